"""Robustness of the numeric core (issue 7): nothing a user types breaks kfanim.

Property (DESIGN.md, Conventions): every public call either returns finite numbers of the
documented shape or raises ``ValueError`` with a message; no other exception, no NaN or inf,
no call slower than ``HANG_GUARD`` seconds. The inputs: NaN, inf, huge (1e308, 10**400),
tiny (1e-300, subnormals), empty, wrong shapes and wrong types. Then one named regression test
per defect that was found, with scipy as the oracle where it computes the same thing.
"""

from __future__ import annotations

import collections
import math
import time
import tracemalloc
import warnings

import numpy as np
import pytest
import scipy.interpolate
import scipy.stats
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

import kfanim as kf

HANG_GUARD = 2.0  # seconds; far above any honest call here (a hang or an n^2 blow-up)
EPS = np.finfo(float).eps
OUTCOMES: collections.Counter = collections.Counter()  # (family, outcome) -> count
SLOWEST: dict[str, float] = collections.defaultdict(float)  # family -> seconds of its slowest call


@pytest.fixture(scope="module", autouse=True)
def _report_outcomes():
    yield
    for (family, outcome), count in sorted(OUTCOMES.items()):
        print(f"\nfuzz {family}: {outcome} {count} (slowest {SLOWEST[family]:.3f} s)", end="")


def _finite(result) -> bool:
    if isinstance(result, tuple | list):
        return all(_finite(part) for part in result)
    if isinstance(result, int | float | np.ndarray | np.generic):
        array = np.asarray(result)
        return array.dtype.kind in "biuf" and bool(np.isfinite(array).all())
    return True  # an object (a curve, a transform): its numbers are checked when used


def call(family: str, function, *args, shape=None, **kwargs):
    """Run one call under the property; return its result, or None when it raised ValueError."""
    start = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", kf.GimbalLockWarning)
            result = function(*args, **kwargs)
    except ValueError as error:
        assert str(error).strip(), f"{family}: ValueError without a message"
        OUTCOMES[family, "ValueError"] += 1
        result = None
    else:
        assert _finite(result), f"{family}: non-finite result {result!r:.200}"
        if shape is not None:
            assert np.shape(result) == shape, f"{family}: shape {np.shape(result)} != {shape}"
        OUTCOMES[family, "returned"] += 1
    elapsed = time.perf_counter() - start
    SLOWEST[family] = max(SLOWEST[family], elapsed)
    assert elapsed < HANG_GUARD, f"{family}: {elapsed:.2f} s"
    return result


# --------------------------------------------------------------------------------------------
# strategies
def one_of(*strategies):
    """Like ``st.one_of``, but a strategy given k times is drawn k times as often (weights)."""
    return st.sampled_from(strategies).flatmap(lambda strategy: strategy)


SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.5, 1e308, -1e308, 1.7e308, 1e150, 1e-300, -1e-300, 5e-324,
           1e-160, 2.2e-308, math.nan, math.inf, -math.inf, 10**400, -(10**400), 3]  # fmt: skip
WRONG = [None, True, False, "1.5", "abc", 1 + 2j, b"x", object()]
moderate = st.floats(-1e3, 1e3)
extreme = st.sampled_from([1e308, -1e308, 1.7e308, 1e150, 1e-300, -1e-300, 5e-324, 1e-160])
finite = one_of(*[moderate] * 8, extreme, st.floats(allow_nan=False, allow_infinity=False))
numbers = one_of(finite, finite, finite, st.sampled_from(SPECIAL))
element = one_of(numbers, numbers, numbers, numbers, numbers, st.sampled_from(WRONG))


def arrays(shape_last: int | None = None, max_rows: int = 6, elements=element):
    """Nested lists of shape (n,) or (n, shape_last), sometimes ragged or of the wrong type."""
    if shape_last is None:
        rows = st.lists(elements, max_size=max_rows)
    else:
        rows = st.lists(st.lists(elements, min_size=shape_last, max_size=shape_last), max_size=6)
    oddities = st.sampled_from(
        [None, "abc", 1 + 1j, [], [[]], [[1.0, 2.0], [3.0]], np.zeros((2, 2, 2)),
         np.array([True, False]), np.array([1 + 1j]), np.array(["a"]), np.array([object()])]
    )  # fmt: skip
    return one_of(rows, rows, rows, rows, rows, oddities, elements)


