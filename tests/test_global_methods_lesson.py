"""The claims lesson 04 (global methods) makes in its text and its summary table.

Locality is measured, not assumed: move one key (or control point), sample every segment
(knot span) before and after, and count the segments whose samples change. Oracles: the
closed forms of the curves' supports (a Hermite segment depends on its two keys and their
tangents, a Catmull-Rom tangent on the neighbours, ``N_{j,p}`` is zero outside
``[xi_j, xi_{j+p+1})``), numpy.polynomial for the degree of the interpolating polynomial.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import kfanim as kf

# the lesson's "local versus global" keys: key 4 moved from 1.0 to 2.2
TIMES = np.arange(9.0)
BEFORE = np.array([0.6, 1.2, 0.9, 1.4, 1.0, 1.5, 1.1, 0.8, 1.3])
MOVED_KEY, MOVED_VALUE = 4, 2.2


def moved(values, key=MOVED_KEY, value=MOVED_VALUE):
    after = np.array(values, dtype=float)
    after[key] = value
    return after


def changed_segments(old, new, breaks, samples=41) -> list[int]:
    """Segments [breaks[s], breaks[s+1]] where the curve's samples (strictly inside) differ."""
    changed = []
    for s in range(len(breaks) - 1):
        x = np.linspace(breaks[s], breaks[s + 1], samples)[1:-1]
        a, b = np.asarray(old(x)), np.asarray(new(x))
        scale = max(1.0, float(np.abs(a).max()), float(np.abs(b).max()))
        if np.abs(a - b).max() > 1e-12 * scale:
            changed.append(s)
    return changed


def segments_around(key, before, after, count):
    """Segment indices key - before .. key + after - 1 that exist among ``count`` segments."""
    return [s for s in range(key - before, key + after) if 0 <= s < count]


# -- the summary table: how far does moving one key reach? -------------------------------------
def test_linear_changes_one_segment_each_side():
    old, new = kf.Linear(TIMES, BEFORE), kf.Linear(TIMES, moved(BEFORE))
    assert changed_segments(old, new, TIMES) == [3, 4]


def test_hermite_with_given_tangents_changes_one_segment_each_side():
    tangents = kf.CatmullRom(TIMES, BEFORE).tangents  # given once, then kept
    old = kf.Hermite(TIMES, BEFORE, tangents)
    new = kf.Hermite(TIMES, moved(BEFORE), tangents)
    assert changed_segments(old, new, TIMES) == [3, 4]


def test_catmull_rom_changes_two_segments_each_side():
    old, new = kf.CatmullRom(TIMES, BEFORE), kf.CatmullRom(TIMES, moved(BEFORE))
    assert changed_segments(old, new, TIMES) == [2, 3, 4, 5]


def test_the_lesson_prints_the_changed_time_ranges():
    """The notebook's cell prints these ranges: Catmull-Rom 2 .. 6, Hermite (tangents kept)
    3 .. 5, the polynomial and Bezier curve everywhere."""
    t = np.linspace(0.0, 8.0, 801)

    def where(old, new):
        differs = np.abs(new(t) - old(t)) > 1e-9
        return round(float(t[differs].min()), 1), round(float(t[differs].max()), 1)

    tangents = kf.CatmullRom(TIMES, BEFORE).tangents
    assert where(kf.CatmullRom(TIMES, BEFORE), kf.CatmullRom(TIMES, moved(BEFORE))) == (2.0, 6.0)
    hermite = (kf.Hermite(TIMES, BEFORE, tangents), kf.Hermite(TIMES, moved(BEFORE), tangents))
    assert where(*hermite) == (3.0, 5.0)
    assert where(kf.Polynomial(TIMES, BEFORE), kf.Polynomial(TIMES, moved(BEFORE))) == (0.0, 8.0)


@pytest.mark.parametrize("method", ["polynomial", "bezier"])
def test_polynomial_and_bezier_change_everywhere(method):
    if method == "polynomial":
        old, new = kf.Polynomial(TIMES, BEFORE), kf.Polynomial(TIMES, moved(BEFORE))
        breaks = TIMES
    else:
        old = kf.Bezier(np.column_stack([TIMES, BEFORE]))
        new = kf.Bezier(np.column_stack([TIMES, moved(BEFORE)]))
        breaks = np.linspace(0.0, 1.0, 9)
    assert changed_segments(lambda u: old(u)[..., -1] if method == "bezier" else old(u),
                            lambda u: new(u)[..., -1] if method == "bezier" else new(u),
                            breaks) == list(range(8))  # fmt: skip


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
def test_bspline_changes_degree_plus_one_spans(degree):
    points = np.column_stack([TIMES, BEFORE])
    old = kf.BSpline(points, degree=degree)
    new = kf.BSpline(np.column_stack([TIMES, moved(BEFORE)]), degree=degree)
    spans = np.unique(old.knots)  # the knot spans, clamped and uniform
    changed = changed_segments(old, new, spans)
    # N_{4,p} is not zero on [xi_4, xi_{4+p+1}): that is spans 4 - p .. 4 of the unique knots
    assert len(changed) == degree + 1
    first = int(np.searchsorted(spans, old.knots[MOVED_KEY]))
    assert changed == list(range(first, first + degree + 1))


