"""Lesson 04's figures and the two computations behind them (kfanim.figures_global).

Oracles: ``scipy.interpolate.BSpline`` (``basis_element`` and ``design_matrix`` for the
Cox-de Boor basis, evaluation for de Boor's last point) and ``scipy.interpolate.insert``: after
inserting u r times, de Boor's step-r points are control points of the refined spline (knot
insertion is de Boor's algorithm). Every figure is drawn with the lesson's own arguments and
measured for readability as in tests/test_readability.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy import interpolate
from test_readability import covered_lines, outside, overlapping, size_px, texts

import kfanim as kf
from kfanim import figures_global as fg

LESSON_POINTS = np.array(
    [[0.0, 0.0], [0.6, 2.0], [2.0, 2.6], [3.0, 0.6], [4.2, 0.2], [5.0, 2.2], [6.2, 1.8]]
)

STATIC = {
    "bspline_basis_figure": lambda: fg.bspline_basis_figure(kf.BSpline(LESSON_POINTS).knots),
    "de_boor_figure": lambda: fg.de_boor_figure(LESSON_POINTS, u=0.4, degree=3),
}
FIGURES = sorted(name for name in fg.__all__ if name.endswith("_figure"))


def test_every_figure_is_covered_and_offered_by_kf_plot():
    assert sorted(STATIC) == FIGURES
    for name in fg.__all__:
        assert getattr(kf.plot, name) is getattr(fg, name)


@pytest.mark.parametrize("name", FIGURES)
def test_figure_is_readable(name):
    figure = STATIC[name]()
    small = [(t.get_text(), round(size_px(t), 1)) for t in texts(figure) if size_px(t) < 11.0]
    assert not small, small
    assert not overlapping(figure)
    assert not outside(figure)
    assert not covered_lines(figure)


# -- the Cox-de Boor basis ------------------------------------------------------------------
def scipy_basis(knots, degree, u):
    """Every N_{j,degree} by scipy's basis_element (zero outside its support)."""
    count = len(knots) - degree - 1
    out = np.zeros((u.size, count))
    for j in range(count):
        local = knots[j : j + degree + 2]
        if local[-1] > local[0]:
            element = interpolate.BSpline.basis_element(local, extrapolate=False)
            out[:, j] = np.nan_to_num(element(u))
    return out


@pytest.mark.parametrize("degree", [0, 1, 2, 3])
def test_cox_de_boor_matches_scipy_degree_by_degree(degree):
    knots = np.array(fg.LESSON_KNOTS)
    u = np.linspace(0.0, 1.0, 97)
    u = u[~np.isin(u, knots)]  # at a knot the two libraries may take different sides
    assert_allclose(fg.cox_de_boor_basis(knots, degree, u), scipy_basis(knots, degree, u),
                    atol=1e-12)  # fmt: skip


def test_cox_de_boor_of_degree_3_is_the_basis_of_kf_bspline_and_scipys_design_matrix():
    spline = kf.BSpline(LESSON_POINTS, degree=3)
    u = np.linspace(0.0, 1.0, 41)  # the end u = 1 included: the last span is closed
    ours = fg.cox_de_boor_basis(spline.knots, 3, u)
    assert_allclose(ours, spline.basis(u), atol=1e-12)
    design = interpolate.BSpline.design_matrix(u, np.asarray(spline.knots), 3).toarray()
    assert_allclose(ours, design, atol=1e-12)
    assert_allclose(ours.sum(axis=1), 1.0, atol=1e-12)


@st.composite
def knot_vectors(draw):
    degree = draw(st.integers(0, 4))
    steps = draw(st.lists(st.sampled_from([0.0, 0.5, 1.0, 2.5]), min_size=degree + 2,
                          max_size=12))  # fmt: skip
    knots = np.concatenate([[0.0], np.cumsum(steps)])
    if knots[-1] == 0.0:
        knots[-1] = 1.0
    return knots, degree


@given(knot_vectors(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=10))
def test_cox_de_boor_matches_scipy_on_any_knot_vector(case, fractions):
    knots, degree = case
    u = knots[0] + np.array(fractions) * (knots[-1] - knots[0])
    u = u[~np.isin(u, knots)]  # at a knot the two libraries may take different sides
    if u.size:
        assert_allclose(fg.cox_de_boor_basis(knots, degree, u), scipy_basis(knots, degree, u),
                        atol=1e-12)  # fmt: skip


