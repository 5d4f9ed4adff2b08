"""Catmull-Rom and Kochanek-Bartels on non-uniform key times.

The default tangent is the derivative at t_i of the quadratic through keys i - 1, i, i + 1 (the
Catmull-Rom / Barry-Goldman spline); the slide's finite difference stays available as
``tangents="finite-difference"``. Oracles: exact quadratics, numpy.polyfit through three keys,
and the ``splines`` package (``splines.CatmullRom`` and ``splines.KochanekBartels`` with a
``grid``), whose inner tangents are the same definition.
"""

from __future__ import annotations

import numpy as np
import pytest
import splines
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import kfanim as kf
from kfanim.curves import CatmullRom, KochanekBartels, catmull_rom_tangents

# lesson 03's example: the uniform keys of its first cell, then key 2 moved to t = 2.6
LESSON_TIMES = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
LESSON_VALUES = np.array([0.0, 1.8, 0.9, 2.6, 0.6, 1.4])
LESSON_MOVED = np.array([0.0, 1.0, 2.6, 3.0, 4.0, 5.0])


def polyfit_tangents(times, values):
    """Inner keys: the derivative at t_i of the parabola numpy fits through three keys."""
    out = []
    for i in range(1, len(times) - 1):
        coefficients = np.polyfit(times[i - 1 : i + 2], values[i - 1 : i + 2], 2)
        out.append(np.polyval(np.polyder(coefficients), times[i]))
    return np.array(out)


def random_keys(rng, n=8, dim=None):
    """Very non-uniform times (steps from 0.05 to 3) and random values."""
    times = np.cumsum(rng.uniform(0.05, 3.0, n)) - 1.0
    return times, rng.normal(scale=2.0, size=(n,) if dim is None else (n, dim))


# ------------------------------------------------------------------------------------------
# quadratics are reproduced exactly, on any spacing
# ------------------------------------------------------------------------------------------
coefficient = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)


