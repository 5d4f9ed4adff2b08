"""kfanim.rotations against scipy.spatial.transform and closed forms, plus properties."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.linalg import polar
from scipy.spatial.transform import Rotation, Slerp

import kfanim as kf
from kfanim import rotations

ORDERS = rotations.AXIS_ORDERS
TAIT_BRYAN = rotations.TAIT_BRYAN_ORDERS
PROPER = rotations.PROPER_EULER_ORDERS
KINDS = ("fixed", "euler")
RNG_SEED = 20240917


def scipy_sequence(order: str, kind: str) -> str:
    """scipy spells rotations about the fixed axes lowercase, about the moving axes uppercase."""
    return order if kind == "fixed" else order.upper()


def forward(kind: str):
    return kf.fixed_angles if kind == "fixed" else kf.euler_angles


def random_angles(count: int, seed: int = RNG_SEED) -> np.ndarray:
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-np.pi, np.pi, (count, 3))
    # include the extremes: +-pi and the lock values of both families
    angles[:6] = [
        [np.pi, np.pi / 2, -np.pi],
        [-np.pi, -np.pi / 2, np.pi],
        [0.0, 0.0, 0.0],
        [np.pi, np.pi, np.pi],
        [0.3, np.pi / 2 - 1e-7, -0.4],
        [0.3, 1e-7, -0.4],
    ]
    return angles


def as_wxyz(rotation: Rotation) -> np.ndarray:
    return rotation.as_quat(scalar_first=True)


def same_rotation_quat(q1, q2, atol=1e-12) -> bool:
    """q and -q are the same rotation."""
    q1, q2 = np.asarray(q1), np.asarray(q2)
    return np.allclose(np.abs(np.sum(q1 * q2, axis=-1)), 1.0, atol=atol)


def random_rotations(count: int, seed: int = RNG_SEED) -> np.ndarray:
    return Rotation.random(count, rng=np.random.default_rng(seed)).as_matrix()


# hypothesis strategies ----------------------------------------------------------------------
angle = st.floats(-np.pi, np.pi, allow_nan=False)
angle_triples = hnp.arrays(float, 3, elements=angle)
orders = st.sampled_from(ORDERS)
kinds = st.sampled_from(KINDS)
quaternion = hnp.arrays(float, 4, elements=st.floats(-1, 1, allow_nan=False)).filter(
    lambda q: np.linalg.norm(q) > 1e-3
)
unit_interval = st.floats(0.0, 1.0, allow_nan=False)


def assert_rotation(R, atol=1e-12):
    R = np.asarray(R)
    eye = np.broadcast_to(np.eye(3), R.shape)
    np.testing.assert_allclose(np.swapaxes(R, -1, -2) @ R, eye, atol=atol)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=atol)


# elementary rotations -------------------------------------------------------------------------


@pytest.mark.parametrize(("axis", "function"), [("x", kf.rot_x), ("y", kf.rot_y), ("z", kf.rot_z)])
def test_elementary_rotations_match_scipy(axis, function):
    theta = np.linspace(-np.pi, np.pi, 25)
    np.testing.assert_allclose(
        function(theta), Rotation.from_euler(axis, theta[:, None]).as_matrix(), atol=1e-15
    )
    assert function(0.7).shape == (3, 3)
    np.testing.assert_allclose(function(0.7), kf.axis_rotation(axis, 0.7))


def test_slide_rot_y_is_the_turn_the_other_way():
    """Note (slides): the printed R_y has the sines swapped; it is R_y(-theta)."""
    theta = 0.4
    c, s = np.cos(theta), np.sin(theta)
    slide = np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])
    np.testing.assert_allclose(slide, kf.rot_y(-theta), atol=1e-15)
    assert not np.allclose(slide, kf.rot_y(theta))
    # the right-handed R_y turns z towards x
    np.testing.assert_allclose(kf.rot_y(np.pi / 2) @ [0, 0, 1], [1, 0, 0], atol=1e-15)


def test_right_handed_turns_x_to_y_to_z():
    np.testing.assert_allclose(kf.rot_z(np.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(kf.rot_x(np.pi / 2) @ [0, 1, 0], [0, 0, 1], atol=1e-15)


# fixed and Euler angles -----------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", ORDERS)
def test_angles_to_matrices_match_scipy_for_every_order(order, kind):
    angles = random_angles(400)
    expected = Rotation.from_euler(scipy_sequence(order, kind), angles).as_matrix()
    np.testing.assert_allclose(forward(kind)(angles, order), expected, atol=2e-15)


def test_fixed_xyz_is_the_slides_product_and_euler_yxz_the_yaw_pitch_roll():
    a, b, c = 0.3, -1.1, 2.0
    np.testing.assert_allclose(
        kf.fixed_angles([a, b, c], "xyz"), kf.rot_z(c) @ kf.rot_y(b) @ kf.rot_x(a), atol=1e-15
    )
    # the lesson: R_y(a) R_x(b) R_y(-a) R_y(a) = R_y(a) R_x(b), then roll in local space
    yaw_pitch = kf.rot_y(a) @ kf.rot_x(b) @ kf.rot_y(-a) @ kf.rot_y(a)
    local_roll = yaw_pitch @ kf.rot_z(c) @ np.linalg.inv(yaw_pitch)
    np.testing.assert_allclose(
        kf.euler_angles([a, b, c], "yxz"), local_roll @ yaw_pitch, atol=1e-14
    )
    np.testing.assert_allclose(
        kf.euler_angles([a, b, c]), kf.rot_y(a) @ kf.rot_x(b) @ kf.rot_z(c), atol=1e-15
    )


def test_the_lessons_example_10_45_90_degrees_xyz():
    angles = np.radians([10.0, 45.0, 90.0])
    expected = Rotation.from_euler("xyz", angles).as_matrix()
    np.testing.assert_allclose(kf.fixed_angles(angles, "xyz"), expected, atol=1e-15)


@given(angles=angle_triples, order=orders)
def test_fixed_angles_equal_euler_angles_of_reversed_order(angles, order):
    """Fixed xyz with (a, b, c) is Euler zyx with (c, b, a), and so for every order."""
    np.testing.assert_allclose(
        kf.fixed_angles(angles, order), kf.euler_angles(angles[::-1], order[::-1]), atol=1e-15
    )


_QUARTER_TURNS = st.integers(-4, 4).map(lambda k: k * 90.0)  # 0 and 180 among them, and more


def _degrees_from(value: float, target: float) -> float:
    """How far ``value`` is from ``target`` (degrees), up to whole turns."""
    return abs((value - target + 180.0) % 360.0 - 180.0)


@given(
    degrees=st.lists(
        st.one_of(_QUARTER_TURNS, st.floats(-400.0, 400.0, allow_nan=False)), min_size=3, max_size=3
    ),
    same_ends=st.booleans(),
)
@example(degrees=[10.0, 45.0, 90.0], same_ends=False)  # the lesson's 57.0 degrees apart
@example(degrees=[10.0, 45.0, 370.0], same_ends=False)  # t1 = t3 up to a whole turn
@example(degrees=[10.0, 0.0, 90.0], same_ends=False)  # t2 = 0
@example(degrees=[30.0, 180.0, 210.0], same_ends=False)  # two half turns
@example(degrees=[10.0, 180.0, 90.0], same_ends=False)  # t2 = 180 alone is not enough
@example(degrees=[0.0, 90.0, 180.0], same_ends=False)  # t3 - t1 = 180 alone is not enough
def test_fixed_and_euler_zxz_of_the_same_angles_agree_only_where_lesson_08_says(degrees, same_ends):
    """Lesson 08: fixed zxz and Euler zxz of the same (t1, t2, t3) are one rotation exactly when
    t1 = t3, t2 = 0, or t2 and t3 - t1 are both 180 degrees (each up to whole turns)."""
    if same_ends:
        degrees[2] = degrees[0] + 360.0 * round(degrees[2] / 360.0)
    t1, t2, t3 = degrees
    ends, middle = _degrees_from(t3 - t1, 0.0), _degrees_from(t2, 0.0)
    half_turns = max(_degrees_from(t2, 180.0), _degrees_from(t3 - t1, 180.0))
    # Within a degree of a case (but not on it) the two differ by little: not asked here.
    assume(all(d < 1e-9 or d >= 1.0 for d in (ends, middle, half_turns)))
    angles = np.radians(degrees)
    apart = np.degrees(
        kf.rotation_angle(kf.fixed_angles(angles, "zxz"), kf.euler_angles(angles, "zxz"))
    )
    said = ends < 1e-9 or middle < 1e-9 or half_turns < 1e-9
    assert (apart < 1e-6) == said, (degrees, apart)
    if not said:
        assert apart > 1e-3, (degrees, apart)


def test_fixed_xyz_equals_euler_zyx_reversed_example():
    a, b, c = np.radians([10.0, 45.0, 90.0])
    np.testing.assert_allclose(
        kf.fixed_angles([a, b, c], "xyz"), kf.euler_angles([c, b, a], "zyx"), atol=1e-15
    )


@given(angles=angle_triples, order=orders, kind=kinds)
def test_angle_triples_give_rotations(angles, order, kind):
    assert_rotation(forward(kind)(angles, order))


def test_angles_vectorize_over_leading_axes():
    angles = random_angles(30).reshape(2, 5, 3, 3)[..., 0, :]
    assert kf.fixed_angles(angles).shape == (2, 5, 3, 3)
    np.testing.assert_allclose(kf.euler_angles(angles, "zxz")[1, 3], kf.euler_angles(
        angles[1, 3], "zxz"))  # fmt: skip
    assert kf.rot_x(np.zeros((4, 2))).shape == (4, 2, 3, 3)


# angles from a matrix -------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", ORDERS)
def test_angles_from_matrix_round_trip_and_match_scipy_as_euler(order, kind):
    matrices = random_rotations(300)
    angles, locked = kf.angles_from_matrix(matrices, order, kind, return_locked=True)
    assert not locked.any()
    np.testing.assert_allclose(forward(kind)(angles, order), matrices, atol=2e-15)
    expected = Rotation.from_matrix(matrices).as_euler(scipy_sequence(order, kind))
    # the same angles (away from lock): compare on the circle
    np.testing.assert_allclose(np.sin(angles - expected), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cos(angles - expected), 1.0, atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", ORDERS)
def test_angle_ranges(order, kind):
    angles = kf.angles_from_matrix(random_rotations(300), order, kind)
    assert (np.abs(angles[:, [0, 2]]) <= np.pi).all()
    middle = angles[:, 1]
    if order in PROPER:
        assert ((middle >= 0) & (middle <= np.pi)).all()
    else:
        assert (np.abs(middle) <= np.pi / 2).all()


def test_named_inverses_are_angles_from_matrix():
    R = random_rotations(5)
    np.testing.assert_array_equal(
        kf.fixed_angles_from_matrix(R, "zxz"), kf.angles_from_matrix(R, "zxz", "fixed")
    )
    np.testing.assert_array_equal(
        kf.euler_angles_from_matrix(R), kf.angles_from_matrix(R, "yxz", "euler")
    )
    np.testing.assert_allclose(kf.fixed_angles(kf.fixed_angles_from_matrix(R)), R, atol=2e-15)


#: Entries of a rotation matrix lie in [-1, 1]; forward map and inverse each round a few times
#: (three sines and cosines, two products and a sum per entry; atan2/arccos of such entries), so
#: away from the lock the round trip reproduces every entry to a few ulp of 1: 16 eps bounds it.
ROUND_TRIP_ULPS = 16 * np.finfo(float).eps


def lock_distance_sine(middle: float, order: str) -> float:
    """sin of the middle angle's distance from gimbal lock (0 or pi proper, +-pi/2 Tait-Bryan)."""
    return abs(np.sin(middle)) if order in PROPER else abs(np.cos(middle))


