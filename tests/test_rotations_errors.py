"""Bad input to kfanim.rotations: ValueError naming what and why; extremes never raise."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import kfanim as kf
from kfanim import rotations

EYE = np.eye(3)
Q = np.array([1.0, 0.0, 0.0, 0.0])


# matrices that are not 3x3 --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: kf.angles_from_matrix(np.eye(4)), r"R must have shape \(3, 3\) .*\(4, 4\)"),
        (lambda: kf.quat_from_matrix(np.ones(3)), r"R must have shape .*got shape \(3,\)"),
        (lambda: kf.reorthonormalize(np.ones((2, 3))), r"M must have shape .*got shape \(2, 3\)"),
        (lambda: kf.orthonormality(np.ones((3, 2))), r"M must have shape .*got shape \(3, 2\)"),
        (lambda: kf.is_rotation(np.ones((5, 3, 4))), r"M must have shape .*\(5, 3, 4\)"),
        (lambda: kf.rotation_angle(np.eye(2)), r"R1 must have shape .*\(2, 2\)"),
        (lambda: kf.matrix_lerp(EYE, np.eye(4), 0.5), r"R2 must have shape .*\(4, 4\)"),
        (lambda: kf.rigid(np.eye(4)), r"R must have shape .*\(4, 4\)"),
        (lambda: kf.rigid(np.stack([EYE, EYE])), r"R must have shape \(3, 3\); .*\(2, 3, 3\)"),
        (lambda: kf.apply_rigid(np.eye(2), [0, 0], np.ones((4, 3))), r"R must have shape"),
        (lambda: kf.compose_rigid(EYE, [0, 0, 0], np.ones(3), [0, 0, 0]), r"R1 must have shape"),
        (lambda: kf.angular_speed(np.zeros((3, 3)), [0, 1, 2]), r"rotations must have shape \(n, 3, 3\) or \(n, 4\)"),  # noqa: E501
    ],
)  # fmt: skip
def test_matrices_that_are_not_3x3(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: kf.fixed_angles([0.0, 1.0]), r"angles must have shape \(3,\) or \(\.\.\., 3\); got shape \(2,\)"),  # noqa: E501
        (lambda: kf.euler_angles("abc"), r"angles must be numeric; got 'abc'"),
        (lambda: kf.quat_to_matrix([1.0, 0.0, 0.0]), r"q must have shape \(4,\)"),
        (lambda: kf.quat_from_axis_angle([1.0, 0.0], 0.3), r"axis must have shape \(3,\)"),
        (lambda: kf.rigid(EYE, [0.0, 0.0]), r"t must have shape \(3,\)"),
        (lambda: kf.apply_rigid(EYE, [0, 0, 0], np.ones((5, 2))), r"points must have shape \(N, 3\); got shape \(5, 2\)"),  # noqa: E501
        (lambda: kf.apply_rigid(EYE, [0, 0, 0], np.ones((5, 3)), out=np.empty((4, 3))), r"out must be a C-contiguous float64 array of shape \(5, 3\) \(like points\); got shape \(4, 3\)"),  # noqa: E501
        (lambda: kf.apply_rigid(EYE, [0, 0, 0], np.ones((5, 3)), out=np.empty((5, 3), np.float32)), r"out must be .*dtype float32"),  # noqa: E501
        (lambda: kf.angular_speed(kf.rot_x(np.zeros(4)), [0, 1, 2]), r"u must have one value per rotation, at least 2 \(4\); got shape \(3,\)"),  # noqa: E501
        (lambda: kf.angular_speed(kf.rot_x(np.zeros(3)), [0, 1, 1]), r"u must be strictly increasing; u\[2\] = 1.0 is not > u\[1\] = 1.0"),  # noqa: E501
    ],
)  # fmt: skip
def test_other_shapes_and_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# non-finite entries ---------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_entries_are_named(bad):
    M = np.eye(3)
    M[1, 2] = bad
    with pytest.raises(ValueError, match=rf"R must be finite; R\[1, 2\] = {bad}"):
        kf.quat_from_matrix(M)
    with pytest.raises(ValueError, match=r"M must be finite; M\[1, 2\]"):
        kf.reorthonormalize(M, "svd")
    with pytest.raises(ValueError, match=r"R must be finite; R\[1, 2\]"):
        kf.angles_from_matrix(M, "zyx", "euler")
    with pytest.raises(ValueError, match=r"angles must be finite; angles\[1\]"):
        kf.fixed_angles([0.0, bad, 0.0])
    with pytest.raises(ValueError, match=r"theta must be finite"):
        kf.rot_z(bad)
    with pytest.raises(ValueError, match=r"q must be finite; q\[3\]"):
        kf.quat_to_matrix([1.0, 0.0, 0.0, bad])
    with pytest.raises(ValueError, match=r"q2 must be finite"):
        kf.slerp(Q, [bad, 0.0, 0.0, 0.0], 0.5)
    with pytest.raises(ValueError, match=r"u must be finite"):
        kf.slerp(Q, Q, bad)
    with pytest.raises(ValueError, match=r"t must be finite"):
        kf.apply_rigid(EYE, [0.0, bad, 0.0], np.ones((3, 3)))


def test_non_finite_in_a_stack_names_the_entry():
    stack = np.stack([np.eye(3)] * 4)
    stack[2, 0, 1] = np.nan
    with pytest.raises(ValueError, match=r"R must be finite; R\[2, 0, 1\] = nan"):
        kf.quat_from_matrix(stack)


# singular matrices to re-orthonormalize -------------------------------------------------------


@pytest.mark.parametrize(
    ("M", "method", "message"),
    [
        (np.zeros((3, 3)), "cross", r"M cannot be re-orthonormalized with method 'cross': its first column a~ is zero"),  # noqa: E501
        (np.diag([1.0, 1.0, 0.0]), "cross", r"its third column c~ is zero"),
        (np.ones((3, 3)), "cross", r"its columns a~ and c~ are parallel, so c~ x a~ = 0"),
        (np.column_stack([[1.0, 2, 3], [0, 1, 0], [-2.0, -4, -6]]), "cross", r"a~ and c~ are parallel"),  # noqa: E501
        (np.zeros((3, 3)), "svd", r"method 'svd': its rank is below 2 .* no single nearest rotation"),  # noqa: E501
        (np.ones((3, 3)), "svd", r"rank is below 2"),
        (np.outer([1.0, 2, 3], [0.5, -1, 2]), "svd", r"rank is below 2"),
    ],
)  # fmt: skip
def test_singular_matrices_cannot_be_reorthonormalized(M, method, message):
    with pytest.raises(ValueError, match=message):
        kf.reorthonormalize(M, method)


def test_singular_matrix_in_a_stack_is_named():
    stack = np.stack([np.eye(3), np.eye(3), np.ones((3, 3))])
    with pytest.raises(ValueError, match=r"M\[2\] cannot be re-orthonormalized"):
        kf.reorthonormalize(stack, "cross")
    with pytest.raises(ValueError, match=r"M\[2\] cannot be re-orthonormalized"):
        kf.reorthonormalize(stack, "svd")


def test_rank_two_matrices_are_fine():
    """b~ = 0 is ignored by 'cross'; a rank-2 matrix still has a nearest rotation."""
    M = np.diag([1.0, 0.0, 1.0])
    np.testing.assert_allclose(kf.reorthonormalize(M, "cross"), EYE, atol=1e-15)
    np.testing.assert_allclose(kf.reorthonormalize(M, "svd"), EYE, atol=1e-15)


def test_rigid_refuses_a_matrix_that_is_not_a_rotation():
    half = kf.matrix_lerp(EYE, kf.rot_z(np.pi / 2), 0.5)
    with pytest.raises(ValueError, match=r"R must be a rotation \(orthonormal, det \+1\)"):
        kf.rigid(half)
    with pytest.raises(ValueError, match=r"det = -1"):
        kf.rigid(np.diag([1.0, 1.0, -1.0]))


# zero quaternions -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: kf.quat_to_matrix([0, 0, 0, 0]), "q"),
        (lambda: kf.quat_normalize([0.0, 0.0, 0.0, 0.0]), "q"),
        (lambda: kf.quat_inverse([0.0, 0.0, 0.0, 0.0]), "q"),
        (lambda: kf.quat_to_axis_angle([0.0, 0.0, 0.0, 0.0]), "q"),
        (lambda: kf.slerp([0.0, 0.0, 0.0, 0.0], Q, 0.5), "q1"),
        (lambda: kf.nlerp(Q, [0.0, 0.0, 0.0, 0.0], 0.5), "q2"),
        (lambda: kf.quat_apply([0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0]), "q"),
        (lambda: kf.angular_speed(np.zeros((3, 4)), [0, 1, 2]), r"rotations\[0\]"),
    ],
)
def test_zero_quaternion(call, name):
    with pytest.raises(ValueError, match=rf"^{name} is the zero quaternion \(0, 0, 0, 0\)"):
        call()


def test_zero_quaternion_in_a_stack_is_named():
    with pytest.raises(ValueError, match=r"q\[1\] is the zero quaternion"):
        kf.quat_to_matrix([[1.0, 0, 0, 0], [0.0, 0, 0, 0]])


def test_zero_axis():
    with pytest.raises(ValueError, match=r"axis is the zero vector; it has no direction"):
        kf.quat_from_axis_angle([0.0, 0.0, 0.0], 1.0)


# axis orders ----------------------------------------------------------------------------------


@pytest.mark.parametrize("order", ["abc", "xy", "xyzx", "", "x y", 123, None])
def test_unknown_axis_orders(order):
    with pytest.raises(ValueError, match=r"order must be three of the letters x, y, z"):
        kf.fixed_angles([0.0, 0.0, 0.0], order)


@pytest.mark.parametrize("order", ["xxy", "xyy", "zzz", "yyx"])
@pytest.mark.parametrize(
    "call",
    [
        lambda order: kf.fixed_angles([0.1, 0.2, 0.3], order),
        lambda order: kf.euler_angles([0.1, 0.2, 0.3], order),
        lambda order: kf.angles_from_matrix(EYE, order, "fixed"),
        lambda order: kf.gimbal_lock_measure([0.1, 0.2, 0.3], order),
        lambda order: kf.angle_rate_jacobian([0.1, 0.2, 0.3], order),
    ],
)
def test_the_same_axis_twice_in_a_row_is_refused_with_the_reason(order, call):
    with pytest.raises(
        ValueError,
        match=rf"order '{order}' turns about the {order[1]} axis twice in a row; two successive "
        r"rotations about the same axis collapse into one, so only two degrees of freedom remain",
    ):
        call(order)


def test_uppercase_orders_get_a_hint():
    with pytest.raises(ValueError, match=r"order must be lowercase .* use euler_angles or kind="):
        kf.fixed_angles([0.0, 0.0, 0.0], "XYZ")


def test_every_valid_order_is_accepted_by_check_order():
    assert all(kf.check_order(order) == order for order in rotations.AXIS_ORDERS)
    assert len(set(rotations.AXIS_ORDERS)) == 12


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: kf.angles_from_matrix(EYE, "xyz", "moving"), r"kind must be one of 'fixed', 'euler'; got 'moving'"),  # noqa: E501
        (lambda: kf.gimbal_lock_measure([0, 0, 0], "xyz", "world"), r"kind must be one of"),
        (lambda: kf.reorthonormalize(EYE, "gram"), r"method must be one of 'cross', 'svd'; got 'gram'"),  # noqa: E501
        (lambda: kf.axis_rotation("w", 0.1), r"axis must be one of 'x', 'y', 'z'; got 'w'"),
        (lambda: kf.angle_rate_jacobian([0, 0, 0], frame="local"), r"frame must be one of 'world', 'body'"),  # noqa: E501
        (lambda: kf.slerp(Q, Q, 1.5), r"u must lie in \[0, 1\]; got u = 1.5"),
        (lambda: kf.nlerp(Q, Q, [0.5, -0.1]), r"u must lie in \[0, 1\]; got u = -0.1"),
        (lambda: kf.matrix_lerp(EYE, EYE, -0.1), r"u must lie in \[0, 1\]; got u = -0.1"),
    ],
)  # fmt: skip
def test_bad_choices_and_parameters(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# extremes never raise (the sliders' ends: +-180 degrees, exactly 90 degrees pitch) -----------

EXTREME_VALUES = (-np.pi, -np.pi / 2, 0.0, np.pi / 2, np.pi)
EXTREMES = np.array(np.meshgrid(EXTREME_VALUES, EXTREME_VALUES, EXTREME_VALUES)).reshape(3, -1).T


@pytest.mark.parametrize("kind", ["fixed", "euler"])
@pytest.mark.parametrize("order", rotations.AXIS_ORDERS)
def test_slider_extremes_never_raise(order, kind):
    forward = kf.fixed_angles if kind == "fixed" else kf.euler_angles
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # not even a warning with return_locked=True
        R = forward(EXTREMES, order)
        angles, locked = kf.angles_from_matrix(R, order, kind, return_locked=True)
        measure = kf.gimbal_lock_measure(EXTREMES, order, kind)
        jacobian = kf.angle_rate_jacobian(EXTREMES, order, kind)
    assert np.isfinite(angles).all() and np.isfinite(measure).all()
    assert np.isfinite(jacobian).all()
    np.testing.assert_allclose(forward(angles, order), R, atol=3e-15)
    assert locked.any()  # the grid holds lock cases
    with pytest.warns(kf.GimbalLockWarning):
        kf.angles_from_matrix(R, order, kind)


def test_exact_half_turns_and_opposite_keys_never_raise():
    for R in (kf.rot_x(np.pi), kf.rot_y(-np.pi), kf.rot_z(np.pi), kf.fixed_angles([np.pi] * 3)):
        q = kf.quat_from_matrix(R)
        np.testing.assert_allclose(kf.quat_to_matrix(q), R, atol=1e-15)
        assert kf.rotation_angle(R) == pytest.approx(np.pi) or kf.rotation_angle(R) < 1e-12
        np.testing.assert_allclose(kf.reorthonormalize(R, "svd"), R, atol=1e-15)
        np.testing.assert_allclose(kf.reorthonormalize(R, "cross"), R, atol=1e-15)
    q1 = Q
    q2 = kf.quat_from_axis_angle([0.0, 0.0, 1.0], np.pi)  # dot = 0: 180 degrees apart
    path = kf.slerp(q1, q2, np.linspace(0, 1, 5))
    np.testing.assert_allclose(np.linalg.norm(path, axis=1), 1.0)
    np.testing.assert_allclose(kf.slerp(q1, -q1, [0.0, 0.5, 1.0]), np.tile(q1, (3, 1)))
    kf.nlerp(q1, q2, 0.5)


# stacks that do not pair up, matrices that are no rotations, odd arguments --------------------

QS3, QS2 = np.tile(Q, (3, 1)), np.tile(Q, (2, 1))
RS3, RS2 = np.tile(EYE, (3, 1, 1)), np.tile(EYE, (2, 1, 1))


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: kf.slerp(QS3, QS2, 0.5), r"q1, q2 and u must pair up item by item; got q1 of shape \(3, 4\), q2 of shape \(2, 4\), u of shape \(\): their leading shapes \(3,\), \(2,\), \(\) must be equal"),  # noqa: E501
        (lambda: kf.slerp(QS3, QS3, [0.1, 0.2]), r"q1, q2 and u must pair up .* u of shape \(2,\)"),
        (lambda: kf.nlerp(QS3, QS3, [0.1, 0.2]), r"q1, q2 and u must pair up"),
        (lambda: kf.matrix_lerp(RS3, EYE, [0.1, 0.2]), r"R1, R2 and u must pair up"),
        (lambda: kf.quat_multiply(QS2, QS3), r"q1 and q2 must pair up"),
        (lambda: kf.quat_apply(QS2, np.ones((3, 3))), r"q and vectors must pair up item by item; got q of shape \(2, 4\)"),  # noqa: E501
        (lambda: kf.quat_from_axis_angle(np.ones((2, 3)), [1.0, 2.0, 3.0]), r"axis and angle must pair up"),  # noqa: E501
        (lambda: kf.rotation_angle(RS2, RS3), r"R1 and R2 must pair up"),
        (lambda: kf.compose_rigid(RS2, np.zeros((2, 3)), RS3, np.zeros((3, 3))), r"R2, t2, R1 and t1 must pair up"),  # noqa: E501
        (lambda: kf.invert_rigid(RS2, np.zeros((3, 3))), r"R and t must pair up"),
        (lambda: kf.apply_rigid(RS2, np.zeros((3, 3)), np.ones((5, 3))), r"R, t and points must pair up"),  # noqa: E501
    ],
)  # fmt: skip
def test_stacks_that_do_not_pair_up_are_named(call, message):
    """Not numpy's 'operands could not be broadcast together': the arguments and their shapes."""
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize(
    ("M", "got"),
    [
        (np.diag([1.0, 1.0, -1.0]), r"got \|\|R\^T R - I\|\| = 0, det = -1"),  # a mirror
        (2.0 * EYE, r"got \|\|R\^T R - I\|\| = 5.2, det = 8"),
        (np.zeros((3, 3)), r"got \|\|R\^T R - I\|\| = 1.73, det = 0 "),
        (kf.matrix_lerp(EYE, kf.rot_z(2.0), 0.5), r"got .* det = 0.29"),  # the shrunken lerp
        (np.stack([EYE, EYE, np.diag([-1.0, 1.0, 1.0])]), r"R\[2\] has \|\|R\^T R - I\|\| = 0, det = -1"),  # noqa: E501
    ],
)  # fmt: skip
def test_matrices_that_are_no_rotations_have_no_quaternion_and_no_angles(M, got):
    """Before, these gave a quaternion and angles of some other matrix, without a word."""
    message = r"^R must be a rotation \(orthonormal, det \+1\); " + got
    for call in (
        kf.quat_from_matrix,
        kf.angles_from_matrix,
        kf.fixed_angles_from_matrix,
        kf.euler_angles_from_matrix,
        kf.rotation_vector,
    ):
        with pytest.raises(ValueError, match=message):
            call(M)
    R = kf.fixed_angles([0.1, 0.2, 0.3])
    kf.angles_from_matrix(R + 1e-9)  # rounding is fine
    np.testing.assert_allclose(kf.quat_to_matrix(kf.quat_from_matrix(R.astype(np.float32))), R,
                               atol=1e-6)  # fmt: skip


