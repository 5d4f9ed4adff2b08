"""Tangent rules, end conditions, the C2 cubic spline and Bezier control points of local curves.

Oracles: ``scipy.interpolate.PchipInterpolator`` (monotone tangents), the ``splines`` package's
``CatmullRom`` with ``endconditions='natural'`` / a pair of tangents / ``'closed'``,
``scipy.interpolate.CubicSpline`` (natural, clamped and periodic), closed forms (P'' = 0 at a
natural end, C1 across the wrap of a closed curve, values within each segment's keys) and
``kf.Bezier`` / ``kf.de_casteljau`` for the control points.
"""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
import splines
from hypothesis import example, given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy import interpolate
from test_robust_numeric import _exercise_curve, arrays, call, keyframes, one_of, parameters

import kfanim as kf
from kfanim import curves, tangents

RULES = kf.CATMULL_ROM_TANGENTS


# ------------------------------------------------------------------------------------------
# the module: tangents.py holds the rules, curves.py re-exports them
# ------------------------------------------------------------------------------------------
def test_the_tangent_rules_live_in_their_own_core_module_and_keep_their_old_names():
    for name in ("catmull_rom_tangents", "kochanek_bartels_tangents", "CATMULL_ROM_TANGENTS"):
        assert getattr(curves, name) is getattr(tangents, name) is getattr(kf, name)
    for name in tangents.__all__:
        assert name in kf.__all__
    assert kf.CATMULL_ROM_TANGENTS == ("quadratic", "finite-difference", "monotone")
    assert kf.END_CONDITIONS == ("one-sided", "natural", "clamped", "closed")


def test_tangents_module_imports_numpy_and_the_standard_library_only():
    path = Path(tangents.__file__)
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            found.add("." * node.level + (node.module or "").split(".")[0])
    assert found <= {"__future__", "numpy", "._validate"}, found


# ------------------------------------------------------------------------------------------
# random keys
# ------------------------------------------------------------------------------------------
value = st.one_of(st.floats(-10.0, 10.0), st.sampled_from([0.0, 1.0, 2.0]))  # ties: flat steps


@st.composite
def key_data(draw, minimum=2, dims=(None, 2)):
    n = draw(st.integers(minimum, 9))
    dim = draw(st.sampled_from(dims))
    steps = draw(st.lists(st.floats(0.02, 4.0), min_size=n - 1, max_size=n - 1))
    times = draw(st.floats(-5.0, 5.0)) + np.concatenate([[0.0], np.cumsum(steps)])
    count = n if dim is None else n * dim
    values = np.array(draw(st.lists(value, min_size=count, max_size=count)))
    return times, values if dim is None else values.reshape(n, dim)


def samples(times, count=301):
    return np.union1d(np.linspace(times[0], times[-1], count), times)


def scale(times, values, order):
    """An error bound for derivatives of order ``order``: rounding of values over the steps."""
    return 1e-9 * (1.0 + np.abs(values).max()) / np.diff(times).min() ** order


# ------------------------------------------------------------------------------------------
# monotone tangents: exactly PCHIP
# ------------------------------------------------------------------------------------------
@given(key_data())
@example((np.array([0.0, 1.0, 3.0]), np.array([0.0, 1.0, 0.9])))  # end rule: 3 v_0 clip
@example((np.array([0.0, 1.0, 1.1, 4.0]), np.array([0.0, 2.0, 2.0, -1.0])))  # a flat step
def test_monotone_tangents_are_scipys_pchip(data):
    times, values = data
    oracle = interpolate.PchipInterpolator(times, values, axis=0)
    mine = kf.monotone_tangents(times, values)
    assert_allclose(mine, oracle.derivative()(times), atol=scale(times, values, 1))
    curve = kf.CatmullRom(times, values, tangents="monotone")
    t = samples(times)
    assert_allclose(curve(t), oracle(t), atol=scale(times, values, 0))
    assert_allclose(curve.derivative(t), oracle(t, 1), atol=scale(times, values, 1))


@pytest.mark.parametrize(
    ("times", "values", "case"),
    [
        ([0.0, 1.0, 3.0], [0.0, 1.0, 0.9], "kept"),  # v = 1, -0.05: d = 1.35 < 3 v_0
        ([0.0, 1.0, 1.2], [0.0, 0.1, 2.0], "zero"),  # d < 0 while v_0 > 0
        ([0.0, 3.0, 3.1], [0.0, 3.0, 2.0], "clipped"),  # v = 1, -10: d = 11.6 > 3 v_0
    ],
)
def test_each_case_of_pchips_end_rule(times, values, case):
    h0, h1 = np.diff(times)
    v0, v1 = np.diff(values) / np.diff(times)
    three_point = ((2 * h0 + h1) * v0 - h0 * v1) / (h0 + h1)
    expected = {"kept": three_point, "zero": 0.0, "clipped": 3 * v0}[case]
    start = kf.monotone_tangents(times, values)[0]
    assert start == pytest.approx(expected)
    assert start == pytest.approx(interpolate.PchipInterpolator(times, values)(times[0], 1))


