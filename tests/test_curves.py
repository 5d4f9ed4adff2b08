"""kfanim.curves against independent oracles (scipy.interpolate, numpy, closed forms)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy import interpolate
from scipy.special import comb

from kfanim import curves
from kfanim.curves import (
    Bezier,
    BSpline,
    CatmullRom,
    Hermite,
    KochanekBartels,
    Linear,
    Polynomial,
    bernstein,
    catmull_rom_tangents,
    de_casteljau,
    hermite_basis,
    hermite_basis_derivative,
    hermite_matrix,
    kochanek_bartels_tangents,
)

SHAPES = [None, 1, 3]  # values of shape (n,), (n, 1), (n, 3)


def keys(rng, n=7, dim=None, spread=3.0):
    """Non-uniform, well-separated key times and random values of shape (n,) or (n, dim)."""
    times = np.cumsum(rng.uniform(0.2, 1.5, n)) - 1.0
    shape = (n,) if dim is None else (n, dim)
    return times, rng.normal(scale=spread, size=shape)


def samples(times, count=501, rng=None):
    t = np.linspace(times[0], times[-1], count)
    return t if rng is None else rng.permutation(t)


def independent_fd_tangents(times, values):
    """The lesson's finite differences, written out key by key (one-sided at the ends)."""
    v = np.asarray(values, dtype=float)
    out = np.empty_like(v)
    n = len(times)
    for i in range(n):
        lo, hi = max(i - 1, 0), min(i + 1, n - 1)
        out[i] = (v[hi] - v[lo]) / (times[hi] - times[lo])
    return out


# ------------------------------------------------------------------------------------------
# local curves against scipy / numpy
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", SHAPES)
@pytest.mark.parametrize("shuffled", [False, True])
def test_hermite_matches_scipy_cubic_hermite_spline(dim, shuffled):
    rng = np.random.default_rng(1)
    times, values = keys(rng, 9, dim)
    tangents = rng.normal(size=values.shape)
    ours = Hermite(times, values, tangents)
    ref = interpolate.CubicHermiteSpline(times, values, tangents)
    t = samples(times, rng=rng if shuffled else None)
    for order in range(4):
        scale = np.abs(ref(t, order)).max() + 1.0
        assert_allclose(ours.derivative(t, order), ref(t, order), atol=1e-10 * scale)
    assert_allclose(ours.derivative(t, 4), 0.0)
    assert_allclose(ours.derivative(t, 7), 0.0)


@pytest.mark.parametrize("dim", SHAPES)
def test_catmull_rom_matches_scipy_with_finite_difference_tangents(dim):
    rng = np.random.default_rng(2)
    times, values = keys(rng, 8, dim)
    tangents = independent_fd_tangents(times, values)
    ref = interpolate.CubicHermiteSpline(times, values, tangents)
    ours = CatmullRom(times, values, tangents="finite-difference")
    assert_allclose(ours.tangents, tangents, rtol=1e-12, atol=1e-12)
    t = samples(times)
    for order in range(4):
        assert_allclose(ours.derivative(t, order), ref(t, order), rtol=1e-9, atol=1e-9)
    slide = catmull_rom_tangents(times, values, tangents="finite-difference")
    assert_allclose(slide, tangents, rtol=1e-12, atol=1e-12)


def test_catmull_rom_end_keys_use_one_sided_differences():
    times = np.array([0.0, 1.0, 3.0, 3.5])
    values = np.array([0.0, 2.0, -1.0, 4.0])
    curve = CatmullRom(times, values)
    first = (values[1] - values[0]) / (times[1] - times[0])
    last = (values[-1] - values[-2]) / (times[-1] - times[-2])
    assert curve.tangents[0] == pytest.approx(first)
    assert curve.tangents[-1] == pytest.approx(last)
    assert curve.derivative(times[0]) == pytest.approx(first)
    assert curve.derivative(times[-1]) == pytest.approx(last)


def test_catmull_rom_with_two_keys_is_the_straight_line():
    times, values = np.array([1.0, 3.0]), np.array([[0.0, 1.0], [4.0, -1.0]])
    t = np.linspace(1.0, 3.0, 11)
    assert_allclose(CatmullRom(times, values)(t), Linear(times, values)(t), atol=1e-12)