def test_apply_rigid_to_one_point_and_checked_out():
    R, t = kf.rot_z(0.5), np.array([1.0, 2.0, 3.0])
    one = kf.apply_rigid(R, t, [1.0, 0.0, 0.0])
    assert one.shape == (3,)
    np.testing.assert_allclose(one, R @ [1.0, 0.0, 0.0] + t, atol=1e-15)
    np.testing.assert_allclose(kf.apply_rigid(RS2, np.zeros(3), [1.0, 0.0, 0.0]), [[1, 0, 0]] * 2)
    out = np.empty((2, 4, 3))
    assert kf.apply_rigid(RS2, np.zeros((2, 3)), np.ones((4, 3)), out=out) is out
    with pytest.raises(ValueError, match=r"out must be a C-contiguous float64 array of shape "
                       r"\(2, 4, 3\) \(the shape of the result\); got shape \(4, 3\)"):  # fmt: skip
        kf.apply_rigid(RS2, np.zeros((2, 3)), np.ones((4, 3)), out=np.empty((4, 3)))
    with pytest.raises(ValueError, match=r"out must be a C-contiguous float64 .*; got \[\[0, 0"):
        kf.apply_rigid(EYE, [0, 0, 0], np.ones((2, 3)), out=[[0, 0, 0], [0, 0, 0]])


