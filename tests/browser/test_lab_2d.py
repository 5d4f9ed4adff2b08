"""The 2D explorers of lessons 01, 03 and 04 in a real JupyterLab and chromium, used as a student
uses them: the keyboard on sliders, a number typed into a slider's readout, mouse drags on keys
and control points (inside the plot and past its edge), edits the lesson refuses.

Each test runs its notebook once (Run All) and drives every explorer in it. What is asserted is
what the lesson says should happen, read from the page (a slider's readout, the message line,
a readout's text) and checked against the kernel's state (``kernel_eval``): the dragged key is
under the pointer, a handle dragged past the edge stays at the edge, a refused edit leaves
every slider showing the state and a message saying why, Play continues from the slider.
Lesson 04's run also checks that no control label is cut off (``readable.assert_readable``).
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from .conftest import (
    FIGURE,
    MARK,
    errors_on_page,
    find_explorer_source,
    frames_drawn,
    kernel_eval,
    open_notebook,
    run_all_cells,
    screenshot_changes,
    wait_until_stable,
)
from .readable import assert_readable

REPO = Path(__file__).resolve().parents[2]
PIXEL_TOLERANCE = 1.5  # a dragged handle is drawn this close to where the pointer holds it

# Kernel side, run once per notebook: small helpers the queries below use.
HELPERS = """
import json as _kf_json_module
import numpy as _kf_np
def _kf_frac(ax, points):
    fig = ax.figure
    pixels = ax.transData.transform(_kf_np.asarray(points, dtype=float).reshape(-1, 2))
    return [[x / fig.bbox.width, 1.0 - y / fig.bbox.height] for x, y in pixels]
def _kf_box(ax):
    fig, box = ax.figure, ax.bbox
    return [box.x0 / fig.bbox.width, 1.0 - box.y1 / fig.bbox.height,
            box.x1 / fig.bbox.width, 1.0 - box.y0 / fig.bbox.height]
def _kf_print(value):
    print(_kf_json_module.dumps(
        value, default=lambda o: o.tolist() if hasattr(o, "tolist") else float(o)))
print(0)
"""


def needs(notebook: str):
    return pytest.mark.skipif(
        not (REPO / "notebooks" / f"{notebook}.ipynb").exists(),
        reason=f"notebooks/{notebook}.ipynb is not written yet",
    )


# -- helpers ----------------------------------------------------------------------------------
def run_notebook(page, server, notebook: str) -> None:
    open_notebook(page, server, notebook)
    state = run_all_cells(page)
    assert all(state["counts"]), state
    assert errors_on_page(page) == []
    kernel_eval(page, HELPERS)


def mark_explorer(page, class_name: str):
    """Mark the notebook's first ``class_name`` explorer (and unmark the one before); its view
    and its canvas on the page."""
    kernel_eval(
        page,
        f"try:\n    _kfanim_under_test.view.remove_class('{MARK}')\n"
        "except NameError:\n    pass\nprint(0)",
    )
    assert kernel_eval(page, find_explorer_source(class_name)) >= 1
    explorer = page.locator(f".{MARK}")
    explorer.wait_for()
    explorer.scroll_into_view_if_needed()
    canvas = explorer.locator(FIGURE).first
    canvas.wait_for()
    page.wait_for_function("(c) => Number(c.dataset.frames) > 0", arg=canvas.element_handle())
    return explorer, canvas


def ask(page, expression: str):
    """The value of ``expression`` in the kernel (``_e`` is the explorer under test)."""
    return kernel_eval(page, f"_e = _kfanim_under_test\n_kf_print({expression})")


def settle(page, canvas, quiet_ms: int = 500, timeout: float = 20.0) -> bytes:
    """Wait until the page has drawn every frame the kernel sent (none new for ``quiet_ms``),
    then until the canvas is stable; its screenshot."""
    deadline = time.monotonic() + timeout
    frames = -1
    while time.monotonic() < deadline and frames != frames_drawn(canvas):
        frames = frames_drawn(canvas)
        page.wait_for_timeout(quiet_ms)
    return wait_until_stable(canvas)


def eventually(page, probe, timeout: float = 10.0):
    """Poll ``probe()`` until it returns a true value (the kernel may still be busy)."""
    deadline = time.monotonic() + timeout
    while True:
        value = probe()
        if value or time.monotonic() > deadline:
            return value
        page.wait_for_timeout(200)


def slider(explorer, description: str):
    """The slider whose label is exactly ``description``."""
    label = explorer.page.locator(
        ".widget-label", has_text=re.compile(f"^{re.escape(description)}$")
    )
    found = explorer.locator(".widget-slider").filter(has=label)
    assert found.count() == 1, f"{found.count()} sliders labelled {description!r}"
    return found


def readout(control) -> str:
    text = control.locator(".widget-readout").first.inner_text().strip()
    return text.replace("\u2212", "-")  # a typographic minus


def press(control, key: str, times: int = 1) -> None:
    """Focus the slider's handle and press ``key`` (ArrowRight, Home, ...) ``times`` times."""
    handle = control.locator(".noUi-handle").first
    handle.focus()
    for _ in range(times):
        handle.press(key)