@given(angles=angle_triples, order=orders, kind=kinds)
# Found by hypothesis on a fresh clone: a middle angle of -6.5e-15 is 6.5e-15 from the lock of a
# proper order; locked, the round trip is off by twice that (1.3e-14), more than 3e-15.
@example(angles=np.full(3, -6.5e-15), order="xyx", kind="fixed")
def test_matrix_angles_matrix_round_trip(angles, order, kind):
    R = forward(kind)(angles, order)
    back, locked = kf.angles_from_matrix(R, order, kind, return_locked=True)
    # Derived bound: a few ulp; within GIMBAL_LOCK_TOLERANCE of the lock the last angle is set to
    # 0, which moves the matrix by at most 2 sin(d), d the middle angle's distance from the lock.
    tolerance = ROUND_TRIP_ULPS
    if locked:
        tolerance += 2 * lock_distance_sine(angles[1], order)
    np.testing.assert_allclose(forward(kind)(back, order), R, rtol=0, atol=tolerance)


def test_round_trip_bound_is_tight_enough_to_fail():
    """The derived bound is not loose: the found case misses it without the lock term."""
    angles, order = np.full(3, -6.5e-15), "xyx"
    R = kf.fixed_angles(angles, order)
    back, locked = kf.angles_from_matrix(R, order, "fixed", return_locked=True)
    error = np.abs(kf.fixed_angles(back, order) - R).max()
    assert locked
    assert ROUND_TRIP_ULPS < error <= ROUND_TRIP_ULPS + 2 * lock_distance_sine(angles[1], order)