@st.composite
def monotone_keys(draw):
    times, values = draw(key_data(minimum=3, dims=(None,)))
    return times, np.sort(values) * draw(st.sampled_from([1.0, -1.0]))


@given(monotone_keys())
def test_monotone_rule_never_overshoots_monotone_keys(data):
    times, values = data
    curve = kf.CatmullRom(times, values, tangents="monotone")
    for i in range(times.size - 1):
        t = np.linspace(times[i], times[i + 1], 41)
        low, high = sorted(values[i : i + 2])
        slack = 1e-12 * (1.0 + np.abs(values).max())
        assert (curve(t) >= low - slack).all() and (curve(t) <= high + slack).all()


def test_quadratic_rule_overshoots_where_the_monotone_rule_does_not():
    times, values = np.arange(4.0), np.array([0.0, 0.0, 1.0, 1.0])  # a step
    t = np.linspace(0.0, 1.0, 101)  # segment 0, between two keys of value 0
    assert kf.CatmullRom(times, values)(t).min() < -0.01  # dips below 0
    assert kf.CatmullRom(times, values, tangents="monotone")(t).min() == 0.0


# ------------------------------------------------------------------------------------------
# end conditions of the local rules
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("rule", RULES)
@given(data=key_data(minimum=3))
def test_natural_ends_have_zero_second_derivative(rule, data):
    times, values = data
    curve = kf.CatmullRom(times, values, tangents=rule, ends="natural")
    for t in times[[0, -1]]:
        assert_allclose(curve.derivative(t, 2), 0.0, atol=scale(times, values, 2))
    inner = kf.catmull_rom_tangents(times, values, rule)[1:-1]
    assert_allclose(curve.tangents[1:-1], inner, rtol=1e-12, atol=1e-12)  # ends only


@pytest.mark.parametrize("dim", [None, 2])
def test_natural_and_clamped_ends_agree_with_the_splines_package(dim):
    rng = np.random.default_rng(11)
    times = np.cumsum(rng.uniform(0.1, 2.0, 7))
    values = rng.normal(size=7 if dim is None else (7, dim))
    t = samples(times)
    natural = kf.CatmullRom(times, values, ends="natural")
    oracle = splines.CatmullRom(values, grid=times, endconditions="natural")
    for order in range(3):
        assert_allclose(natural.derivative(t, order), oracle.evaluate(t, order), atol=1e-9)
    ends = rng.normal(size=(2,) if dim is None else (2, dim))
    clamped = kf.CatmullRom(times, values, ends="clamped", end_tangents=ends)
    oracle = splines.CatmullRom(values, grid=times, endconditions=tuple(ends.tolist()))
    assert_allclose(clamped(t), oracle.evaluate(t), atol=1e-9)
    assert_allclose(clamped.tangents[[0, -1]], ends)


def test_clamped_ends_default_to_zero_tangents():
    curve = kf.CatmullRom([0.0, 1.0, 3.0], [1.0, 2.0, 0.0], ends="clamped")
    assert_allclose(curve.derivative([0.0, 3.0]), 0.0, atol=1e-12)


@pytest.mark.parametrize("dim", [None, 3])
def test_closed_curve_agrees_with_the_splines_package(dim):
    rng = np.random.default_rng(12)
    times = np.cumsum(rng.uniform(0.1, 2.0, 7))
    values = rng.normal(size=7 if dim is None else (7, dim))
    values[-1] = values[0]
    curve = kf.CatmullRom(times, values, ends="closed")
    oracle = splines.CatmullRom(values[:-1], grid=times, endconditions="closed")
    t = samples(times)
    for order in range(3):
        assert_allclose(curve.derivative(t, order), oracle.evaluate(t, order), atol=1e-9)


@pytest.mark.parametrize("rule", RULES)
@given(data=key_data(minimum=2))
def test_closed_curves_are_c1_where_they_close(rule, data):
    times, values = data
    values = values.copy()
    values[-1] = values[0]
    curve = kf.CatmullRom(times, values, tangents=rule, ends="closed")
    # t_0 and t_n are the same point of the loop: the one-sided velocities from inside meet
    assert_allclose(curve.derivative(times[0]), curve.derivative(times[-1]), atol=1e-12)
    assert_allclose(curve(times), values, atol=1e-12)