steps = one_of(
    *[st.floats(0.01, 10.0)] * 6,
    st.sampled_from([1e-300, 5e-324, 1e-10, 1e150, 1e308]),
    st.floats(min_value=1e-300, max_value=1e300),
)


@st.composite
def increasing_times(draw, min_size=1, max_size=6):
    start = draw(one_of(moderate, moderate, st.sampled_from([-1e308, 1e308, 1e-300]), finite))
    gaps = draw(st.lists(steps, min_size=min_size - 1, max_size=max_size - 1))
    with np.errstate(over="ignore"):
        return list(start + np.concatenate([[0.0], np.cumsum(gaps)]))


@st.composite
def keyframes(draw, min_size=1):
    good = increasing_times(min_size)
    times = draw(one_of(good, good, good, good, arrays()))
    n = len(times) if isinstance(times, list) else 3
    dim = draw(st.sampled_from([None, 1, 2]))
    if dim is None:
        good = st.lists(finite, min_size=n, max_size=n)
        values = draw(one_of(good, good, good, arrays()))
    else:
        row = st.lists(finite, min_size=dim, max_size=dim)
        good = st.lists(row, min_size=n, max_size=n)
        values = draw(one_of(good, good, good, arrays(dim)))
    return times, values


parameters = one_of(
    st.floats(0, 1),
    st.lists(st.floats(0, 1), max_size=5),
    numbers,
    st.lists(numbers, max_size=5),
    st.sampled_from(WRONG),
)
orders = one_of(st.integers(0, 4), st.sampled_from([10**400, -1, True, 1.5, None, "1"]))


# --------------------------------------------------------------------------------------------
# fuzz: curves
KEY_CURVES = {
    "Linear": lambda t, v, extra: kf.Linear(t, v),
    "CatmullRom": lambda t, v, extra: kf.CatmullRom(t, v),
    "Hermite": lambda t, v, extra: kf.Hermite(t, v, extra),
    "KochanekBartels": lambda t, v, extra: kf.KochanekBartels(t, v, extra, -0.5, extra),
    "Polynomial": lambda t, v, extra: kf.Polynomial(t, v),
}


def _exercise_curve(family, curve, t, order):
    call(family, curve, t)
    call(family, curve.derivative, t, order)
    if curve is not None:
        low, high = curve.domain
        inside = np.linspace(low, high, 7) if math.isfinite(high - low) else [low, high]
        call(family, curve.derivative, inside, 1)
        call(family, curve.derivative, inside, 3)


@pytest.mark.parametrize("kind", sorted(KEY_CURVES))
@given(data=keyframes(), t=parameters, order=orders, extra=one_of(parameters, arrays()))
def test_fuzz_key_frame_curves(kind, data, t, order, extra):
    times, values = data
    if kind == "Hermite" and not isinstance(extra, list):
        extra = values  # tangents of the values' shape, so that construction gets further
    curve = call(f"curves.{kind}", KEY_CURVES[kind], times, values, extra)
    if curve is not None:
        _exercise_curve(f"curves.{kind}", curve, t, order)
        if hasattr(curve, "segment"):
            call(f"curves.{kind}", curve.segment, t)


@given(
    points=one_of(st.lists(st.lists(finite, min_size=2, max_size=2), max_size=8), arrays(2)),
    u=parameters,
    order=orders,
    method=st.sampled_from(["auto", "power", "casteljau", "x", None]),
)
def test_fuzz_bezier(points, u, order, method):
    curve = call("curves.Bezier", kf.Bezier, points, method=method)
    if curve is not None:
        _exercise_curve("curves.Bezier", curve, u, order)
        call("curves.Bezier", curve.derivative_points, order)
    call("curves.de_casteljau", kf.de_casteljau, points, u)


@given(
    points=one_of(st.lists(st.lists(finite, min_size=2, max_size=2), max_size=8), arrays(2)),
    degree=one_of(st.integers(1, 5), st.sampled_from([0, 10**400, 2.0, None, 199])),
    knots=one_of(st.none(), st.lists(finite, min_size=3, max_size=12), arrays()),
    u=parameters,
    order=orders,
)
def test_fuzz_bspline(points, degree, knots, u, order):
    if isinstance(knots, list) and knots and all(isinstance(k, float) for k in knots):
        knots = sorted(knots)
    curve = call("curves.BSpline", kf.BSpline, points, degree, knots)
    if curve is not None:
        _exercise_curve("curves.BSpline", curve, u, order)
        call("curves.BSpline", curve.basis, u)


