"""The 2D explorers of lessons 01-04 at their edges, without a browser: drags past the plot
edge, refused edits, Play after a scrub, the local-versus-global readout, readable numbers.

Mouse events are matplotlib ``MouseEvent`` s sent through ``figure.canvas.callbacks.process``
at pixel positions; controls get values the way the page sends them (a comm message handled by
the widget) and what goes back to the page is recorded. The expected positions are computed
here from the axes' transforms and bounding boxes, never read from the explorer's own numbers.
"""

from __future__ import annotations

import html
import math
import re

import ipywidgets
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from matplotlib.backend_bases import MouseEvent
from numpy.testing import assert_allclose
from scipy.interpolate import CubicHermiteSpline

from kfanim import widgets
from kfanim.widgets._base import same_state
from kfanim.widgets._drag import EDGE_GROWTH
from kfanim.widgets._layout import factor, signed_sum

EXPLORERS_2D = [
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


def send(explorer, kind: str, px, py, button=1) -> None:
    """One mouse event at display pixel (px, py); None for a pointer outside the figure."""
    event = MouseEvent(kind, explorer.figure.canvas, px, py, button=button)
    explorer.figure.canvas.callbacks.process(kind, event)


def key_points(explorer) -> np.ndarray:
    return np.column_stack([explorer.times, explorer.values])


def control_points(explorer) -> np.ndarray:
    return explorer.points


# the explorers whose handles a mouse drags in the "curve" axes: (factory, handle points)
DRAGGED = {
    "hermite": (widgets.hermite_explorer, key_points),
    "catmull_rom": (widgets.catmull_rom_explorer, key_points),
    "bezier": (widgets.bezier_explorer, control_points),
    "bspline": (widgets.bspline_explorer, control_points),
}


def catmull_rom_slopes(times, values) -> np.ndarray:
    """The lesson's finite differences, written out here as the oracle."""
    slopes = np.empty_like(values)
    slopes[1:-1] = (values[2:] - values[:-2]) / (times[2:] - times[:-2])
    slopes[0] = (values[1] - values[0]) / (times[1] - times[0])
    slopes[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
    return slopes


def pixel_of(ax, point) -> np.ndarray:
    return ax.transData.transform(np.asarray(point, dtype=float))


def held_inside(ax, pixel) -> np.ndarray:
    """The pixel moved into the axes' box (where a handle dragged past the edge stays)."""
    box = ax.bbox
    return np.array([np.clip(pixel[0], box.x0, box.x1), np.clip(pixel[1], box.y0, box.y1)])


class RecordingComm:
    """Stands in for a widget's comm: keeps every message the kernel sends to the page."""

    kernel = True
    comm_id = "recording"

    def __init__(self) -> None:
        self.sent: list[dict] = []

    def on_msg(self, callback) -> None:
        pass

    def send(self, data=None, metadata=None, buffers=None) -> None:
        self.sent.append(data)

    def shown(self, key: str = "value"):
        """What the page shows after the messages so far (the last one sent wins)."""
        values = [m["state"][key] for m in self.sent if key in m.get("state", {})]
        return values[-1] if values else None


def record_controls(explorer) -> dict[str, RecordingComm]:
    comms = {}
    for name, control in explorer._state_controls().items():
        comms[name] = control.comm = RecordingComm()
    return comms


def from_page(control, value) -> None:
    """The page sets ``control`` to ``value`` (as the browser does: a comm message; a choice
    sends the index of its option, None for no choice)."""
    state = {"value": value}
    if isinstance(control, ipywidgets.Dropdown | ipywidgets.ToggleButtons):
        values = [o[1] if isinstance(o, tuple) else o for o in control.options]
        state = {"index": None if value is None else values.index(value)}
    message = {"method": "update", "state": state, "buffer_paths": []}
    control._handle_msg({"content": {"data": message}, "buffers": []})


RAW_FLOAT = re.compile(r"\d\.\d{5,}")  # a float repr: more than 4 decimals
PLUS_MINUS = re.compile(r"[+\-\u2212]\s*[\-\u2212]\s*\d")  # "+ -0.233", "1.0 - -0.5"


def shown_texts(root) -> list[str]:
    """The text of every HTML readout and message line under ``root`` (tags stripped)."""
    texts, stack = [], [root]
    while stack:
        item = stack.pop()
        if isinstance(item, ipywidgets.HTML | ipywidgets.HTMLMath | ipywidgets.Label):
            text = html.unescape(re.sub(r"<[^>]+>", " ", item.value or ""))
            texts.append(re.sub(r"\s+", " ", text))
        stack.extend(getattr(item, "children", ()) or ())
    return texts


def unreadable(explorer) -> list[str]:
    return [t for t in shown_texts(explorer.view) if RAW_FLOAT.search(t) or PLUS_MINUS.search(t)]


# -- 1. a dragged handle stays under the pointer, and at the edge past it ----------------------


def data_range(ax) -> np.ndarray:
    """The x and y ranges of the data drawn in ``ax``: lines (curves, keys) and arrows."""
    xy = [
        np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)
        for line in ax.lines
        if line.get_visible() and line.get_transform() == ax.transData and len(line.get_xdata())
    ]
    for arrows in ax.collections:  # tangent arrows (quiver, in data units): their tips too
        if hasattr(arrows, "U") and arrows.get_visible():
            base = np.asarray(arrows.get_offsets(), dtype=float).reshape(-1, 2)
            tips = base + np.column_stack([np.ravel(arrows.U), np.ravel(arrows.V)])
            xy += [base, tips]
    points = np.concatenate(xy) if xy else np.zeros((1, 2))
    points = points[np.isfinite(points).all(axis=1)]
    return np.ptp(points, axis=0)


pointer_step = st.one_of(
    st.none(),  # the pointer left the figure (matplotlib gives x = y = None)
    st.tuples(st.floats(-3.0, 4.0), st.floats(-3.0, 4.0)),  # in units of the axes' box
    st.tuples(st.floats(-0.05, 1.05), st.floats(-0.05, 1.05)),  # near and inside the box
)


@pytest.mark.parametrize("name", sorted(DRAGGED))
@settings(max_examples=8)
@given(
    data=st.data(),
    offset=st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)),
    path=st.lists(pointer_step, min_size=1, max_size=12),
)
def test_a_dragged_handle_follows_the_pointer_and_never_runs_away(name, data, offset, path):
    factory, handles = DRAGGED[name]
    explorer = factory()
    ax = explorer.axes["curve"]
    index = data.draw(st.integers(0, handles(explorer).shape[0] - 1), label="handle")
    press = pixel_of(ax, handles(explorer)[index]) + np.asarray(offset)
    send(explorer, "button_press_event", *press)
    if explorer._mouse.drag is None or explorer._mouse.drag[1] != index:
        return  # another handle was nearer to the press: not this drag
    grab = pixel_of(ax, handles(explorer)[index]) - press
    limits = (ax.get_xlim(), ax.get_ylim())
    box = ax.bbox.frozen()
    for step in path:
        before = handles(explorer)[index].copy()
        if step is None:
            send(explorer, "motion_notify_event", None, None, button=None)
            assert_allclose(handles(explorer)[index], before)
            continue
        pointer = np.array([box.x0 + step[0] * box.width, box.y0 + step[1] * box.height])
        send(explorer, "motion_notify_event", *pointer, button=None)
        point = handles(explorer)[index]
        assert np.all(np.isfinite(point))
        assert (ax.get_xlim(), ax.get_ylim()) == limits  # the mapping did not change under it
        if np.array_equal(point, before) and explorer.last_error is not None:
            assert "cannot move" in explorer.last_error  # refused (past a neighbour key)
            continue
        wanted = held_inside(ax, pointer + grab)
        assert np.hypot(*(pixel_of(ax, point) - wanted)) <= 1.5
    last = handles(explorer)[index].copy()
    send(explorer, "button_release_event", *press)
    assert explorer._mouse.drag is None
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert np.all(np.isfinite([x0, x1, y0, y1]))
    assert x0 <= last[0] <= x1 and y0 <= last[1] <= y1  # visible after the refit
    spans = np.array([x1 - x0, y1 - y0]) / np.ptp(np.array(limits), axis=1)
    # grown by a bounded rule, not run away: at most 4 times the view before the drag, or, when
    # the curve itself got that tall (a key close in time to its neighbour gives a steep
    # Catmull-Rom tangent and a big swing), the curve's own range with fit_limits' room
    # (fit_limits: the data's span plus margin + headroom on each side, after EDGE_GROWTH)
    tall = 1.0 + EDGE_GROWTH + data_range(ax) * 2.1 / np.ptp(np.array(limits), axis=1)
    assert np.all((spans < 4.0) | (spans <= tall)), (spans, tall)
    assert not unreadable(explorer)
    # the state after the release is sane: the next drag picks the handle and it follows
    start = pixel_of(ax, last)
    send(explorer, "button_press_event", *start)
    assert explorer._mouse.drag is not None
    target = held_inside(ax, start + (4.0, -3.0))
    send(explorer, "motion_notify_event", *target, button=None)
    moved = handles(explorer)[explorer._mouse.drag[1]]
    if explorer.last_error is None:
        assert np.hypot(*(pixel_of(ax, moved) - held_inside(ax, target))) <= 1.5
    send(explorer, "button_release_event", *target)