@given(
    first=angle,
    last=angle,
    offset=st.floats(1e-12, 1e-2),
    side=st.sampled_from([-1.0, 1.0]),
    order=orders,
    kind=kinds,
)
def test_round_trip_stays_accurate_right_next_to_the_lock(first, last, offset, side, order, kind):
    if order in PROPER:
        middle = offset if side < 0 else np.pi - offset
    else:
        middle = side * (np.pi / 2 - offset)
    R = forward(kind)([first, middle, last], order)
    back, locked = kf.angles_from_matrix(R, order, kind, return_locked=True)
    # treated as locked within the tolerance: then the matrix is off by about the offset
    assert locked == (offset < kf.GIMBAL_LOCK_TOLERANCE)
    tolerance = ROUND_TRIP_ULPS + (2 * offset if locked else 0.0)
    np.testing.assert_allclose(forward(kind)(back, order), R, atol=tolerance)
    np.testing.assert_allclose(back[1], middle, atol=1e-14)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", ORDERS)
def test_gimbal_lock_sets_the_last_angle_to_zero_and_warns(order, kind):
    lock_values = (0.0, np.pi) if order in PROPER else (np.pi / 2, -np.pi / 2)
    for middle in lock_values:
        angles = np.array([[0.3, middle, 0.5], [-2.0, middle, 2.9]])
        R = forward(kind)(angles, order)
        with pytest.warns(kf.GimbalLockWarning, match="last angle is set to 0"):
            back = kf.angles_from_matrix(R, order, kind)
        np.testing.assert_allclose(back[:, 2], 0.0, atol=0)
        np.testing.assert_allclose(back[:, 1], middle, atol=1e-15)
        np.testing.assert_allclose(forward(kind)(back, order), R, atol=3e-15)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            flagged, locked = kf.angles_from_matrix(R, order, kind, return_locked=True)
        assert locked.tolist() == [True, True]
        np.testing.assert_array_equal(flagged, back)


def test_gimbal_lock_warning_is_a_user_warning():
    assert issubclass(kf.GimbalLockWarning, UserWarning)


def test_lock_flag_is_per_matrix():
    R = kf.fixed_angles([[0.1, 0.2, 0.3], [0.1, np.pi / 2, 0.3]], "xyz")
    _, locked = kf.fixed_angles_from_matrix(R, "xyz", return_locked=True)
    assert locked.tolist() == [False, True]


# gimbal-lock measure and the angle-rate Jacobian ----------------------------------------------


def finite_difference_jacobian(angles, order, kind, step=1e-6):
    """Columns: vee(dR/d angle_i R^T), the angular velocity per unit angle rate (world frame)."""
    R = forward(kind)(angles, order)
    columns = []
    for i in range(3):
        delta = step * np.eye(3)[i]
        dR = (forward(kind)(angles + delta, order) - forward(kind)(angles - delta, order)) / (
            2 * step
        )
        omega = dR @ R.T
        columns.append([omega[2, 1], omega[0, 2], omega[1, 0]])
    return np.array(columns).T


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", ORDERS)
def test_angle_rate_jacobian_matches_finite_differences(order, kind):
    rng = np.random.default_rng(RNG_SEED)
    for angles in rng.uniform(-np.pi, np.pi, (4, 3)):
        J = kf.angle_rate_jacobian(angles, order, kind)
        np.testing.assert_allclose(J, finite_difference_jacobian(angles, order, kind), atol=1e-8)
        R = forward(kind)(angles, order)
        np.testing.assert_allclose(
            kf.angle_rate_jacobian(angles, order, kind, frame="body"), R.T @ J, atol=1e-14
        )


@given(angles=angle_triples, order=orders, kind=kinds)
def test_gimbal_lock_measure_is_the_smallest_singular_value(angles, order, kind):
    J = kf.angle_rate_jacobian(angles, order, kind)
    smallest = np.linalg.svd(J, compute_uv=False)[-1]
    measure = kf.gimbal_lock_measure(angles, order, kind)
    assert 0.0 <= measure <= 1.0
    np.testing.assert_allclose(measure, smallest, atol=1e-7)


@pytest.mark.parametrize("order", ORDERS)
def test_gimbal_lock_measure_is_zero_at_lock_and_one_far_away(order):
    far, locked = (np.pi / 2, 0.0) if order in PROPER else (0.0, np.pi / 2)
    assert kf.gimbal_lock_measure([0.4, far, -0.2], order) == pytest.approx(1.0)
    assert kf.gimbal_lock_measure([0.4, locked, -0.2], order) == pytest.approx(0.0, abs=1e-7)
    assert kf.gimbal_lock_measure(np.zeros((7, 3)), order).shape == (7,)


def test_at_pitch_90_roll_and_yaw_make_the_same_motion():
    """The lesson's gimbal lock: with pitch 90 degrees, turning the first and last angle moves
    the object about the same axis."""
    J = kf.angle_rate_jacobian([0.3, np.pi / 2, -0.5], "yxz", "euler")
    np.testing.assert_allclose(np.abs(J[:, 0] @ J[:, 2]), 1.0, atol=1e-15)
    assert np.linalg.matrix_rank(J, tol=1e-9) == 2


