"""Lesson 08 in a real JupyterLab and chromium: run all cells, turn the gimbal's pitch.

The student moves the pitch slider of the gimbal explorer with the keyboard; its 3D view (the
rendered image of the scene: the tests run the "image" 3D backend) must change, and no cell may
show an error.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from .conftest import (
    errors_on_page,
    open_notebook,
    run_all_cells,
    screenshot_changes,
    wait_until_changed,
    wait_until_stable,
)

NOTEBOOK = "08_gimbal_lock"
REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(
    not (REPO / "notebooks" / f"{NOTEBOOK}.ipynb").exists(),
    reason=f"notebooks/{NOTEBOOK}.ipynb is not written yet",
)


def test_pitch_slider_turns_the_3d_view(page, jupyterlab, shots):
    open_notebook(page, jupyterlab, NOTEBOOK)
    run_all_cells(page)
    assert errors_on_page(page) == []

    # The first output that has a pitch slider and a rendered 3D view is the gimbal explorer.
    pitch_sliders = page.locator(".widget-slider", has_text=re.compile("pitch", re.IGNORECASE))
    explorer = (
        page.locator(".jp-OutputArea-output")
        .filter(has=pitch_sliders)
        .filter(has=page.locator("img.widget-image"))
    )
    assert explorer.count() >= 1, "no output with a pitch slider and a 3D view"
    explorer = explorer.first
    explorer.scroll_into_view_if_needed()
    view = explorer.locator("img.widget-image").first
    view.wait_for()
    slider = explorer.locator(".widget-slider", has_text=re.compile("pitch", re.IGNORECASE))
    handle = slider.first.locator(".noUi-handle")
    before = wait_until_stable(view)
    source = view.get_attribute("src")
    pitch = float(handle.get_attribute("aria-valuenow"))
    shots.take(explorer, "run-all")

    handle.focus()
    for _ in range(40):  # 1 degree a step
        page.keyboard.press("ArrowRight")
    after = wait_until_changed(view, before)
    shots.take(explorer, "after-pitch")

    assert float(handle.get_attribute("aria-valuenow")) > pitch
    assert view.get_attribute("src") != source
    assert screenshot_changes(before, after) > 0.01
    page.wait_for_timeout(1500)  # a kernel that died on the last change shows by now
    assert errors_on_page(page) == []
    shots.take(page, "final")