def test_cox_de_boor_names_bad_arguments():
    with pytest.raises(ValueError, match="knots must be non-decreasing"):
        fg.cox_de_boor_basis([0.0, 1.0, 0.5], 0, 0.2)
    with pytest.raises(ValueError, match="degree"):
        fg.cox_de_boor_basis([0.0, 1.0, 2.0], 2, 0.2)
    with pytest.raises(ValueError, match="u"):
        fg.cox_de_boor_basis([0.0, 1.0, 2.0], 1, 3.0)
    with pytest.raises(ValueError, match="knots must be finite"):
        fg.cox_de_boor_basis([0.0, np.inf], 0, 0.2)


# -- de Boor's algorithm step by step -----------------------------------------------------------
def test_de_boor_steps_end_in_the_curve_point_of_kf_and_scipy():
    spline = kf.BSpline(LESSON_POINTS, degree=3)
    span, levels = fg.de_boor_steps(spline, 0.4)
    assert span == 4  # xi_4 = 0.25 <= 0.4 < xi_5 = 0.5
    assert [len(level) for level in levels] == [4, 3, 2, 1]
    assert_allclose(levels[0], LESSON_POINTS[1:5])
    reference = interpolate.BSpline(np.asarray(spline.knots), LESSON_POINTS, 3)(0.4)
    assert_allclose(levels[-1][0], spline(0.4), atol=1e-12)
    assert_allclose(levels[-1][0], reference, atol=1e-12)


def inserted_points(spline, u, times):
    """The control points after inserting the knot u ``times`` times (scipy)."""
    knots = np.asarray(spline.knots)
    points = np.asarray(spline.points).reshape(len(spline.points), -1)
    columns = []
    for column in points.T:
        padded = np.concatenate([column, np.zeros(len(knots) - len(column))])  # FITPACK's layout
        _, c, _ = interpolate.insert(u, (knots, padded, spline.degree), m=times)
        columns.append(c[: len(points) + times])
    return np.column_stack(columns)


@given(
    st.integers(0, 2**32 - 1),
    st.integers(1, 4),
    st.integers(0, 4),
    st.floats(0.0, 1.0),
)
def test_each_step_of_de_boor_is_knot_insertion(seed, degree, extra, u):
    rng = np.random.default_rng(seed)
    spline = kf.BSpline(rng.normal(size=(degree + 1 + extra, 2)), degree=degree)
    span, levels = fg.de_boor_steps(spline, u)
    assert_allclose(levels[-1][0], spline(u), atol=1e-9)
    scipy_spline = interpolate.BSpline(np.asarray(spline.knots), np.asarray(spline.points), degree)
    assert_allclose(levels[-1][0], scipy_spline(u), atol=1e-9)
    if u in spline.knots:
        return  # inserting an existing knot shifts the indices; the end point is checked above
    for r in range(1, degree + 1):
        refined = inserted_points(spline, u, r)
        for point in levels[r]:
            distance = np.abs(refined - point).max(axis=1).min()
            assert distance < 1e-9, (r, point)


def test_de_boor_steps_at_the_end_of_the_domain_and_on_numbers():
    spline = kf.BSpline([0.0, 1.0, 3.0, 2.0, 5.0], degree=2)
    span, levels = fg.de_boor_steps(spline, 1.0)
    assert spline.knots[span] < spline.knots[span + 1] == 1.0
    assert levels[0].shape == (3,)
    assert_allclose(levels[-1][0], 5.0)


def test_de_boor_steps_names_bad_arguments():
    spline = kf.BSpline(LESSON_POINTS)
    with pytest.raises(ValueError, match="spline must be a kfanim.BSpline"):
        fg.de_boor_steps(kf.Bezier(LESSON_POINTS), 0.5)
    with pytest.raises(ValueError, match="u"):
        fg.de_boor_steps(spline, 1.5)
    with pytest.raises(ValueError, match="u must be one number"):
        fg.de_boor_steps(spline, [0.1, 0.2])


# -- what the figures draw ------------------------------------------------------------------------
def test_the_basis_figure_draws_the_cox_de_boor_functions_and_their_two_terms():
    knots = np.array(fg.LESSON_KNOTS)
    figure = fg.bspline_basis_figure(knots, degrees=(0, 1, 2, 3), highlight=3)
    assert len(figure.axes) == 4
    for p, ax in enumerate(figure.axes):
        lines = [line for line in ax.lines if len(line.get_xdata()) > 2]
        u = np.asarray(lines[0].get_xdata())
        table = fg.cox_de_boor_basis(knots, p, u)
        thick = next(line for line in lines if line.get_label() == f"$N_{{3,{p}}}$")
        assert_allclose(np.nan_to_num(thick.get_ydata()), table[:, 3])  # drawn where not zero
        if p:
            dashed = [
                np.nan_to_num(line.get_ydata()) for line in lines if line.get_linestyle() == "--"
            ]
            assert_allclose(dashed[0] + dashed[1], table[:, 3], atol=1e-12)


