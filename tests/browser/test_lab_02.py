"""Lesson 02 in a real JupyterLab and chromium: run all cells, then use both explorers.

A student moves the "value P" slider with the keyboard and drags a key with the mouse; the
plot must change, the explorer's state must follow, and no cell may show an error. A tangent
handle dragged with the mouse gives the key the slope from the key to the pointer (the
"tangent m" slider shows it); with the tangent scale at 0 the drag is refused with a message
saying why. In the linear explorer the time slider (keyboard, a typed number) shows the
segment and its local parameter u of that time, and the interpolated value, in the readout.

After each step, once the canvas has stopped changing, the pixels the browser shows must be the
figure the kernel rendered: a fast, long drag sends many more pointer moves than the kernel can
draw frames for, and every frame is a diff against what the page has, so a frame lost or drawn
out of order would leave stale pieces of old curves on the canvas.
"""

from __future__ import annotations

import base64
import time
from pathlib import Path

import numpy as np
import pytest

from .conftest import (
    FIGURE,
    MARK,
    canvas_pixels,
    errors_on_page,
    find_explorer_source,
    frames_drawn,
    kernel_eval,
    open_notebook,
    pixel_mismatch,
    png_pixels,
    run_all_cells,
    screenshot_changes,
    wait_until_changed,
    wait_until_stable,
)

NOTEBOOK = "02_linear_and_hermite"
REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(
    not (REPO / "notebooks" / f"{NOTEBOOK}.ipynb").exists(),
    reason=f"notebooks/{NOTEBOOK}.ipynb is not written yet",
)

# Kernel side: find the notebook's first Hermite explorer (by cell order), mark its view so the
# page can find it, and say where it draws each key (as fractions of the figure, from the top
# left) so the mouse can press on one.
FIND_EXPLORER = find_explorer_source("HermiteExplorer")
STATE = """
import json as _json
_e = _kfanim_under_test
_fig, _ax = _e.figure, _e.axes["curve"]
_pixels = _ax.transData.transform(list(zip(_e.times, _e.values)))
print(_json.dumps({
    "times": [float(t) for t in _e.times],
    "values": [float(v) for v in _e.values],
    "keys": [[x / _fig.bbox.width, 1.0 - y / _fig.bbox.height] for x, y in _pixels],
    "error": _e.last_error,
}))
"""

# Kernel side: the pixels of the explorer's figure as Agg renders them (the canvas' buffer_rgba
# draws the moving artists the page drew from a layer into it first), as a base64 PNG.
PICTURE = """
import base64 as _b64, io as _io, json as _json
import numpy as _np
from PIL import Image as _Image
_rgba = _np.asarray(_kfanim_under_test.figure.canvas.buffer_rgba())
_png = _io.BytesIO()
_Image.fromarray(_rgba).save(_png, format="png", compress_level=1)
print(_json.dumps(_b64.b64encode(_png.getvalue()).decode("ascii")))
"""
# Both sides show the same figure (PNG is lossless, the page's devicePixelRatio is 1; the moving
# artists antialiased by the page's canvas, see pixel_mismatch); a stale piece of one curve
# already covers more than this.
MAX_MISMATCH = 0.001
DRAG_LEGS = 6  # a fast drag: up and down DRAG_LEGS times, DRAG_STEPS mouse moves each, no waits
DRAG_STEPS = 25


def assert_shows_kernel_figure(page, canvas, shots, step: str) -> None:
    """The canvas shows exactly the kernel's figure (waiting a little for a frame on its way)."""
    png = base64.b64decode(kernel_eval(page, PICTURE))
    expected = png_pixels(png)
    deadline = time.monotonic() + 3.0
    while True:
        shown = canvas_pixels(canvas)
        mismatch = pixel_mismatch(shown, expected)
        if mismatch <= MAX_MISMATCH or time.monotonic() > deadline:
            break
        page.wait_for_timeout(250)
    if mismatch > MAX_MISMATCH:
        shots.save(png, f"{step}-kernel-figure")
        shots.take(canvas, f"{step}-browser-canvas")
    assert mismatch <= MAX_MISMATCH, (
        f"after {step}, {mismatch:.3%} of the canvas' pixels differ from the figure the kernel "
        f"rendered (browser {shown.shape}, kernel {expected.shape}): stale pieces of a frame?"
    )