@given(
    n=one_of(st.integers(0, 1500), st.sampled_from([10**400, -1, 2.5, True])),
    i=one_of(st.integers(0, 1500), st.sampled_from([10**400, -1, None])),
    u=parameters,
    order=orders,
)
def test_fuzz_bases(n, i, u, order):
    call("curves.bases", kf.bernstein, n, i, u)
    call("curves.bases", kf.hermite_basis, u)
    call("curves.bases", kf.hermite_basis_derivative, u, order)


@given(data=keyframes(min_size=2), options=st.lists(parameters, min_size=3, max_size=3))
def test_fuzz_tangent_functions(data, options):
    call("curves.tangents", kf.catmull_rom_tangents, *data)
    call("curves.tangents", kf.kochanek_bartels_tangents, *data, *options)


# --------------------------------------------------------------------------------------------
# fuzz: rotations
scales = st.sampled_from([1.0, 1.0, 1.0, 1.0 + 1e-9, *SPECIAL[:14]])
ORDERS = st.sampled_from(["xyz", "zxz", "yxz", "XYZ", "xxy", 3, None])
vectors3 = one_of(*[st.lists(numbers, min_size=3, max_size=3)] * 3, arrays(3), arrays())
vectors4 = one_of(*[st.lists(numbers, min_size=4, max_size=4)] * 3, arrays(4), arrays())
matrices = one_of(
    st.lists(st.lists(numbers, min_size=3, max_size=3), min_size=3, max_size=3),
    *[
        st.builds(
            lambda scale, a: kf.fixed_angles(a) * scale,
            scales,
            st.lists(st.floats(-4, 4), min_size=3, max_size=3),
        )
    ]
    * 3,  # fmt: skip
    arrays(3),
    arrays(),
)


@given(angles=vectors3, theta=parameters, order=ORDERS, kind=st.sampled_from(["fixed", "euler", 1]))
def test_fuzz_angles(angles, theta, order, kind):
    for function in (kf.rot_x, kf.rot_y, kf.rot_z):
        call("rotations.angles", function, theta)
    call("rotations.angles", kf.fixed_angles, angles, order)
    call("rotations.angles", kf.euler_angles, angles, order)
    call("rotations.angles", kf.euler_filter, angles, order)
    call("rotations.angles", kf.angle_rate_jacobian, angles, order, kind)
    call("rotations.angles", kf.gimbal_lock_measure, angles, order, kind)
    call("rotations.angles", kf.rotation_axes, angles, order, kind)


@given(R=matrices, M=matrices, u=parameters, order=ORDERS, method=st.sampled_from(["cross", "svd"]))
def test_fuzz_matrices(R, M, u, order, method):
    call("rotations.matrices", kf.fixed_angles_from_matrix, R, order)
    call("rotations.matrices", kf.euler_angles_from_matrix, R, order, True)
    call("rotations.matrices", kf.quat_from_matrix, R)
    call("rotations.matrices", kf.rotation_vector, R)
    call("rotations.matrices", kf.matrix_lerp, R, M, u)
    call("rotations.matrices", kf.reorthonormalize, M, method)
    call("rotations.matrices", kf.is_rotation, M)
    call("rotations.matrices", kf.rotation_angle, R, M)
    report = call("rotations.matrices", kf.orthonormality, M)
    if report is not None:
        assert _finite((report.orthogonality_error, report.determinant, report.column_angles))
    call("rotations.matrices", kf.compose_rigid, R, [1.0, 2.0, 3.0], M, [0.0, 0.0, 1e308])
    call("rotations.matrices", kf.invert_rigid, R, [1.0, 2.0, 3.0])


@given(q1=vectors4, q2=vectors4, u=parameters, v=vectors3, w=vectors3, angle=parameters)
def test_fuzz_quaternions(q1, q2, u, v, w, angle):
    family = "rotations.quaternions"
    for function in (kf.quat_normalize, kf.quat_conjugate, kf.quat_inverse, kf.quat_to_matrix):
        call(family, function, q1)
    call(family, kf.quat_to_axis_angle, q1)
    call(family, kf.quat_multiply, q1, q2)
    call(family, kf.quat_apply, q1, v)
    call(family, kf.slerp, q1, q2, u)
    call(family, kf.nlerp, q1, q2, u)
    call(family, kf.quat_from_axis_angle, v, angle)
    call(family, kf.angle_between, v, w)
    call(family, kf.angle_between, v, w, undirected=True)