@pytest.mark.parametrize("dim", SHAPES)
def test_linear_matches_numpy_interp_inside_and_outside(dim):
    rng = np.random.default_rng(3)
    times, values = keys(rng, 6, dim)
    curve = Linear(times, values)
    t = np.linspace(times[0] - 1.0, times[-1] + 1.0, 401)
    got = curve(t)
    columns = values[:, None] if dim is None else values
    expected = np.stack([np.interp(t, times, col) for col in columns.T], axis=-1)
    assert_allclose(got, expected[:, 0] if dim is None else expected, atol=1e-12)


def test_linear_is_the_lessons_formula_with_the_local_parameter():
    rng = np.random.default_rng(4)
    times, values = keys(rng, 5, 2)
    curve = Linear(times, values)
    t = samples(times, 97)
    index, u = curve.segment(t)
    expected = (1 - u)[:, None] * values[index] + u[:, None] * values[index + 1]
    assert_allclose(curve(t), expected, atol=1e-12)
    assert_allclose(curve.derivative(t, 2), 0.0)


def test_segment_gives_index_and_local_parameter():
    times = np.array([0.0, 1.0, 4.0])
    curve = Linear(times, [0.0, 1.0, 0.0])
    assert curve.segment(2.5) == (1, 0.5)
    assert curve.segment(0.0) == (0, 0.0)
    assert curve.segment(1.0) == (1, 0.0)
    assert curve.segment(4.0) == (1, 1.0)
    assert curve.segment(-3.0) == (0, 0.0)
    assert curve.segment(9.0) == (1, 1.0)
    index, u = curve.segment(np.array([[0.5, 3.25]]))
    assert index.shape == u.shape == (1, 2)
    assert_allclose(u, [[0.5, 0.75]])


# ------------------------------------------------------------------------------------------
# Kochanek-Bartels
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", SHAPES)
def test_kochanek_bartels_all_zero_is_catmull_rom_on_non_uniform_times(dim):
    rng = np.random.default_rng(5)
    times, values = keys(rng, 8, dim)
    t = samples(times)
    kb, cr = KochanekBartels(times, values), CatmullRom(times, values)
    for order in range(3):
        assert_allclose(kb.derivative(t, order), cr.derivative(t, order), atol=1e-12)


def classic_kb(values, tension, continuity, bias):
    """The textbook (uniform, per-segment) TCB tangents at inner keys."""
    t, c, b = tension, continuity, bias
    before, after = values[1:-1] - values[:-2], values[2:] - values[1:-1]
    incoming = (1 - t) * (1 - c) * (1 + b) / 2 * before + (1 - t) * (1 + c) * (1 - b) / 2 * after
    outgoing = (1 - t) * (1 + c) * (1 + b) / 2 * before + (1 - t) * (1 - c) * (1 - b) / 2 * after
    return incoming, outgoing


@pytest.mark.parametrize(
    "params", [(0.5, 0.0, 0.0), (0.0, 0.7, 0.0), (0.0, 0.0, -0.6), (0.3, -0.4, 0.8)]
)
def test_kochanek_bartels_on_uniform_times_is_the_classic_formula(params):
    rng = np.random.default_rng(6)
    step = 0.5
    times = np.arange(7) * step
    values = rng.normal(size=(7, 2))
    incoming, outgoing = kochanek_bartels_tangents(times, values, *params)
    ref_in, ref_out = classic_kb(values, *params)
    assert_allclose(incoming[1:-1], ref_in / step, atol=1e-12)
    assert_allclose(outgoing[1:-1], ref_out / step, atol=1e-12)


def test_kochanek_bartels_segments_use_outgoing_then_incoming_tangents():
    rng = np.random.default_rng(7)
    times, values = keys(rng, 6, 2)
    curve = KochanekBartels(times, values, tension=0.2, continuity=0.6, bias=-0.3)
    # oracle: one scipy CubicHermiteSpline per segment, with (outgoing, next incoming) tangents
    t = samples(times, 301)
    expected = np.empty((t.size, 2))
    index = np.clip(np.searchsorted(times, t, "right") - 1, 0, times.size - 2)
    for i in range(times.size - 1):
        piece = interpolate.CubicHermiteSpline(
            times[i : i + 2],
            values[i : i + 2],
            np.stack([curve.outgoing_tangents[i], curve.incoming_tangents[i + 1]]),
        )
        expected[index == i] = piece(t[index == i])
    assert_allclose(curve(t), expected, atol=1e-10)
    # right-continuous derivative at an inner key: the outgoing tangent
    assert_allclose(curve.derivative(times[2]), curve.outgoing_tangents[2], atol=1e-10)
    assert_allclose(curve.derivative(times[2] - 1e-9), curve.incoming_tangents[2], atol=1e-6)
    assert_allclose(curve.tangents, curve.outgoing_tangents)


