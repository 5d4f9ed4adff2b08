"""Lesson 02 in a real JupyterLab and chromium: run all cells, then use the Hermite explorer.

A student moves the "value P" slider with the keyboard and drags a key with the mouse; the
plot must change, the explorer's state must follow, and no cell may show an error.

After each step, once the canvas has stopped changing, the pixels the browser shows must be the
figure the kernel rendered: a fast, long drag sends many more pointer moves than the kernel can
draw frames for, and every frame is a diff against what the page has, so a frame lost or drawn
out of order would leave stale pieces of old curves on the canvas.
"""

from __future__ import annotations

import base64
import time
from pathlib import Path

import pytest

from .conftest import (
    FIGURE,
    MARK,
    canvas_pixels,
    errors_on_page,
    find_explorer_source,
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

# Kernel side: the pixels of the explorer's figure as Agg last rendered them (what the last
# frame sent to the browser was made from), as a base64 PNG.
PICTURE = """
import base64 as _b64, io as _io, json as _json
import numpy as _np
from PIL import Image as _Image
_rgba = _np.asarray(_kfanim_under_test.figure.canvas.get_renderer().buffer_rgba())
_png = _io.BytesIO()
_Image.fromarray(_rgba).save(_png, format="png", compress_level=1)
print(_json.dumps(_b64.b64encode(_png.getvalue()).decode("ascii")))
"""
# Both sides hold the same Agg pixels (PNG is lossless, the page's devicePixelRatio is 1), so
# they should be equal; a stale piece of one curve already covers more than this.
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
    shots.take(page, "final")
