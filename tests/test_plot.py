"""kfanim.plot: figures, blitting, limits, sampling helpers and the static lesson figures.

The static figures are checked on the data they draw, against scipy / closed forms.
"""

from __future__ import annotations

import io

import numpy as np
import pytest
from matplotlib.figure import Figure
from numpy.testing import assert_allclose
from PIL import Image
from scipy.interpolate import BarycentricInterpolator, BPoly, CubicHermiteSpline

from kfanim import plot

TIMES = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0)
VALUES = (0.0, 1.8, 0.9, 2.6, 0.6, 1.4)


def rendered(fig: Figure) -> np.ndarray:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return np.asarray(Image.open(io.BytesIO(buffer.getvalue())).convert("RGB"))


# -- figures and the Blitter -------------------------------------------------------------


def test_new_figure_is_a_widget_canvas_outside_pyplot():
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    fig = plot.new_figure((3, 2), dpi=50)
    assert plt.get_fignums() == before
    assert plot.is_widget_canvas(fig)
    assert not plot.has_frontend(fig)
    fig.canvas._on_frame_message(fig.canvas, {"type": "ready"}, [])  # what the browser sends
    assert plot.has_frontend(fig)


def test_blitter_draws_moving_artists_over_a_cached_background():
    fig = plot.new_figure((3, 2), dpi=50)
    ax = fig.add_subplot()
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    line = ax.plot([0, 1], [0.5, 0.5], color="red", linewidth=6)[0]
    top = ax.plot([0, 1], [0.5, 0.5], color="blue", linewidth=6, zorder=1)[0]
    blitter = plot.Blitter(fig, [line, top])
    assert line.get_animated()
    assert blitter.artists == [top, line]  # drawn in z-order (line has zorder 2)
    blitter.update()  # nothing cached yet: a full draw
    assert (blitter.full_draws, blitter.blits) == (1, 0)
    line.set_ydata([0.2, 0.2])
    blitter.update()
    assert (blitter.full_draws, blitter.blits) == (1, 1)
    pixels = np.asarray(fig.canvas.buffer_rgba())[:, :, :3]
    red = (pixels[:, :, 0] > 200) & (pixels[:, :, 1] < 60) & (pixels[:, :, 2] < 60)
    rows = np.flatnonzero(red.any(axis=1))
    height = pixels.shape[0]
    assert rows.min() > 0.6 * height  # the red line is now low (image rows run downwards)
    assert red.any(axis=1)[: int(0.5 * height)].sum() == 0  # and gone from its old place
    blitter.full_redraw()
    assert blitter.full_draws == 2
    saved = rendered(fig)  # savefig draws the animated artists too
    assert ((saved[:, :, 0] > 200) & (saved[:, :, 2] < 60) & (saved[:, :, 1] < 60)).any()


# -- limits ---------------------------------------------------------------------------------


def test_padded_limits():
    assert plot.padded_limits(0.0, 10.0, 0.1) == pytest.approx((-1.0, 11.0))
    low, high = plot.padded_limits(2.0, 2.0)
    assert low < 2.0 < high
    assert plot.padded_limits(0.0, np.inf) == (-1.0, 1.0)


def test_fit_limits_first_fits_then_only_grows_with_head_room():
    fig = Figure()
    ax = fig.add_subplot()
    assert plot.fit_limits(ax, y=[0.0, 1.0], margin=0.1)
    assert ax.get_ylim() == pytest.approx((-0.1, 1.1))
    assert not plot.fit_limits(ax, y=[0.2, 1.05])  # inside: nothing to redraw
    assert plot.fit_limits(ax, y=[0.0, 1.5], margin=0.1, headroom=0.4)
    low, high = ax.get_ylim()
    assert low == pytest.approx(-0.1)  # the side the data did not cross stays
    assert high == pytest.approx(1.5 + 0.5 * 1.5)
    assert plot.fit_limits(ax, y=[0.5, 0.6], margin=0.1)  # shrunk below 20 %: fit again
    assert ax.get_ylim() == pytest.approx((0.49, 0.61))
    assert not plot.fit_limits(ax, y=[np.nan, np.nan])