def test_the_closing_tangent_is_the_rule_across_the_wrap():
    times, values = np.array([0.0, 1.0, 3.0, 3.5]), np.array([1.0, 3.0, 0.0, 1.0])
    curve = kf.CatmullRom(times, values, ends="closed")
    # key 0 seen as a key between key n-1 (h_{n-1} before) and key 1: extend the keys by one
    wrapped = kf.catmull_rom_tangents([-0.5, 0.0, 1.0], [0.0, 1.0, 3.0])
    assert curve.tangents[0] == pytest.approx(wrapped[1])
    assert curve.tangents[-1] == pytest.approx(wrapped[1])


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"ends": "periodic"}, "ends must be one of 'one-sided', 'natural', 'clamped', 'closed'"),
        ({"ends": "closed"}, r"ends='closed' needs the first and the last key values equal"),
        ({"ends": "natural", "end_tangents": [0, 0]}, "end_tangents is only used with"),
        ({"ends": "clamped", "end_tangents": [0, 0, 0]}, r"end_tangents must be \(m_0, m_n\)"),
        ({"ends": "clamped", "end_tangents": [0, np.nan]}, "end_tangents must be finite"),
        ({"tangents": "pchip"}, "tangents must be one of 'quadratic', 'finite-difference', "),
    ],
)
def test_bad_end_conditions_are_refused_by_name(options, message):
    with pytest.raises(ValueError, match=message):
        kf.CatmullRom([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], **options)
    with pytest.raises(ValueError, match=message):
        kf.catmull_rom_tangents([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], **options)


# ------------------------------------------------------------------------------------------
# the C2 cubic spline against scipy
# ------------------------------------------------------------------------------------------
@st.composite
def spline_case(draw):
    times, values = draw(key_data(minimum=3))
    ends = draw(st.sampled_from(["natural", "clamped", "closed"]))
    given_ends = None
    if ends == "clamped":
        size = values[:2].size
        drawn = draw(st.lists(value, min_size=size, max_size=size))
        given_ends = np.array(drawn).reshape(values[:2].shape)
    if ends == "closed":
        values = values.copy()
        values[-1] = values[0]
    return times, values, ends, given_ends


@given(spline_case())
def test_cubic_spline_is_scipys_cubic_spline(case):
    times, values, ends, end_tangents = case
    bc = {"natural": "natural", "closed": "periodic"}.get(ends)
    if ends == "clamped":
        bc = ((1, end_tangents[0]), (1, end_tangents[1]))
    oracle = interpolate.CubicSpline(times, values, bc_type=bc, axis=0)
    curve = kf.CubicSpline(times, values, ends=ends, end_tangents=end_tangents)
    t = samples(times)
    assert_allclose(curve.tangents, oracle(times, 1), atol=scale(times, values, 1))
    for order in range(3):
        assert_allclose(curve.derivative(t, order), oracle(t, order),
                        atol=scale(times, values, order))  # fmt: skip


def test_cubic_spline_with_two_keys_is_the_line_or_the_clamped_cubic():
    line = kf.CubicSpline([0.0, 2.0], [1.0, 5.0])
    assert_allclose(line([0.5, 1.5]), [2.0, 4.0])
    clamped = kf.CubicSpline([0.0, 2.0], [1.0, 5.0], ends="clamped", end_tangents=[0.0, 1.0])
    oracle = interpolate.CubicSpline([0.0, 2.0], [1.0, 5.0], bc_type=((1, 0.0), (1, 1.0)))
    assert_allclose(clamped([0.5, 1.5]), oracle([0.5, 1.5]))


def test_cubic_spline_refuses_local_end_conditions_and_open_loops():
    with pytest.raises(ValueError, match="ends must be one of 'natural', 'clamped', 'closed'"):
        kf.CubicSpline([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], ends="one-sided")
    with pytest.raises(ValueError, match="needs the first and the last key values equal"):
        kf.CubicSpline([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], ends="closed")


big = st.floats(-1e308, 1e308, allow_nan=False, allow_infinity=False)


@given(
    st.lists(st.floats(1e-300, 1e300), min_size=1, max_size=6),
    st.lists(big, min_size=7, max_size=7),
    st.sampled_from(["natural", "clamped", "closed"]),
    st.sampled_from(RULES),
)
def test_new_curves_return_finite_numbers_or_refuse_with_value_error(steps, raw, ends, rule):
    times = np.concatenate([[0.0], np.cumsum(steps)])
    values = np.array(raw[: times.size])
    if ends == "closed":
        values[-1] = values[0]
    for build in (
        lambda: kf.CubicSpline(times, values, ends=ends),
        lambda: kf.CatmullRom(times, values, tangents=rule, ends=ends),
        lambda: kf.monotone_tangents(times, values),
    ):
        try:
            curve = build()
        except ValueError:
            continue
        if isinstance(curve, np.ndarray):
            assert np.isfinite(curve).all()
            continue
        t = np.linspace(times[0], times[-1], 9)
        assert np.isfinite(curve(t)).all() and np.isfinite(curve.tangents).all()