def test_kochanek_bartels_per_key_parameters_and_full_tension():
    rng = np.random.default_rng(8)
    times, values = keys(rng, 5)
    tension = np.array([0.0, 1.0, 0.0, 1.0, 0.0])
    curve = KochanekBartels(times, values, tension=tension)
    assert curve.tangents[1] == pytest.approx(0.0)
    assert curve.tangents[3] == pytest.approx(0.0)
    assert_allclose(curve.tangents[[0, 2, 4]], CatmullRom(times, values).tangents[[0, 2, 4]])
    assert_allclose(curve.tension, tension)
    assert_allclose(curve.continuity, 0.0)


# ------------------------------------------------------------------------------------------
# polynomial
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", SHAPES)
def test_polynomial_matches_scipy_barycentric_interpolator(dim):
    rng = np.random.default_rng(9)
    times, values = keys(rng, 7, dim, spread=1.0)
    ours = Polynomial(times, values)
    ref = interpolate.BarycentricInterpolator(times, values)
    t = samples(times, 333)
    assert_allclose(ours(t), ref(t), atol=1e-9)
    for order in range(1, 7):
        scale = np.abs(ref.derivative(t, order)).max() + 1.0
        assert_allclose(ours.derivative(t, order), ref.derivative(t, order), atol=1e-8 * scale)
    assert_allclose(ours.derivative(t, 7), 0.0)
    assert_allclose(ours.derivative(times, 1), ref.derivative(times, 1), atol=1e-8)


def test_polynomial_matches_numpy_polyfit_on_small_cases():
    times = np.array([0.0, 0.5, 2.0, 3.0])
    values = np.array([1.0, -1.0, 2.0, 0.5])
    coefficients = np.polyfit(times, values, 3)
    t = np.linspace(0.0, 3.0, 41)
    curve = Polynomial(times, values)
    assert_allclose(curve(t), np.polyval(coefficients, t), atol=1e-10)
    assert_allclose(curve.derivative(t, 2), np.polyval(np.polyder(coefficients, 2), t), atol=1e-9)


def test_polynomial_with_one_key_is_constant():
    curve = Polynomial([2.0], [[1.0, 3.0]])
    assert_allclose(curve([0.0, 2.0, 5.0]), [[1.0, 3.0]] * 3)
    assert_allclose(curve.derivative(2.0), [0.0, 0.0])


def test_polynomial_stays_accurate_for_many_keys():
    """Runge's function on 40 Chebyshev points: the barycentric form does not lose digits."""
    n = 40
    times = np.cos(np.pi * (np.arange(n) + 0.5) / n)[::-1]
    curve = Polynomial(times, 1.0 / (1.0 + 25.0 * times**2))
    ref = interpolate.BarycentricInterpolator(times, 1.0 / (1.0 + 25.0 * times**2))
    t = np.linspace(times[0], times[-1], 777)
    assert_allclose(curve(t), ref(t), atol=1e-12)


# ------------------------------------------------------------------------------------------
# evaluation outside the keys, shapes
# ------------------------------------------------------------------------------------------
def time_curves(times, values):
    tangents = np.cos(np.arange(values.size)).reshape(values.shape)
    return [
        Linear(times, values),
        Hermite(times, values, tangents),
        CatmullRom(times, values),
        KochanekBartels(times, values, 0.1, 0.2, 0.3),
        Polynomial(times, values),
    ]


@pytest.mark.parametrize("dim", SHAPES)
def test_time_curves_hold_their_end_keys_outside(dim):
    rng = np.random.default_rng(10)
    times, values = keys(rng, 5, dim)
    before = np.array([times[0] - 10.0, times[0] - 1e-9])
    after = np.array([times[-1] + 1e-9, times[-1] + 7.0])
    for curve in time_curves(times, values):
        assert curve.domain == (times[0], times[-1])
        assert_allclose(curve(before), np.stack([values[0]] * 2), atol=1e-12)
        assert_allclose(curve(after), np.stack([values[-1]] * 2), atol=1e-12)
        for order in (1, 2, 3):
            assert_allclose(curve.derivative(before, order), 0.0)
            assert_allclose(curve.derivative(after, order), 0.0)
        # the same, sorted and many samples (the slice-by-slice evaluation path)
        t = np.linspace(times[0] - 2.0, times[-1] + 2.0, 5000)
        outside = (t < times[0]) | (t > times[-1])
        assert_allclose(curve.derivative(t, 1)[outside], 0.0)
        assert_allclose(curve(t), curve(t[::-1])[::-1], atol=1e-12)


