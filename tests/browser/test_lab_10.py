"""Notebook 10 in JupyterLab, in Debian's chromium: run all cells, a key press, play, scrub.

The key press goes to the 3D view of the key-press explorer: the mouse points at it (ipyevents
then takes the keyboard), ArrowRight steps to the next key frame and the picture changes; the
kernel confirms what the handler did.
"""

from __future__ import annotations

import time

from .conftest import (
    errors_on_page,
    kernel_eval,
    open_notebook,
    run_all_cells,
    screenshot_changes,
    wait_until_changed,
    wait_until_stable,
)
from .test_voila_studio import drag_slider, looks_rendered, readout


def test_lesson_10_key_press_play_and_scrub(jupyterlab, page, shots):
    open_notebook(page, jupyterlab, "10_application")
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

    play = explorer.locator(".widget-play").first
    play.locator("button:has(.fa-play)").click()
    deadline, changed = time.monotonic() + 20, 0.0
    while time.monotonic() < deadline and changed == 0.0:
        page.wait_for_timeout(500)
        changed = screenshot_changes(after_yaw, view.screenshot())
    shots.take(explorer, "playing")
    assert changed > 0.0, "the 3D view did not change while playing"
    # JupyterLab sends widget messages to a kernel subshell (another thread): still a scene
    assert looks_rendered(view.screenshot())
    play.locator("button:has(.fa-pause)").click()
    paused = wait_until_stable(view, timeout=15)

    slider = explorer.locator(".widget-slider").first
    frame_before = readout(slider)
    drag_slider(page, slider, 120)
    scrubbed = wait_until_changed(view, paused)
    shots.take(explorer, "scrubbed")
    assert readout(slider) != frame_before
    assert screenshot_changes(paused, scrubbed) > 0.0
    assert looks_rendered(scrubbed) and looks_rendered(after_key)
    assert errors_on_page(page) == []