@pytest.mark.parametrize("direction", [1, -1], ids=["top", "bottom"])
@pytest.mark.parametrize(
    "name, index", [("hermite", 1), ("catmull_rom", 2), ("bezier", 2), ("bspline", 2)]
)
def test_the_issues_drag_past_the_edge_holds_the_handle_at_the_edge(name, index, direction):
    """The drag of the issue: 10 px past the top (bottom) of the axes, 30 mouse moves. The
    handle used to fly off (a Catmull-Rom key to 547899, a Bezier point to -17525); it stays
    at the edge, and the release grows that side by EDGE_GROWTH of the view."""
    factory, handles = DRAGGED[name]
    explorer = factory()
    ax = explorer.axes["curve"]
    start = pixel_of(ax, handles(explorer)[index])
    (low, high) = ax.get_ylim()
    edge = ax.bbox.y1 if direction > 0 else ax.bbox.y0
    send(explorer, "button_press_event", *start)
    for k in range(1, 31):
        y = start[1] + (edge + 10.0 * direction - start[1]) * min(1.0, k / 10)
        send(explorer, "motion_notify_event", start[0], y, button=None)
    assert ax.get_ylim() == (low, high)
    value = handles(explorer)[index][1]
    assert value == pytest.approx(high if direction > 0 else low, abs=1e-9 * (high - low))
    send(explorer, "button_release_event", start[0], edge + 10.0 * direction)
    new_low, new_high = ax.get_ylim()
    span = high - low
    if direction > 0:
        assert new_high == pytest.approx(high + EDGE_GROWTH * span)
        assert new_low <= low
    else:
        assert new_low == pytest.approx(low - EDGE_GROWTH * span)
        assert new_high >= high
    assert explorer.last_error is None