@pytest.mark.parametrize("dim", SHAPES)
def test_result_shapes_for_scalar_and_array_parameters(dim):
    rng = np.random.default_rng(11)
    times, values = keys(rng, 5, dim)
    tail = () if dim is None else (dim,)
    points = values[:4]
    all_curves = [*time_curves(times, values), Bezier(points), BSpline(points, 2)]
    for curve in all_curves:
        start, end = curve.domain
        mid = 0.5 * (start + end)
        assert np.shape(curve(mid)) == tail
        assert np.shape(curve.derivative(mid, 2)) == tail
        assert np.shape(curve(np.array([start, mid, end]))) == (3, *tail)
        grid = np.full((2, 3), mid)
        assert np.shape(curve(grid)) == (2, 3, *tail)
        assert_allclose(curve(grid)[1, 2], curve(mid))
        assert np.shape(curve(np.array([]))) == (0, *tail)


def test_scalar_results_are_floats_and_attributes_read_only():
    curve = CatmullRom([0.0, 1.0, 2.0], [0.0, 1.0, 0.0])
    assert isinstance(curve(0.5), float)
    for array in (curve.times, curve.values, curve.tangents):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0
    assert repr(curve) == "CatmullRom(3 keys, t in [0.0, 2.0], values shape (3,))"


def test_values_keep_their_given_shape():
    curve = Hermite([0.0, 1.0], [[1.0, 2.0], [3.0, 4.0]], [[0.0, 0.0], [1.0, 1.0]])
    assert curve.values.shape == (2, 2)
    assert curve.tangents.shape == (2, 2)
    assert Hermite([0.0, 1.0], [1.0, 3.0], [0.0, 0.0]).values.shape == (2,)


# ------------------------------------------------------------------------------------------
# Hermite basis and matrix
# ------------------------------------------------------------------------------------------
def test_hermite_basis_is_the_lessons_closed_form():
    u = np.linspace(-0.5, 1.5, 41)
    expected = np.stack(
        [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, -2 * u**3 + 3 * u**2],
        axis=-1,
    )
    assert_allclose(hermite_basis(u), expected, atol=1e-12)
    assert hermite_basis(0.25).shape == (4,)
    assert hermite_basis(np.zeros((2, 3))).shape == (2, 3, 4)


def test_hermite_basis_boundary_table_of_the_slide():
    """Columns H(0), H'(0), H'(1), H(1) of the slide's table: the identity."""
    table = np.stack(
        [
            hermite_basis(0.0),
            hermite_basis_derivative(0.0, 1),
            hermite_basis_derivative(1.0, 1),
            hermite_basis(1.0),
        ],
        axis=-1,
    )  # rows H0..H3
    assert_allclose(table, np.eye(4), atol=1e-15)


def test_hermite_basis_derivatives_match_numpy_polyder():
    u = np.linspace(0.0, 1.0, 13)
    rows = [[2, -3, 0, 1], [1, -2, 1, 0], [1, -1, 0, 0], [-2, 3, 0, 0]]
    for order in range(5):
        expected = np.stack([np.polyval(np.polyder(r, order), u) for r in rows], axis=-1)
        assert_allclose(hermite_basis_derivative(u, order), expected, atol=1e-12)


def test_hermite_matrix_reproduces_the_segment_for_vector_p0_dp0_p1_dp1():
    rng = np.random.default_rng(12)
    times, values = np.array([0.5, 2.0]), rng.normal(size=(2, 3))
    tangents = rng.normal(size=(2, 3))
    h = times[1] - times[0]
    geometry = np.stack([values[0], h * tangents[0], values[1], h * tangents[1]])
    u = np.linspace(0.0, 1.0, 21)
    powers = np.stack([u**3, u**2, u, np.ones_like(u)], axis=-1)
    expected = interpolate.CubicHermiteSpline(times, values, tangents)(times[0] + h * u)
    assert_allclose(powers @ hermite_matrix() @ geometry, expected, atol=1e-12)
    # the slide's weighted sum P0 H0 + P0' H1 + P1' H2 + P1 H3 agrees
    weighted = hermite_basis(u) @ geometry[[0, 1, 3, 2]]
    assert_allclose(weighted, expected, atol=1e-12)
    # Note (slides): the slide's matrix has the columns of H0..H3: the last two swapped
    slide = np.array([[2, 1, 1, -2], [-3, -2, -1, 3], [0, 1, 0, 0], [1, 0, 0, 0]])
    assert_allclose(hermite_matrix()[:, [0, 1, 3, 2]], slide)
    assert not np.allclose(powers @ slide @ geometry, expected)


