"""Lesson 02 in a real JupyterLab and chromium: run all cells, then use the Hermite explorer.

A student moves the "value P" slider with the keyboard and drags a key with the mouse; the
plot must change, the explorer's state must follow, and no cell may show an error.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from .conftest import (
    errors_on_page,
    kernel_eval,
    open_notebook,
    run_all_cells,
    screenshot_changes,
    wait_until_changed,
    wait_until_stable,
)

NOTEBOOK = "02_linear_and_hermite"
REPO = Path(__file__).resolve().parents[2]
MARK = "kfanim-under-test"  # a CSS class the test puts on the explorer's view

pytestmark = pytest.mark.skipif(
    not (REPO / "notebooks" / f"{NOTEBOOK}.ipynb").exists(),
    reason=f"notebooks/{NOTEBOOK}.ipynb is not written yet",
)

# Kernel side: find the notebook's first Hermite explorer (by cell order), mark its view so the
# page can find it, and say where it draws each key (as fractions of the figure, from the top
# left) so the mouse can press on one.
FIND_EXPLORER = f"""
import gc as _gc, json as _json
from IPython import get_ipython as _ip
from kfanim.widgets import HermiteExplorer as _Hermite
_out = _ip().user_ns.get("Out", {{}})
_found = [v for _, v in sorted(_out.items()) if isinstance(v, _Hermite)]
_found = _found or [o for o in _gc.get_objects() if isinstance(o, _Hermite)]
_kfanim_under_test = _found[0]
_kfanim_under_test.view.add_class("{MARK}")
print(_json.dumps(len(_found)))
"""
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


def test_hermite_explorer_follows_slider_and_mouse(page, jupyterlab, shots):
    open_notebook(page, jupyterlab, NOTEBOOK)
    state = run_all_cells(page)
    assert all(state["counts"]), state
    assert errors_on_page(page) == []
    assert kernel_eval(page, FIND_EXPLORER) >= 1

    explorer = page.locator(f".{MARK}")
    explorer.scroll_into_view_if_needed()
    canvas = explorer.locator(".jupyter-matplotlib-canvas-div").first
    canvas.wait_for()
    start = kernel_eval(page, STATE)
    first = wait_until_stable(canvas)
    shots.take(page, "run-all")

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

    # 2. Drag key 2 upwards by 40 pixels with the mouse.
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    fx, fy = moved["keys"][2]
    x, y = box["x"] + fx * box["width"], box["y"] + fy * box["height"]
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x, y - 20, steps=4)
    page.mouse.move(x, y - 40, steps=4)
    page.mouse.up()
    after_drag = wait_until_changed(canvas, after_slider)
    shots.take(explorer, "after-drag")
    dragged = kernel_eval(page, STATE)
    assert dragged["values"][2] > moved["values"][2] + 0.05, (moved, dragged)
    assert dragged["times"][2] == pytest.approx(moved["times"][2], abs=0.05)
    assert dragged["values"][:2] == moved["values"][:2]
    assert screenshot_changes(after_slider, after_drag) > 0.002

    assert dragged["error"] is None
    page.wait_for_timeout(1500)  # a kernel that died on the last change shows by now
    assert errors_on_page(page) == []
    shots.take(page, "final")