def test_a_press_without_the_last_release_ends_the_old_drag_first():
    explorer = widgets.bezier_explorer()
    ax = explorer.axes["curve"]
    start = pixel_of(ax, explorer.points[1])
    send(explorer, "button_press_event", *start)
    send(explorer, "motion_notify_event", start[0], ax.bbox.y1 + 50, button=None)  # at the top
    limits = ax.get_ylim()
    other = pixel_of(ax, explorer.points[3])
    send(explorer, "button_press_event", *other)  # the release of the first drag never came
    assert ax.get_ylim()[1] > limits[1]  # the first drag ended: its side grew
    assert explorer._mouse.drag[1] == 3  # picked where the student saw it
    shown = pixel_of(ax, explorer.points[3])
    send(explorer, "motion_notify_event", *(other + (5.0, 4.0)), button=None)
    assert_allclose(pixel_of(ax, explorer.points[3]), shown + (5.0, 4.0), atol=1.0)  # no jump
    send(explorer, "button_release_event", *other)


def test_the_limits_of_other_panels_still_fit_during_a_drag():
    """Only the dragged axes are frozen: the velocity panel under it follows the new curve."""
    explorer = widgets.hermite_explorer()
    ax, vel = explorer.axes["curve"], explorer.axes["velocity"]
    start = pixel_of(ax, (explorer.times[1], explorer.values[1]))
    send(explorer, "button_press_event", *start)
    send(explorer, "motion_notify_event", start[0], ax.bbox.y1, button=None)
    low, high = vel.get_ylim()
    velocity = np.concatenate([line.get_ydata() for line in explorer.vel.lines])
    velocity = velocity[np.isfinite(velocity)]
    assert low <= velocity.min() and velocity.max() <= high
    assert vel.get_xlim() == ax.get_xlim()  # shared time axis: frozen with the dragged one
    send(explorer, "button_release_event", start[0], ax.bbox.y1)


# -- 2. after a refused edit every control shows the state ------------------------------------


def refusable_controls(explorer) -> list[tuple[str, object]]:
    """``(name, refused value)`` for every control: NaN for a number, None for a choice."""
    out = []
    for name, control in explorer._state_controls().items():
        if isinstance(control, ipywidgets.FloatSlider | ipywidgets.FloatText):
            out.append((name, math.nan))
        elif isinstance(control, ipywidgets.Dropdown | ipywidgets.ToggleButtons):
            out.append((name, None))
    return out