def type_into(control, text: str) -> None:
    """Type ``text`` into a slider's readout and press Enter (as a student sets an exact
    number)."""
    field = control.locator(".widget-readout").first
    field.click()
    field.fill(text)  # replaces the readout's text at once (a select-all could miss on a busy page)
    assert field.inner_text().strip() == text, field.inner_text()
    field.press("Enter")


def choose(explorer, label_text: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label_text``."""
    label = explorer.page.locator(
        ".widget-label", has_text=re.compile(f"^{re.escape(label_text)}$")
    )
    explorer.locator(".widget-dropdown").filter(has=label).locator("select").select_option(
        label=option
    )


def message(explorer) -> str:
    errors = explorer.locator(".kfanim-error")
    text = errors.first.inner_text() if errors.count() else ""
    return re.sub(r"\s+", " ", text.replace("\xa0", " ")).strip()


def text_of(explorer) -> str:
    text = explorer.inner_text().replace("\xa0", " ").replace("\u2212", "-")
    return re.sub(r"\s+", " ", text)


def at(canvas, fraction) -> tuple[float, float]:
    """Page coordinates of a point given as fractions of the figure (from the top left)."""
    box = canvas.bounding_box()
    return box["x"] + fraction[0] * box["width"], box["y"] + fraction[1] * box["height"]


def drag(page, start, path, steps: int = 10, wait_ms: int = 15, release: bool = True) -> None:
    """Press at ``start`` (page pixels), move through ``path`` (``steps`` moves per leg, a short
    wait between moves, as a hand moves), release at the last point."""
    page.mouse.move(*start)
    page.mouse.down()
    here = start
    for point in path:
        for k in range(1, steps + 1):
            page.mouse.move(
                here[0] + (point[0] - here[0]) * k / steps,
                here[1] + (point[1] - here[1]) * k / steps,
            )
            page.wait_for_timeout(wait_ms)
        here = point
    if release:
        page.mouse.up()


def pixel_gap(canvas, fraction, page_point) -> float:
    """Distance in page pixels between a point (fractions of the figure) and a page point."""
    x, y = at(canvas, fraction)
    return ((x - page_point[0]) ** 2 + (y - page_point[1]) ** 2) ** 0.5


def assert_drag_follows(page, canvas, handle_expr: str, start_fraction, offset, shots, name):
    """Drag the handle at ``start_fraction`` by ``offset`` page pixels: before the release the
    handle (``handle_expr``, fractions of the figure) is drawn under the pointer; release."""
    start = at(canvas, start_fraction)
    end = (start[0] + offset[0], start[1] + offset[1])
    drag(page, start, [end], release=False)
    settle(page, canvas)
    shots.take(canvas, name)
    shown = ask(page, handle_expr)
    page.mouse.up()
    gap = pixel_gap(canvas, shown, end)
    assert gap <= PIXEL_TOLERANCE + 1.0, f"{name}: the handle is {gap:.1f} px from the pointer"
    settle(page, canvas)
    return shown


def drag_past_edge(page, canvas, explorer, shots, name, handle, box, top: bool):
    """Drag the handle (expression of its data point; ``handle`` fractions) 25 px past the
    top (bottom) of the axes ``box`` and hold it there: during the drag the limits do not
    change and the handle is held at the edge; release: the limits grew, the handle is inside.
    Returns (limits during the drag, limits after, point at the edge)."""
    point_expr, pixel_expr, limits_expr = handle
    start = at(canvas, ask(page, pixel_expr))
    limits = ask(page, limits_expr)
    edge_y = (box[1] if top else box[3]) * canvas.bounding_box()["height"]
    edge_y += canvas.bounding_box()["y"]
    past = (start[0], edge_y + (-25 if top else 25))
    drag(page, start, [past], steps=30, release=False)
    settle(page, canvas)
    shots.take(explorer, f"{name}-held-past-the-edge")
    held = ask(page, point_expr)
    during = ask(page, limits_expr)
    assert during == limits, f"{name}: the limits changed under the pointer ({limits} -> {during})"
    low, high = limits[1]
    assert held[1] == pytest.approx(high if top else low, abs=1e-6 * (high - low)), held
    gap = pixel_gap(canvas, ask(page, pixel_expr), (start[0], edge_y))
    assert gap <= PIXEL_TOLERANCE + 1.0, f"{name}: the held handle is {gap:.1f} px off the edge"
    page.mouse.up()
    settle(page, canvas)
    shots.take(explorer, f"{name}-released")
    after = ask(page, limits_expr)
    new_low, new_high = after[1]
    assert (new_high > high) if top else (new_low < low), (limits, after)
    assert new_high - new_low < 4 * (high - low), (limits, after)  # grown, not run away
    final = ask(page, point_expr)
    assert new_low <= final[1] <= new_high
    return held


def no_errors(page, explorer) -> None:
    assert message(explorer) == ""
    assert errors_on_page(page) == []


# -- 01: the avars explorer -------------------------------------------------------------------
@needs("01_keyframes_and_avars")
def test_lesson_01_avars_explorer_scrubs_plays_on_from_the_slider(page, jupyterlab, shots):
    run_notebook(page, jupyterlab, "01_keyframes_and_avars")
    explorer, canvas = mark_explorer(page, "AvarsExplorer")
    first = settle(page, canvas)
    shots.take(explorer, "run-all")
    time_slider = slider(explorer, "time t (s)")
    start = ask(page, "[_e.t, _e.fps, _e.end]")
    t0, fps, end = start
    assert readout(time_slider) == f"{t0:.2f}"

    # 1. ten steps with the keyboard: ten frames (1 / fps each) later, on the slider, in the
    # state and in the "state at t = ..." readout
    press(time_slider, "ArrowRight", 10)
    expected = t0 + 10 / fps
    assert eventually(page, lambda: abs(ask(page, "_e.t") - expected) < 1e-6), ask(page, "_e.t")
    stepped = settle(page, canvas)
    shots.take(explorer, "ten-steps")
    assert readout(time_slider) == f"{expected:.2f}"
    assert f"state at t = {expected:.2f} s" in text_of(explorer)
    assert screenshot_changes(first, stepped) > 0.001

    # 2. type 3.00 into the slider, press Play: it plays on from 3.00 s (not from 0.04 s)
    type_into(time_slider, "3.00")
    assert eventually(page, lambda: abs(ask(page, "_e.t") - 3.0) < 1e-9)
    play = explorer.locator(".widget-play").first
    play.locator("button:has(.fa-play)").click()
    page.wait_for_timeout(700)
    playing = ask(page, "_e.t")
    shots.take(explorer, "playing-from-3s")
    play.locator("button:has(.fa-pause)").click()
    page.wait_for_timeout(400)
    paused = ask(page, "_e.t")
    assert 3.0 < playing <= paused < 3.0 + 3.0, (playing, paused)  # on from 3.00 s
    assert readout(time_slider) == f"{paused:.2f}"

    # 3. paused: scrub back to 1.00 s, Play again: on from 1.00 s, not from Play's old time
    type_into(time_slider, "1.00")
    assert eventually(page, lambda: abs(ask(page, "_e.t") - 1.0) < 1e-9)
    play.locator("button:has(.fa-play)").click()
    page.wait_for_timeout(500)
    play.locator("button:has(.fa-pause)").click()
    page.wait_for_timeout(400)
    again = ask(page, "_e.t")
    assert 1.0 < again < min(paused, 1.0 + 2.5), (paused, again)
    settle(page, canvas)
    assert readout(time_slider) == f"{again:.2f}"
    assert f"state at t = {again:.2f} s" in text_of(explorer)
    shots.take(explorer, "played-from-1s")

    # 4. End: the last frame; the readout says so
    press(time_slider, "End")
    assert eventually(page, lambda: abs(ask(page, "_e.t") - end) < 1e-9)
    settle(page, canvas)
    assert readout(time_slider) == f"{end:.2f}"
    no_errors(page, explorer)

    # 5. the small figure at the sentence on in-betweens: its frame-rate slider, by keyboard
    inline, inline_canvas = mark_explorer(page, "InbetweensInline")
    before = settle(page, inline_canvas)
    rate = slider(inline, "frames per s")
    fps = ask(page, "_e.fps")
    press(rate, "ArrowRight", 2)
    assert eventually(page, lambda: ask(page, "_e.fps") == fps + 2)
    after = settle(page, inline_canvas)
    assert screenshot_changes(before, after) > 0.0005
    frames = ask(page, "len(_e.artists['frames'].get_xdata())")
    assert frames == ask(page, "int(round((_e.curve.times[-1] - _e.curve.times[0]) * _e.fps)) + 1")
    assert f"({frames} frames in" in text_of(inline)
    shots.take(inline, "inbetweens-more-frames")
    no_errors(page, inline)


def chosen(explorer, label_text: str) -> str:
    """The option a dropdown shows."""
    label = explorer.page.locator(
        ".widget-label", has_text=re.compile(f"^{re.escape(label_text)}$")
    )
    select = explorer.locator(".widget-dropdown").filter(has=label).locator("select")
    return select.evaluate("s => s.options[s.selectedIndex].text").replace("\xa0", " ")


def key_expressions(axes: str, points: str, index: int) -> tuple[str, str, str]:
    """Kernel expressions of handle ``index`` of ``points`` ((n, 2) data) in ``axes``: its data
    point, its position (fractions of the figure), the axes' limits."""
    ax = f"_e.axes['{axes}']"
    return (
        f"[float(v) for v in _kf_np.asarray({points})[{index}]]",
        f"_kf_frac({ax}, _kf_np.asarray({points})[{index}])[0]",
        f"[list({ax}.get_xlim()), list({ax}.get_ylim())]",
    )


KEYS = "_kf_np.column_stack([_e.times, _e.values])"


# -- 03: the Catmull-Rom explorer ---------------------------------------------------------------
@needs("03_catmull_rom")
def test_lesson_03_catmull_rom_keys_follow_and_refusals_show(page, jupyterlab, shots):
    run_notebook(page, jupyterlab, "03_catmull_rom")
    explorer, canvas = mark_explorer(page, "CatmullRomExplorer")
    first = settle(page, canvas)
    shots.take(explorer, "run-all")
    times = ask(page, "_e.times")
    assert chosen(explorer, "key") == "key 2"
    its_time = slider(explorer, "its time")
    assert readout(its_time) == f"{times[2]:.2f}"

    # 1. the keyboard moves key 2 in time: 25 steps of 0.01
    press(its_time, "ArrowRight", 25)
    moved = times[2] + 0.25
    assert eventually(page, lambda: abs(ask(page, "_e.times[2]") - moved) < 1e-9)
    stepped = settle(page, canvas)
    assert readout(its_time) == f"{moved:.2f}"
    assert screenshot_changes(first, stepped) > 0.001
    shots.take(explorer, "key-2-later")

    # 2. typed past key 3: refused, the slider shows the key's time, the message says why
    type_into(its_time, "4.74")
    wanted = (
        f"key 2 cannot move to t = 4.74: it must stay between key 1 (t = {times[1]:.2f}) "
        f"and key 3 (t = {times[3]:.2f})"
    )
    assert eventually(page, lambda: wanted in message(explorer)), message(explorer)
    settle(page, canvas)
    shots.take(explorer, "refused-4.74")
    assert ask(page, "_e.times[2]") == pytest.approx(moved)
    assert eventually(page, lambda: readout(its_time) == f"{moved:.2f}"), readout(its_time)

    # 3. drag key 3 down 40 px: under the pointer; the key chooser and "its time" show key 3
    _, pixel, _ = key_expressions("curve", KEYS, 3)
    before = ask(page, "[float(_e.times[3]), float(_e.values[3])]")
    assert_drag_follows(page, canvas, pixel, ask(page, pixel), (0, 40), shots, "key-3-dragged")
    after = ask(page, "[float(_e.times[3]), float(_e.values[3])]")
    assert after[1] < before[1] and after[0] == pytest.approx(before[0], abs=0.05)
    assert chosen(explorer, "key") == "key 3"
    assert readout(its_time) == f"{after[0]:.2f}"
    assert message(explorer) == ""  # the good edit cleared the old refusal

    # 4. key 3 dragged 25 px past the top of the plot: held at the edge, no run-away
    box = ask(page, "_kf_box(_e.axes['curve'])")
    drag_past_edge(
        page, canvas, explorer, shots, "key-3", key_expressions("curve", KEYS, 3), box, True
    )
    assert message(explorer) == ""

    # 5. key 2 dragged right past key 3: refused with its reason; key 2 stays before key 3.
    times = ask(page, "_e.times")
    start = at(canvas, ask(page, key_expressions("curve", KEYS, 2)[1]))
    past = at(
        canvas, ask(page, f"_kf_frac(_e.axes['curve'], [({times[3]} + 0.5, _e.values[2])])[0]")
    )
    drag(page, start, [past], steps=1)  # one move, straight past key 3
    settle(page, canvas)
    shots.take(explorer, "key-2-past-key-3-refused")
    text = message(explorer)
    assert re.search(
        r"key 2 cannot move to t = \d+\.\d\d: it must stay between key 1 \(t = \d\.\d\d\) "
        rf"and key 3 \(t = {times[3]:.2f}\)",
        text,
    ), text
    now = ask(page, "_e.times")
    assert now[1] < now[2] < now[3] == pytest.approx(times[3])
    assert chosen(explorer, "key") == "key 2"
    assert readout(its_time) == f"{now[2]:.2f}"
    assert errors_on_page(page) == [f".kfanim-error: {text}"]


# -- 04: polynomial, Bezier, B-spline, local versus global ---------------------------------------
def toggle(explorer, label: str) -> None:
    explorer.locator(".widget-toggle-buttons button", has_text=label).first.click()


def caption_error(explorer) -> float:
    found = re.search(r"max \|P\(x\) - f\(x\)\| = (\d+\.\d+)", text_of(explorer))
    assert found, text_of(explorer)
    return float(found.group(1))


@needs("04_global_methods")
def test_lesson_04_global_explorers_follow_the_student(page, jupyterlab, shots):
    run_notebook(page, jupyterlab, "04_global_methods")
    assert_readable(page, shots, "04_global_methods")

    # -- polynomial: two more keys with the keyboard; Chebyshev spacing tames Runge's swing
    explorer, canvas = mark_explorer(page, "PolynomialExplorer")
    settle(page, canvas)
    count = slider(explorer, "number of keys")
    start = ask(page, "_e.count")
    press(count, "ArrowRight", 2)
    assert eventually(page, lambda: ask(page, "_e.count") == start + 2)
    settle(page, canvas)
    assert readout(count) == str(start + 2)
    assert f"{start + 2} keys, degree {start + 1}" in text_of(explorer)
    assert len(ask(page, "_e.times")) == start + 2
    equal = caption_error(explorer)
    shots.take(explorer, "polynomial-9-equal")
    toggle(explorer, "Chebyshev")
    assert eventually(page, lambda: ask(page, "_e.spacing") == "chebyshev")
    settle(page, canvas)
    chebyshev = caption_error(explorer)
    shots.take(explorer, "polynomial-9-chebyshev")
    assert chebyshev < equal / 2, (equal, chebyshev)  # the lesson: Chebyshev tames the ends
    no_errors(page, explorer)

    # -- Bezier: u with the keyboard; a control point under the pointer and past the bottom
    explorer, canvas = mark_explorer(page, "BezierExplorer")
    settle(page, canvas)
    u = slider(explorer, "u")
    u0 = ask(page, "_e.u")
    press(u, "ArrowLeft", 10)
    assert eventually(page, lambda: abs(ask(page, "_e.u") - (u0 - 0.1)) < 1e-9)
    assert readout(u) == f"{u0 - 0.1:.2f}"
    points = "_e.points"
    _, pixel, _ = key_expressions("curve", points, 2)
    assert_drag_follows(page, canvas, pixel, ask(page, pixel), (30, 20), shots, "bezier-point-2")
    box = ask(page, "_kf_box(_e.axes['curve'])")
    drag_past_edge(
        page,
        canvas,
        explorer,
        shots,
        "bezier-point-3",
        key_expressions("curve", points, 3),
        box,
        False,
    )
    no_errors(page, explorer)

    # -- B-spline: move a knot with the keyboard; a knot typed past its neighbour is refused
    explorer, canvas = mark_explorer(page, "BSplineExplorer")
    settle(page, canvas)
    knot = slider(explorer, "inner knot")
    toggle(explorer, "move a knot")
    assert eventually(page, lambda: ask(page, "_e.mode") == "moved")
    index = ask(page, "_e.moved_index()")
    knots = ask(page, "list(_e.curve.knots)")
    press(knot, "ArrowRight", 5)
    wanted = knots[index] + 0.05
    assert eventually(page, lambda: abs(ask(page, f"_e.curve.knots[{index}]") - wanted) < 1e-9)
    settle(page, canvas)
    assert readout(knot) == f"{wanted:.2f}"
    low, high = knots[index - 1], knots[index + 1]
    type_into(knot, f"{low - 0.15:.2f}")
    text = f"the inner knot must stay between its neighbours {low:.2f} and {high:.2f}"
    assert eventually(page, lambda: text in message(explorer)), message(explorer)
    settle(page, canvas)
    shots.take(explorer, "bspline-knot-refused")
    assert ask(page, f"_e.curve.knots[{index}]") == pytest.approx(wanted)
    assert eventually(page, lambda: readout(knot) == f"{wanted:.2f}"), readout(knot)
    drag_past_edge(
        page,
        canvas,
        explorer,
        shots,
        "bspline-point-2",
        key_expressions("curve", points, 2),
        ask(page, "_kf_box(_e.axes['curve'])"),
        True,
    )
    assert message(explorer) == ""  # the drag went through: the old refusal is gone

    # -- local versus global: choosing key 2 moves nothing; moving it is local for Catmull-Rom
    explorer, canvas = mark_explorer(page, "LocalGlobalExplorer")
    settle(page, canvas)
    values = ask(page, "_e.values")
    choose(explorer, "key", "key 2")
    report = f"key 2 at {values[2]:.2f}, not moved: no curve changed"
    assert eventually(page, lambda: report in text_of(explorer)), text_of(explorer)
    assert "changed:" not in text_of(explorer)
    its_value = slider(explorer, "its value")
    assert readout(its_value) == f"{values[2]:.2f}"
    shots.take(explorer, "local-key-2-chosen")
    press(its_value, "ArrowLeft", 50)
    moved = values[2] - 0.5
    assert eventually(page, lambda: abs(ask(page, "_e.values[2]") - moved) < 1e-9)
    settle(page, canvas)
    shots.take(explorer, "local-key-2-moved")
    text = text_of(explorer)
    assert readout(its_value) == f"{moved:.2f}"
    assert f"key 2 moved from {values[2]:.2f} to {moved:.2f}" in text
    times = ask(page, "_e.times")
    span = re.search(r"Catmull-Rom changed: (\d+\.\d) < t < (\d+\.\d)", text)
    assert span, text
    assert times[0] - 0.05 <= float(span.group(1)) < times[1]  # key 2 reaches two keys out
    assert times[3] < float(span.group(2)) <= times[4] + 0.05
    assert "polynomial changed: everywhere" in text  # global
    no_errors(page, explorer)


@needs("03_catmull_rom")
def test_lesson_03_a_held_key_stays_where_the_pointer_put_it(page, jupyterlab, shots):
    """Drag key 2 by (13, 7) px and hold it: its time and value are the ones the last pointer
    move gave it (recorded on the kernel side as the drag hands them to the explorer), not the
    slider's rounding of them."""
    run_notebook(page, jupyterlab, "03_catmull_rom")
    explorer, canvas = mark_explorer(page, "CatmullRomExplorer")
    settle(page, canvas)
    kernel_eval(
        page,
        """_kf_moves = []
_kf_drag = _kfanim_under_test._mouse
_kf_dragged = _kf_drag.dragged
def _kf_record(kind, index, x, y):
    _kf_moves.append([index, x, y])
    return _kf_dragged(kind, index, x, y)
_kf_drag.dragged = _kf_record
print(0)""",
    )
    start = at(canvas, ask(page, key_expressions("curve", KEYS, 2)[1]))
    end = (start[0] + 13, start[1] + 7)
    drag(page, start, [end], steps=10, release=False)
    settle(page, canvas)
    page.wait_for_timeout(1000)  # an echo from the page has arrived by now
    shots.take(explorer, "key-2-held")
    moves = ask(page, "_kf_moves")
    held = ask(page, "[float(_e.times[2]), float(_e.values[2])]")
    page.mouse.up()
    assert len(moves) >= 2 and moves[-1][0] == 2, moves
    assert held[1] == pytest.approx(moves[-1][2], abs=1e-9)  # the value: no slider shows it
    assert held[0] == pytest.approx(moves[-1][1], abs=1e-9), (held, moves[-3:])


# -- 05: timing -----------------------------------------------------------------------------------
@needs("05_timing")
def test_lesson_05_timing_keys_follow_and_catmull_rom_moves_back(page, jupyterlab, shots):
    run_notebook(page, jupyterlab, "05_timing")
    explorer, canvas = mark_explorer(page, "TimingExplorer")
    first = settle(page, canvas)
    shots.take(explorer, "run-all")
    time_slider = slider(explorer, "time t (s)")
    start_t = ask(page, "_e.t")
    assert readout(time_slider) == f"{start_t:.2f}"

    # 1. the keyboard scrubs time: the three objects move, the readout follows
    press(time_slider, "ArrowRight", 50)
    assert eventually(page, lambda: abs(ask(page, "_e.t") - (start_t + 0.5)) < 1e-9)
    stepped = settle(page, canvas)
    assert screenshot_changes(first, stepped) > 0.001
    share = ask(page, "float(_e.curve(_e.t))")
    assert f"t = {start_t + 0.5:.2f} s: your timing has covered {100 * share:.1f} %" in text_of(
        explorer
    )

    # 2. key 2 of the timing curve dragged up 30 px: under the pointer, the sliders show it
    _, pixel, _ = key_expressions("curve", KEYS, 2)
    before = ask(page, "[float(_e.times[2]), float(_e.values[2])]")
    assert_drag_follows(page, canvas, pixel, ask(page, pixel), (0, -30), shots, "key-2-up")
    after = ask(page, "[float(_e.times[2]), float(_e.values[2])]")
    assert after[1] > before[1] and after[0] == pytest.approx(before[0], abs=0.02)
    assert chosen(explorer, "key") == "key 2"
    assert readout(slider(explorer, "its share")) == f"{after[1]:.2f}"

    # 3. the last key cannot move in time: a drag sideways leaves it where it is
    _, last_pixel, _ = key_expressions("curve", KEYS, 4)
    end = ask(page, "[float(_e.times[4]), float(_e.values[4])]")
    start = at(canvas, ask(page, last_pixel))
    drag(page, start, [(start[0] - 40, start[1])])
    settle(page, canvas)
    moved = ask(page, "[float(_e.times[4]), float(_e.values[4])]")
    assert moved[0] == end[0] and moved[1] == pytest.approx(end[1], abs=0.02)
    assert message(explorer) == ""

    # 4. Catmull-Rom tangents: the object moves backwards near the end, and the readout says so
    toggle(explorer, "Catmull-Rom")
    assert eventually(page, lambda: ask(page, "_e.rule") == "quadratic")
    backwards = ask(
        page,
        "[float(t) for t in _kf_np.linspace(_e.times[0], _e.times[-1], 801)"
        " if _e.motion.speed(float(t)) < 0]",
    )
    assert backwards, "with Catmull-Rom tangents the timing curve should overshoot"
    target = round(backwards[len(backwards) // 2], 2)
    type_into(time_slider, f"{target:.2f}")
    assert eventually(page, lambda: "moving backwards" in text_of(explorer)), text_of(explorer)
    settle(page, canvas)
    shots.take(explorer, "catmull-rom-backwards")
    toggle(explorer, "monotone")
    assert eventually(page, lambda: "moving backwards" not in text_of(explorer))

    # 5. the small easing figure: a click on "ease-in" moves the spacing dots
    inline, inline_canvas = mark_explorer(page, "EasingInline")
    before = settle(page, inline_canvas)
    toggle(inline, "ease-in")
    assert eventually(page, lambda: ask(page, "_e.easing") == "ease-in")
    after = settle(page, inline_canvas)
    assert screenshot_changes(before, after) > 0.0005
    assert "E(u) = 2u^2 - u^3" in text_of(inline)
    shots.take(inline, "ease-in")
    no_errors(page, explorer)
