"""The curve explorers without a browser: sliders and mouse drags change the plot correctly.

Controls are set programmatically (``explorer.controls[name].value = ...``), mouse drags are
synthetic ``MouseEvent``s sent through the canvas' callbacks at pixel positions computed from
``ax.transData``, and the plotted data is compared with an independent oracle (scipy.interpolate
or numpy written out in the test), never with the explorer's own numbers.
"""

from __future__ import annotations

import base64

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.backend_bases import MouseEvent
from numpy.testing import assert_allclose
from scipy.interpolate import (
    BarycentricInterpolator,
    BPoly,
    CubicHermiteSpline,
)
from scipy.interpolate import BSpline as ScipyBSpline

from kfanim import widgets

FACTORIES = [
    widgets.avars_explorer,
    widgets.linear_explorer,
    widgets.hermite_explorer,
    widgets.catmull_rom_explorer,
    widgets.polynomial_explorer,
    widgets.bezier_explorer,
    widgets.bspline_explorer,
    widgets.local_global_explorer,
]


# -- helpers ------------------------------------------------------------------------------


def mouse(explorer, kind: str, ax, x: float, y: float, button=1) -> None:
    """Send one mouse event at data point (x, y) of ``ax``."""
    px, py = ax.transData.transform((x, y))
    event = MouseEvent(kind, explorer.figure.canvas, px, py, button=button)
    explorer.figure.canvas.callbacks.process(kind, event)


def drag(explorer, ax, start, end, steps: int = 3) -> None:
    """Press at ``start``, move to ``end`` in a few steps, release there."""
    mouse(explorer, "button_press_event", ax, *start)
    for k in range(1, steps + 1):
        point = np.asarray(start) + k / steps * (np.asarray(end) - np.asarray(start))
        mouse(explorer, "motion_notify_event", ax, *point, button=None)
    mouse(explorer, "button_release_event", ax, *end)


def pixel_size(ax) -> np.ndarray:
    """Data units per pixel along x and y (the precision of a mouse event)."""
    inverse = ax.transData.inverted()
    return np.abs(inverse.transform((1.0, 1.0)) - inverse.transform((0.0, 0.0)))


def finite_xy(line) -> np.ndarray:
    xy = np.asarray(line.get_xydata(), dtype=float)
    return xy[np.all(np.isfinite(xy), axis=1)]