@given(
    path=one_of(
        st.lists(st.lists(numbers, min_size=4, max_size=4), max_size=5),
        st.builds(
            lambda s, a: list(kf.fixed_angles(a) * s),
            scales,
            st.lists(st.lists(st.floats(-4, 4), min_size=3, max_size=3), min_size=1, max_size=4),
        ),
        arrays(),
    ),  # fmt: skip
    u=one_of(increasing_times(1, 5), arrays()),
)
def test_fuzz_paths(path, u):
    call("rotations.paths", kf.total_angle, path)
    call("rotations.paths", kf.angular_speed, path, u)
    call("rotations.paths", kf.angular_velocity, path, u)


# --------------------------------------------------------------------------------------------
# fuzz: timing
@given(
    u=parameters,
    t=parameters,
    start=parameters,
    end=parameters,
    easing=st.sampled_from([*kf.EASINGS, "nope", None, 3]),
)
def test_fuzz_easing(u, t, start, end, easing):
    call("timing.easing", kf.ease, u, easing)
    call("timing.easing", kf.retime, t, start, end, easing)
    if easing in kf.EASINGS:
        call("timing.easing", kf.EASINGS[easing].derivative, u)


@given(
    data=keyframes(min_size=2),
    samples=one_of(st.integers(2, 64), st.sampled_from([10**400, 1, 1.5, 10**9])),
    refine=one_of(st.integers(0, 3), st.sampled_from([10**400, -1, 10**6])),
    s=parameters,
    t0=one_of(st.none(), parameters),
)
def test_fuzz_arc_length(data, samples, refine, s, t0):
    curve = call("timing.ArcLength", kf.CatmullRom, *data)
    if curve is None:
        curve = kf.Linear([0.0, 1.0], [[0.0, 0.0], [1e300, 1e300]])
    arc = call("timing.ArcLength", kf.ArcLength, curve, t0, None, samples, refine)
    if arc is not None:
        call("timing.ArcLength", arc.time_at, s)
        call("timing.ArcLength", arc.length_at, s)
        call("timing.ArcLength", arc.speed, s)
        call("timing.ArcLength", arc.constant_speed_times, 5)


# --------------------------------------------------------------------------------------------
# regression tests, one per defect
def test_huge_python_int_in_values_is_a_value_error_not_overflow_error():
    with pytest.raises(ValueError, match="values must be numbers within the float range"):
        kf.Linear([0, 1], [0, 10**400])
    with pytest.raises(ValueError, match="times must be numbers within the float range"):
        kf.Linear([0, 10**400], [0, 1])
    with pytest.raises(ValueError, match="u must be numbers within the float range"):
        kf.ease(-(10**400))


def test_huge_python_int_option_is_a_value_error_not_overflow_error():
    with pytest.raises(ValueError, match="tension must be numbers within the float range"):
        kf.KochanekBartels([0, 1, 2], [0, 1, 0], tension=10**400)
    with pytest.raises(ValueError, match="order must be an integer"):
        kf.Linear([0, 1], [0, 1]).derivative(0.5, order=-(10**400))
    assert kf.Linear([0, 1], [0, 1]).derivative(0.5, order=10**400) == 0.0  # beyond the degree


def test_catmull_rom_tangent_overflow_names_the_key():
    with pytest.raises(ValueError, match="tangent at key 0 overflows"):
        kf.CatmullRom([0, 1, 2], [1e308, -1e308, 1e308])
    with pytest.raises(ValueError, match="tangent at key 1 overflows"):
        kf.catmull_rom_tangents([0, 1, 2], [1e308, 1.7e308, -1.7e308])


def test_kochanek_bartels_huge_tension_builds_no_infinite_tangent():
    with pytest.raises(ValueError, match="KochanekBartels cannot be built|tangent at key"):
        kf.KochanekBartels([0, 1, 2], [0, 1, 0], tension=1e308)