def test_set_limits_marks_the_axes_fitted():
    ax = Figure().add_subplot()
    plot.set_limits(ax, x=[0, 10], y=[-1, 1], margin=0.0)
    assert ax.get_xlim() == (0.0, 10.0)
    assert not plot.fit_limits(ax, y=[-0.5, 0.5])  # not a first fit any more


# -- sampling and artists ----------------------------------------------------------------


def test_piecewise_samples_stay_inside_segments_and_gap_between_them():
    times = np.array([0.0, 1.0, 3.0])
    samples = plot.PiecewiseSamples(times, total=20)
    assert samples.times.size == 20
    first, second = samples.times[:10], samples.times[10:]
    assert 0.0 < first.min() and first.max() < 1.0
    assert 1.0 < second.min() and second.max() < 3.0
    assert first[0] == pytest.approx(0.0, abs=1e-8) and second[-1] == pytest.approx(3.0)
    gapped = samples.gapped(np.column_stack([samples.times, 2 * samples.times]))
    assert gapped.shape == (21, 2)
    assert np.isnan(gapped[10]).all() and np.isfinite(np.delete(gapped, 10, axis=0)).all()
    assert_allclose(samples.gapped_times[:10], first)


def test_key_lines_span_the_axes_height_at_the_key_times():
    ax = Figure().add_subplot()
    lines = plot.KeyLines(ax, [0.5, 2.0])
    segments = lines.collection.get_segments()
    assert_allclose([s[:, 0] for s in segments], [[0.5, 0.5], [2.0, 2.0]])
    assert_allclose([s[:, 1] for s in segments], [[0.0, 1.0], [0.0, 1.0]])
    lines.set_times([1.0, 2.0, 3.0])
    assert len(lines.collection.get_segments()) == 3


def test_span_and_pixel_distance():
    fig = Figure(figsize=(4, 3), dpi=50)
    ax = fig.add_subplot()
    band = plot.axes_span(ax)
    assert not band.get_visible()
    plot.set_span(band, 1.0, 2.5)
    assert band.get_visible() and band.get_x() == 1.0 and band.get_width() == 1.5
    plot.set_span(band, None, None)
    assert not band.get_visible()
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    x, y = ax.transData.transform((5.0, 5.0))
    distance = plot.pixel_distance(ax, [[5.0, 5.0], [6.0, 5.0]], x, y)
    assert distance[0] == pytest.approx(0.0)
    assert distance[1] == pytest.approx(ax.transData.transform((6.0, 5.0))[0] - x)
    assert plot.pixel_distance(ax, np.empty((0, 2)), x, y).size == 0


def test_derivative_axes_sets_lines_and_fits():
    ax = Figure().add_subplot()
    panel = plot.DerivativeAxes(ax, colors=("red", "blue"), labels=("a", "b"), key_times=[1.0])
    x = np.linspace(0, 2, 5)
    panel.set_data(x, np.column_stack([x, -x]))
    assert_allclose(panel.lines[1].get_ydata(), -x)
    assert panel.fit()
    low, high = ax.get_ylim()
    assert low < -2.0 and high > 2.0
    panel.set_cursor(1.5)
    assert_allclose(panel.cursor.get_xdata(), [1.5, 1.5])
    assert len(panel.artists) == 4


# -- static figures ----------------------------------------------------------------------


def lines_of(ax):
    """The drawn curves (many points, joined by a line) of an axes."""
    return [
        line
        for line in ax.get_lines()
        if len(line.get_xdata()) > 20 and line.get_linestyle() != "None"
    ]


def test_linear_figure_draws_linear_interpolation():
    points = ((0, 0), (2, 1.6), (3.6, 0.4), (3.2, 2.4), (5, 2), (6, 1))
    fig = plot.linear_figure(TIMES, VALUES, points, t=1.6)
    ax1, ax2 = fig.axes
    curve = lines_of(ax1)[0].get_xydata()
    assert_allclose(curve[:, 1], np.interp(curve[:, 0], TIMES, VALUES))
    xy = lines_of(ax2)[0].get_xydata()
    grid = np.linspace(0, 5, xy.shape[0])
    assert_allclose(xy[:, 0], np.interp(grid, TIMES, np.array(points)[:, 0]))
    assert any("segment 1, u = 0.60" in text.get_text() for text in ax1.texts)
    rendered(fig)


