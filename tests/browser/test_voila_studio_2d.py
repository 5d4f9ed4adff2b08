"""The Studio's timeline and graph editor in Voila, in Debian's chromium, used with the mouse.

Voila gives the page no way to ask the kernel, so everything is read from what the page shows:
the keys are found on the figure's canvas by their colour (the timeline's key diamonds, the
graph editor's key dots), the selected key's fields ("time (s)" and its value) say where a key
is, and the message line says why an edit was refused. The mapping from pixels to seconds and
values is measured on the page too: two keys are clicked and their fields read.

A student clicks a key (it is selected: its fields show it), drags it (it stays under the
pointer, the fields follow), drags it out of the plot (it stays where the pointer left, and
the release outside the figure ends the drag: the pointer is captured), and types a time
another key has (refused: the field shows the key's time again, the message says why).
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest

from .conftest import FIGURE, canvas_pixels, frames_drawn, wait_until_stable
from .test_voila_studio import voila_errors

TIMELINE_KEY = (0xC6, 0x28, 0x28)  # kfanim.plot.COLORS["key"]
GRAPH_KEY = (0xD6, 0x27, 0x28)  # the first component's colour (kfanim.scene.COLORS["x"])
FPS = 30.0  # the default animation's frame rate: a dragged key's time snaps to frames


def open_studio(page, voila):
    uncaught: list[str] = []
    page.on("pageerror", lambda error: uncaught.append(str(error)))
    page.goto(voila.url("/"))
    studio = page.locator(".kfanim-studio")
    studio.wait_for(timeout=180_000)
    figure = studio.locator(f"{FIGURE}:not(.kfanim-scene {FIGURE})").first
    figure.wait_for()
    page.wait_for_function("(c) => Number(c.dataset.frames) > 0", arg=figure.element_handle())
    figure.scroll_into_view_if_needed()
    settle(page, figure)
    return studio, figure, uncaught


def settle(page, canvas, quiet_ms: int = 500) -> None:
    deadline, frames = time.monotonic() + 20, -1
    while time.monotonic() < deadline and frames != frames_drawn(canvas):
        frames = frames_drawn(canvas)
        page.wait_for_timeout(quiet_ms)
    wait_until_stable(canvas)


def blobs(canvas, colour, rows: tuple[float, float]) -> list[tuple[float, float]]:
    """Centres (canvas pixels, x then y) of the marks of ``colour`` between the fractions
    ``rows`` of the canvas' height, left to right."""
    from scipy import ndimage

    pixels = canvas_pixels(canvas)[..., :3].astype(int)
    near = np.all(np.abs(pixels - np.array(colour)) <= 12, axis=-1)
    height = near.shape[0]
    near[: int(rows[0] * height)] = False
    near[int(rows[1] * height) :] = False
    # a 3 x 3 opening keeps the filled markers and drops the curves (1.6 px wide) drawn in
    # the same colour
    near = ndimage.binary_opening(near, structure=np.ones((3, 3), dtype=bool))
    labels, count = ndimage.label(near)
    centres = []
    for index in range(1, count + 1):
        ys, xs = np.nonzero(labels == index)
        if xs.size >= 4:
            centres.append((float(xs.mean()), float(ys.mean())))
    return sorted(centres)


def page_point(canvas, centre) -> tuple[float, float]:
    """A canvas pixel as a page position (the canvas is shown one pixel per pixel)."""
    box = canvas.bounding_box()
    return box["x"] + centre[0] + 0.5, box["y"] + centre[1] + 0.5


def timeline_rows(canvas) -> list[list[tuple[float, float]]]:
    """The timeline's key diamonds, one row per track (top to bottom), each left to right."""
    found = sorted(blobs(canvas, TIMELINE_KEY, (0.0, 0.42)), key=lambda c: c[1])
    rows: list[list[tuple[float, float]]] = []
    for centre in found:
        if rows and abs(rows[-1][-1][1] - centre[1]) < 4:
            rows[-1].append(centre)
        else:
            rows.append([centre])
    return [sorted(row) for row in rows]


def key_time(studio) -> float:
    return float(field(studio, "time (s)").input_value())


def field(studio, label: str):
    """The selected key's number field labelled ``label``."""
    box = studio.locator(".widget-text").filter(
        has=studio.page.locator(".widget-label", has_text=re.compile(f"^{re.escape(label)}$"))
    )
    return box.first.locator("input")