def test_tiny_time_step_rule_refuses_derivatives_that_would_overflow():
    # the rule: every value and derivative bound of every piece must be finite at construction
    linear = kf.Linear([0, 1e-300], [0, 1])  # slope 1e300: finite, allowed
    assert linear.derivative(0.5e-300) == pytest.approx(1e300)
    with pytest.raises(ValueError, match=r"Hermite cannot be built.*segment 0"):
        kf.Hermite([0, 1e-300], [0, 1], [0, 0])  # second derivative ~ 6 / h^2 = inf
    with pytest.raises(ValueError, match="CatmullRom cannot be built"):
        kf.CatmullRom([0, 1e-300, 1], [0, 1, 0])


def test_a_built_curve_is_finite_at_every_t_and_order():
    curve = kf.CatmullRom([0, 1e-50, 1], [1e100, -1e100, 0])
    t = np.concatenate([np.linspace(-1, 2, 101), [1e-51, 5e-324, 1e308, -1e308]])
    for order in range(5):
        assert np.isfinite(curve.derivative(t, order)).all()


def test_times_whose_span_overflows_are_refused():
    with pytest.raises(ValueError, match="times must span a range within the float range"):
        kf.CatmullRom([-1e308, 0, 1e308], [0, 1, 2])
    with pytest.raises(ValueError, match="steps within the float range"):
        kf.Linear([-1.7e308, 1.7e308], [0, 1])


def test_bernstein_degree_1030_does_not_overflow_and_matches_binomial_pmf():
    u = np.array([0.0, 1e-300, 0.001, 0.3, 0.5, 0.77, 0.999, 1.0])
    for n, i in [(1030, 515), (1030, 0), (1030, 1030), (1100, 3), (12, 5), (1100, 550)]:
        ours = kf.bernstein(n, i, u)
        oracle = scipy.stats.binom.pmf(i, n, u)
        # log-space error: eps times the size of the logarithms summed, plus the oracle's own
        logs = math.log(math.comb(n, i)) + n * np.abs(np.log(np.clip(u * (1 - u), 1e-300, 1)))
        tolerance = (8 * EPS * (1 + logs) + 1e-14) * np.abs(oracle) + 1e-300
        assert (np.abs(ours - oracle) <= tolerance).all(), (n, i, ours, oracle)
    with pytest.raises(ValueError, match="too far outside"):
        kf.bernstein(1100, 3, 10.0)


def test_bezier_with_1030_points_matches_bernstein_sum():
    points = np.random.default_rng(7).normal(size=(1030, 2))
    curve = kf.Bezier(points)
    u = np.linspace(0, 1, 9)
    basis = np.stack([scipy.stats.binom.pmf(i, 1029, u) for i in range(1030)], axis=1)
    # de Casteljau is a chain of convex combinations: error <= n eps max|P| (and the oracle's)
    assert_allclose(curve(u), basis @ points, atol=1030 * 4 * EPS * np.abs(points).max())
    assert np.isfinite(curve.derivative(u)).all()
    with pytest.raises(ValueError, match="derivative of order 1029 overflows|points too large"):
        curve.derivative(0.5, 1029)


def test_bezier_matches_scipy_bpoly():
    points = np.random.default_rng(3).normal(size=(15, 3))
    u = np.linspace(0, 1, 33)
    oracle = scipy.interpolate.BPoly(points[:, None, :], [0.0, 1.0])
    for method in ("power", "casteljau"):
        assert_allclose(kf.Bezier(points, method)(u), oracle(u), atol=1e-9)


def test_bezier_and_de_casteljau_limits_are_refused_fast():
    start = time.perf_counter()
    with pytest.raises(ValueError, match="MAX_BEZIER_DEGREE"):
        kf.Bezier(np.zeros(kf.MAX_BEZIER_DEGREE + 2))
    with pytest.raises(ValueError, match="n must be an integer in"):
        kf.bernstein(10**400, 0, 0.5)
    with pytest.raises(ValueError, match="MAX_CASTELJAU_NUMBERS"):
        kf.de_casteljau(np.zeros((1000, 2)), np.linspace(0, 1, 100))
    assert time.perf_counter() - start < 0.5


def test_polynomial_key_limit_is_refused_before_any_n_squared_work():
    tracemalloc.start()
    start = time.perf_counter()
    with pytest.raises(ValueError, match="MAX_POLYNOMIAL_KEYS"):
        kf.Polynomial(np.arange(30_000.0), np.zeros(30_000))
    elapsed = time.perf_counter() - start
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert elapsed < 0.5 and peak < 5e6