@pytest.mark.parametrize("factory", EXPLORERS_2D, ids=lambda f: f.__name__)
def test_every_refused_control_value_is_written_back_from_the_state(factory):
    explorer = factory()
    cases = refusable_controls(explorer)
    assert cases
    for name, refused in cases:
        comms = record_controls(explorer)
        shown = {n: c.value for n, c in explorer._state_controls().items()}
        state = explorer.state_snapshot()["attributes"]
        from_page(explorer.controls[name], refused)
        assert explorer.last_error and explorer.controls[name].description in explorer.last_error
        assert "kfanim-error" in explorer.status.value
        for other, control in explorer._state_controls().items():
            assert control.value == shown[other], (name, other)
            if isinstance(control, ipywidgets.Dropdown | ipywidgets.ToggleButtons):
                assert comms[other].shown("index") == control.index, (name, other)  # the page
            else:
                assert comms[other].shown() == control.value, (name, other)  # the page too
        after = explorer.state_snapshot()["attributes"]
        assert same_state(after, state)
        explorer.clear_message()


@settings(max_examples=12)
@given(key=st.integers(1, 4), time=st.floats(0.0, 5.0))
@example(key=2, time=4.74)
def test_catmull_rom_time_refused_past_a_neighbour_leaves_the_slider_at_the_key(key, time):
    explorer = widgets.catmull_rom_explorer()
    explorer.controls["key"].value = key
    comms = record_controls(explorer)
    times = explorer.times.copy()
    from_page(explorer.controls["time"], time)
    slider = explorer.controls["time"]
    if not times[key - 1] < time < times[key + 1]:
        assert f"key {key} cannot move to t = " in explorer.last_error
        assert "it must stay between" in explorer.last_error
    if explorer.last_error is None:
        assert explorer.times[key] == time
    else:  # past a neighbour, or a step too short for the core (t = 1e-308)
        assert f"key {key} cannot move to t = " in explorer.last_error
        assert_allclose(explorer.times, times)
    assert slider.value == explorer.times[key]
    assert comms["time"].shown() == explorer.times[key]


@settings(max_examples=12)
@given(value=st.floats(0.0, 1.0))
@example(value=0.10)
def test_bspline_knot_refused_past_a_neighbour_leaves_the_slider_at_the_knot(value):
    explorer = widgets.bspline_explorer()
    explorer.controls["mode"].value = "moved"
    from_page(explorer.controls["knot"], 0.25)  # a double knot: allowed
    comms = record_controls(explorer)
    index = explorer.moved_index()
    from_page(explorer.controls["knot"], value)
    knots = np.asarray(explorer.curve.knots)
    if knots[index - 1] <= value <= knots[index + 1]:
        assert explorer.last_error is None and knots[index] == value
    else:
        assert "the inner knot must stay between its neighbours" in explorer.last_error
        assert knots[index] == 0.25
    assert explorer.controls["knot"].value == explorer.knot_value == knots[index]
    assert comms["knot"].shown() == knots[index]


def test_a_refused_mouse_drag_leaves_the_key_controls_at_the_key():
    explorer = widgets.hermite_explorer()
    ax = explorer.axes["curve"]
    start = pixel_of(ax, (explorer.times[1], explorer.values[1]))
    send(explorer, "button_press_event", *start)
    past = pixel_of(ax, (explorer.times[2] + 0.3, explorer.values[1] + 0.2))
    send(explorer, "motion_notify_event", *past, button=None)
    send(explorer, "button_release_event", *past)
    assert "key 1 cannot move" in explorer.last_error
    assert explorer.controls["key"].value == 1
    assert explorer.controls["value"].value == explorer.values[1] == 1.6


# -- 3. Play continues from the time slider ----------------------------------------------------


def test_avars_play_continues_from_the_scrubbed_time():
    explorer = widgets.avars_explorer(t=0.0)
    play, time = explorer.controls["play"], explorer.controls["t"]
    from_page(time, 3.0)  # scrub to 3.00 s
    assert play.value == 75  # frame of 3.00 s at 25 fps: Play counts on from here
    from_page(play, play.value + 1)  # Play's next tick
    assert explorer.t == pytest.approx(3.04) and time.value == pytest.approx(3.04)
    from_page(play, play.value + 1)
    assert explorer.t == pytest.approx(3.08)
    # pause, scrub back, play again: no jump back to Play's own old time
    from_page(time, 1.0)
    assert play.value == 25
    from_page(play, play.value + 1)
    assert explorer.t == pytest.approx(1.04)
    assert explorer.snapshot(explorer.t) == explorer.snapshot(1.04)