POWERS_U = np.linspace(0.0, 1.0, 17)
POWERS = np.stack([POWERS_U**3, POWERS_U**2, POWERS_U, np.ones_like(POWERS_U)], axis=-1)


@pytest.mark.parametrize("dim", SHAPES)
def test_segment_geometry_in_the_matrix_form_matches_scipy_on_non_uniform_times(dim):
    rng = np.random.default_rng(21)
    times, values = keys(rng, 6, dim)
    tangents = rng.normal(size=values.shape)
    curve = Hermite(times, values, tangents)
    ref = interpolate.CubicHermiteSpline(times, values, tangents)
    for i in range(times.size - 1):
        geometry = curve.segment_geometry(i)
        assert geometry.shape == (4,) + values.shape[1:]
        h = times[i + 1] - times[i]
        assert_allclose(POWERS @ hermite_matrix() @ geometry, ref(times[i] + POWERS_U * h),
                        atol=1e-12)  # fmt: skip


def test_segment_geometry_of_catmull_rom_and_kochanek_bartels():
    rng = np.random.default_rng(22)
    times, values = keys(rng, 6, 2)
    ref = interpolate.CubicHermiteSpline(times, values, independent_fd_tangents(times, values))
    slide = CatmullRom(times, values, tangents="finite-difference")
    kb = KochanekBartels(times, values, tension=0.3, continuity=-0.4, bias=0.2)
    for i in range(times.size - 1):
        t = times[i] + POWERS_U * (times[i + 1] - times[i])
        assert_allclose(POWERS @ hermite_matrix() @ slide.segment_geometry(i),
                        ref(t), atol=1e-12)  # fmt: skip
        # differing tangents: outgoing at key i, incoming at key i + 1
        assert_allclose(POWERS @ hermite_matrix() @ kb.segment_geometry(i), kb(t), atol=1e-12)


@pytest.mark.parametrize("bad", [-1, 5, 1.0, True])
def test_segment_geometry_rejects_a_bad_index(bad):
    rng = np.random.default_rng(23)
    curve = Hermite(*keys(rng, 6), np.zeros(6))
    with pytest.raises(ValueError, match=r"i must be"):
        curve.segment_geometry(bad)


# ------------------------------------------------------------------------------------------
# Bezier
# ------------------------------------------------------------------------------------------
def test_bernstein_matches_the_comb_formula():
    u = np.linspace(0.0, 1.0, 17)
    for n in range(8):
        for i in range(n + 1):
            expected = comb(n, i, exact=False) * u**i * (1 - u) ** (n - i)
            assert_allclose(bernstein(n, i, u), expected, atol=1e-14)
    assert bernstein(3, 1, 0.5) == pytest.approx(0.375)


@pytest.mark.parametrize("degree", [1, 2, 3, 5, 8, 10])
@pytest.mark.parametrize("method", ["auto", "power", "casteljau"])
def test_bezier_matches_scipy_bpoly(degree, method):
    rng = np.random.default_rng(13 + degree)
    points = rng.normal(size=(degree + 1, 2))
    ours = Bezier(points, method=method)
    ref = interpolate.BPoly(points[:, None, :], [0.0, 1.0])
    u = np.random.default_rng(0).permutation(np.linspace(0.0, 1.0, 257))
    for order in range(degree + 1):
        scale = np.abs(ref(u, order)).max() + 1.0
        assert_allclose(ours.derivative(u, order), ref(u, order), atol=1e-11 * scale)
    assert_allclose(ours.derivative(u, degree + 1), 0.0)


def test_high_degree_bezier_uses_de_casteljau_and_stays_accurate():
    rng = np.random.default_rng(14)
    points = rng.normal(size=(31, 3))
    curve = Bezier(points)
    assert curve.method == "casteljau"
    ref = interpolate.BPoly(points[:, None, :], [0.0, 1.0])
    u = np.linspace(0.0, 1.0, 101)
    assert_allclose(curve(u), ref(u), atol=1e-12)
    assert_allclose(curve.derivative(u), ref(u, 1), rtol=1e-9, atol=1e-9)


def test_bezier_derivative_points_are_scaled_differences():
    points = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [4.0, 0.0]])
    curve = Bezier(points)
    assert_allclose(curve.derivative_points(), 3 * np.diff(points, axis=0))
    assert_allclose(curve.derivative_points(2), 6 * np.diff(points, 2, axis=0))
    hodograph = Bezier(curve.derivative_points())
    u = np.linspace(0, 1, 11)
    assert_allclose(hodograph(u), curve.derivative(u), atol=1e-12)
    assert_allclose(curve.derivative_points(4), [[0.0, 0.0]])