@given(
    st.integers(0, 2**32 - 1),
    st.integers(6, 12),
    st.floats(0.1, 5.0),
    st.sampled_from([1.0, -1.0]),
)
def test_locality_holds_for_any_keys_and_any_spacing(seed, n, size, sign):
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.1, 3.0, n))
    values = rng.normal(size=n)
    key = int(rng.integers(0, n))
    after = moved(values, key, values[key] + sign * size)
    tangents = rng.normal(size=n)
    segments = n - 1
    pairs = {
        "linear": (kf.Linear(times, values), kf.Linear(times, after), (1, 1)),
        "hermite": (
            kf.Hermite(times, values, tangents),
            kf.Hermite(times, after, tangents),
            (1, 1),
        ),
        "catmull-rom": (kf.CatmullRom(times, values), kf.CatmullRom(times, after), (2, 2)),
    }
    for name, (old, new, (left, right)) in pairs.items():
        expected = segments_around(key, left, right, segments)
        assert changed_segments(old, new, times) == expected, name
    polynomial = (kf.Polynomial(times, values), kf.Polynomial(times, after))
    assert changed_segments(*polynomial, times) == list(range(segments))


# -- "at most n - 1": the degree of the interpolating polynomial --------------------------------
LINE_TIMES = np.array([0.0, 1.0, 2.5, 3.0, 4.0])  # the notebook's keys on the line 0.5 + 2 t


def test_keys_on_a_line_give_a_polynomial_of_degree_one():
    values = 0.5 + 2.0 * LINE_TIMES
    fit = np.polynomial.Polynomial.fit(LINE_TIMES, values, deg=len(LINE_TIMES) - 1).convert()
    assert fit.trim(tol=1e-9).degree() == 1
    assert_allclose(fit.trim(tol=1e-9).coef, [0.5, 2.0], atol=1e-9)
    t = np.linspace(-1.0, 5.0, 61)
    inside = t[(t >= 0.0) & (t <= 4.0)]
    assert_allclose(kf.Polynomial(LINE_TIMES, values)(inside), 0.5 + 2.0 * inside, atol=1e-12)


@given(st.integers(0, 2**32 - 1), st.integers(2, 9), st.integers(0, 8))
def test_the_interpolant_of_a_low_degree_polynomial_is_that_polynomial(seed, n, degree):
    degree = min(degree, n - 1)
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.2, 1.5, n))
    coefficients = rng.normal(size=degree + 1)
    values = np.polyval(coefficients, times)
    t = np.linspace(times[0], times[-1], 50)
    scale = max(1.0, float(np.abs(values).max()))
    assert_allclose(kf.Polynomial(times, values)(t), np.polyval(coefficients, t), atol=1e-8 * scale)


def test_catmull_rom_moving_key_1_changes_t_0_to_3():
    """The answer of the predict-first question before the local/global explorer."""
    old, new = kf.CatmullRom(TIMES, BEFORE), kf.CatmullRom(TIMES, moved(BEFORE, 1, 2.0))
    assert changed_segments(old, new, TIMES) == [0, 1, 2]


def test_bernstein_weights_are_positive_inside_so_every_point_moves_the_curve():
    u = np.linspace(0.0, 1.0, 101)[1:-1]
    for i in range(5):
        assert (kf.bernstein(4, i, u) > 0).all()
    assert kf.bernstein(4, 0, 0.0) == 1.0 and kf.bernstein(4, 4, 1.0) == 1.0


# -- the natural cubic spline: through the keys, C2, not local ---------------------------------
def test_natural_spline_is_c2_and_not_local():
    old, new = kf.CubicSpline(TIMES, BEFORE), kf.CubicSpline(TIMES, moved(BEFORE))
    assert changed_segments(old, new, TIMES) == list(range(8))
    assert_allclose(old(TIMES), BEFORE, atol=1e-12)
    # P'' from the left (the segment before, at u = 1) equals P'' from the right at every key
    for i in range(1, 8):
        left = kf.Hermite(TIMES[i - 1 : i + 1], BEFORE[i - 1 : i + 1], old.tangents[i - 1 : i + 1])
        right = kf.Hermite(TIMES[i : i + 2], BEFORE[i : i + 2], old.tangents[i : i + 2])
        assert left.derivative(TIMES[i], 2) == pytest.approx(
            right.derivative(TIMES[i], 2), abs=1e-9
        )