def fast_drag(page, x: float, y: float, y_end: float, low: float, high: float) -> None:
    """Press at (x, y), move up and down between ``low`` and ``high`` (page y) quickly, then
    release at ``y_end``: many more mouse moves than the kernel can send frames for."""
    page.mouse.move(x, y)
    page.mouse.down()
    for leg in range(DRAG_LEGS):
        page.mouse.move(x, low if leg % 2 == 0 else high, steps=DRAG_STEPS)
    page.mouse.move(x, y_end, steps=DRAG_STEPS)
    page.mouse.up()


def test_hermite_explorer_follows_slider_and_mouse(page, jupyterlab, shots):
    open_notebook(page, jupyterlab, NOTEBOOK)
    state = run_all_cells(page)
    assert all(state["counts"]), state
    assert errors_on_page(page) == []
    assert kernel_eval(page, FIND_EXPLORER) >= 1

    explorer = page.locator(f".{MARK}")
    explorer.scroll_into_view_if_needed()
    canvas = explorer.locator(FIGURE).first
    canvas.wait_for()
    start = kernel_eval(page, STATE)
    first = wait_until_stable(canvas)
    shots.take(page, "run-all")
    assert_shows_kernel_figure(page, canvas, shots, "run-all")

    # 1. The "value P" slider of the selected key (key 0), moved with the keyboard.
    slider = explorer.locator(".widget-slider", has_text="value P").locator(".noUi-handle")
    slider.focus()
    for _ in range(25):
        page.keyboard.press("ArrowRight")
    after_slider = wait_until_changed(canvas, first)
    shots.take(explorer, "after-slider")
    moved = kernel_eval(page, STATE)
    assert float(slider.get_attribute("aria-valuenow")) > start["values"][0]
    assert moved["values"][0] > start["values"][0]
    assert moved["values"][1:] == start["values"][1:]
    assert screenshot_changes(first, after_slider) > 0.002
    assert_shows_kernel_figure(page, canvas, shots, "slider")

    # 2. Drag key 2 quickly up and down many times, and release it 40 pixels above its start.
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    fx, fy = moved["keys"][2]
    x, y = box["x"] + fx * box["width"], box["y"] + fy * box["height"]
    low, high = max(box["y"] + 10, y - 120), min(box["y"] + box["height"] - 10, y + 60)
    fast_drag(page, x, y, y - 40, low, high)
    after_drag = wait_until_changed(canvas, after_slider)
    shots.take(explorer, "after-drag")
    dragged = kernel_eval(page, STATE)
    assert dragged["values"][2] > moved["values"][2] + 0.05, (moved, dragged)
    assert dragged["times"][2] == pytest.approx(moved["times"][2], abs=0.05)
    assert dragged["values"][:2] == moved["values"][:2]
    assert screenshot_changes(after_slider, after_drag) > 0.002
    assert_shows_kernel_figure(page, canvas, shots, "drag")

    assert dragged["error"] is None
    page.wait_for_timeout(1500)  # a kernel that died on the last change shows by now
    assert errors_on_page(page) == []

    # 3. a tangent handle under the pointer; refused at tangent scale 0
    drag_tangent_handle(page, explorer, canvas, shots)
    # 4. the linear explorer's time slider and readout
    drive_linear_explorer(page, shots)
    assert errors_on_page(page) == []
    shots.take(page, "final")