def test_de_casteljau_levels_shapes_and_curve_point():
    points = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [4.0, 0.0]])
    levels = de_casteljau(points, 0.25)
    assert [lvl.shape for lvl in levels] == [(4, 2), (3, 2), (2, 2), (1, 2)]
    assert_allclose(levels[0], points)
    assert_allclose(levels[1][0], 0.75 * points[0] + 0.25 * points[1])
    assert_allclose(levels[-1][0], Bezier(points)(0.25), atol=1e-12)
    u = np.array([0.0, 0.5, 1.0])
    many = de_casteljau(points, u)
    assert [lvl.shape for lvl in many] == [(3, 4, 2), (3, 3, 2), (3, 2, 2), (3, 1, 2)]
    assert_allclose(many[-1][:, 0], Bezier(points)(u), atol=1e-12)
    scalar = de_casteljau([0.0, 1.0, 0.0], 0.5)
    assert [lvl.shape for lvl in scalar] == [(3,), (2,), (1,)]
    assert scalar[-1][0] == pytest.approx(0.5)


# ------------------------------------------------------------------------------------------
# B-splines
# ------------------------------------------------------------------------------------------
def random_knots(rng, count, degree):
    """Non-decreasing knots with a repeated inner knot, not clamped, domain not [0, 1]."""
    inner = np.sort(rng.uniform(0.0, 3.0, count - degree - 1))
    if inner.size >= 2:
        inner[1] = inner[0]  # a double knot
    low = np.sort(rng.uniform(-1.0, 0.0, degree + 1))
    high = np.sort(rng.uniform(3.0, 4.0, degree + 1))
    return np.concatenate([low, inner, high])


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("dim", [None, 2])
def test_bspline_matches_scipy_with_default_knots(degree, dim):
    rng = np.random.default_rng(15 + degree)
    count = degree + 5
    points = rng.normal(size=(count,) if dim is None else (count, dim))
    ours = BSpline(points, degree)
    knots = np.r_[np.zeros(degree), np.linspace(0, 1, count - degree + 1), np.ones(degree)]
    assert_allclose(ours.knots, knots, atol=1e-15)
    ref = interpolate.BSpline(knots, points, degree)
    u = np.random.default_rng(1).permutation(np.linspace(0.0, 1.0, 301))
    for order in range(degree + 1):
        scale = np.abs(ref(u, order)).max() + 1.0
        assert_allclose(ours.derivative(u, order), ref(u, order), atol=1e-11 * scale)
    assert_allclose(ours.derivative(u, degree + 1), 0.0)
    assert_allclose(ours(0.0), points[0], atol=1e-12)
    assert_allclose(ours(1.0), points[-1], atol=1e-12)


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5])
def test_bspline_matches_scipy_with_user_knots(degree):
    rng = np.random.default_rng(25 + degree)
    count = degree + 6
    points = rng.normal(size=(count, 3))
    knots = random_knots(rng, count, degree)
    ours = BSpline(points, degree, knots)
    ref = interpolate.BSpline(knots, points, degree)
    assert ours.domain == (knots[degree], knots[count])
    u = np.linspace(*ours.domain, 400)
    for order in range(degree + 1):
        scale = np.abs(ref(u, order)).max() + 1.0
        assert_allclose(ours.derivative(u, order), ref(u, order), atol=1e-10 * scale)


@pytest.mark.parametrize("degree", [1, 2, 3, 5])
def test_bspline_basis_matches_scipy_design_matrix(degree):
    count = degree + 4
    curve = BSpline(np.zeros(count), degree)
    u = np.linspace(0.0, 1.0, 50)
    design = interpolate.BSpline.design_matrix(u, curve.knots, degree).toarray()
    assert_allclose(curve.basis(u), design, atol=1e-12)
    assert curve.basis(0.3).shape == (count,)
    assert_allclose(curve.basis(0.3), curve.basis(np.array([0.3]))[0])


def test_bspline_with_as_many_points_as_degree_plus_one_is_bezier():
    points = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [4.0, 0.0]])
    u = np.linspace(0, 1, 31)
    assert_allclose(BSpline(points, 3)(u), Bezier(points)(u), atol=1e-12)