def key_label(studio) -> str:
    texts = studio.locator(".widget-html").all_inner_texts()
    found = [t for t in texts if re.search(r"key \d+ of \d+|no key selected", t)]
    return " ".join(found[0].split()) if found else ""


def message(studio) -> str:
    errors = studio.locator(".kfanim-error")
    return " ".join(errors.first.inner_text().split()) if errors.count() else ""


def click(page, point) -> None:
    page.mouse.click(*point)


def drag(page, start, path, steps: int = 15, wait_ms: int = 20, release: bool = True) -> None:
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


def wait_for(page, probe, timeout: float = 10.0):
    deadline = time.monotonic() + timeout
    while True:
        value = probe()
        if value or time.monotonic() > deadline:
            return value
        page.wait_for_timeout(200)


def step_frames(page, studio, count: int) -> tuple[int, str]:
    """Press ArrowRight ``count`` times on the frame slider (at a student's pace); once the
    clock agrees with the slider, the slider's frame and the clock's text."""
    slider = studio.locator(".widget-slider", has_text="frame")
    frame = slider.locator(".noUi-handle").first
    frame.focus()
    for _ in range(count):
        frame.press("ArrowRight")
        page.wait_for_timeout(80)
    clock = studio.get_by_text("fps)")

    def agreed():
        shown = int(slider.locator(".widget-readout").inner_text())
        return shown if clock.inner_text().startswith(f"t = {shown / FPS:.2f} s") else None

    shown = wait_for(page, agreed)
    return shown, clock.inner_text()