@st.composite
def quadratic_keys(draw):
    n = draw(st.integers(4, 9))
    start = draw(st.floats(-5.0, 5.0))
    steps = draw(st.lists(st.floats(0.01, 5.0), min_size=n - 1, max_size=n - 1))
    times = start + np.concatenate([[0.0], np.cumsum(steps)])
    a, b, c = draw(coefficient), draw(coefficient), draw(coefficient)
    fractions = draw(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
    return times, (a, b, c), np.array(fractions)


@given(quadratic_keys())
def test_default_reproduces_any_quadratic_between_the_second_and_the_last_but_one_key(data):
    times, (a, b, c), fractions = data
    values = a * times**2 + b * times + c
    curve = CatmullRom(times, values)
    scale = 1.0 + np.abs(values).max() + np.abs(2 * a * times + b).max()
    # every inner tangent is the quadratic's derivative there
    assert_allclose(curve.tangents[1:-1], 2 * a * times[1:-1] + b, atol=1e-9 * scale)
    # so every segment between two inner keys is the quadratic itself
    t = times[1] + fractions * (times[-2] - times[1])
    assert_allclose(curve(t), a * t**2 + b * t + c, atol=1e-9 * scale)
    assert_allclose(curve.derivative(t), 2 * a * t + b, atol=1e-8 * scale)


def test_finite_difference_tangents_do_not_reproduce_a_quadratic_on_uneven_times():
    times = LESSON_MOVED
    values = times**2
    exact = 2 * times[1:-1]
    quadratic = catmull_rom_tangents(times, values)
    slide = catmull_rom_tangents(times, values, tangents="finite-difference")
    assert_allclose(quadratic[1:-1], exact, atol=1e-12)
    # the slide's tangent is t_{i-1} + t_{i+1}, not 2 t_i, where t_i is off-centre
    assert_allclose(slide[1:-1], times[:-2] + times[2:], atol=1e-12)
    assert np.abs(slide[1:-1] - exact).max() > 0.5


def test_default_inner_tangents_equal_numpy_polyfit_through_three_keys():
    rng = np.random.default_rng(31)
    times, values = random_keys(rng, 9)
    assert_allclose(catmull_rom_tangents(times, values)[1:-1], polyfit_tangents(times, values),
                    rtol=1e-8, atol=1e-8)  # fmt: skip


# ------------------------------------------------------------------------------------------
# the splines package as oracle
# ------------------------------------------------------------------------------------------
def splines_samples(times, count=401):
    return np.linspace(times[0], times[-1], count)


@pytest.mark.parametrize("dim", [None, 1, 2, 3])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_catmull_rom_agrees_with_the_splines_package_on_non_uniform_times(dim, seed):
    times, values = random_keys(np.random.default_rng(seed), 8, dim)
    ours = CatmullRom(times, values)
    # splines' default ends are "natural" (P'' = 0); kfanim's are the one-sided chord slopes,
    # given to splines as clamped end tangents: everything else is splines' own construction.
    ends = (ours.tangents[0].tolist(), ours.tangents[-1].tolist())
    oracle = splines.CatmullRom(values, grid=times, endconditions=ends)
    t = splines_samples(times)
    scale = 1.0 + np.abs(values).max()
    for order in range(3):
        expected = oracle.evaluate(t, order)
        assert_allclose(ours.derivative(t, order), expected, atol=1e-9 * scale * 10**order)


def test_inner_tangents_agree_with_splines_default_end_conditions():
    """With splines' defaults (natural ends) the inner tangents are still the same numbers."""
    times, values = random_keys(np.random.default_rng(4), 7, 2)
    oracle = splines.CatmullRom(values, grid=times)
    assert_allclose(CatmullRom(times, values).tangents[1:-1], oracle.evaluate(times[1:-1], 1),
                    atol=1e-10)  # fmt: skip


@pytest.mark.parametrize(
    "tcb", [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (0.0, 0.7, 0.0), (0.0, 0.0, -0.6), (0.3, -0.4, 0.8)]
)
def test_kochanek_bartels_agrees_with_the_splines_package_on_non_uniform_times(tcb):
    times, values = random_keys(np.random.default_rng(5), 7, 2)
    ours = KochanekBartels(times, values, *tcb)
    ends = (ours.outgoing_tangents[0].tolist(), ours.incoming_tangents[-1].tolist())
    oracle = splines.KochanekBartels(values, grid=times, tcb=tcb, endconditions=ends)
    t = splines_samples(times)
    assert_allclose(ours(t), oracle.evaluate(t), atol=1e-9)
    assert_allclose(ours.derivative(t), oracle.evaluate(t, 1), atol=1e-8)
    # the incoming tangent is the velocity arriving at an inner key, the outgoing one leaving it
    inner = times[1:-1]
    assert_allclose(ours.incoming_tangents[1:-1], oracle.evaluate(inner - 1e-9, 1), atol=1e-6)
    assert_allclose(ours.outgoing_tangents[1:-1], oracle.evaluate(inner + 1e-9, 1), atol=1e-6)


def test_kochanek_bartels_per_key_parameters_agree_with_splines():
    rng = np.random.default_rng(6)
    times, values = random_keys(rng, 6, 3)
    tcb = rng.uniform(-0.8, 0.8, (3, times.size))
    ours = KochanekBartels(times, values, *tcb)
    ends = (ours.outgoing_tangents[0].tolist(), ours.incoming_tangents[-1].tolist())
    oracle = splines.KochanekBartels(values, grid=times, tcb=tcb.T[1:-1], endconditions=ends)
    t = splines_samples(times)
    assert_allclose(ours(t), oracle.evaluate(t), atol=1e-9)


@given(st.integers(0, 2**32 - 1), st.integers(2, 9))
def test_kochanek_bartels_all_zero_is_the_default_catmull_rom_on_any_times(seed, n):
    times, values = random_keys(np.random.default_rng(seed), n, 2)
    kb, cr = KochanekBartels(times, values), CatmullRom(times, values)
    assert_allclose(kb.incoming_tangents, cr.tangents, rtol=1e-12, atol=1e-12)
    assert_allclose(kb.outgoing_tangents, cr.tangents, rtol=1e-12, atol=1e-12)
    t = splines_samples(times, 97)
    assert_allclose(kb(t), cr(t), atol=1e-12)


# ------------------------------------------------------------------------------------------
# uniform times: nothing changes; the slide's numbers by name
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("step", [1.0, 0.04, 7.5])
def test_uniform_times_give_the_old_tangents(step):
    rng = np.random.default_rng(7)
    times = 3.0 + step * np.arange(8)
    values = rng.normal(size=(8, 2))
    old = np.empty_like(values)  # the former formula, written out: centred, one-sided ends
    old[1:-1] = (values[2:] - values[:-2]) / (2 * step)
    old[0], old[-1] = (values[1] - values[0]) / step, (values[-1] - values[-2]) / step
    for rule in ("quadratic", "finite-difference"):  # monotone: tests/test_tangent_rules.py
        assert_allclose(catmull_rom_tangents(times, values, rule), old, rtol=1e-12, atol=1e-12)
        assert_allclose(CatmullRom(times, values, rule).tangents, old, rtol=1e-12, atol=1e-12)


def test_lesson_03_example_finite_difference_and_quadratic_tangents():
    slide = catmull_rom_tangents(LESSON_MOVED, LESSON_VALUES, tangents="finite-difference")
    quadratic = catmull_rom_tangents(LESSON_MOVED, LESSON_VALUES)
    # the slide's formula, key by key: (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})
    expected = (LESSON_VALUES[2:] - LESSON_VALUES[:-2]) / (LESSON_MOVED[2:] - LESSON_MOVED[:-2])
    assert_allclose(slide[1:-1], expected, rtol=1e-12)
    assert_allclose(quadratic[1:-1], polyfit_tangents(LESSON_MOVED, LESSON_VALUES), rtol=1e-9)
    # the numbers issue 10 and lesson 03 state for keys 1, 2, 3
    assert_allclose(slide[1:4].round(3), [0.346, 0.400, -0.214])
    assert_allclose(quadratic[1:4].round(3), [0.891, 3.288, 2.464])
    # under the slide's formula key 2's own tangent does not depend on its time
    before = catmull_rom_tangents(LESSON_TIMES, LESSON_VALUES, tangents="finite-difference")
    assert slide[2] == pytest.approx(before[2])
    assert quadratic[2] != pytest.approx(before[2])


def test_finite_difference_curve_is_hermite_with_the_slides_tangents():
    times, values = random_keys(np.random.default_rng(8), 7)
    slide = np.empty_like(values)
    slide[1:-1] = (values[2:] - values[:-2]) / (times[2:] - times[:-2])
    slide[0] = (values[1] - values[0]) / (times[1] - times[0])
    slide[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
    curve = CatmullRom(times, values, tangents="finite-difference")
    assert curve.tangent_rule == "finite-difference"
    assert CatmullRom(times, values).tangent_rule == "quadratic"
    t = splines_samples(times)
    assert_allclose(curve(t), kf.Hermite(times, values, slide)(t), atol=1e-12)


def test_end_keys_use_the_one_sided_chord_slope_under_both_rules():
    times, values = random_keys(np.random.default_rng(9), 5)
    for rule in ("quadratic", "finite-difference"):  # monotone: PCHIP ends
        tangents = catmull_rom_tangents(times, values, tangents=rule)
        assert tangents[0] == pytest.approx((values[1] - values[0]) / (times[1] - times[0]))
        assert tangents[-1] == pytest.approx((values[-1] - values[-2]) / (times[-1] - times[-2]))


@pytest.mark.parametrize(
    ("bad", "message"),
    [
        (
            "chordal",
            "tangents must be one of 'quadratic', 'finite-difference', 'monotone'; got 'chordal'",
        ),
        ("Quadratic", "got 'Quadratic'"),
        (
            None,
            "tangents must name a rule, one of 'quadratic', 'finite-difference', 'monotone'; "
            "got None",
        ),
        ([0.0, 1.0, 0.0], "for tangents given as numbers use kf.Hermite"),
    ],
)
def test_an_unknown_tangent_rule_is_refused_by_name(bad, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        CatmullRom([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], tangents=bad)
    with pytest.raises(ValueError, match="tangents must"):
        catmull_rom_tangents([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], tangents=bad)


def test_overflowing_quadratic_tangent_names_the_key():
    with pytest.raises(ValueError, match="tangent at key 1 overflows"):
        CatmullRom([0.0, 1.0, 2.0, 3.0], [0.0, 1e308, -1e308, -1e308])


# ------------------------------------------------------------------------------------------
# lesson 03's explorer: both tangents, both curves
# ------------------------------------------------------------------------------------------
def test_explorer_overlays_the_slides_curve_and_its_readout_adds_up():
    import re

    from scipy.interpolate import CubicHermiteSpline

    from kfanim import widgets

    explorer = widgets.catmull_rom_explorer(LESSON_TIMES, LESSON_VALUES)
    assert not explorer.artists["slide"].get_visible()  # uniform: it would be the curve itself
    explorer.controls["time"].value = 2.6
    assert explorer.artists["slide"].get_visible()
    times = explorer.times
    slide = np.empty_like(LESSON_VALUES)
    slide[1:-1] = (LESSON_VALUES[2:] - LESSON_VALUES[:-2]) / (times[2:] - times[:-2])
    slide[0] = (LESSON_VALUES[1] - LESSON_VALUES[0]) / (times[1] - times[0])
    slide[-1] = (LESSON_VALUES[-1] - LESSON_VALUES[-2]) / (times[-1] - times[-2])
    xy = explorer.artists["slide"].get_xydata()
    assert_allclose(xy[:, 1], CubicHermiteSpline(times, LESSON_VALUES, slide)(xy[:, 0]), atol=1e-10)
    # the blue curve is the quadratic-tangent Catmull-Rom, not the slide's
    curve = explorer.artists["curve"].get_xydata()
    assert_allclose(curve[:, 1], splines.CatmullRom(
        LESSON_VALUES, grid=times, endconditions=(slide[0], slide[-1])).evaluate(curve[:, 0]),
        atol=1e-10)  # fmt: skip
    assert np.abs(curve[:, 1] - xy[:, 1]).max() > 0.3

    number = r"(-?\d+\.\d+)"
    text = explorer.caption()
    shown = re.search(rf"\(h2·v1 \+ h1·v2\) / \(h1 \+ h2\) = {number}", text)
    parts = re.search(rf"h1 = {number}, h2 = {number}, v1 = {number}, v2 = {number}", text)
    fd = re.search(rf"slide: \({number} - \(?{number}\)?\) / \({number} - \(?{number}\)?\) = "
                   rf"{number}", text)  # fmt: skip
    assert shown and parts and fd, text
    h1, h2, v1, v2 = map(float, parts.groups())
    assert float(shown.group(1)) == pytest.approx((h2 * v1 + h1 * v2) / (h1 + h2), abs=2e-3)
    assert float(shown.group(1)) == pytest.approx(3.288, abs=1e-3)
    a, b, c, d, value = map(float, fd.groups())
    assert value == pytest.approx((a - b) / (c - d), abs=2e-3)
    assert value == pytest.approx(0.4, abs=1e-3)