def test_bspline_is_local():
    """Moving one point changes the curve only on the degree + 1 spans of its support."""
    points = np.zeros((8, 2))
    moved = points.copy()
    moved[3] = [1.0, 1.0]
    before, after = BSpline(points, 3), BSpline(moved, 3)
    u = np.linspace(0.0, 1.0, 401)
    changed = np.any(after(u) != before(u), axis=1)
    knots = before.knots
    support = (u > knots[3]) & (u < knots[3 + 3 + 1])
    assert not changed[~support].any()
    assert changed[support].all()


# ------------------------------------------------------------------------------------------
# hypothesis properties (bounded, well-conditioned)
# ------------------------------------------------------------------------------------------
finite = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
unit = st.floats(0.0, 1.0, allow_nan=False, allow_infinity=False)


@st.composite
def key_sets(draw, min_keys=2, max_keys=7):
    n = draw(st.integers(min_keys, max_keys))
    dim = draw(st.sampled_from([None, 1, 2, 3]))
    start = draw(st.floats(-5.0, 5.0))
    steps = draw(st.lists(st.floats(0.25, 2.0), min_size=n - 1, max_size=n - 1))
    times = start + np.concatenate([[0.0], np.cumsum(steps)])
    shape = (n,) if dim is None else (n, dim)
    flat = draw(st.lists(finite, min_size=int(np.prod(shape)), max_size=int(np.prod(shape))))
    return times, np.array(flat).reshape(shape)


@st.composite
def control_points(draw, min_points=2, max_points=8):
    n = draw(st.integers(min_points, max_points))
    dim = draw(st.sampled_from([None, 2, 3]))
    shape = (n,) if dim is None else (n, dim)
    flat = draw(st.lists(finite, min_size=int(np.prod(shape)), max_size=int(np.prod(shape))))
    return np.array(flat).reshape(shape)


def interpolating_curves(times, values, rng):
    curves_ = [
        Linear(times, values),
        Hermite(times, values, rng.normal(size=values.shape)),
        CatmullRom(times, values),
        KochanekBartels(times, values, *rng.uniform(-1, 1, (3, times.size))),
    ]
    if times.size <= 6:
        curves_.append(Polynomial(times, values))
    return curves_


@given(key_sets())
def test_every_interpolating_curve_passes_through_its_keys(data):
    times, values = data
    for curve in interpolating_curves(times, values, np.random.default_rng(0)):
        assert_allclose(curve(times), values, atol=1e-9 * (1 + np.abs(values).max()))
        for i in range(times.size):
            assert_allclose(curve(times[i]), values[i], atol=1e-9 * (1 + np.abs(values).max()))


@given(key_sets())
def test_hermite_matches_its_key_tangents(data):
    times, values = data
    tangents = np.random.default_rng(1).normal(size=values.shape)
    curve = Hermite(times, values, tangents)
    assert_allclose(curve.derivative(times), tangents, atol=1e-8)
    for i in range(1, times.size):  # from the left: the curve cut at key i ends there
        left = Hermite(times[: i + 1], values[: i + 1], tangents[: i + 1])
        assert_allclose(left.derivative(times[i]), tangents[i], atol=1e-8)


@given(key_sets(min_keys=2, max_keys=7))
def test_kochanek_bartels_all_zero_equals_catmull_rom(data):
    times, values = data
    t = np.linspace(times[0], times[-1], 57)
    kb, cr = KochanekBartels(times, values, 0, 0, 0), CatmullRom(times, values)
    assert_allclose(kb(t), cr(t), atol=1e-12 * (1 + np.abs(values).max()))
    assert_allclose(kb.tangents, cr.tangents, atol=1e-12 * (1 + np.abs(values).max()))


@given(key_sets(), st.lists(unit, min_size=1, max_size=5))
def test_scalar_and_array_evaluation_agree(data, fractions):
    times, values = data
    t = times[0] + np.array(fractions) * (times[-1] - times[0])
    for curve in interpolating_curves(times, values, np.random.default_rng(2)):
        many = curve(t)
        one_by_one = np.array([curve(x) for x in t])
        assert_allclose(many, one_by_one, atol=1e-12 * (1 + np.abs(values).max()))


@given(key_sets(), st.floats(0.1, 0.9))
def test_derivatives_agree_with_finite_differences(data, fraction):
    times, values = data
    rng = np.random.default_rng(3)
    index = rng.integers(0, times.size - 1)
    t = times[index] + fraction * (times[index + 1] - times[index])  # inside a segment
    step = 1e-5
    size = 1 + np.abs(values).max()
    for curve in interpolating_curves(times, values, rng):
        for order in (1, 2):
            central = (
                curve.derivative(t + step, order - 1) - curve.derivative(t - step, order - 1)
            ) / (2 * step)
            assert_allclose(curve.derivative(t, order), central, atol=1e-3 * size, rtol=1e-4)