def test_polynomial_memory_is_linear_in_the_keys():
    n = kf.MAX_POLYNOMIAL_KEYS
    times = np.cos(np.pi * np.arange(n) / (n - 1))[::-1]
    tracemalloc.start()
    curve = kf.Polynomial(times, np.sin(times))
    curve(np.linspace(-1, 1, 20_000))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 40e6  # n^2 doubles would be 200 MB; blocks of 2^18 numbers are 2 MB


def test_polynomial_2000_keys_is_finite_and_accurate():
    x = np.linspace(0, 1, 2000)
    value = kf.Polynomial(x, np.sin(x))(0.5)  # was NaN: the weights underflowed
    with np.errstate(all="ignore"):  # scipy's weights overflow here
        scipy_value = scipy.interpolate.BarycentricInterpolator(x, np.sin(x))(0.5)
    assert np.isfinite(value) and abs(value - np.sin(0.5)) < 1e-12
    if np.isfinite(scipy_value):
        assert abs(value - scipy_value) < 1e-12
    # Chebyshev keys: Lebesgue constant ~ (2/pi) log n, so the barycentric formula's error is
    # at most about (3n + 4) eps Lambda max|f| (Higham 2004)
    n = 2000
    c = np.cos(np.pi * np.arange(n) / (n - 1))[::-1]
    u = np.linspace(-1, 1, 1001) + 1e-7
    lebesgue = 2 / np.pi * math.log(n) + 1
    cubic = 1 + c - 2 * c**2 + 0.5 * c**3
    bound = (3 * n + 4) * EPS * lebesgue * np.abs(cubic).max()
    assert_allclose(kf.Polynomial(c, cubic)(u[:-1]), np.polyval([0.5, -2, 1, 1], u[:-1]),
                    atol=bound)  # fmt: skip
    oracle = scipy.interpolate.BarycentricInterpolator(c, np.sin(c))(u[:-1])
    assert_allclose(kf.Polynomial(c, np.sin(c))(u[:-1]), oracle, atol=2 * bound)
    # derivative by the differentiation matrix: error O(n^2 eps)
    assert_allclose(kf.Polynomial(c, np.sin(c)).derivative(u[:-1]), np.cos(u[:-1]),
                    atol=4 * n * n * EPS)  # fmt: skip


def test_polynomial_derivative_work_limit_and_ill_conditioning_are_value_errors():
    x = np.linspace(0, 1, 2000)
    curve = kf.Polynomial(x, np.sin(x))
    with pytest.raises(ValueError, match="MAX_POLYNOMIAL_WORK"):
        curve.derivative(0.5, 500)
    with pytest.raises(ValueError, match="ill-conditioned"):
        curve.derivative(0.5, 1)  # equispaced: D has entries ~ 2^2000


def test_bspline_degree_and_point_limits_are_refused_fast():
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"degree must be an integer in \[1, "):
        kf.BSpline(np.random.default_rng(0).random((200, 2)), 199)  # was OverflowError
    with pytest.raises(ValueError, match="degree must be an integer"):
        kf.BSpline(np.random.default_rng(0).random((200, 2)), 120)  # took seconds
    with pytest.raises(ValueError, match="MAX_BSPLINE_POINTS"):
        kf.BSpline(np.zeros((kf.MAX_BSPLINE_POINTS + 1, 2)))
    assert time.perf_counter() - start < 0.5
    curve = kf.BSpline(np.random.default_rng(0).random((kf.MAX_BSPLINE_POINTS, 2)), 5)
    assert curve.basis(np.linspace(0, 1, 11)).shape == (11, kf.MAX_BSPLINE_POINTS)
    assert time.perf_counter() - start < HANG_GUARD


def test_bspline_basis_at_highest_degree_matches_scipy():
    count, degree = 40, kf.MAX_BSPLINE_DEGREE
    curve = kf.BSpline(np.zeros((count, 1)), degree)
    u = np.linspace(0, 1, 57)
    design = scipy.interpolate.BSpline.design_matrix(u, curve.knots, degree).toarray()
    assert_allclose(curve.basis(u), design, atol=1e-12)


def test_bspline_tiny_knot_spans_are_refused():
    with pytest.raises(ValueError, match="BSpline cannot be built"):
        kf.BSpline([0.0, 1e300, 0.0, 1.0], 3, [0, 0, 0, 0, 1e-300, 1e-300, 1e-300, 1e-300])