def test_studio_timeline_and_graph_editor_keys_follow_the_mouse(voila, page, shots):
    studio, figure, uncaught = open_studio(page, voila)
    shots.take(page, "opened")
    assert voila_errors(page, uncaught) == []

    # -- the frame slider, ten steps with the keyboard: the clock and the cursor move (off the
    # keys at t = 0, which it covered)
    frame, clock = step_frames(page, studio, 10)
    # the clock shows the slider's frame, every press counted
    assert frame == 10, (frame, clock)
    settle(page, figure)

    # -- the timeline: four tracks; throttle (the last row) has 6 keys
    rows = timeline_rows(figure)
    assert [len(row) for row in rows] == [18, 18, 3, 6], [len(row) for row in rows]
    throttle = rows[3]
    # two clicks measure the time axis from what the page shows
    click(page, page_point(figure, throttle[1]))
    assert wait_for(page, lambda: "throttle key 2 of 6" in key_label(studio)), key_label(studio)
    t1 = key_time(studio)
    click(page, page_point(figure, throttle[3]))
    assert wait_for(page, lambda: "throttle key 4 of 6" in key_label(studio)), key_label(studio)
    t3 = key_time(studio)
    assert t1 < t3
    per_second = (throttle[3][0] - throttle[1][0]) / (t3 - t1)  # canvas pixels per second

    # 1. drag key 4 right by 0.5 s worth of pixels: it moves 0.5 s, under the pointer
    start = page_point(figure, throttle[3])
    end = (start[0] + 0.5 * per_second, start[1])
    drag(page, start, [end], release=False)
    settle(page, figure)
    shots.take(figure, "timeline-key-dragged")
    page.mouse.up()
    settle(page, figure)
    near = 1.0 / FPS + 1.0 / per_second
    wait_for(page, lambda: abs(key_time(studio) - (t3 + 0.5)) <= near)  # a busy kernel: later
    moved = key_time(studio)
    assert abs(moved - (t3 + 0.5)) <= near, (t3, moved)
    assert abs(moved * FPS - round(moved * FPS)) < 1e-6  # snapped to a frame
    assert "throttle key 4 of 6" in key_label(studio)
    row = timeline_rows(figure)[3]
    assert min(abs(c[0] - throttle[3][0] - (moved - t3) * per_second) for c in row) <= 1.5
    assert message(studio) == ""

    # 2. drag it down out of the timeline, on past the bottom of the figure, and release
    # there: held on its row, it follows the pointer's time (as every drag past an edge
    # does: the pointer is captured); the release ends the drag
    # (to the left: to the right it would end next to key 5, and the graph's dots would merge)
    start = page_point(figure, row[3])
    box = figure.bounding_box()
    aside = (start[0] - 0.25 * per_second, start[1])
    below = (aside[0] - 20, box["y"] + box["height"] + 40)
    drag(page, start, [aside, below], release=False)
    settle(page, figure)
    shots.take(page, "timeline-key-dragged-out-of-the-figure")
    page.mouse.up()
    settle(page, figure)
    expected = moved - 0.25 - 20 / per_second  # the pointer's time when released
    near = 2.0 / FPS + 1.0 / per_second
    wait_for(page, lambda: abs(key_time(studio) - expected) <= near)
    left_at = key_time(studio)
    assert abs(left_at - expected) <= near, (moved, left_at)
    page.mouse.move(start[0] + 60, start[1])  # no button: the drag has ended
    page.mouse.move(start[0] + 80, start[1], steps=5)
    page.wait_for_timeout(800)
    assert key_time(studio) == left_at
    assert message(studio) == ""

    # 3. typed a time another key has: refused; the field shows the key's time; the message
    time_field = field(studio, "time (s)")
    other = t1  # key 2's time
    time_field.fill(f"{other:g}")
    time_field.press("Enter")
    assert wait_for(page, lambda: "two keys cannot share a time" in message(studio)), message(
        studio
    )
    shots.take(page, "refused-time-of-another-key")
    assert wait_for(page, lambda: key_time(studio) == left_at), key_time(studio)
    assert "throttle key 4 of 6" in key_label(studio)
    text = message(studio)
    assert re.search(r"time = 1(\.0)? is already the time of another key", text), text

    # -- the graph editor on the throttle track: value up and down, time left and right
    studio.locator(".widget-dropdown select").first.select_option(label="throttle")
    wait_for(page, lambda: len(blobs(figure, GRAPH_KEY, (0.42, 1.0))) == 6)
    settle(page, figure)
    keys = blobs(figure, GRAPH_KEY, (0.42, 1.0))
    assert len(keys) == 6, keys
    shots.take(figure, "graph-editor-throttle")
    click(page, page_point(figure, keys[1]))
    assert wait_for(page, lambda: "throttle key 2 of 6" in key_label(studio))
    v1 = float(field(studio, "throttle").input_value())
    click(page, page_point(figure, keys[2]))
    assert wait_for(page, lambda: "throttle key 3 of 6" in key_label(studio))
    v2 = float(field(studio, "throttle").input_value())
    per_unit = (keys[1][1] - keys[2][1]) / (v2 - v1)  # canvas pixels per unit, up
    assert per_unit > 0

    # 4. drag key 2 (value v1) 30 px up: its value field goes up 30 px worth, under the pointer
    start = page_point(figure, keys[1])
    drag(page, start, [(start[0], start[1] - 30)], release=False)
    settle(page, figure)
    shots.take(figure, "graph-key-dragged-up")
    page.mouse.up()
    settle(page, figure)
    raised = float(field(studio, "throttle").input_value())
    assert abs(raised - (v1 + 30 / per_unit)) <= 1.5 / per_unit, (v1, raised)
    assert abs(key_time(studio) - t1) <= 1.0 / FPS  # straight up: the time stays
    assert "throttle key 2 of 6" in key_label(studio)
    assert message(studio) == ""  # the drag went through: the refusal's message is gone

    # 5. drag it up past the top of the graph (into the timeline above): it stays in the graph,
    # the value does not run away, the release there ends the drag
    keys = blobs(figure, GRAPH_KEY, (0.42, 1.0))
    start = page_point(figure, min(keys, key=lambda c: abs(c[0] - keys[1][0])))
    top = box["y"] + 0.42 * box["height"]
    drag(page, start, [(start[0], top), (start[0], box["y"] - 30)], release=False)
    settle(page, figure)
    shots.take(page, "graph-key-dragged-past-the-top")
    held = float(field(studio, "throttle").input_value())
    page.mouse.up()
    settle(page, figure)
    shots.take(figure, "graph-key-released-past-the-top")
    after = float(field(studio, "throttle").input_value())
    assert after == held
    # bounded: at most a few times what the pointer travelled inside the graph (the issue's
    # run-away explorers reached 131.5); where it should be exactly: the test below
    assert np.isfinite(after) and raised < after < raised + 4.0 * (start[1] - top) / per_unit
    keys = blobs(figure, GRAPH_KEY, (0.42, 1.0))
    assert len(keys) == 6, keys  # every key still drawn inside the graph
    assert message(studio) == ""
    assert voila_errors(page, uncaught) == []