def scipy_turn_axes(angles, order, kind, step=1e-5):
    """Axis k: rotation vector of R(a + step e_k) R(a - step e_k)^-1 (scipy), normalised."""
    sequence = scipy_sequence(order, kind)
    axes = []
    for k in range(3):
        delta = step * np.eye(3)[k]
        turn = (
            Rotation.from_euler(sequence, angles + delta)
            * Rotation.from_euler(sequence, angles - delta).inv()
        )
        vector = turn.as_rotvec()
        axes.append(vector / np.linalg.norm(vector))
    return np.array(axes)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", ORDERS)
def test_rotation_axes_match_scipy_finite_differences(order, kind):
    angles = random_angles(8)[2:]  # extremes (zero, +-pi, near lock) and random triples
    axes = kf.rotation_axes(angles, order, kind)
    assert axes.shape == (angles.shape[0], 3, 3)
    for one, found in zip(angles, axes, strict=True):
        np.testing.assert_allclose(found, scipy_turn_axes(one, order, kind), atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(axes, axis=-1), 1.0, atol=1e-14)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("order", TAIT_BRYAN)
def test_first_and_last_axes_are_parallel_at_pitch_90(order, kind):
    rng = np.random.default_rng(RNG_SEED)
    angles = rng.uniform(-np.pi, np.pi, (6, 3))
    angles[:3, 1], angles[3:, 1] = np.pi / 2, -np.pi / 2
    axes = kf.rotation_axes(angles, order, kind)
    between = kf.angle_between(axes[:, 0], axes[:, 2])
    np.testing.assert_allclose(np.minimum(between, np.pi - between), 0.0, atol=1e-7)
    np.testing.assert_allclose(kf.angle_between(axes[:, 0], axes[:, 2], undirected=True), 0.0,
                               atol=1e-7)  # fmt: skip
    # away from lock they meet at 90 - |pitch| (closed form: cosine sin(pitch))
    pitch = np.radians(25.0)
    axes = kf.rotation_axes([0.4, pitch, -0.7], order, kind)
    assert kf.angle_between(axes[0], axes[2], undirected=True) == pytest.approx(np.pi / 2 - pitch)


