"""Notebook 11 in JupyterLab, in Debian's chromium: run all cells, a key press, play, scrub;
drag, zoom and double click in both views of the key-press explorer.

The key press goes to the 3D view of the key-press explorer: the mouse points at it (ipyevents
then takes the keyboard), ArrowRight steps to the next key frame and the picture changes; the
kernel confirms what the handler did. A click on the picture, then ArrowRight, does the same.
"""

from __future__ import annotations

import numpy as np
import pytest

from .conftest import (
    canvas_pixels,
    errors_on_page,
    kernel_eval,
    notebook_state,
    open_notebook,
    run_all_cells,
    wait_until_changed,
    wait_until_stable,
)
from .test_lab_3d import FIND_3D, camera, drive_views
from .test_voila_studio import looks_rendered, play_pause_and_scrub


def test_lesson_10_key_press_play_and_scrub(jupyterlab, page, shots):
    open_notebook(page, jupyterlab, "11_application")
    run_all_cells(page)
    assert errors_on_page(page) == []
    explorer = page.locator(".kfanim-keypress").first
    explorer.scroll_into_view_if_needed()
    view = explorer.locator(".kfanim-scene").first
    view.wait_for()
    start = wait_until_stable(view)
    shots.take(explorer, "explorer")

    kernel_eval(page, "explorer.on_key({'type': 'keydown', 'key': 'r'}); print(1)")
    box = view.bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.8, box["y"] + box["height"] * 0.2)
    page.wait_for_timeout(300)
    page.keyboard.press("ArrowRight")
    after_key = wait_until_changed(view, start)
    shots.take(explorer, "after-ArrowRight")
    action = kernel_eval(page, "import json; print(json.dumps(explorer.last_action))")
    assert action.startswith("ArrowRight: next key frame"), action
    page.keyboard.press("d")
    after_yaw = wait_until_changed(view, after_key)
    action = kernel_eval(page, "import json; print(json.dumps(explorer.last_action))")
    assert action.startswith("d: yaw right"), action
    page.mouse.move(box["x"] - 50, box["y"] - 50)  # leave the picture: keys go to the page again

    play_pause_and_scrub(page, explorer, view, after_yaw, shots, explorer, dx=120)
    assert looks_rendered(after_key)
    assert errors_on_page(page) == []


KEYPRESS_STATE = """
import json as _json
_e = _kfanim_3d[0]
print(_json.dumps({"time": float(_e.time), "action": _e.last_action, "error": _e.last_error,
                   "key_times": [float(t) for t in _e.key_times]}))
"""


def test_lesson_10_both_views_turn_zoom_and_reset_and_a_click_takes_the_keys(
    jupyterlab, page, shots
):
    open_notebook(page, jupyterlab, "11_application")
    run_all_cells(page)
    assert errors_on_page(page) == []
    since = min(notebook_state(page)["counts"])
    kernel_eval(page, FIND_3D.format(names=["KeyPressExplorer"], since=since))
    home = camera(page, 0, 1)  # the close-up as the notebook left it
    # Both views: a 300 px drag turns the pressed one 150 degrees; the edge drag; the wheel
    # and the double click on the whole flight.
    drive_views(page, shots, ["KeyPressExplorer"], ["KeyPressExplorer"])

    canvas = page.locator(".kfanim-3d-0 .kfanim-scene canvas").first
    box = canvas.bounding_box()
    closeup = (box["x"] + box["width"] * 0.75, box["y"] + box["height"] * 0.5)
    shots.take(canvas, "closeup-turned")
    page.mouse.move(*closeup)
    for _ in range(4):
        page.mouse.wheel(0, -120)
        page.wait_for_timeout(60)
    zoomed = camera(page, 0, 1)
    assert zoomed["angle"] < home["angle"] * 0.8, (home["angle"], zoomed["angle"])
    shots.take(canvas, "closeup-zoomed")
    page.mouse.dblclick(*closeup)
    reset = camera(page, 0, 1)
    np.testing.assert_allclose(reset["position"], home["position"], atol=1e-6)
    np.testing.assert_allclose(reset["focus"], home["focus"], atol=1e-6)
    assert reset["angle"] == pytest.approx(home["angle"])
    shots.take(canvas, "closeup-after-double-click")

    # A click on the picture (no drag: the camera stays) gives it the keys: ArrowRight steps
    # to the next key frame, and the close-up follows the airplane there.
    before = kernel_eval(page, KEYPRESS_STATE)
    pixels = canvas_pixels(canvas)
    page.mouse.click(*closeup)
    page.keyboard.press("ArrowRight")
    page.wait_for_timeout(500)
    after = kernel_eval(page, KEYPRESS_STATE)
    wait_until_stable(canvas)
    later = [t for t in before["key_times"] if t > before["time"] + 1e-9]
    assert after["time"] == pytest.approx(later[0]), (before, after)
    number = before["key_times"].index(later[0]) + 1
    assert after["action"].startswith(f"ArrowRight: next key frame: key frame {number} "), after
    assert after["error"] is None
    assert float(np.mean(np.any(canvas_pixels(canvas) != pixels, axis=-1))) > 0.01
    moved = camera(page, 0, 1)
    assert np.linalg.norm(np.subtract(moved["focus"], home["focus"])) > 0.1  # followed
    shots.take(canvas, "after-click-and-ArrowRight")
    assert errors_on_page(page) == []