def test_studio_refusal_names_the_other_key_by_its_time_not_a_number_of_another_scheme(
    voila, page, shots
):
    """The Studio numbers keys from 1 ("key 4 of 6"), the lessons from 0: a refusal names the
    other key by its time, which both read the same way."""
    studio, figure, uncaught = open_studio(page, voila)
    step_frames(page, studio, 10)  # the time cursor off the keys at t = 0
    settle(page, figure)
    throttle = timeline_rows(figure)[3]
    click(page, page_point(figure, throttle[1]))
    assert wait_for(page, lambda: "throttle key 2 of 6" in key_label(studio)), key_label(studio)
    other = key_time(studio)
    click(page, page_point(figure, throttle[3]))
    assert wait_for(page, lambda: "throttle key 4 of 6" in key_label(studio)), key_label(studio)
    time_field = field(studio, "time (s)")
    time_field.fill(f"{other:g}")
    time_field.press("Enter")
    assert wait_for(page, lambda: "two keys cannot share a time" in message(studio))
    shots.take(page, "refused")
    text = message(studio)
    found = re.search(r"is already the time of another key \(the one at t = ([-\d.]+)\)", text)
    assert found and float(found.group(1)) == pytest.approx(other), text
    assert not re.search(r"time of key \d", text), text


def graph_top(canvas) -> float:
    """The canvas row of the graph editor's top edge: the top of its left spine, the longest
    unbroken dark vertical line in the lower part of the figure (not counting what lies in
    the same column above it with a gap between, as the title's first letter does)."""
    pixels = canvas_pixels(canvas)[..., :3].astype(int)
    dark = np.all(pixels < 110, axis=-1)
    start = int(0.42 * dark.shape[0])
    column = int(np.argmax(dark[start:].sum(axis=0)))
    rows = np.flatnonzero(dark[start:, column]) + start
    runs = np.split(rows, np.flatnonzero(np.diff(rows) > 1) + 1)
    return float(max(runs, key=len)[0])


def test_studio_graph_key_dragged_to_the_top_stays_under_the_pointer(voila, page, shots):
    """A key dragged 12 px past the graph's top is held at the top (the limits are frozen
    during the drag), and drawn whole there: keys are not clipped by the axes (a clipped key
    at the edge was cut in half, and the half left could not be found)."""
    studio, figure, uncaught = open_studio(page, voila)
    step_frames(page, studio, 10)  # the time cursor off the keys at t = 0
    studio.locator(".widget-dropdown select").first.select_option(label="throttle")
    wait_for(page, lambda: len(blobs(figure, GRAPH_KEY, (0.42, 1.0))) == 6)
    settle(page, figure)
    keys = blobs(figure, GRAPH_KEY, (0.42, 1.0))
    top = graph_top(figure)
    start = page_point(figure, keys[1])
    box = figure.bounding_box()
    drag(page, start, [(start[0], box["y"] + top - 12)], steps=25, release=False)
    settle(page, figure)
    shots.take(page, "held-at-the-top")
    held = blobs(figure, GRAPH_KEY, (0.42, 1.0))
    page.mouse.up()
    assert len(held) == 6, held  # every key drawn whole, the held one too
    key = min(held, key=lambda c: abs(c[0] - keys[1][0]))
    assert abs(key[0] - keys[1][0]) <= 1.0  # straight up: its time stays
    assert abs(key[1] - top) <= 4.0, f"the key is {key[1] - top:.0f} px below the graph's top"


@pytest.mark.parametrize("gap_ms", [80, 30])
def test_studio_frame_slider_keeps_every_key_press(voila, page, shots, gap_ms):
    """Twenty presses of ArrowRight on the frame slider, at a student's pace (80 ms) and at a
    held key's repeat rate (30 ms), end on frame 20, and the clock says so. The slider and the
    Play button are linked in the page; the kernel used to copy Play's value back into the
    slider as its own change, which reached the page after later presses and set the slider
    back (a few presses of ten were lost)."""
    studio, figure, uncaught = open_studio(page, voila)
    slider = studio.locator(".widget-slider", has_text="frame")
    handle = slider.locator(".noUi-handle").first
    handle.focus()
    for _ in range(20):
        handle.press("ArrowRight")
        page.wait_for_timeout(gap_ms)
    clock = studio.get_by_text("fps)")
    expected = f"t = {20 / FPS:5.2f} s".replace("  ", " ")

    def settled():
        shown = int(slider.locator(".widget-readout").inner_text())
        return shown if shown == 20 and clock.inner_text().startswith(expected) else None

    wait_for(page, settled)
    page.wait_for_timeout(1000)  # nothing the kernel sends late moves it afterwards
    assert int(slider.locator(".widget-readout").inner_text()) == 20
    assert clock.inner_text().startswith(expected), clock.inner_text()
    assert voila_errors(page, uncaught) == []
    shots.take(page, f"frame-20-at-{gap_ms}-ms")