@given(control_points())
def test_bezier_ends_at_its_end_points_with_end_tangents(points):
    curve = Bezier(points)
    n = points.shape[0] - 1
    size = 1 + np.abs(points).max()
    assert_allclose(curve(0.0), points[0], atol=1e-12 * size)
    assert_allclose(curve(1.0), points[-1], atol=1e-9 * size)
    assert_allclose(curve.derivative(0.0), n * (points[1] - points[0]), atol=1e-9 * size)
    assert_allclose(curve.derivative(1.0), n * (points[-1] - points[-2]), atol=1e-8 * size)


@given(control_points(), unit)
def test_de_casteljau_levels_shrink_and_end_on_the_curve(points, u):
    levels = de_casteljau(points, u)
    n = points.shape[0] - 1
    assert [lvl.shape[0] for lvl in levels] == list(range(n + 1, 0, -1))
    size = 1 + np.abs(points).max()
    assert_allclose(levels[-1][0], Bezier(points)(u), atol=1e-10 * size)


@given(st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=20))
def test_hermite_h0_plus_h3_is_one(us):
    basis = hermite_basis(np.array(us))
    assert_allclose(basis[..., 0] + basis[..., 3], 1.0, atol=1e-12)


@given(st.integers(0, 20), st.lists(unit, min_size=1, max_size=10))
def test_bernstein_basis_is_a_partition_of_unity(n, us):
    u = np.array(us)
    total = sum(bernstein(n, i, u) for i in range(n + 1))
    assert_allclose(total, 1.0, atol=1e-12)
    assert (np.array([bernstein(n, i, u) for i in range(n + 1)]) >= 0).all()


@given(st.integers(1, 5), st.integers(0, 4), st.integers(0, 10**6))
def test_bspline_basis_is_a_partition_of_unity(degree, extra, seed):
    rng = np.random.default_rng(seed)
    count = degree + 1 + extra
    knots = random_knots(rng, count, degree) if extra and seed % 2 else None
    curve = BSpline(np.zeros(count), degree, knots)
    u = np.linspace(*curve.domain, 37)
    basis = curve.basis(u)
    assert_allclose(basis.sum(axis=1), 1.0, atol=1e-12)
    assert (basis > -1e-14).all()


# ------------------------------------------------------------------------------------------
# engine details
# ------------------------------------------------------------------------------------------
def test_sorted_slice_path_and_gather_path_agree():
    rng = np.random.default_rng(16)
    times, values = keys(rng, 12, 3)
    curve = CatmullRom(times, values)
    t = np.linspace(times[0] - 1, times[-1] + 1, 200_001)  # sorted: slice path
    shuffled = rng.permutation(t)  # gather path
    order = np.argsort(shuffled)
    for k in range(4):
        assert_allclose(curve.derivative(shuffled, k)[order], curve.derivative(t, k), atol=1e-9)
    assert curves._SAMPLES_PER_SEGMENT * (times.size - 1) < t.size


def test_curve_base_class_is_shared():
    points = np.array([0.0, 1.0, 0.0])
    for curve in (
        *time_curves(np.array([0.0, 1.0, 2.0]), points),
        Bezier(points),
        BSpline(points, 2),
    ):
        assert isinstance(curve, curves.Curve)
        assert_allclose(curve.evaluate(0.5, 1), curve.derivative(0.5))
        assert_allclose(curve.evaluate(0.5), curve(0.5))


def test_factorial_scaling_of_high_derivatives():
    """The n-th derivative of a degree-n Bezier is n! times the n-th forward difference."""
    points = np.array([0.0, 0.0, 0.0, 0.0, 1.0])
    assert Bezier(points).derivative(0.3, 4) == pytest.approx(math.factorial(4))


def test_bench_quick_runs(monkeypatch):
    """The benchmark runs and gives well-formed rows (its speed is for ``make bench``)."""
    import gc

    from benchmarks import bench_curves
    from benchmarks._harness import Comparison

    monkeypatch.setattr(gc, "collect", lambda: 0)  # timing hygiene: ~0.1 s a call in a test run

    rows = bench_curves.run(quick=True)
    assert len(rows) >= 5
    for row in rows:
        assert isinstance(row, Comparison)
        assert row.kfanim_s > 0 and row.reference_s > 0
        assert row.name and row.reference
        assert np.isfinite(row.ratio)
