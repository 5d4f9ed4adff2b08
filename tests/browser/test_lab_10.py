"""Notebook 10 in JupyterLab, in Debian's chromium: run all cells, a key press, play, scrub.

The key press goes to the 3D view of the key-press explorer: the mouse points at it (ipyevents
then takes the keyboard), ArrowRight steps to the next key frame and the picture changes; the
kernel confirms what the handler did.
"""

from __future__ import annotations

from .conftest import (
    errors_on_page,
    kernel_eval,
    open_notebook,
    run_all_cells,
    wait_until_changed,
    wait_until_stable,
)
from .test_voila_studio import looks_rendered, play_pause_and_scrub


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

    play_pause_and_scrub(page, explorer, view, after_yaw, shots, explorer, dx=120)
    assert looks_rendered(after_key)
    assert errors_on_page(page) == []
