"""The exercises of notebooks 01 and 02 and the numbers their text states.

Each check accepts the worked solution (and other correct answers), reports "not done yet" for
the stub that raises NotImplementedError, and rejects each typical mistake with the message
that names it. The oracles are independent of kfanim: ``np.searchsorted`` for the segment,
scipy's ``CubicHermiteSpline`` and ``minimize_scalar`` for the car's height, closed forms for the
Hermite basis, its matrix and the tangent-length loop.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import minimize_scalar

import kfanim as kf
from kfanim.widgets import avars


def stub(*args):
    raise NotImplementedError("your code here")


def text(result) -> str:
    return "\n".join(result.messages)


# -- 01: find the segment and u ------------------------------------------------------------
def by_loop(times, t):  # correct, written differently: a loop over the segments
    t = min(max(t, times[0]), times[-1])
    for i in range(len(times) - 1):
        if times[i] <= t <= times[i + 1]:
            return i, (t - times[i]) / (times[i + 1] - times[i])
    raise AssertionError("unreachable")


def not_divided(times, t):
    t = min(max(t, times[0]), times[-1])
    i = min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2)
    return i, t - times[i]


def floor_index(times, t):
    i = math.floor(t)
    return i, (t - times[i]) / (times[i + 1] - times[i])


def out_of_range_at_last_key(times, t):
    t = min(max(t, times[0]), times[-1])
    i = int(np.searchsorted(times, t, side="right")) - 1
    return i, (t - times[i]) / (times[i + 1] - times[i])  # IndexError at t = t_n


def last_key_index(times, t):  # no error, but the index of the last key
    t = min(max(t, times[0]), times[-1])
    i = int(np.searchsorted(times, t, side="right")) - 1
    if i == len(times) - 1:
        return i, 0.0
    return i, (t - times[i]) / (times[i + 1] - times[i])


def extrapolates(times, t):  # the index is clamped, t is not
    i = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
    return i, (t - times[i]) / (times[i + 1] - times[i])


def test_segment_solution_and_other_correct_answers_pass():
    worked = kf.widgets.solution("segment_and_u").function
    for fn in (worked, by_loop):
        result = kf.widgets.check_segment_and_u(fn)
        assert result.passed, repr(result)
        assert [kind for kind, _ in result.lines].count("ok") == 4


def test_segment_solution_matches_searchsorted_oracle():
    worked = kf.widgets.solution("segment_and_u").function
    times = np.array([0.0, 0.3, 1.0, 2.5, 2.6, 4.0])
    for t in np.linspace(-1.0, 5.0, 61):
        clamped = min(max(t, times[0]), times[-1])
        i = min(int(np.searchsorted(times, clamped, side="right")) - 1, times.size - 2)
        got_i, got_u = worked(times, t)
        assert got_i == i
        assert got_u == pytest.approx((clamped - times[i]) / (times[i + 1] - times[i]))
        assert times[got_i] <= clamped <= times[got_i + 1]


def test_segment_stub_is_not_done_yet():
    result = kf.widgets.check_segment_and_u(stub)
    assert not result.done and not result.passed
    assert "not done yet" in repr(result)
    assert "raises NotImplementedError" in text(result)


@pytest.mark.parametrize(
    ("fn", "names"),
    [
        (not_divided, "u = t - t_i is not divided by h_i"),
        (floor_index, "i = floor(t) is right only for keys at t = 0, 1, 2"),
        (out_of_range_at_last_key, "the answer is the last segment, i = 3 with u = 1"),
        (last_key_index, "the answer is the last segment i = 3 with u = 1, not i = 4"),
        (extrapolates, "Outside the keys kf clamps"),
    ],
)
def test_segment_mistakes_are_named(fn, names):
    result = kf.widgets.check_segment_and_u(fn)
    assert result.done and not result.passed
    assert names in text(result), repr(result)


def test_segment_floor_mistake_also_fails_at_the_last_key():
    failures = kf.widgets.check_segment_and_u(floor_index).failures()
    assert any("floor(t)" in line for line in failures)
    assert any("there is no segment 4" in line for line in failures)


def test_segment_outside_message_states_what_kf_does():
    # the message says: segment (0, 0.0) and P_0 before, (n - 1, 1.0) and P_n after
    curve = kf.Linear(avars.SEGMENT_TIMES, [1.0, 2.0, 0.0, 3.0, 5.0])
    assert curve.segment(-1.0) == (0, 0.0) and curve(-1.0) == 1.0
    assert curve.segment(5.0) == (3, 1.0) and curve(5.0) == 5.0
    line = next(m for m in kf.widgets.check_segment_and_u(extrapolates).failures())
    assert "(0, 0.0)" in line and "(n - 1, 1.0)" in line


def test_segment_accepts_the_end_of_the_previous_segment_at_an_inner_key():
    def left_closed(times, t):
        if t == 2.0:
            return 1, 1.0  # times[1] <= 2.0 <= times[2], u = 1: also right
        return by_loop(times, t)

    assert kf.widgets.check_segment_and_u(left_closed).passed


returns = st.one_of(
    st.none(),
    st.integers(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=3),
    st.tuples(
        st.one_of(st.integers(-(10**30), 10**30), st.floats(), st.booleans(), st.none()),
        st.one_of(st.integers(-(10**400), 10**400), st.floats(), st.text(max_size=2)),
    ),
    st.lists(st.floats(), max_size=6),
)
raises = st.sampled_from([None, IndexError, ValueError, ZeroDivisionError, TypeError])


@given(value=returns, error=raises)
def test_segment_check_never_raises(value, error):
    def student(times, t):
        if error is not None and t > 3.0:
            raise error("boom")
        return value

    result = kf.widgets.check_segment_and_u(student)
    assert isinstance(result, kf.widgets.CheckResult)
    assert not result.passed  # none of these is a right answer at every t
    repr(result), result._repr_html_()


# -- 02: write the Hermite basis -----------------------------------------------------------
def powers(u):
    u = np.asarray(u, dtype=float)
    return np.stack([u**3, u**2, u, np.ones_like(u)], axis=-1)


SLIDE = np.array([[2, 1, 1, -2], [-3, -2, -1, 3], [0, 1, 0, 0], [1, 0, 0, 0]], dtype=float)


def closed_form(u):
    u = np.asarray(u, dtype=float)
    return np.stack(
        [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, 3 * u**2 - 2 * u**3], -1
    )


def slide_columns(u):  # correct: the slide's matrix has the columns of H0, H1, H2, H3
    return powers(u) @ SLIDE


def matrix_order(u):  # the order of G = [P_i, h m_i, P_(i+1), h m_(i+1)]: H2 and H3 swapped
    return powers(u) @ kf.hermite_matrix()


def values_and_tangents_swapped(u):
    return closed_form(u)[..., [1, 0, 3, 2]]


def sign_error(u):
    basis = closed_form(u)
    basis[..., 2] *= -1.0  # H2 = u^2 - u^3
    return basis


def forgot_the_one(u):
    basis = closed_form(u)
    basis[..., 0] -= 1.0  # H0 = 2u^3 - 3u^2
    return basis


def scalar_only(u):
    u = float(u)
    return [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, -2 * u**3 + 3 * u**2]


def weights_first(u):
    u = np.asarray(u, dtype=float)
    return np.array(
        [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, 3 * u**2 - 2 * u**3]
    )


def test_closed_form_basis_is_the_kfanim_basis():
    u = np.linspace(-0.5, 1.5, 41)
    assert np.allclose(kf.hermite_basis(u), closed_form(u), rtol=1e-12, atol=1e-12)


def test_hermite_basis_solution_and_other_correct_answers_pass():
    worked = kf.widgets.solution("hermite_basis").function
    for fn in (worked, closed_form, slide_columns):
        result = kf.widgets.check_hermite_basis(fn)
        assert result.passed, repr(result)
        assert [kind for kind, _ in result.lines].count("ok") == 2


def test_hermite_basis_stub_is_not_done_yet():
    result = kf.widgets.check_hermite_basis(stub)
    assert not result.done and not result.passed
    assert "not done yet" in repr(result)


@pytest.mark.parametrize(
    ("fn", "names"),
    [
        (matrix_order, "H2 and H3 are swapped"),
        (values_and_tangents_swapped, "tangent weights swapped with value weights"),
        (sign_error, "sign error in the tangent weight H2"),
        (forgot_the_one, "the value weights must sum to 1, H0 + H3 = 1"),
        (scalar_only, "works for one u but raised TypeError for an array"),
        (weights_first, "the weights along the first axis"),
    ],
)
def test_hermite_basis_mistakes_are_named(fn, names):
    result = kf.widgets.check_hermite_basis(fn)
    assert result.done and not result.passed
    assert names in text(result), repr(result)


def test_hermite_basis_sum_mistake_also_names_the_wrong_weight():
    failures = kf.widgets.check_hermite_basis(forgot_the_one).failures()
    assert any("H0 (the weight of P_i) is off" in line for line in failures)
    assert not any("H1" in line and "is off" in line for line in failures)


@given(
    shape=st.sampled_from([(), (4,), (21, 4), (4, 21), (3,), (21, 5)]),
    fill=st.floats(allow_nan=True, allow_infinity=True),
    error=st.sampled_from([None, TypeError, ValueError, OverflowError]),
)
def test_hermite_basis_check_never_raises(shape, fill, error):
    def student(u):
        if error is not None and np.ndim(u):
            raise error("boom")
        return np.full(shape, fill)

    result = kf.widgets.check_hermite_basis(student)
    assert isinstance(result, kf.widgets.CheckResult) and not result.passed
    repr(result), result._repr_html_()


# -- the derivation in 02: the four conditions as a linear system ----------------------------
def test_inverting_the_conditions_gives_the_hermite_matrix():
    # rows: P(0), dP/du(0), P(1), dP/du(1) on the coefficients [a3, a2, a1, a0]
    conditions = np.array([[0, 0, 0, 1], [0, 0, 1, 0], [1, 1, 1, 1], [3, 2, 1, 0]], dtype=float)
    assert np.allclose(np.linalg.inv(conditions), kf.hermite_matrix(), atol=1e-12)
    # in the table's order P(0), dP/du(0), dP/du(1), P(1): the slide's matrix, columns H0..H3
    table_order = conditions[[0, 1, 3, 2]]
    assert np.allclose(np.linalg.inv(table_order), SLIDE, atol=1e-12)


def test_weighted_sum_with_h_times_tangent_matches_scipy():
    times = np.array([0.0, 1.0, 2.5, 3.5])
    values = np.array([0.0, 1.6, 0.6, 1.4])
    tangents = np.array([1.5, 0.0, -0.5, 1.0])  # dP/dt
    oracle = CubicHermiteSpline(times, values, tangents)
    i, u = 1, np.linspace(0.0, 1.0, 11)
    h = times[i + 1] - times[i]
    weights = np.array([values[i], h * tangents[i], h * tangents[i + 1], values[i + 1]])
    assert np.allclose(kf.hermite_basis(u) @ weights, oracle(times[i] + u * h), atol=1e-12)


# -- the numbers the lesson text states ------------------------------------------------------
CAR_TIMES = (0, 1, 2, 3, 4, 5)
CAR_HEIGHT = (0.0, 0.0, 1.4, 0.2, 0.0, 0.0)


def car_oracle():
    """The car's height y(t) from scipy: Catmull-Rom tangents on evenly spaced keys, one-sided
    chord slopes at the ends."""
    y = np.array(CAR_HEIGHT)
    m = np.empty_like(y)
    m[1:-1] = (y[2:] - y[:-2]) / 2.0
    m[0], m[-1] = y[1] - y[0], y[-1] - y[-2]
    return CubicHermiteSpline(CAR_TIMES, y, m)


def test_car_dips_below_the_road_before_the_jump_and_after_landing():
    kf_y, oracle = kf.CatmullRom(CAR_TIMES, CAR_HEIGHT), car_oracle()
    t = np.linspace(0.0, 5.0, 501)
    assert np.allclose(kf_y(t), oracle(t), atol=1e-12)
    # before the jump: y = 0.7 (u^3 - u^2), lowest at u = 2/3, -0.7 * 4/27
    low = minimize_scalar(oracle, bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-10})
    assert low.x == pytest.approx(2 / 3, abs=1e-6)
    assert float(kf_y(low.x)) == pytest.approx(-0.7 * 4 / 27, abs=1e-9)
    assert round(float(kf_y(low.x)), 3) == -0.104
    # after landing: y = -0.1 u (1 - u)^2 on [4, 5], lowest at u = 1/3, -0.1 * 4/27
    land = minimize_scalar(oracle, bounds=(4.0, 5.0), method="bounded", options={"xatol": 1e-10})
    assert land.x == pytest.approx(4 + 1 / 3, abs=1e-6)
    assert float(kf_y(land.x)) == pytest.approx(-0.1 * 4 / 27, abs=1e-9)
    # and nowhere else below the road
    assert kf_y(np.linspace(1.0, 4.0, 3001)).min() >= -1e-12


def test_tangent_length_figure_loops_only_at_the_longest_tangents():
    # the figure's segment: (0, 0) -> (1, 0), tangents s (1, 1.5) and s (1, -1.5), h = 1
    values, tangents = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.5], [1.0, -1.5]])
    u = np.linspace(0.0, 1.0, 2001)
    for scale in (0.5, 1.0, 2.0):
        path = kf.Hermite((0.0, 1.0), values, scale * tangents)
        assert (np.diff(path(u)[:, 0]) > 0).all()  # x always moves forward: no loop
    # at scale 4, x = 6u^3 - 9u^2 + 4u: the path crosses itself at u = (3 -+ sqrt 3) / 6
    path = kf.Hermite((0.0, 1.0), values, 4.0 * tangents)
    a, b = (3 - math.sqrt(3)) / 6, (3 + math.sqrt(3)) / 6
    assert np.allclose(path(a), path(b), atol=1e-12)
    assert not np.allclose(path(a), path(0.5))