HANDLES = """
import json as _json
_e = _kfanim_under_test
_fig, _ax = _e.figure, _e.axes["curve"]
_h = _e.handle_points()
_pixels = _ax.transData.transform(_h)
_box = _ax.bbox
print(_json.dumps({
    "handles": [[x / _fig.bbox.width, 1.0 - y / _fig.bbox.height] for x, y in _pixels],
    "box": [_box.x0 / _fig.bbox.width, 1.0 - _box.y1 / _fig.bbox.height,
            _box.x1 / _fig.bbox.width, 1.0 - _box.y0 / _fig.bbox.height],
    "limits": [list(_ax.get_xlim()), list(_ax.get_ylim())],
    "times": [float(t) for t in _e.times], "values": [float(v) for v in _e.values],
    "tangents": [float(v) for v in _e.tangents], "scale": float(_e.scale),
    "key": int(_e.key), "error": _e.last_error,
}))
"""


def settle(page, canvas, quiet_ms: int = 500) -> bytes:
    deadline, frames = time.monotonic() + 20, -1
    while time.monotonic() < deadline and frames != frames_drawn(canvas):
        frames = frames_drawn(canvas)
        page.wait_for_timeout(quiet_ms)
    return wait_until_stable(canvas)


def to_data(canvas, state, page_point) -> tuple[float, float]:
    """A page point in the data units of the curve axes, from the axes' box and limits (the
    mapping the student sees; the limits do not change during a drag)."""
    box = canvas.bounding_box()
    fx = (page_point[0] - box["x"]) / box["width"]
    fy = (page_point[1] - box["y"]) / box["height"]
    left, top, right, bottom = state["box"]
    (x0, x1), (y0, y1) = state["limits"]
    return (
        x0 + (fx - left) / (right - left) * (x1 - x0),
        y0 + (bottom - fy) / (bottom - top) * (y1 - y0),
    )


def shown_number(slider) -> float:
    """The number a slider's readout shows (with a typographic minus)."""
    return float(slider.locator(".widget-readout").inner_text().replace("\u2212", "-"))


def shown_key(explorer) -> str:
    select = explorer.locator(".widget-dropdown select").first
    return select.evaluate("s => s.options[s.selectedIndex].text").replace("\xa0", " ")


def drag_tangent_handle(page, explorer, canvas, shots) -> None:
    tangent = explorer.locator(".widget-slider", has_text="tangent m")
    start = kernel_eval(page, HANDLES)
    box = canvas.bounding_box()
    fx, fy = start["handles"][1]  # the right handle of key 1
    x, y = box["x"] + fx * box["width"], box["y"] + fy * box["height"]
    # straight down, inside the axes: a handle stays at its time offset from the key, so a
    # vertical drag keeps it under the pointer (a sideways one only turns the tangent)
    end = (x, y + 30)
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, 16):
        page.mouse.move(x + (end[0] - x) * k / 15, y + (end[1] - y) * k / 15)
        page.wait_for_timeout(15)
    settle(page, canvas)
    held = kernel_eval(page, HANDLES)
    shots.take(explorer, "tangent-handle-dragged")
    page.mouse.up()
    assert held["limits"] == start["limits"]  # frozen while the handle is dragged
    hx, hy = held["handles"][1]
    gap = (
        (box["x"] + hx * box["width"] - end[0]) ** 2 + (box["y"] + hy * box["height"] - end[1]) ** 2
    ) ** 0.5
    assert gap <= 2.5, f"the tangent handle is {gap:.1f} px from the pointer"
    # the slope from key 1 to the pointer, in the axes' own units: the tangent times the scale
    px, py = to_data(canvas, start, end)
    slope = (py - start["values"][1]) / (px - start["times"][1]) / start["scale"]
    one_pixel = (start["limits"][1][1] - start["limits"][1][0]) / (
        box["height"] * (start["box"][3] - start["box"][1])
    )
    tolerance = 2.5 * one_pixel / (px - start["times"][1]) / start["scale"]
    assert held["tangents"][1] == pytest.approx(slope, abs=tolerance), (slope, held["tangents"])
    assert held["tangents"][1] < start["tangents"][1]
    assert held["values"] == pytest.approx(start["values"], abs=1e-12)
    assert held["times"] == pytest.approx(start["times"], abs=1e-12)
    settle(page, canvas)
    assert shown_key(explorer) == "key 1"
    shown = shown_number(tangent)
    assert shown == pytest.approx(held["tangents"][1], abs=0.006)
    assert held["error"] is None

    # tangent scale 0 (Home on its slider): a dragged handle cannot give a slope: refused
    scale = explorer.locator(".widget-slider", has_text="tangent scale").locator(".noUi-handle")
    scale.focus()
    scale.press("Home")
    deadline = time.monotonic() + 10
    while kernel_eval(page, HANDLES)["scale"] != 0.0 and time.monotonic() < deadline:
        page.wait_for_timeout(200)
    settle(page, canvas)
    zero = kernel_eval(page, HANDLES)
    assert zero["scale"] == 0.0
    fx, fy = zero["handles"][2]  # the right handle of key 2
    x, y = box["x"] + fx * box["width"], box["y"] + fy * box["height"]
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(x + 2 * k / 10, y - 30 * k / 10)
        page.wait_for_timeout(15)
    page.mouse.up()
    settle(page, canvas)
    shots.take(explorer, "tangent-drag-refused-at-scale-0")
    refused = kernel_eval(page, HANDLES)
    text = explorer.locator(".kfanim-error").inner_text()
    assert "tangent scale is 0, so a dragged handle cannot set a tangent" in text, text
    assert refused["tangents"] == zero["tangents"]
    assert shown_key(explorer) == "key 2"
    shown = shown_number(tangent)
    assert shown == pytest.approx(refused["tangents"][2], abs=0.006)
    assert errors_on_page(page) == [f".kfanim-error: {text.strip()}"]
    scale.focus()
    scale.press("End")  # a good edit clears the message
    deadline = time.monotonic() + 10
    while explorer.locator(".kfanim-error").count() and time.monotonic() < deadline:
        page.wait_for_timeout(200)
    assert explorer.locator(".kfanim-error").count() == 0