def test_natural_spline_changes_fade_away_from_the_moved_key():
    t = np.linspace(0.0, 8.0, 801)
    change = np.abs(kf.CubicSpline(TIMES, moved(BEFORE))(t) - kf.CubicSpline(TIMES, BEFORE)(t))
    per_segment = [change[(t >= i) & (t <= i + 1)].max() for i in range(8)]
    assert all(a < b for a, b in zip(per_segment[:3], per_segment[1:4], strict=True))
    assert all(a > b for a, b in zip(per_segment[4:7], per_segment[5:], strict=True))


def test_catmull_rom_end_conditions_change_only_the_end_segments():
    times = np.arange(6.0)
    values = np.array([0.0, 1.8, 0.9, 2.6, 0.6, 0.0])
    inner = np.linspace(1.0, 4.0, 61)
    reference = kf.CatmullRom(times, values)(inner)
    ends = {}
    for end in ("natural", "clamped", "closed"):
        curve = kf.CatmullRom(times, values, ends=end)
        assert_allclose(curve(inner), reference, atol=1e-12)
        ends[end] = float(curve.tangents[0])
    ends["one-sided"] = float(kf.CatmullRom(times, values).tangents[0])
    assert len(set(ends.values())) == 4  # four different end tangents: four curves to compare


# -- the car of lesson 01: overshoot, and monotone tangents that stop it ---------------------------
CAR_TIMES = np.arange(6.0)
CAR_HEIGHT = np.array([0.0, 0.0, 1.4, 0.2, 0.0, 0.0])


def test_the_car_dips_below_the_road_before_the_jump_and_after_the_landing():
    car = kf.CatmullRom(CAR_TIMES, CAR_HEIGHT)
    t = np.linspace(0.0, 5.0, 5001)
    y = car(t)
    # closed form: segment 0 is 0.7 * H2(u) = 0.7 (u^3 - u^2), lowest -0.7 * 4/27 at u = 2/3
    assert float(car.tangents[1]) == pytest.approx(0.7)
    assert y.min() == pytest.approx(-0.7 * 4.0 / 27.0, abs=1e-6)
    assert t[np.argmin(y)] == pytest.approx(2.0 / 3.0, abs=1e-3)
    assert (y[(t > 4.0) & (t < 5.0)] < 0.0).any()


def test_monotone_tangents_keep_the_car_on_the_road_as_scipys_pchip():
    from scipy.interpolate import PchipInterpolator

    monotone = kf.CatmullRom(CAR_TIMES, CAR_HEIGHT, tangents="monotone")
    t = np.linspace(0.0, 5.0, 5001)
    assert (monotone(t) >= 0.0).all()
    assert_allclose(monotone(t), PchipInterpolator(CAR_TIMES, CAR_HEIGHT)(t), atol=1e-12)


def test_natural_spline_of_the_car_matches_scipy():
    from scipy.interpolate import CubicSpline

    t = np.linspace(0.0, 5.0, 501)
    ours = kf.CubicSpline(CAR_TIMES, CAR_HEIGHT, ends="natural")
    assert_allclose(ours(t), CubicSpline(CAR_TIMES, CAR_HEIGHT, bc_type="natural")(t), atol=1e-12)


# -- Bezier <-> Hermite ----------------------------------------------------------------------------
def test_de_casteljau_on_the_handles_runs_along_the_hermite_segment():
    hermite = kf.Hermite([0.0, 1.0, 2.5, 3.0], [0.5, 2.0, 1.0, 2.4], tangents=[2.0, 1.0, -2.0, 3.0])
    handles = kf.bezier_control_points(hermite, 1)
    # the closed form P_i, P_i + h m_i / 3, P_{i+1} - h m_{i+1} / 3, P_{i+1} with h = 1.5
    assert_allclose(handles, [2.0, 2.0 + 1.5 * 1.0 / 3, 1.0 - 1.5 * -2.0 / 3, 1.0])
    for u in np.linspace(0.0, 1.0, 11):
        assert kf.de_casteljau(handles, u)[-1][0] == pytest.approx(
            hermite(1.0 + 1.5 * u), abs=1e-12
        )