def test_avars_play_at_the_end_and_a_refused_time_keep_play_at_the_slider():
    explorer = widgets.avars_explorer()
    play, time = explorer.controls["play"], explorer.controls["t"]
    from_page(time, explorer.end)
    assert play.value == play.max
    from_page(time, math.nan)  # refused
    assert time.value == explorer.end and play.value == play.max
    assert "time t (s) = nan" in explorer.last_error


# -- 4. local versus global: the readout compares with the state before this key's edit -------


def test_local_global_choosing_a_key_reports_no_move_from_another_key():
    explorer = widgets.local_global_explorer()  # key 4 moved to 2.2
    assert "key 4 moved from 1.00 to 2.20" in explorer.readout.value
    explorer.controls["key"].value = 2
    text = html.unescape(explorer.readout.value)
    assert "key 2 at 0.90, not moved: no curve changed" in text
    assert "changed:" not in text
    assert set(explorer.changes.values()) == {"unchanged"}
    for name in explorer.NAMES:
        assert not explorer.artists[f"{name}_band"].get_visible()
    # the dashed "before" curves are the curves now (key 4 at 2.2)
    old = explorer.artists["catmull-rom_old"].get_xydata()
    assert_allclose(old, explorer.artists["catmull-rom_curve"].get_xydata())
    # moving key 2 now reports key 2's move and only the change it made
    before = explorer.values.copy()
    explorer.controls["value"].value = 0.4
    text = html.unescape(explorer.readout.value)
    assert text.count("key 2 moved from 0.90 to 0.40") == 1
    after = explorer.values
    times = explorer.times
    grid = explorer.artists["catmull-rom_curve"].get_xdata()
    old_cr, new_cr = (
        CubicHermiteSpline(times, v, catmull_rom_slopes(times, v))(grid) for v in (before, after)
    )
    changed = grid[np.abs(new_cr - old_cr) > 1e-9]
    band = explorer.artists["catmull-rom_band"]
    step = grid[1] - grid[0]
    assert band.get_x() == pytest.approx(changed.min(), abs=step)
    assert band.get_x() + band.get_width() == pytest.approx(changed.max(), abs=step)
    assert changed.min() < times[1] and changed.max() > times[3]  # key 2 +- two keys
    assert "Catmull-Rom changed: 0.0 < t < 4.0" in text


@settings(max_examples=12)
@given(key=st.integers(0, 8), value=st.floats(0.0, 2.7))
@example(key=4, value=0.27)
def test_local_global_limits_hold_every_curve_and_key_drawn(key, value):
    explorer = widgets.local_global_explorer()
    explorer.controls["key"].value = key
    explorer.controls["value"].value = value
    for ax in [*explorer.axes["curves"], *explorer.axes["velocities"]]:
        low, high = ax.get_ylim()
        for line in ax.get_lines():
            if not line.get_visible() or line.get_transform() != ax.transData:
                continue
            y = np.asarray(line.get_ydata(), dtype=float)
            y = y[np.isfinite(y)]
            if y.size == 0:
                continue
            assert low <= y.min() and y.max() <= high, (ax.get_title(loc="left"), line)
            if line.get_marker() not in (None, "None", ""):  # a marker is not cut at the edge
                radius = line.get_markersize() / 2 * ax.figure.dpi / 72
                pixels = ax.transData.transform(np.column_stack([np.zeros(y.size), y]))[:, 1]
                assert pixels.min() - ax.bbox.y0 >= radius - 0.5
                assert ax.bbox.y1 - pixels.max() >= radius - 0.5


# -- 5. numbers for reading ----------------------------------------------------------------------


def test_signed_sum_and_factor_write_signs_for_reading():
    assert signed_sum([0.055, -0.019, 0.162, -0.653]) == "0.055 - 0.019 + 0.162 - 0.653"
    assert signed_sum([-0.5, 0.25], 2) == "-0.50 + 0.25"
    assert signed_sum([1.0, -0.0001]) == "1.000 + 0.000"  # never "- 0.000" or "-0.000"
    assert factor(-0.5, 2) == "(-0.50)" and factor(0.5, 2) == "0.50" and factor(-1e-9) == "0.000"
    assert PLUS_MINUS.search("1.0 + -0.233") and not PLUS_MINUS.search("1.0 - (-0.233)")
    assert RAW_FLOAT.search("t = 3.9104970414201183") and not RAW_FLOAT.search("t = 3.9105")