def test_angle_between_matches_arccos_and_broadcasts():
    rng = np.random.default_rng(RNG_SEED)
    u, v = rng.normal(size=(50, 3)), rng.normal(scale=3.0, size=(50, 3))
    cosine = np.sum(u * v, axis=1) / np.linalg.norm(u, axis=1) / np.linalg.norm(v, axis=1)
    np.testing.assert_allclose(kf.angle_between(u, v), np.arccos(cosine), atol=1e-12)
    np.testing.assert_allclose(kf.angle_between(u, v, undirected=True),
                               np.arccos(np.abs(cosine)), atol=1e-12)  # fmt: skip
    assert kf.angle_between(u[0], v).shape == (50,)
    assert kf.angle_between([1, 0, 0], [-1, 1e-9, 0]) == pytest.approx(np.pi - 1e-9, abs=1e-15)
    assert kf.angle_between([1, 0, 0], [1, 1e-9, 0]) == pytest.approx(1e-9, rel=1e-6)
    with pytest.raises(ValueError, match=r"v\[1\] is the zero vector; it has no direction"):
        kf.angle_between([1, 0, 0], [[1, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match=r"u must have shape \(3,\) or \(\.\.\., 3\)"):
        kf.angle_between([1, 0], [1, 0, 0])


# rigid transformations ------------------------------------------------------------------------


def homogeneous(R, t):
    H = np.eye(4)
    H[:3, :3], H[:3, 3] = R, t
    return H


def test_compose_invert_and_apply_agree_with_4x4_matrices():
    rng = np.random.default_rng(RNG_SEED)
    R1, R2 = random_rotations(2)
    t1, t2 = rng.normal(size=(2, 3))
    R, t = kf.compose_rigid(R2, t2, R1, t1)
    np.testing.assert_allclose(homogeneous(R, t), homogeneous(R2, t2) @ homogeneous(R1, t1))
    assert_rotation(R)  # the composition of rigid transformations is rigid
    Ri, ti = kf.invert_rigid(R1, t1)
    np.testing.assert_allclose(homogeneous(Ri, ti), np.linalg.inv(homogeneous(R1, t1)), atol=1e-14)
    points = rng.normal(size=(50, 3))
    np.testing.assert_allclose(kf.apply_rigid(R1, t1, points), points @ R1.T + t1, atol=1e-14)
    second_after_first = kf.apply_rigid(R2, t2, kf.apply_rigid(R1, t1, points))
    np.testing.assert_allclose(kf.apply_rigid(R, t, points), second_after_first, atol=1e-14)


def test_rigid_transform_object():
    rng = np.random.default_rng(RNG_SEED)
    R1, R2 = random_rotations(2)
    first, second = kf.rigid(R1, [1, 2, 3]), kf.rigid(R2, rng.normal(size=3))
    both = second @ first
    points = rng.normal(size=(20, 3))
    np.testing.assert_allclose(both(points), second(first(points)), atol=1e-14)
    np.testing.assert_allclose((both.inverse() @ both)(points), points, atol=1e-14)
    np.testing.assert_allclose(both.as_matrix(), second.as_matrix() @ first.as_matrix())
    np.testing.assert_array_equal(kf.rigid(R1).translation, np.zeros(3))


@pytest.mark.parametrize("count", [1, 2047, 2048, 32768 + 2049, 70001])
def test_apply_rigid_writes_into_out_for_every_block_size(count):
    """Block and tile boundaries of the fast path: the result is points @ R.T + t."""
    rng = np.random.default_rng(count)
    R, t = random_rotations(1)[0], rng.normal(size=3)
    points = rng.normal(size=(count, 3))
    out = np.empty_like(points)
    result = kf.apply_rigid(R, t, points, out=out)
    assert result is out
    np.testing.assert_allclose(out, points @ R.T + t, atol=1e-14)
    in_place = points.copy()
    kf.apply_rigid(R, t, in_place, out=in_place)
    np.testing.assert_allclose(in_place, points @ R.T + t, atol=1e-14)


def test_apply_rigid_keeps_float32_vertices_float32():
    rng = np.random.default_rng(RNG_SEED)
    R, t = random_rotations(1)[0], rng.normal(size=3)
    points = rng.normal(size=(5000, 3)).astype(np.float32)
    out = np.empty_like(points)
    assert kf.apply_rigid(R, t, points, out=out) is out
    assert kf.apply_rigid(R, t, points).dtype == np.float32
    np.testing.assert_allclose(out, points.astype(float) @ R.T + t, atol=1e-5)


def test_apply_rigid_takes_any_matrix_and_stacks():
    rng = np.random.default_rng(RNG_SEED)
    shear = kf.matrix_lerp(np.eye(3), kf.rot_z(np.pi / 2), 0.5)
    points = rng.normal(size=(10, 3))
    np.testing.assert_allclose(kf.apply_rigid(shear, np.zeros(3), points), points @ shear.T)
    Rs, ts = random_rotations(4), rng.normal(size=(4, 3))
    stacked = kf.apply_rigid(Rs, ts, np.broadcast_to(points, (4, 10, 3)))
    for R, t, moved in zip(Rs, ts, stacked, strict=True):
        np.testing.assert_allclose(moved, points @ R.T + t, atol=1e-14)


# matrix interpolation and re-orthonormalization -----------------------------------------------


def slide_permutation() -> np.ndarray:
    """The slide's second matrix: rows (0 1 0), (0 0 1), (1 0 0); each row has one 1."""
    P = np.zeros((3, 3))
    P[[0, 1, 2], [1, 2, 0]] = 1.0
    return P


def test_the_lessons_lerp_example_is_half_of_i_plus_p():
    P = slide_permutation()
    assert kf.is_rotation(P)  # a rotation: 120 degrees about (1, 1, 1)
    assert kf.rotation_angle(P) == pytest.approx(2 * np.pi / 3)
    half = kf.matrix_lerp(np.eye(3), P, 0.5)
    np.testing.assert_allclose(half, 0.5 * (np.eye(3) + P))
    assert not kf.is_rotation(half)
    report = kf.orthonormality(half)
    np.testing.assert_allclose(report.column_lengths, np.linalg.norm(half, axis=0))
    np.testing.assert_allclose(report.determinant, np.linalg.det(half))
    assert report.determinant < 1  # it shrinks volumes


def test_matrix_lerp_stacks_over_u_and_hits_the_keys():
    R1, R2 = random_rotations(2)
    u = np.linspace(0, 1, 9)
    path = kf.matrix_lerp(R1, R2, u)
    assert path.shape == (9, 3, 3)
    np.testing.assert_allclose(path[0], R1)
    np.testing.assert_allclose(path[-1], R2)
    np.testing.assert_allclose(path[3], (1 - u[3]) * R1 + u[3] * R2)


def orthonormality_oracle(M):
    a, b, c = M.T

    def angle(p, q):  # noqa: E306
        return np.arccos(np.clip(p @ q / np.linalg.norm(p) / np.linalg.norm(q), -1, 1))

    return (
        np.sqrt(np.sum((M.T @ M - np.eye(3)) ** 2)),
        np.linalg.det(M),
        [np.linalg.norm(a), np.linalg.norm(b), np.linalg.norm(c)],
        [angle(a, b), angle(b, c), angle(c, a)],
    )


@given(M=hnp.arrays(float, (3, 3), elements=st.floats(-2, 2, allow_nan=False)))
def test_orthonormality_report(M):
    assume(np.linalg.norm(M, axis=0).min() > 1e-3)
    report = kf.orthonormality(M)
    error, det, lengths, angles = orthonormality_oracle(M)
    np.testing.assert_allclose(report.orthogonality_error, error, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(report.determinant, det, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(report.column_lengths, lengths, rtol=1e-12)
    np.testing.assert_allclose(report.column_angles, angles, atol=1e-7)


def test_orthonormality_of_a_rotation_and_a_mirror():
    R = random_rotations(1)[0]
    report = kf.orthonormality(R)
    assert report.orthogonality_error < 1e-14
    np.testing.assert_allclose(report.column_angles, np.pi / 2, atol=1e-14)
    mirror = R @ np.diag([1.0, 1.0, -1.0])
    assert kf.is_rotation(R) and not kf.is_rotation(mirror)
    assert kf.orthonormality(mirror).determinant == pytest.approx(-1.0)
    assert kf.is_rotation(np.stack([R, mirror])).tolist() == [True, False]


perturbations = hnp.arrays(float, (3, 3), elements=st.floats(-0.3, 0.3, allow_nan=False))


@given(angles=angle_triples, noise=perturbations, method=st.sampled_from(["cross", "svd"]))
def test_reorthonormalize_returns_a_rotation(angles, noise, method):
    M = kf.fixed_angles(angles) + noise
    assert_rotation(kf.reorthonormalize(M, method), atol=1e-12)


@given(angles=angle_triples, noise=perturbations)
def test_svd_is_the_nearest_rotation(angles, noise):
    M = kf.fixed_angles(angles) + noise
    svd, cross = kf.reorthonormalize(M, "svd"), kf.reorthonormalize(M, "cross")
    assert np.linalg.norm(M - svd) <= np.linalg.norm(M - cross) + 1e-12
    unitary, _ = polar(M)  # scipy's polar factor is the nearest orthogonal matrix
    if np.linalg.det(unitary) > 0:
        np.testing.assert_allclose(svd, unitary, atol=1e-9)


@given(angles=angle_triples, noise=perturbations)
def test_cross_keeps_the_first_column_direction_and_ignores_the_second(angles, noise):
    M = kf.fixed_angles(angles) + noise
    R = kf.reorthonormalize(M, "cross")
    np.testing.assert_allclose(R[:, 0], M[:, 0] / np.linalg.norm(M[:, 0]), atol=1e-14)
    other = M.copy()
    other[:, 1] = 0.0
    np.testing.assert_allclose(kf.reorthonormalize(other, "cross"), R, atol=1e-14)


def test_reorthonormalize_leaves_rotations_alone():
    R = random_rotations(10)
    for method in ("cross", "svd"):
        np.testing.assert_allclose(kf.reorthonormalize(R, method), R, atol=1e-14)


def test_cross_on_the_lessons_example_and_the_slides_step_two():
    """Note (slides): b = a x c~ gives the frame turned 180 degrees about a, far from M."""
    M = kf.matrix_lerp(np.eye(3), slide_permutation(), 0.5)
    a_tilde, c_tilde = M[:, 0], M[:, 2]
    a = a_tilde / np.linalg.norm(a_tilde)
    b = np.cross(c_tilde, a)
    b /= np.linalg.norm(b)
    ours = kf.reorthonormalize(M, "cross")
    np.testing.assert_allclose(ours, np.column_stack([a, b, np.cross(a, b)]), atol=1e-15)
    slide_b = np.cross(a, c_tilde)
    slide_b /= np.linalg.norm(slide_b)
    slide = np.column_stack([a, slide_b, np.cross(a, slide_b)])
    assert np.linalg.det(slide) == pytest.approx(1.0)
    np.testing.assert_allclose(slide, ours @ np.diag([1.0, -1.0, -1.0]), atol=1e-15)
    assert kf.rotation_angle(slide, ours) == pytest.approx(np.pi)
    assert np.linalg.norm(M - slide) > np.linalg.norm(M - ours) + 1.0


def gram_schmidt_a_then_c(M):
    """The oracle for 'cross': numpy's QR of the columns (a~, c~) gives a and c (signs made
    positive along a~ and c~), and b completes the right-handed frame: b = c x a."""
    Q, upper = np.linalg.qr(M[:, [0, 2]])
    a, c = (Q * np.sign(np.diag(upper))).T
    return np.column_stack([a, np.cross(c, a), c])


@given(angles=angle_triples, noise=perturbations)
def test_cross_is_gram_schmidt_of_a_and_c_and_close_to_scipys_nearest_rotation(angles, noise):
    """Independent of the formula: a QR factorization, and scipy's polar factor. The slide's
    b = a x c~ would be the same rotation turned 180 degrees about a, far from both."""
    M = kf.fixed_angles(angles) + noise
    cross = kf.reorthonormalize(M, "cross")
    np.testing.assert_allclose(cross, gram_schmidt_a_then_c(M), atol=1e-12)
    unitary, _ = polar(M)
    assume(np.linalg.det(unitary) > 0)
    assert kf.rotation_angle(cross, unitary) < 2.5 * np.linalg.norm(noise) + 1e-12


def test_reorthonormalize_stacks():
    M = kf.matrix_lerp(*random_rotations(2), np.linspace(0, 1, 7))
    cross, svd = kf.reorthonormalize(M, "cross"), kf.reorthonormalize(M, "svd")
    assert cross.shape == svd.shape == (7, 3, 3)
    np.testing.assert_allclose(cross, [gram_schmidt_a_then_c(m) for m in M], atol=1e-12)
    np.testing.assert_allclose(svd, [polar(m)[0] for m in M], atol=1e-12)


# quaternions ----------------------------------------------------------------------------------


def near_half_turns(count: int) -> np.ndarray:
    rng = np.random.default_rng(RNG_SEED)
    axes = rng.normal(size=(count, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    axes[:3] = np.eye(3)  # exactly about x, y and z
    angles = np.pi - np.concatenate([[0.0, 0.0, 0.0], np.logspace(-16, -2, count - 3)])
    return Rotation.from_rotvec(axes * angles[:, None]).as_matrix()


@pytest.mark.parametrize("matrices", [random_rotations(500), near_half_turns(60)])
def test_quat_from_matrix_matches_scipy_up_to_sign(matrices):
    ours = kf.quat_from_matrix(matrices)
    expected = as_wxyz(Rotation.from_matrix(matrices))
    assert same_rotation_quat(ours, expected)
    np.testing.assert_allclose(np.linalg.norm(ours, axis=-1), 1.0, atol=1e-15)
    assert (ours[:, 0] >= 0).all()
    np.testing.assert_allclose(kf.quat_to_matrix(ours), matrices, atol=2e-15)


def test_quat_from_matrix_exact_half_turns():
    for axis, R in zip(np.eye(3), (kf.rot_x(np.pi), kf.rot_y(np.pi), kf.rot_z(np.pi)), strict=True):
        q = kf.quat_from_matrix(R)
        np.testing.assert_allclose(np.abs(q), np.concatenate([[0.0], axis]), atol=1e-15)


@given(q=quaternion)
def test_matrix_quaternion_matrix_round_trip(q):
    R = kf.quat_to_matrix(q)
    assert_rotation(R, atol=1e-14)
    np.testing.assert_allclose(R, Rotation.from_quat(q, scalar_first=True).as_matrix(), atol=1e-14)
    back = kf.quat_from_matrix(R)
    assert same_rotation_quat(back, q / np.linalg.norm(q))
    np.testing.assert_allclose(kf.quat_to_matrix(back), R, atol=2e-15)


def test_quat_from_axis_angle_matches_scipy_rotvec():
    rng = np.random.default_rng(RNG_SEED)
    axes = rng.normal(size=(50, 3))
    angles = rng.uniform(-2 * np.pi, 2 * np.pi, 50)
    q = kf.quat_from_axis_angle(axes, angles)
    unit = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    expected = as_wxyz(Rotation.from_rotvec(unit * angles[:, None]))
    assert same_rotation_quat(q, expected)
    axis, angle = kf.quat_to_axis_angle(q)
    np.testing.assert_allclose(
        axis * angle[:, None], Rotation.from_quat(q, scalar_first=True).as_rotvec(), atol=1e-14
    )
    assert ((angle >= 0) & (angle <= np.pi)).all()
    R = kf.quat_to_matrix(q)
    np.testing.assert_allclose(kf.rotation_vector(R), Rotation.from_matrix(R).as_rotvec(),
                               atol=1e-13)  # fmt: skip


def test_axis_angle_of_the_identity():
    axis, angle = kf.quat_to_axis_angle([1.0, 0, 0, 0])
    assert angle == 0.0
    np.testing.assert_array_equal(axis, [1.0, 0.0, 0.0])


@given(q1=quaternion, q2=quaternion)
def test_quat_multiply_is_matrix_product_and_matches_scipy(q1, q2):
    product = kf.quat_multiply(q1, q2)
    np.testing.assert_allclose(
        kf.quat_to_matrix(product), kf.quat_to_matrix(q1) @ kf.quat_to_matrix(q2), atol=1e-13
    )
    expected = Rotation.from_quat(q1, scalar_first=True) * Rotation.from_quat(q2, scalar_first=True)
    assert same_rotation_quat(kf.quat_normalize(product), as_wxyz(expected), atol=1e-12)


@given(q=quaternion)
def test_conjugate_inverse_normalize_and_apply(q):
    unit = kf.quat_normalize(q)
    np.testing.assert_allclose(np.linalg.norm(unit), 1.0)
    identity = kf.quat_multiply(unit, kf.quat_conjugate(unit))
    np.testing.assert_allclose(identity, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(kf.quat_multiply(q, kf.quat_inverse(q)), [1, 0, 0, 0], atol=1e-14)
    vectors = np.array([[1.0, 2.0, 3.0], [-0.5, 0.0, 4.0]])
    np.testing.assert_allclose(
        kf.quat_apply(q, vectors), Rotation.from_quat(q, scalar_first=True).apply(vectors),
        atol=1e-13,
    )  # fmt: skip


# slerp and nlerp ------------------------------------------------------------------------------


def test_slerp_matches_scipy_two_keys():
    keys = Rotation.random(2, rng=np.random.default_rng(RNG_SEED))
    q1, q2 = as_wxyz(keys)
    u = np.linspace(0, 1, 101)
    ours = kf.slerp(q1, q2, u)
    assert ours.shape == (101, 4)
    assert same_rotation_quat(ours, as_wxyz(Slerp([0, 1], keys)(u)))
    assert same_rotation_quat(kf.slerp(q1, q2, 0.25), as_wxyz(Slerp([0, 1], keys)(0.25)))


def test_slerp_matches_scipy_for_many_key_pairs():
    keys = Rotation.random(40, rng=np.random.default_rng(RNG_SEED))
    times = np.arange(40.0)
    t = np.linspace(0, 39, 500)
    index = np.minimum(t.astype(int), 38)
    quats = as_wxyz(keys)
    ours = kf.slerp(quats[index], quats[index + 1], t - index)
    assert same_rotation_quat(ours, as_wxyz(Slerp(times, keys)(t)))


@given(q1=quaternion, q2=quaternion, u=unit_interval)
def test_slerp_stays_unit_and_pairs_agree_with_two_keys(q1, q2, u):
    one = kf.slerp(q1, q2, u)
    np.testing.assert_allclose(np.linalg.norm(one), 1.0, atol=1e-14)
    paired = kf.slerp(np.stack([q1, q1]), np.stack([q2, q2]), np.array([u, u]))
    np.testing.assert_allclose(paired, np.stack([one, one]), atol=1e-14)


@given(q1=quaternion, q2=quaternion)
def test_slerp_moves_at_constant_speed_along_the_shorter_arc(q1, q2):
    u = np.linspace(0, 1, 33)
    path = kf.slerp(q1, q2, u)
    np.testing.assert_allclose(np.linalg.norm(path, axis=1), 1.0, atol=1e-14)
    matrices = kf.quat_to_matrix(path)
    R1, R2 = kf.quat_to_matrix(q1), kf.quat_to_matrix(q2)
    np.testing.assert_allclose(matrices[0], R1, atol=1e-14)
    np.testing.assert_allclose(matrices[-1], R2, atol=1e-14)
    total = kf.rotation_angle(R1, R2)  # the shorter arc: at most pi
    steps = kf.rotation_angle(matrices[:-1], matrices[1:])
    np.testing.assert_allclose(steps, total / 32, atol=1e-7)
    np.testing.assert_allclose(steps.sum(), total, atol=1e-7)
    # flipping the sign of a key (the same rotation) does not change the path
    assert same_rotation_quat(kf.slerp(q1, -q2, u), path)


def test_slerp_takes_the_shorter_arc_when_keys_point_apart():
    q1 = kf.quat_from_axis_angle([0, 0, 1], 0.0)
    q2 = -kf.quat_from_axis_angle([0, 0, 1], 0.5)  # same rotation as +0.5 rad, dot < 0
    middle = kf.slerp(q1, q2, 0.5)
    assert kf.rotation_angle(kf.quat_to_matrix(middle), kf.rot_z(0.25)) < 1e-14


@given(q1=quaternion, q2=quaternion, u=unit_interval)
def test_nlerp_is_unit_and_agrees_with_slerp_at_ends_and_middle(q1, q2, u):
    np.testing.assert_allclose(np.linalg.norm(kf.nlerp(q1, q2, u)), 1.0, atol=1e-14)
    for at in (0.0, 0.5, 1.0):
        assert same_rotation_quat(kf.nlerp(q1, q2, at), kf.slerp(q1, q2, at), atol=1e-12)


@given(q1=quaternion, q2=quaternion, u=unit_interval)
def test_nlerp_is_slerp_at_a_reparametrized_u(q1, q2, u):
    """nlerp's chord point (1-u) q1 + u q2 lies on slerp's arc, at the angle theta with
    tan(theta) = u sin(W) / (1 - u + u cos(W)) (W: the angle between the unit keys). Oracle:
    scipy's Slerp at u' = theta / W."""
    a, b = q1 / np.linalg.norm(q1), q2 / np.linalg.norm(q2)
    b = -b if a @ b < 0 else b
    omega = np.arccos(np.clip(a @ b, -1.0, 1.0))
    assume(omega > 1e-6)
    theta = np.arctan2(u * np.sin(omega), 1 - u + u * np.cos(omega))
    keys = Rotation.from_quat(np.stack([a, b]), scalar_first=True)
    expected = as_wxyz(Slerp([0.0, 1.0], keys)(theta / omega))
    assert same_rotation_quat(kf.nlerp(q1, q2, u), expected, atol=1e-9)


def test_slerp_of_equal_keys_falls_back_to_nlerp():
    q = kf.quat_from_axis_angle([1, 2, 3], 0.7)
    path = kf.slerp(q, q, np.linspace(0, 1, 5))
    np.testing.assert_allclose(path, np.broadcast_to(q, (5, 4)), atol=1e-15)
    np.testing.assert_allclose(kf.slerp(q, -q, 0.3), q, atol=1e-15)
    np.testing.assert_allclose(kf.slerp(np.stack([q, q]), np.stack([q, -q]), 0.3), [q, q])


# angles between rotations and speed along a path ----------------------------------------------


def test_rotation_angle_matches_scipy_including_near_0_and_pi():
    R1 = random_rotations(200)
    R2 = np.concatenate([random_rotations(197, seed=7), near_half_turns(3)])
    expected = (Rotation.from_matrix(R1).inv() * Rotation.from_matrix(R2)).magnitude()
    np.testing.assert_allclose(kf.rotation_angle(R1, R2), expected, atol=1e-13)
    small = kf.rot_x(1e-10)
    assert kf.rotation_angle(small) == pytest.approx(1e-10, rel=1e-6)
    assert kf.rotation_angle(kf.rot_y(np.pi)) == pytest.approx(np.pi)
    assert kf.rotation_angle(kf.rot_y(np.pi - 1e-9)) == pytest.approx(np.pi - 1e-9, abs=1e-15)


def test_angular_speed_and_velocity_of_a_constant_turn():
    u = np.linspace(0, 1, 21)
    matrices = kf.rot_z(2.0 * u)
    np.testing.assert_allclose(kf.angular_speed(matrices, u), 2.0, atol=1e-12)
    velocity = kf.angular_velocity(matrices, u)
    np.testing.assert_allclose(velocity, np.broadcast_to([0, 0, 2.0], (21, 3)), atol=1e-12)
    quats = kf.quat_from_matrix(matrices)
    np.testing.assert_allclose(kf.angular_speed(quats, u), 2.0, atol=1e-12)


def test_matrix_lerp_turns_at_varying_speed_slerp_at_constant_speed():
    R1, R2 = np.eye(3), kf.rot_z(2.5)
    u = np.linspace(0, 1, 41)
    lerp_speed = kf.angular_speed(kf.matrix_lerp(R1, R2, u), u)  # nearest rotations
    q1, q2 = kf.quat_from_matrix(R1), kf.quat_from_matrix(R2)
    slerp_speed = kf.angular_speed(kf.slerp(q1, q2, u), u)
    np.testing.assert_allclose(slerp_speed, 2.5, atol=1e-9)
    assert lerp_speed.max() > 1.5 * lerp_speed.min()
    # both get there: the area under the speed is the total angle
    assert np.trapezoid(lerp_speed, u) == pytest.approx(2.5, rel=1e-2)


def test_total_angle_of_a_slerp_path_is_the_geodesic_angle_between_its_ends():
    start, end = Rotation.random(2, random_state=RNG_SEED)
    u = np.linspace(0.0, 1.0, 41)
    path = Slerp([0.0, 1.0], Rotation.concatenate([start, end]))(u)
    expected = (start.inv() * end).magnitude()
    assert kf.total_angle(path.as_matrix()) == pytest.approx(expected, rel=1e-12)
    quaternions = path.as_quat()[:, [3, 0, 1, 2]]  # scipy is (x, y, z, w); kfanim (w, x, y, z)
    assert kf.total_angle(quaternions) == pytest.approx(expected, rel=1e-12)
    assert kf.total_angle(path.as_matrix()[:1]) == 0.0


def test_total_angle_is_the_integral_of_angular_speed_and_exceeds_the_geodesic():
    rng = np.random.default_rng(RNG_SEED)
    u = np.linspace(0.0, 1.0, 201)
    wobble = np.column_stack([2.0 * u, np.sin(5.0 * u), u**2]) + rng.normal(size=3)
    path = Rotation.from_euler("YXZ", wobble).as_matrix()
    steps = (Rotation.from_matrix(path[:-1]).inv() * Rotation.from_matrix(path[1:])).magnitude()
    total = kf.total_angle(path)
    assert total == pytest.approx(steps.sum(), rel=1e-12)
    assert total == pytest.approx(np.trapezoid(kf.angular_speed(path, u), u), rel=1e-12)
    ends = (Rotation.from_matrix(path[0]).inv() * Rotation.from_matrix(path[-1])).magnitude()
    assert total > ends
    with pytest.raises(ValueError, match=r"rotations must have shape \(n, 3, 3\) or \(n, 4\)"):
        kf.total_angle(np.eye(3))


# the fast trigonometry behind the kernels ----------------------------------------------------


@pytest.mark.parametrize("scale", [1e-9, 1.0, np.pi, 100.0, 1e4])
def test_cos_sin_from_one_tangent_is_accurate(scale):
    theta = np.random.default_rng(RNG_SEED).uniform(-scale, scale, 20000)
    theta[:4] = [np.pi, -np.pi, np.pi / 2, 0.0]
    cos, sin = rotations._cos_sin(theta)
    np.testing.assert_allclose(cos, np.cos(theta), rtol=0, atol=5e-16)
    np.testing.assert_allclose(sin, np.sin(theta), rtol=0, atol=5e-16)


# the benchmark module runs (not its speed) ---------------------------------------------------


def test_benchmark_quick_run_gives_well_formed_rows(monkeypatch):
    import gc

    from benchmarks import bench_rotations
    from benchmarks._harness import Comparison

    monkeypatch.setattr(gc, "collect", lambda: 0)  # timing hygiene: ~0.1 s a call in a test run

    rows = bench_rotations.run(quick=True)
    assert len(rows) == 5
    for row in rows:
        assert isinstance(row, Comparison)
        assert row.name and row.reference
        assert row.kfanim_s > 0 and row.reference_s > 0
        assert np.isfinite(row.ratio)
    assert {row.target for row in rows} == {1.0, 3.0}


def test_slerp_single_pair_stack_matches_scipy():
    """A stack of one key pair (shape (1, 4)) must work: it once hit a read-only view."""
    from scipy.spatial.transform import Rotation, Slerp

    q1 = np.array([[1.0, 0.0, 0.0, 0.0]])
    q2 = kf.quat_from_axis_angle([0.0, 0.0, 1.0], 1.0)[None]
    got = kf.slerp(q1, q2, np.array([0.3]))
    keys = Rotation.from_quat(np.concatenate([q1, q2])[:, [1, 2, 3, 0]])
    want = Slerp([0.0, 1.0], keys)([0.3]).as_matrix()
    np.testing.assert_allclose(kf.quat_to_matrix(got), want, atol=1e-12)