@pytest.mark.parametrize("atol", [None, "0.1", -1.0, np.nan, True])
def test_tolerances_must_be_numbers(atol):
    with pytest.raises(ValueError, match=r"atol must be a (finite )?number >= 0; got atol = "):
        kf.rigid(EYE, atol=atol)
    with pytest.raises(ValueError, match=r"atol must be"):
        kf.is_rotation(EYE, atol=atol)


@pytest.mark.parametrize("method", ["cross", "svd"])
@pytest.mark.parametrize("scale", [1e-200, 1e200])
def test_reorthonormalize_does_not_depend_on_the_scale(method, scale):
    M = kf.matrix_lerp(EYE, kf.rot_x(1.0), 0.3)
    np.testing.assert_allclose(
        kf.reorthonormalize(scale * M, method), kf.reorthonormalize(M, method), atol=1e-15
    )


def test_messages_name_what_the_caller_passed():
    with pytest.raises(ValueError, match=r"^theta must be finite; got theta = nan$"):
        kf.rot_z(np.nan)
    with pytest.raises(ValueError, match=r"^u must be numeric; got None$"):
        kf.slerp(Q, Q, None)
    with pytest.raises(ValueError, match=r"^angles must be real numbers, not True/False"):
        kf.fixed_angles([True, False, True])
    with pytest.raises(ValueError, match=r"^axis must be one of 'x', 'y', 'z'; got array"):
        kf.axis_rotation(np.array(["x", "y"]), 0.1)
    with pytest.raises(ValueError, match=r"^rotations\[0\] cannot be re-orthonormalized"):
        kf.angular_speed(np.zeros((3, 3, 3)), [0.0, 1.0, 2.0])