LINEAR = """
import json as _json
_e = _kfanim_under_test
print(_json.dumps({"t": float(_e.t), "times": [float(t) for t in _e.times],
                   "values": [float(v) for v in _e.line1.values]}))
"""


def drive_linear_explorer(page, shots) -> None:
    kernel_eval(page, f"_kfanim_under_test.view.remove_class('{MARK}')\nprint(0)")
    assert kernel_eval(page, find_explorer_source("LinearExplorer")) >= 1
    explorer = page.locator(f".{MARK}")
    explorer.scroll_into_view_if_needed()
    canvas = explorer.locator(FIGURE).first
    settle(page, canvas)
    state = kernel_eval(page, LINEAR)
    times, values = np.array(state["times"]), np.array(state["values"])
    slider = explorer.locator(".widget-slider", has_text="time t")
    field = slider.locator(".widget-readout")

    def shows(t: float) -> None:
        """The slider, the state and the readout at time ``t`` (the oracle: the lesson's
        formulas, written out here)."""
        deadline = time.monotonic() + 10
        while abs(kernel_eval(page, LINEAR)["t"] - t) > 1e-9 and time.monotonic() < deadline:
            page.wait_for_timeout(200)
        assert kernel_eval(page, LINEAR)["t"] == pytest.approx(t, abs=1e-9)
        settle(page, canvas)
        i = min(int(np.searchsorted(times, t, side="right")) - 1, times.size - 2)
        u = (t - times[i]) / (times[i + 1] - times[i])
        value = (1 - u) * values[i] + u * values[i + 1]
        text = " ".join(explorer.inner_text().replace("\xa0", " ").split())
        assert field.inner_text().strip() == f"{t:.2f}"
        assert f"segment {i}, u = {u:.2f}" in text, text
        assert f"= {value:.3f}" in text, (value, text)

    shows(state["t"])
    field.click()
    field.press("Control+A")
    field.type("2.75")
    field.press("Enter")
    shows(2.75)
    handle = slider.locator(".noUi-handle")
    handle.focus()
    for _ in range(5):
        handle.press("ArrowRight")
    shows(2.80)
    shots.take(explorer, "linear-at-2.80")
    handle.press("End")
    shows(float(times[-1]))
    handle.press("Home")
    shows(float(times[0]))
    shots.take(explorer, "linear-at-start")
