"""Lesson 09 in a real JupyterLab and chromium: run all cells, turn the gimbal's pitch.

The student moves the pitch slider of the gimbal explorer with the keyboard. Its 3D view (the
rendered picture of the scene: the tests run the "image" 3D backend) must change, and must show
the new pitch: it is compared with a picture of the same angles rendered here, in the test's own
process. No cell may show an error, and the kernel must not die.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np
import pytest

from .conftest import (
    MARK,
    canvas_pixels,
    errors_on_page,
    find_explorer_source,
    frames_drawn,
    kernel_eval,
    open_notebook,
    run_all_cells,
    screenshot_changes,
    wait_until_changed,
    wait_until_stable,
)

NOTEBOOK = "09_gimbal_lock"
REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(
    not (REPO / "notebooks" / f"{NOTEBOOK}.ipynb").exists(),
    reason=f"notebooks/{NOTEBOOK}.ipynb is not written yet",
)

# Kernel side: mark the notebook's first gimbal explorer (by cell order) so the page can find it.
FIND_EXPLORER = find_explorer_source("GimbalExplorer")
STATE = """
import json as _json
import numpy as _np
from kfanim import default_mesh as _default_mesh
_e = _kfanim_under_test
print(_json.dumps({
    "angles": [float(a) for a in _e.angles()],
    "order": _e.order,
    "size": list(_e.viewer.size),
    "default_mesh": bool(_np.array_equal(_e.mesh.vertices, _default_mesh().vertices)),
    "error": _e.last_error,
}))
"""


def reference_view(state: dict) -> np.ndarray:
    """The gimbal at the kernel's angles, rendered in this process: what the view must show."""
    from PIL import Image

    from kfanim.widgets import GimbalExplorer

    explorer = GimbalExplorer(state["angles"], state["order"], size=tuple(state["size"]))
    return np.asarray(Image.open(io.BytesIO(explorer.viewer.screenshot())).convert("RGB"))


def far_pixels(shown: np.ndarray, reference: np.ndarray) -> float:
    """Fraction of the view's pixels far (> 40 of 255) from the reference picture's.

    ``shown`` is the canvas' own pixels (``canvas_pixels``): a screenshot of the element would
    resample them when the page places it at a fractional position.
    """
    shown = shown[..., :3]
    assert shown.shape == reference.shape, (shown.shape, reference.shape)
    difference = np.abs(shown.astype(int) - reference.astype(int)).max(axis=-1)
    return float(np.mean(difference > 40))


def test_pitch_slider_turns_the_3d_view(page, jupyterlab, shots):
    open_notebook(page, jupyterlab, NOTEBOOK)
    run_all_cells(page)
    assert errors_on_page(page) == []
    assert kernel_eval(page, FIND_EXPLORER) >= 1

    explorer = page.locator(f".{MARK}")
    explorer.scroll_into_view_if_needed()
    view = explorer.locator(".kfanim-scene canvas").first
    view.wait_for()
    view.scroll_into_view_if_needed()
    slider = explorer.locator(".widget-slider", has_text=re.compile("pitch", re.IGNORECASE))
    handle = slider.first.locator(".noUi-handle")
    before = wait_until_stable(view)
    before_pixels = canvas_pixels(view)
    frames = frames_drawn(view)
    pitch = float(handle.get_attribute("aria-valuenow"))
    start = kernel_eval(page, STATE)
    shots.take(explorer, "run-all")

    handle.focus()
    for _ in range(40):  # 1 degree a step
        page.keyboard.press("ArrowRight")
    wait_until_changed(view, before)
    page.wait_for_timeout(1500)  # the last of the queued renders; a kernel that died shows now
    after = wait_until_stable(view)
    after_pixels = canvas_pixels(view)
    shots.take(explorer, "after-pitch")
    assert errors_on_page(page) == []

    state = kernel_eval(page, STATE)
    assert float(handle.get_attribute("aria-valuenow")) == pytest.approx(pitch + 40.0)
    assert np.degrees(state["angles"][1]) == pytest.approx(pitch + 40.0)
    assert frames_drawn(view) > frames
    assert screenshot_changes(before, after) > 0.01
    assert state["error"] is None
    if state["default_mesh"]:
        # The view shows the new pitch (not a stale or garbled render of the old one).
        assert far_pixels(before_pixels, reference_view(start)) < 0.02
        assert far_pixels(after_pixels, reference_view(state)) < 0.02
        assert far_pixels(after_pixels, reference_view(start)) > 0.04
    shots.take(page, "final")