# ------------------------------------------------------------------------------------------
# Bezier control points of a local cubic segment
# ------------------------------------------------------------------------------------------
def local_curves(dim):
    rng = np.random.default_rng(13)
    times = np.cumsum(rng.uniform(0.2, 2.0, 6))
    values = rng.normal(size=6 if dim is None else (6, dim))
    closed = values.copy()
    closed[-1] = closed[0]
    return [
        kf.Hermite(times, values, rng.normal(size=values.shape)),
        kf.CatmullRom(times, values),
        kf.CatmullRom(times, values, tangents="monotone", ends="natural"),
        kf.KochanekBartels(times, values, 0.3, -0.6, 0.2),  # in != out: a corner at each key
        kf.CubicSpline(times, closed, ends="closed"),
        kf.Linear(times, values),
    ]


@pytest.mark.parametrize("dim", [None, 2])
def test_bezier_control_points_give_the_segment_back(dim):
    u = np.linspace(0.0, 1.0, 21)
    for curve in local_curves(dim):
        for segment in range(curve.times.size - 1):
            points = kf.bezier_control_points(curve, segment)
            assert points.shape == ((4,) if dim is None else (4, dim))
            t_i, t_next = curve.times[segment], curve.times[segment + 1]
            expected = curve(t_i + u * (t_next - t_i))
            assert_allclose(kf.Bezier(points)(u), expected, atol=1e-12)
            for k in (0.0, 0.3, 1.0):
                last = kf.de_casteljau(points, k)[-1]
                assert_allclose(np.reshape(last, np.shape(curve(t_i))),
                                curve(t_i + k * (t_next - t_i)), atol=1e-12)  # fmt: skip


def test_bezier_control_points_use_out_then_in_tangents():
    curve = kf.KochanekBartels([0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 1.0, 3.0], continuity=0.5)
    points = kf.bezier_control_points(curve, 1)
    h = 2.0
    assert points[1] == pytest.approx(2.0 + h * curve.outgoing_tangents[1] / 3)
    assert points[2] == pytest.approx(1.0 - h * curve.incoming_tangents[2] / 3)
    assert curve.outgoing_tangents[1] != pytest.approx(curve.incoming_tangents[1])


@pytest.mark.parametrize(
    ("segment", "message"),
    [
        (3, r"segment must be an index in \[0, 2\] \(3 segments\); got segment = 3"),
        (-1, "segment must be an integer >= 0; got segment = -1"),
        (1.0, "segment must be an integer >= 0; got segment = 1.0"),
        (True, "segment must be an integer"),
    ],
)
def test_bezier_control_points_refuse_a_bad_segment(segment, message):
    curve = kf.CatmullRom([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match=message):
        kf.bezier_control_points(curve, segment)


def test_bezier_control_points_refuse_a_global_curve():
    with pytest.raises(ValueError, match="curve must be a local key-frame curve .* got Bezier"):
        kf.bezier_control_points(kf.Bezier([0.0, 1.0, 0.0]), 0)


# ------------------------------------------------------------------------------------------
# fuzz: any input gives finite numbers or a ValueError with a message (the project's harness)
# ------------------------------------------------------------------------------------------
@given(
    data=keyframes(min_size=2),
    rule=st.sampled_from([*RULES, "pchip", None]),
    ends=st.sampled_from([*kf.END_CONDITIONS, "periodic", 3]),
    extra=one_of(parameters, arrays(), arrays(2)),
    alpha=one_of(st.floats(0.0, 1.0), parameters),
    segment=one_of(st.integers(-1, 7), st.sampled_from([1.5, True, None, 10**400])),
)
def test_fuzz_tangent_rules_splines_paths_and_control_points(
    data, rule, ends, extra, alpha, segment
):
    times, values = data
    call("tangents.monotone", kf.monotone_tangents, times, values)
    call("tangents.rules", kf.catmull_rom_tangents, times, values, rule, ends)
    call("tangents.rules", kf.catmull_rom_tangents, times, values, rule, "clamped", extra)
    call("tangents.path_knots", kf.path_knots, values, alpha)
    t = np.linspace(-1.0, 8.0, 5)
    built = [
        call("curves.CatmullRom", kf.CatmullRom, times, values, rule, ends),
        call("curves.CatmullRom", kf.CatmullRom, values, alpha=alpha, ends=ends),
        call("curves.CubicSpline", kf.CubicSpline, times, values, ends),
        call("curves.CubicSpline", kf.CubicSpline, times, values, "clamped", extra),
    ]
    for curve in filter(None, built):
        _exercise_curve("curves.new", curve, t, 2)
        call("curves.bezier_control_points", kf.bezier_control_points, curve, segment)