def catmull_rom_slopes(times, values) -> np.ndarray:
    """Catmull-Rom's tangents written out as the oracle: the derivative at t_i of the quadratic
    through keys i - 1, i, i + 1 (the slide's finite difference on uniform times)."""
    times, values = np.asarray(times, float), np.asarray(values, float)
    slopes = np.empty_like(values)
    h, v = np.diff(times), np.diff(values) / np.diff(times)
    slopes[1:-1] = (h[1:] * v[:-1] + h[:-1] * v[1:]) / (h[:-1] + h[1:])
    slopes[0] = (values[1] - values[0]) / (times[1] - times[0])
    slopes[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
    return slopes


def clamped_knots(count: int, degree: int) -> np.ndarray:
    inner = np.linspace(0.0, 1.0, count - degree + 1)[1:-1]
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


# -- every explorer -----------------------------------------------------------------------


@pytest.mark.parametrize("factory", FACTORIES, ids=lambda f: f.__name__)
def test_display_bundle_has_widget_text_and_png(factory):
    explorer = factory()
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"] == repr(explorer)
    assert "interactive explorer" in bundle["text/plain"]
    assert base64.b64decode(bundle["image/png"])[:8] == b"\x89PNG\r\n\x1a\n"
    assert explorer.figure.canvas in explorer.view.children
    assert explorer.status in explorer.view.children
    assert explorer.last_error is None
    # a page that restores the widget without a kernel shows the same picture
    assert explorer.figure.canvas.fallback == base64.b64decode(bundle["image/png"])


@pytest.mark.parametrize("factory", FACTORIES, ids=lambda f: f.__name__)
def test_slider_changes_blit_and_never_raise(factory):
    """Every slider, pushed to both ends and back, redraws without an exception escaping."""
    explorer = factory()
    draws = explorer.blitter.blits + explorer.blitter.full_draws
    for name, control in explorer.controls.items():
        if not hasattr(control, "min") or name == "play":
            continue
        start = control.value
        for value in (control.min, control.max, start):
            control.value = value
    assert explorer.blitter.blits + explorer.blitter.full_draws > draws


# -- 01 avars -----------------------------------------------------------------------------


def test_avars_time_slider_moves_the_scene_to_the_keyed_values():
    explorer = widgets.avars_explorer(t=0.5)
    explorer.controls["t"].value = 2.3
    for name, (times, values, method) in explorer.keys.items():
        if method == "linear":
            expected = np.interp(2.3, times, values)
        else:
            expected = CubicHermiteSpline(times, values, catmull_rom_slopes(times, values))(2.3)
        dot = explorer.artists[f"{name}_dot"].get_xydata()[0]
        assert_allclose(dot, [2.3, expected], atol=1e-12)
        assert_allclose(explorer.artists[f"{name}_cursor"].get_xdata(), [2.3, 2.3])
    state = explorer.snapshot(2.3)
    matrix = explorer.parts["cabin"].get_data_transform().get_affine().get_matrix()
    scene = explorer.parts["body"].axes.transData.get_affine().get_matrix()
    car = np.linalg.solve(scene, matrix)  # car frame -> scene data
    angle = np.radians(state["angle"])
    assert_allclose(car[:2, 2], [state["x"], state["y"]], atol=1e-9)
    assert_allclose(car[1, 0] / car[0, 0], np.tan(angle), atol=1e-9)
    assert explorer.parts["cone"].get_alpha() == pytest.approx(0.65 * state["light"])
    assert explorer.artists["camera"].get_x() == pytest.approx(state["camera"] - 3.0)


def test_avars_interpolation_switch_redraws_the_timeline():
    explorer = widgets.avars_explorer()
    explorer.controls["interpolation"].value = "linear"
    times, values, _ = explorer.keys["y"]
    line = explorer.artists["y_curve"].get_xydata()
    assert_allclose(line[:, 1], np.interp(line[:, 0], times, values), atol=1e-12)
    explorer.controls["play"].value = 50  # frame 50 at 25 fps
    assert explorer.controls["t"].value == pytest.approx(2.0)
    assert explorer.t == pytest.approx(2.0)


def test_avars_bad_keys_raise_at_construction():
    avars = dict(widgets.avars.DEFAULT_AVARS)
    avars["x"] = ((0, 1, 1), (0, 1, 2), "linear")
    with pytest.raises(ValueError, match=r"times must be strictly increasing; times\[2\]"):
        widgets.avars_explorer(avars=avars)
    with pytest.raises(ValueError, match="missing"):
        widgets.avars_explorer(avars={"x": avars["x"]})


# -- 02 linear ----------------------------------------------------------------------------


def test_linear_time_slider_shows_segment_u_and_point():
    explorer = widgets.linear_explorer()
    times = explorer.times
    values = np.asarray(explorer.line1.values)
    points = np.asarray(explorer.line2.values)
    for t in (0.3, 1.0, 2.7, 3.99):
        explorer.controls["t"].value = t
        index = int(np.searchsorted(times, t, side="right") - 1)
        u = (t - times[index]) / (times[index + 1] - times[index])
        assert f"segment {index}, u = {u:.2f}" in explorer.caption()
        assert f"<b>segment {index}</b>, u = {u:.2f}" in explorer.readout.value
        assert_allclose(
            explorer.artists["point1"].get_xydata()[0], [t, np.interp(t, times, values)]
        )
        expected = [np.interp(t, times, points[:, 0]), np.interp(t, times, points[:, 1])]
        assert_allclose(explorer.artists["point2"].get_xydata()[0], expected)
        assert_allclose(explorer.artists["segment2"].get_xydata(), points[index : index + 2])
        assert "u = (t" in explorer.readout.value


def test_linear_velocity_jumps_at_the_keys():
    explorer = widgets.linear_explorer()
    times, values = explorer.times, np.asarray(explorer.line1.values)
    xy = explorer.vel1.lines[0].get_xydata()
    pieces = np.split(xy, np.flatnonzero(np.isnan(xy[:, 0])))
    slopes = np.diff(values) / np.diff(times)
    assert len(pieces) == times.size - 1
    for piece, slope in zip(pieces, slopes, strict=True):
        piece = piece[np.isfinite(piece[:, 0])]
        assert_allclose(piece[:, 1], slope, atol=1e-9)


# -- 02 hermite ---------------------------------------------------------------------------


def hermite_oracle(explorer) -> CubicHermiteSpline:
    return CubicHermiteSpline(explorer.times, explorer.values, explorer.scale * explorer.tangents)


def assert_hermite_plot_matches(explorer):
    oracle = hermite_oracle(explorer)
    curve = explorer.artists["curve"].get_xydata()
    assert_allclose(curve[:, 1], oracle(curve[:, 0]), atol=1e-10)
    velocity = finite_xy(explorer.vel.lines[0])
    assert_allclose(velocity[:, 1], oracle(velocity[:, 0], 1), atol=1e-8)
    assert_allclose(
        explorer.artists["keys"].get_xydata(), np.column_stack([explorer.times, explorer.values])
    )


def test_hermite_value_tangent_and_scale_sliders():
    explorer = widgets.hermite_explorer()
    explorer.controls["key"].value = 2
    explorer.controls["value"].value = 1.3
    assert explorer.values[2] == pytest.approx(1.3)
    explorer.controls["tangent"].value = -2.0
    assert explorer.tangents[2] == pytest.approx(-2.0)
    explorer.controls["scale"].value = 1.5
    assert_hermite_plot_matches(explorer)
    handles = explorer.artists["handles"].get_xydata()
    n, reach = explorer.times.size, explorer.reach
    assert_allclose(handles[2], [explorer.times[2] + reach, 1.3 + reach * 1.5 * -2.0])
    assert_allclose(handles[n + 2], [explorer.times[2] - reach, 1.3 - reach * 1.5 * -2.0])
    assert explorer.last_error is None


def test_hermite_basis_bars_and_matrix_at_u():
    explorer = widgets.hermite_explorer()
    explorer.controls["segment"].value = 2
    explorer.controls["u"].value = 0.3
    u = 0.3
    basis = np.array(
        [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, -2 * u**3 + 3 * u**2]
    )
    assert_allclose(
        explorer.artists["basis_dots"].get_offsets(), np.column_stack([np.full(4, u), basis])
    )
    times = explorer.times
    t = times[2] + u * (times[3] - times[2])
    value = float(hermite_oracle(explorer)(t))
    bars = explorer.artists["bars"]
    heights = np.array([bar.get_height() for bar in bars])
    bottoms = np.array([bar.get_y() for bar in bars])
    assert heights[:4].sum() == pytest.approx(value)  # the weighted sum is P(u)
    assert heights[4] == pytest.approx(value)
    assert_allclose(bottoms[1:4], np.cumsum(heights[:3]))  # a waterfall
    h = times[3] - times[2]
    assert heights[1] == pytest.approx(h * explorer.tangents[2] * basis[1])
    assert_allclose(explorer.artists["point"].get_xydata()[0], [t, value])
    assert f"= {round(value, 3) + 0.0:.3f}" in explorer.matrix.value


def test_hermite_mouse_drags_a_key():
    explorer = widgets.hermite_explorer()
    ax = explorer.axes["curve"]
    start = (explorer.times[1], explorer.values[1])
    target = (start[0] + 0.2, start[1] - 0.5)
    drag(explorer, ax, start, target)
    tolerance = 2 * pixel_size(ax)
    assert abs(explorer.times[1] - target[0]) <= tolerance[0]
    assert abs(explorer.values[1] - target[1]) <= tolerance[1]
    assert explorer.controls["key"].value == 1
    assert explorer.controls["value"].value == pytest.approx(explorer.values[1], abs=1e-9)
    assert_hermite_plot_matches(explorer)


def test_hermite_mouse_drags_a_tangent_handle():
    explorer = widgets.hermite_explorer()
    ax = explorer.axes["curve"]
    handle = explorer.artists["handles"].get_xydata()[2]  # right handle of key 2
    target = (handle[0], handle[1] + 0.4)
    drag(explorer, ax, handle, target)
    key = np.array([explorer.times[2], explorer.values[2]])
    # the handle now sits where the mouse let go: the tangent is the slope key -> mouse
    slope = (target[1] - key[1]) / (target[0] - key[0])
    pixel = pixel_size(ax)
    assert explorer.tangents[2] == pytest.approx(slope, abs=3 * pixel[1] / explorer.reach)
    assert explorer.controls["tangent"].value == pytest.approx(explorer.tangents[2])
    assert_hermite_plot_matches(explorer)
    assert_allclose(explorer.times, widgets.hermite_explorer().times)  # keys did not move


def test_hermite_dragging_a_key_past_its_neighbour_shows_a_message():
    explorer = widgets.hermite_explorer()
    ax = explorer.axes["curve"]
    before = explorer.times.copy()
    start = (before[1], explorer.values[1])
    drag(explorer, ax, start, (before[2] + 0.3, explorer.values[1]), steps=1)
    assert "key 1 cannot move to t = 2.80: it must stay between key 0 (t = 0.00) and key 2" in (
        explorer.status.value
    )
    assert "key 1 cannot move" in explorer.last_error
    assert_allclose(explorer.times, before)
    # back in range: the message goes away
    drag(explorer, ax, (before[1], explorer.values[1]), (before[1] + 0.1, explorer.values[1]))
    assert explorer.last_error is None


def test_hermite_tangent_drag_at_zero_scale_shows_a_message():
    explorer = widgets.hermite_explorer()
    explorer.controls["scale"].value = 0.0
    ax = explorer.axes["curve"]
    handle = explorer.artists["handles"].get_xydata()[1]
    drag(explorer, ax, handle, (handle[0], handle[1] + 0.5))
    assert "tangent scale is 0" in explorer.status.value


def test_hermite_press_far_from_any_handle_does_nothing():
    explorer = widgets.hermite_explorer()
    ax = explorer.axes["curve"]
    before = (explorer.times.copy(), explorer.values.copy(), explorer.tangents.copy())
    drag(explorer, ax, (0.5, -0.45), (0.9, 1.0))
    for old, new in zip(before, (explorer.times, explorer.values, explorer.tangents), strict=True):
        assert_allclose(old, new)


HERMITE = {}


@settings(max_examples=10)
@given(
    key=st.integers(0, 3),
    value=st.floats(0.0, 1.0),
    tangent=st.floats(0.0, 1.0),
    scale=st.floats(0.0, 1.0),
)
def test_hermite_any_slider_state_plots_the_oracle_curve(key, value, tangent, scale):
    """Any position of the sliders (drawn as fractions of their ranges)."""
    explorer = HERMITE.setdefault("explorer", widgets.hermite_explorer())
    controls = explorer.controls

    def at(name, fraction):
        return controls[name].min + fraction * (controls[name].max - controls[name].min)

    value, tangent = at("value", value), at("tangent", tangent)
    controls["key"].value = key
    controls["value"].value = value
    controls["tangent"].value = tangent
    controls["scale"].value = at("scale", scale)
    assert explorer.last_error is None
    assert explorer.values[key] == pytest.approx(value)
    assert explorer.tangents[key] == pytest.approx(tangent)
    assert_hermite_plot_matches(explorer)


def test_hermite_u_slider_only_blits():
    explorer = widgets.hermite_explorer()
    full = explorer.blitter.full_draws
    for u in np.linspace(0.0, 1.0, 6):
        explorer.controls["u"].value = float(u)
    assert explorer.blitter.full_draws == full


def test_hermite_bad_arguments():
    with pytest.raises(ValueError, match="tangents must have the same shape"):
        widgets.hermite_explorer(tangents=(1.0, 2.0))
    with pytest.raises(ValueError, match="segment must be in 0..2"):
        widgets.hermite_explorer(segment=3)
    with pytest.raises(ValueError, match=r"values must hold one number per key"):
        widgets.hermite_explorer(times=(0, 1), values=((0, 0), (1, 1)), tangents=((0, 0), (1, 1)))


# -- 03 catmull-rom -----------------------------------------------------------------------


def assert_catmull_rom_plot_matches(explorer):
    slopes = catmull_rom_slopes(explorer.times, explorer.values)
    oracle = CubicHermiteSpline(explorer.times, explorer.values, slopes)
    curve = explorer.artists["curve"].get_xydata()
    assert_allclose(curve[:, 1], oracle(curve[:, 0]), atol=1e-10)
    velocity = finite_xy(explorer.vel.lines[0])
    assert_allclose(velocity[:, 1], oracle(velocity[:, 0], 1), atol=1e-8)
    acceleration = finite_xy(explorer.acc.lines[0])
    assert_allclose(acceleration[:, 1], oracle(acceleration[:, 0], 2), atol=1e-6)
    arrows = explorer.artists["outgoing"]
    reach = explorer.reach
    assert_allclose(arrows.get_offsets(), np.column_stack([explorer.times, explorer.values])[:-1])
    assert_allclose(arrows.V, reach * slopes[:-1])
    assert_allclose(explorer.artists["incoming"].V, reach * slopes[1:])


def test_catmull_rom_key_time_slider_makes_times_non_uniform():
    explorer = widgets.catmull_rom_explorer()
    assert not explorer.artists["uniform"].get_visible()
    explorer.controls["time"].value = 2.6
    assert explorer.times[2] == pytest.approx(2.6)
    assert explorer.artists["uniform"].get_visible()
    assert_catmull_rom_plot_matches(explorer)
    explorer.controls["uniform"].click()
    assert_allclose(explorer.times, np.arange(6.0))
    assert explorer.controls["time"].value == pytest.approx(2.0)
    assert_catmull_rom_plot_matches(explorer)


def test_catmull_rom_velocity_continuous_acceleration_jumps():
    explorer = widgets.catmull_rom_explorer()
    for line, continuous in ((explorer.vel.lines[0], True), (explorer.acc.lines[0], False)):
        xy = line.get_xydata()
        gaps = np.flatnonzero(np.isnan(xy[:, 0]))
        left, right = xy[gaps - 1, 1], xy[gaps + 1, 1]
        jumps = np.abs(right - left)
        if continuous:
            assert jumps.max() < 1e-6
        else:
            assert jumps.min() > 0.1


def test_catmull_rom_tension_one_gives_flat_tangents():
    explorer = widgets.catmull_rom_explorer()
    explorer.controls["tension"].value = 1.0
    oracle = CubicHermiteSpline(explorer.times, explorer.values, np.zeros(6))
    curve = explorer.artists["curve"].get_xydata()
    assert_allclose(curve[:, 1], oracle(curve[:, 0]), atol=1e-10)
    assert explorer.artists["reference"].get_visible()


def test_catmull_rom_continuity_makes_velocity_jump_by_the_kb_tangents():
    explorer = widgets.catmull_rom_explorer()
    explorer.controls["continuity"].value = 0.5
    c, times, values = 0.5, explorer.times, explorer.values
    i = 2
    before, after = values[i] - values[i - 1], values[i + 1] - values[i]
    span = times[i + 1] - times[i - 1]
    incoming = ((1 - c) * before + (1 + c) * after) / span
    outgoing = ((1 + c) * before + (1 - c) * after) / span
    xy = explorer.vel.lines[0].get_xydata()
    gap = np.flatnonzero(np.isnan(xy[:, 0]))[i - 1]
    assert xy[gap - 1, 1] == pytest.approx(incoming, abs=1e-6)
    assert xy[gap + 1, 1] == pytest.approx(outgoing, abs=1e-6)


def test_catmull_rom_mouse_drag_and_bad_time():
    explorer = widgets.catmull_rom_explorer()
    ax = explorer.axes["curve"]
    drag(explorer, ax, (explorer.times[3], explorer.values[3]), (3.3, 1.5))
    tolerance = 2 * pixel_size(ax)
    assert abs(explorer.times[3] - 3.3) <= tolerance[0]
    assert abs(explorer.values[3] - 1.5) <= tolerance[1]
    assert explorer.controls["key"].value == 3
    assert_catmull_rom_plot_matches(explorer)
    before = explorer.times.copy()
    explorer.controls["time"].value = 4.5  # past key 4
    assert "its time = 4.5: key 3 cannot move to t = 4.50: it must stay between key 2" in (
        explorer.status.value
    )
    assert explorer.controls["time"].value == explorer.times[3]
    assert_allclose(explorer.times, before)


# -- 04 polynomial ------------------------------------------------------------------------


def test_polynomial_count_and_spacing():
    explorer = widgets.polynomial_explorer()
    for count in (3, 9, 13):
        explorer.controls["count"].value = count
        keys = np.linspace(-1.0, 1.0, count)
        oracle = BarycentricInterpolator(keys, 1.0 / (1.0 + 25.0 * keys**2))
        curve = explorer.artists["curve"].get_xydata()
        assert_allclose(curve[:, 1], oracle(curve[:, 0]), atol=1e-9)
        assert_allclose(explorer.artists["keys"].get_xdata(), keys)
        error = np.max(np.abs(oracle(curve[:, 0]) - 1.0 / (1.0 + 25.0 * curve[:, 0] ** 2)))
        assert f"max |P(x) - f(x)| = {error:.3f}" in explorer.readout.value
    explorer.controls["spacing"].value = "chebyshev"
    keys = np.sort(np.cos(np.arange(13) * np.pi / 12))  # Chebyshev extreme points
    assert_allclose(explorer.artists["keys"].get_xdata(), keys, atol=1e-12)
    oracle = BarycentricInterpolator(keys, 1.0 / (1.0 + 25.0 * keys**2))
    curve = explorer.artists["curve"].get_xydata()
    assert_allclose(curve[:, 1], oracle(curve[:, 0]), atol=1e-9)
    assert np.max(np.abs(curve[:, 1])) < 1.1  # Chebyshev keys tame Runge


def test_polynomial_keys_slider_only_blits():
    explorer = widgets.polynomial_explorer(count=5)
    full = explorer.blitter.full_draws
    for count in range(2, 16):
        explorer.controls["count"].value = count
    assert explorer.blitter.full_draws == full  # fixed limits: the swings leave the frame
    assert np.max(explorer.artists["curve"].get_ydata()) > explorer.axes["curve"].get_ylim()[1]


# -- 04 bezier ----------------------------------------------------------------------------


def bezier_oracle(points) -> BPoly:
    points = np.asarray(points, float)
    return BPoly(points[:, None, :], [0.0, 1.0])


def test_bezier_de_casteljau_levels_at_u():
    explorer = widgets.bezier_explorer()
    explorer.controls["u"].value = 0.7
    u, level = 0.7, np.asarray(explorer.points)
    for line in explorer.artists["levels"]:
        assert_allclose(line.get_xydata(), level, atol=1e-12)
        level = (1 - u) * level[:-1] + u * level[1:]
    point = explorer.artists["point"].get_xydata()[0]
    assert_allclose(point, level[0], atol=1e-12)
    assert_allclose(point, bezier_oracle(explorer.points)(u), atol=1e-12)
    velocity = explorer.vel.lines[1].get_xydata()
    assert_allclose(
        velocity[:, 1], bezier_oracle(explorer.points).derivative()(velocity[:, 0])[:, 1], atol=1e-9
    )


def test_bezier_mouse_drags_a_control_point():
    explorer = widgets.bezier_explorer()
    ax = explorer.axes["curve"]
    start = explorer.points[2].copy()
    drag(explorer, ax, start, start + (0.3, -0.6))
    tolerance = 2 * pixel_size(ax)
    assert np.all(np.abs(explorer.points[2] - (start + (0.3, -0.6))) <= tolerance)
    curve = explorer.artists["curve"].get_xydata()
    assert_allclose(
        curve, bezier_oracle(explorer.points)(np.linspace(0, 1, curve.shape[0])), atol=1e-10
    )
    assert_allclose(explorer.artists["levels"][0].get_xydata(), explorer.points)


# -- 04 b-spline --------------------------------------------------------------------------


def assert_bspline_plot_matches(explorer, knots):
    oracle = ScipyBSpline(knots, explorer.points, explorer.degree)
    curve = explorer.artists["curve"].get_xydata()
    u = finite_xy(explorer.vel.lines[0])[:, 0]
    assert_allclose(curve, oracle(u), atol=1e-10)
    assert_allclose(finite_xy(explorer.vel.lines[1])[:, 1], oracle.derivative()(u)[:, 1], atol=1e-7)
    basis = ScipyBSpline.design_matrix(u, knots, explorer.degree).toarray()
    for i, line in enumerate(explorer.artists["basis"]):
        assert_allclose(finite_xy(line)[:, 1], basis[:, i], atol=1e-10)


def test_bspline_degree_and_moved_knot():
    explorer = widgets.bspline_explorer()
    count = explorer.points.shape[0]
    for degree in (1, 2, 4):
        explorer.controls["degree"].value = degree
        assert_bspline_plot_matches(explorer, clamped_knots(count, degree))
    explorer.controls["degree"].value = 3
    explorer.controls["mode"].value = "moved"
    explorer.controls["knot"].value = 0.6
    knots = clamped_knots(count, 3)
    knots[5] = 0.6  # the middle inner knot of [0,0,0,0,.25,.5,.75,1,1,1,1]
    assert_allclose(explorer.curve.knots, knots)
    assert_bspline_plot_matches(explorer, knots)
    assert_allclose(explorer.artists["moved_knot"].get_xydata(), [[0.6, 0.0]])
    assert "<b" in explorer.readout.value


def test_bspline_double_knot_makes_acceleration_jump():
    explorer = widgets.bspline_explorer()
    explorer.controls["mode"].value = "moved"
    explorer.controls["knot"].value = 0.75  # onto its neighbour: a double knot
    assert explorer.last_error is None
    assert "u = 0.75: C1" in explorer.readout.value
    xy = explorer.acc.lines[1].get_xydata()
    gaps = np.flatnonzero(np.isnan(xy[:, 0]))
    at = gaps[np.argmin(np.abs(xy[gaps - 1, 0] - 0.75))]
    assert abs(xy[at + 1, 1] - xy[at - 1, 1]) > 1.0


def test_bspline_bad_knot_shows_a_message_and_keeps_the_curve():
    explorer = widgets.bspline_explorer()
    explorer.controls["mode"].value = "moved"
    before = np.array(explorer.curve.knots)
    explorer.controls["knot"].value = 0.9  # past the next knot 0.75
    assert "the inner knot must stay between its neighbours 0.25 and 0.75" in (
        explorer.status.value
    )
    assert explorer.controls["knot"].value == explorer.knot_value == 0.5
    assert_allclose(explorer.curve.knots, before)


def test_bspline_mouse_drags_a_control_point():
    explorer = widgets.bspline_explorer()
    ax = explorer.axes["curve"]
    start = explorer.points[4].copy()
    drag(explorer, ax, start, start + (0.4, 0.8))
    assert np.all(np.abs(explorer.points[4] - (start + (0.4, 0.8))) <= 2 * pixel_size(ax))
    assert_bspline_plot_matches(explorer, clamped_knots(explorer.points.shape[0], 3))


# -- 04 local versus global ---------------------------------------------------------------


def test_local_global_shading_shows_where_each_curve_changed():
    explorer = widgets.local_global_explorer(value=None)
    assert not explorer.artists["catmull-rom_band"].get_visible()
    explorer.controls["value"].value = 2.5
    times, values = explorer.times, explorer.values
    assert values[4] == pytest.approx(2.5)
    oracle = CubicHermiteSpline(times, values, catmull_rom_slopes(times, values))
    curve = explorer.artists["catmull-rom_curve"].get_xydata()
    assert_allclose(curve[:, 1], oracle(curve[:, 0]), atol=1e-10)
    step = times[-1] / 359
    band = explorer.artists["catmull-rom_band"]
    assert band.get_x() == pytest.approx(times[2], abs=step)  # two keys before ...
    assert band.get_x() + band.get_width() == pytest.approx(times[6], abs=step)  # ... and after
    poly = explorer.artists["polynomial_curve"].get_xydata()
    assert_allclose(poly[:, 1], BarycentricInterpolator(times, values)(poly[:, 0]), atol=1e-9)
    assert explorer.changes["polynomial"] == "changed: everywhere"
    assert explorer.changes["bezier"] == "changed: everywhere"
    assert explorer.changes["catmull-rom"] == "changed: 2.0 < t < 6.0"
    control = np.column_stack([times, values])
    bezier = explorer.artists["bezier_curve"].get_xydata()
    assert_allclose(bezier, bezier_oracle(control)(np.linspace(0, 1, bezier.shape[0])), atol=1e-10)
    # the cubic B-spline changes only on the support of N_4: knots[4] < u < knots[8]
    knots = clamped_knots(times.size, 3)
    spline = ScipyBSpline(knots, control, 3)
    band = explorer.artists["bspline_band"]
    x0, x1 = spline([knots[4], knots[8]])[:, 0]
    assert band.get_x() == pytest.approx(x0, abs=0.05)
    assert band.get_x() + band.get_width() == pytest.approx(x1, abs=0.05)
    explorer.controls["reset"].click()
    assert not explorer.artists["bspline_band"].get_visible()


# -- static picture and benchmark -----------------------------------------------------------


def test_snapshot_draws_the_captions_only_into_the_picture():
    explorer = widgets.linear_explorer(t=2.7)
    label = explorer.artists["label"]
    assert not label.get_visible()
    shown = []
    explorer.figure.canvas.mpl_connect(
        "draw_event", lambda event: shown.append((label.get_visible(), label.get_text()))
    )
    explorer.snapshot_png()
    assert shown == [(True, "t = 2.70: segment 2, u = 0.40")]
    assert not label.get_visible()  # the live canvas stays free of slow text


def test_a_browser_view_makes_every_frame_go_out():
    explorer = widgets.bezier_explorer()
    sent = []
    canvas = explorer.figure.canvas
    canvas.send = lambda message, buffers=None: sent.append((message["type"], buffers))
    explorer.controls["u"].value = 0.5
    assert sent == []  # no front-end yet: render only
    canvas._on_frame_message(canvas, {"type": "ready"}, [])
    assert [kind for kind, _ in sent] == ["frame"]  # the new view gets the picture at once
    explorer.controls["u"].value = 0.6
    assert [kind for kind, _ in sent] == ["frame", "frame"] and len(sent[1][1][0]) > 0


def test_bench_explorers_quick_run_gives_a_row_per_case():
    from benchmarks import bench_explorers
    from benchmarks._harness import Latency

    rows = bench_explorers.run(quick=True)
    assert len(rows) == 12
    assert all(isinstance(row, Latency) and row.median_ms > 0 for row in rows)