def test_the_de_boor_figure_marks_the_curve_point():
    figure = fg.de_boor_figure(LESSON_POINTS, u=0.4)
    marker = next(line for line in figure.axes[0].lines if line.get_label() == "P(u = 0.4)")
    point = np.array([marker.get_xdata()[0], marker.get_ydata()[0]])
    assert_allclose(point, kf.BSpline(LESSON_POINTS)(0.4), atol=1e-12)


def test_de_boor_on_bezier_knots_is_de_casteljau():
    points = LESSON_POINTS[:4]
    spline = kf.BSpline(points, degree=3)  # knots 0, 0, 0, 0, 1, 1, 1, 1
    for u in (0.0, 0.3, 0.75, 1.0):
        _, levels = fg.de_boor_steps(spline, u)
        for ours, casteljau in zip(levels, kf.de_casteljau(points, u), strict=True):
            assert_allclose(ours, casteljau, atol=1e-12)


HERMITE = kf.Hermite([0.0, 1.0, 2.5, 3.0], [0.5, 2.0, 1.0, 2.4], tangents=[2.0, 1.0, -2.0, 3.0])
CAR = (np.arange(6.0), np.array([0.0, 0.0, 1.4, 0.2, 0.0, 0.0]))
STATIC.update(
    {
        "hermite_bezier_figure": lambda: fg.hermite_bezier_figure(HERMITE, segment=1, u=0.4),
        "end_conditions_figure": lambda: fg.end_conditions_figure(
            np.arange(6.0), [0.0, 1.8, 0.9, 2.6, 0.6, 0.0]
        ),
        "overshoot_figure": lambda: fg.overshoot_figure(*CAR),
    }
)


def test_the_hermite_bezier_figure_puts_the_de_casteljau_point_on_the_curve():
    figure = fg.hermite_bezier_figure(HERMITE, segment=1, u=0.4)
    marker = next(line for line in figure.axes[0].lines if line.get_label() == "P at u = 0.4")
    t, value = marker.get_xdata()[0], marker.get_ydata()[0]
    assert t == pytest.approx(1.0 + 0.4 * 1.5, abs=1e-12)
    assert value == pytest.approx(HERMITE(t), abs=1e-12)
    inner = next(line for line in figure.axes[0].lines if line.get_label() == "inner Bezier points")
    assert_allclose(inner.get_xdata(), [1.5, 2.0])  # a third of the segment in from each key
    assert_allclose(inner.get_ydata(), kf.bezier_control_points(HERMITE, 1)[1:3])


def test_the_hermite_bezier_figure_draws_2d_curves_in_the_plane():
    curve = kf.CatmullRom([0.0, 1.0, 2.0, 3.0], [[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.0]])
    figure = fg.hermite_bezier_figure(curve, segment=1, u=0.25)
    marker = next(line for line in figure.axes[0].lines if line.get_label() == "P at u = 0.25")
    assert_allclose([marker.get_xdata()[0], marker.get_ydata()[0]], curve(1.25), atol=1e-12)
    with pytest.raises(ValueError, match="curve must have values"):
        fg.hermite_bezier_figure(kf.CatmullRom([0.0, 1.0], [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]), 0)


def test_the_overshoot_figure_marks_catmull_roms_lowest_point():
    figure = fg.overshoot_figure(*CAR)
    marker = next(line for line in figure.axes[0].lines if line.get_label().startswith("lowest"))
    assert marker.get_ydata()[0] == pytest.approx(-0.7 * 4.0 / 27.0, abs=1e-5)  # 0.7 H2(2/3)
    monotone = next(line for line in figure.axes[0].lines if "monotone" in line.get_label())
    assert (np.asarray(monotone.get_ydata()) >= 0.0).all()


def test_the_end_conditions_figure_draws_the_four_curves():
    times, values = np.arange(6.0), [0.0, 1.8, 0.9, 2.6, 0.6, 0.0]
    figure = fg.end_conditions_figure(times, values)
    lines = {line.get_label().split(":")[0]: line for line in figure.axes[0].lines}
    for ends in ("one-sided", "natural", "clamped", "closed"):
        line = lines[ends]
        curve = kf.CatmullRom(times, values, ends=ends)
        assert_allclose(line.get_ydata(), curve(np.asarray(line.get_xdata())), atol=1e-12)