def test_quat_to_matrix_of_a_tiny_quaternion_is_its_rotation():
    for scale in (1e-160, 1e-300, 5e-324, 1e200, 1.7e308):
        q = np.array([0.0, 1.0, 0.0, 0.0]) * scale
        assert_allclose(kf.quat_to_matrix(q), np.diag([1.0, -1.0, -1.0]), atol=1e-15)
    q = np.array([0.3, -0.5, 0.1, 0.8])
    oracle = Rotation.from_quat(q, scalar_first=True).as_matrix()
    assert_allclose(kf.quat_to_matrix(q * 1e-200), oracle, atol=4 * EPS)
    assert_allclose(kf.quat_normalize(q * 1e-200), q / np.linalg.norm(q), atol=4 * EPS)
    assert_allclose(kf.slerp(q * 1e-200, q * 1e200, 0.5), q / np.linalg.norm(q), atol=4 * EPS)
    assert_allclose(kf.quat_inverse(q * 1e-160), kf.quat_inverse(q) * 1e160, rtol=4 * EPS)


def test_quat_from_matrix_of_huge_entries_says_it_is_no_rotation():
    with pytest.raises(ValueError, match="R must be a rotation"):
        kf.quat_from_matrix(np.full((3, 3), 1.7e308))  # was [nan, 0, 0, 0]
    with pytest.raises(ValueError, match="R must be a rotation"):
        kf.quat_from_matrix(np.eye(3) * 1.7e308)
    assert not kf.is_rotation(np.full((3, 3), 1.7e308))
    with pytest.raises(ValueError, match="too large for its orthonormality"):
        kf.orthonormality(np.full((3, 3), 1.7e308))


def test_angles_and_axes_of_huge_and_tiny_vectors():
    for scale in (1e-200, 5e-324, 1e200, 1.7e308):
        assert kf.angle_between([scale, 0, 0], [scale, scale, 0]) == pytest.approx(np.pi / 4)
        q = kf.quat_from_axis_angle([0.0, 0.0, scale], np.pi / 2)
        assert_allclose(q, [math.cos(np.pi / 4), 0, 0, math.sin(np.pi / 4)], atol=4 * EPS)


def test_orthonormality_of_a_zero_column_is_finite():
    lerp = kf.matrix_lerp(np.eye(3), kf.rot_z(np.pi), 0.5)  # columns a and b are zero
    report = kf.orthonormality(lerp)
    assert np.isfinite(report.column_angles).all()
    assert_allclose(report.column_angles, np.pi / 2)


def test_quaternion_products_beyond_the_float_range_raise():
    with pytest.raises(ValueError, match="quat_multiply: the inputs are too large"):
        kf.quat_multiply([1e200, 0, 0, 0], [1e200, 0, 0, 0])


def test_retime_and_arc_length_spans_that_overflow_are_refused():
    with pytest.raises(ValueError, match="end - start must lie within the float range"):
        kf.retime(0.0, -1e308, 1e308)
    with pytest.raises(ValueError, match="samples must be an integer in"):
        kf.ArcLength(kf.Linear([0, 1], [0, 1]), samples=10**400)
    with pytest.raises(ValueError, match="refine must be an integer in"):
        kf.ArcLength(kf.Linear([0, 1], [0, 1]), refine=10**9)
    with pytest.raises(ValueError, match="curve is too long"):
        values = [[0, 0], [5e307, 5e307], [0, 0], [5e307, 5e307], [0, 0]]
        kf.ArcLength(kf.Linear([0, 1, 2, 3, 4], values), samples=4)
    huge = kf.ArcLength(kf.Linear([0, 1], [[0, 0], [1e200, 1e200]]), samples=4)
    assert huge.length == pytest.approx(math.sqrt(2) * 1e200)  # norm scaled: no overflow


@pytest.mark.parametrize(
    "values",
    [[True, 0], [0, False], [[0.5, True], [1.0, 2.0]], (1.5, np.True_), [[0, 1], (2, False)]],
)
def test_regression_booleans_mixed_into_number_lists_are_refused(values):
    """numpy reads [True, 0] as the integers [1, 0]; True/False are not numbers anywhere."""
    with pytest.raises(ValueError, match="must be real numbers, not True/False"):
        kf.Linear([0, 1], values)