def test_hermite_basis_figure_draws_the_four_polynomials():
    fig = plot.hermite_basis_figure()
    lines = lines_of(fig.axes[0])
    u = lines[0].get_xdata()
    expected = [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, -2 * u**3 + 3 * u**2]
    for line, values in zip(lines, expected, strict=True):
        assert_allclose(line.get_ydata(), values, atol=1e-12)


def test_tangent_length_figure_scales_the_tangents():
    values, tangents = np.array([(0.0, 0.0), (1.0, 0.0)]), np.array([(1.0, 1.5), (1.0, -1.5)])
    fig = plot.tangent_length_figure(scales=(1, 3))
    for line, scale in zip(lines_of(fig.axes[0]), (1, 3), strict=True):
        t = np.linspace(0, 1, line.get_xydata().shape[0])
        oracle = CubicHermiteSpline([0.0, 1.0], values, scale * tangents)
        assert_allclose(line.get_xydata(), oracle(t), atol=1e-12)
    rendered(fig)


def test_catmull_rom_figure_uses_the_finite_difference_tangents():
    fig = plot.catmull_rom_figure(TIMES, VALUES)
    t, v = np.array(TIMES), np.array(VALUES)
    slopes = np.gradient(v, t, edge_order=1)  # uniform times: central differences
    curve = lines_of(fig.axes[0])[0].get_xydata()
    assert_allclose(curve[:, 1], CubicHermiteSpline(t, v, slopes)(curve[:, 0]), atol=1e-12)
    arrows = fig.axes[0].collections[0]
    assert_allclose(np.asarray(arrows.V) / np.asarray(arrows.U), slopes)


def test_runge_figure_draws_the_interpolating_polynomials():
    fig = plot.runge_figure(counts=(5, 11))
    curves = lines_of(fig.axes[0])[1:]
    for line, count in zip(curves, (5, 11), strict=True):
        keys = np.linspace(-1, 1, count)
        oracle = BarycentricInterpolator(keys, 1 / (1 + 25 * keys**2))
        assert_allclose(line.get_ydata(), oracle(line.get_xdata()), atol=1e-9)


def test_de_casteljau_figure_ends_at_the_curve_point():
    points = np.array([(0, 0), (1, 2), (3, 2.5), (4, 0.5)], dtype=float)
    fig = plot.de_casteljau_figure(points, u=0.3)
    ax = fig.axes[0]
    marker = [line for line in ax.get_lines() if line.get_label().startswith("P(u")][0]
    oracle = BPoly(points[:, None, :], [0.0, 1.0])
    assert_allclose(marker.get_xydata()[0], oracle(0.3), atol=1e-12)
    assert [line.get_label() for line in ax.get_lines()][1:4] == [
        "control polygon",
        "level 1",
        "level 2",
    ]


def test_continuity_figure_shows_c0_c1_c2():
    fig = plot.continuity_figure(TIMES, VALUES)
    assert len(fig.axes) == 9

    def jumps(ax):
        xy = ax.get_lines()[0].get_xydata()
        gaps = np.flatnonzero(np.isnan(xy[:, 0]))
        return np.abs(xy[gaps + 1, 1] - xy[gaps - 1, 1])

    linear_velocity, cr_velocity, cr_acceleration = fig.axes[3], fig.axes[4], fig.axes[7]
    spline_acceleration = fig.axes[8]
    assert jumps(linear_velocity).min() > 0.5
    assert jumps(cr_velocity).max() < 1e-6
    assert jumps(cr_acceleration).min() > 0.1
    assert jumps(spline_acceleration).max() < 1e-4
    rendered(fig)


def test_plot_offers_every_static_figure_of_the_figure_modules():
    import importlib

    drawn = set()
    for name in plot._FIGURE_MODULES:
        module = importlib.import_module(f"kfanim.{name}")
        drawn |= {n for n in module.__all__ if n.endswith("_figure")}
    assert set(plot._FIGURES) == drawn
    for name in drawn:
        assert callable(getattr(plot, name)) and name in dir(plot) and name in plot.__all__