def control_steps(explorer):
    """A strategy of ``(control name, value)`` within each control's range."""
    steps = []
    for name, control in explorer._state_controls().items():
        if isinstance(control, ipywidgets.FloatSlider):
            steps.append(st.tuples(st.just(name), st.floats(control.min, control.max)))
        elif isinstance(control, ipywidgets.IntSlider | ipywidgets.Play):
            steps.append(st.tuples(st.just(name), st.integers(control.min, control.max)))
        elif isinstance(control, ipywidgets.Dropdown | ipywidgets.ToggleButtons):
            values = [o[1] if isinstance(o, tuple) else o for o in control.options]
            steps.append(st.tuples(st.just(name), st.sampled_from(values)))
    return st.one_of(steps)


@pytest.mark.parametrize("factory", EXPLORERS_2D, ids=lambda f: f.__name__)
@settings(max_examples=6)
@given(data=st.data())
def test_readouts_print_numbers_for_reading_in_any_state(factory, data):
    """Random control values (refused ones too: their messages are readouts) never show a
    float repr (3.9104970414201183) or a doubled sign ("+ -0.233")."""
    explorer = factory()
    for name, value in data.draw(st.lists(control_steps(explorer), min_size=1, max_size=8)):
        from_page(explorer.controls[name], value)
        assert not unreadable(explorer), (name, value)


# -- the limit helpers the fixes rest on ----------------------------------------------------------


def test_fit_limits_leave_frozen_axes_and_the_axes_sharing_them_alone():
    from kfanim import plot

    fig = plot.new_figure((4.0, 3.0), dpi=80)
    top = fig.add_subplot(2, 1, 1)
    below = fig.add_subplot(2, 1, 2, sharex=top)
    plot.set_limits(top, x=[0.0, 1.0], y=[0.0, 1.0])
    plot.set_limits(below, y=[0.0, 1.0])
    limits = (top.get_xlim(), top.get_ylim())
    plot.freeze_limits(top)
    assert not plot.fit_limits(top, x=[-5.0, 5.0], y=[-5.0, 5.0])
    plot.set_limits(top, x=[-5.0, 5.0], y=[-5.0, 5.0])
    assert (top.get_xlim(), top.get_ylim()) == limits
    assert plot.fit_limits(below, x=[-5.0, 5.0], y=[-5.0, 5.0])  # its y is its own
    assert below.get_ylim()[1] > 5.0 and top.get_xlim() == limits[0]  # the shared x is not
    plot.freeze_limits(top, False)
    assert plot.fit_limits(top, y=[-5.0, 5.0])


def test_fit_limits_make_room_for_data_at_an_edge():
    from kfanim import plot

    fig = plot.new_figure((4.0, 3.0), dpi=80)
    ax = fig.add_subplot()
    ax.set_ylim(0.0, 1.0)
    ax._kfanim_fitted = True
    assert not plot.fit_limits(ax, y=[0.2, 0.9])  # inside, away from the edges
    assert plot.fit_limits(ax, y=[0.2, 0.99])  # a marker at 0.99 would be cut at the top
    low, high = ax.get_ylim()
    assert low == 0.0 and high >= 0.99 + 0.06


# -- controls moved in the page ---------------------------------------------------------------
def _from_page(widget, value) -> None:
    """What ipywidgets does with a value the page sent: set it under the property lock."""
    widget.set_state({"value": value})


def test_a_slider_value_sent_back_rounded_by_the_page_is_not_an_edit():
    """The kernel shows a dragged key's time (2.1396) on a 0.01-step slider; the page rounds it
    and sends 2.14 back: the key stays where the drag put it, and a real step still counts."""
    from kfanim import widgets as kw

    explorer = kw.catmull_rom_explorer()
    key, slider = explorer.key, explorer.controls["time"]
    shown = float(explorer.times[key]) + 0.0004  # where a drag left the key
    explorer._move_key(key, shown, float(explorer.values[key]))
    explorer._show_key()  # as a drag does: the slider shows the key's time
    assert explorer.times[key] == pytest.approx(shown) and slider.value == pytest.approx(shown)
    _from_page(slider, round(shown, 2))  # the echo
    assert explorer.times[key] == pytest.approx(shown)
    _from_page(slider, round(shown, 2) + slider.step)  # a student's step
    assert explorer.times[key] == pytest.approx(round(shown, 2) + slider.step)
