"""Drag-to-turn, wheel zoom and double-click reset in the 3D views of lessons 06-10, in JupyterLab.

One test per notebook (each Run All costs 10-20 s) drives every 3D explorer of that notebook the
way a student does, with the real mouse (Playwright's ``page.mouse``: move, down, moves in steps,
up). For every sub-view of every explorer:

- a 300 px horizontal drag turns the camera of the pressed sub-view by 150 degrees
  (``scene.DEGREES_PER_PIXEL``), measured in the kernel: the angle between the camera's offset
  from its focus before and after, about the camera's view-up;
- the picture changes (frames drawn, canvas pixels).

And once per explorer: a drag that ends outside the picture keeps turning (the pointer is
captured) and is released when the button is (a move afterwards turns nothing); the wheel zooms
(the view angle narrows); a double click puts the camera back where it started.

Right after each Run All, ``readable.assert_readable`` checks the notebook's control labels
(none cut off) and its own layout checks, on the same run.

Lesson 09's gimbal explorer (the first one) is driven by test_lab_09.py; lesson 11 and the
Studio have their own files.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from .conftest import (
    canvas_pixels,
    errors_on_page,
    find_explorer_source,
    frames_drawn,
    kernel_eval,
    notebook_state,
    open_notebook,
    run_all_cells,
    wait_until_stable,
)
from .readable import assert_readable

REPO = Path(__file__).resolve().parents[2]
DEGREES_PER_PIXEL = 0.5  # kfanim.scene.DEGREES_PER_PIXEL (checked in the kernel below)
DRAG = 300  # pixels
STEPS = 30  # pointer moves per drag
STEP_MS = 20  # pause between moves: a 300 px drag lasts about 0.6 s, as a student's does
TOLERANCE = 0.5  # degrees

# Kernel side: every explorer of the given classes shown by this Run All (cell order; the kernel
# may have run the notebook before, for another test), its view marked with a CSS class
# kfanim-3d-<k>; what the page needs to know about each.
FIND_3D = """
import gc as _gc, json as _json
from IPython import get_ipython as _ip
import kfanim.scene as _scene
import kfanim.widgets as _widgets
_kinds = tuple(getattr(_widgets, _name) for _name in {names!r})
_out = _ip().user_ns.get("Out", {{}})
_kfanim_3d = []
for _count, _value in sorted(_out.items()):
    _new = all(_value is not _e for _e in _kfanim_3d)
    if _count >= {since} and isinstance(_value, _kinds) and _new:
        _kfanim_3d.append(_value)
for _k, _e in enumerate(_kfanim_3d):
    _e.view.add_class(f"kfanim-3d-{{_k}}")
print(_json.dumps({{"degrees_per_pixel": _scene.DEGREES_PER_PIXEL, "views": [
    {{"class": type(_e).__name__, "shape": list(_e.viewer.shape), "size": list(_e.viewer.size)}}
    for _e in _kfanim_3d]}}))
"""

CAMERA = """
import json as _json
_v = _kfanim_3d[{k}].viewer
_c = _v.plotter.renderers[{i}].camera
print(_json.dumps({{"position": list(_c.position), "focus": list(_c.focal_point),
    "up": list(_c.up), "angle": _c.view_angle, "dragging": _v._drag is not None,
    "cursor": _v.widget.cursor}}))
"""


PIXELS = """
import base64 as _b64, io as _io, json as _json
from PIL import Image as _Image
_buffer = _io.BytesIO()
_Image.fromarray(_kfanim_3d[{k}].viewer.pixels()).save(_buffer, format="png")
print(_json.dumps(_b64.b64encode(_buffer.getvalue()).decode()))
"""


def kernel_pixels(page, k: int) -> np.ndarray:
    """The last picture explorer ``k``'s viewer rendered, (height, width, 3) int."""
    import base64
    import io

    from PIL import Image

    png = base64.b64decode(kernel_eval(page, PIXELS.format(k=k)))
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def camera(page, k: int, i: int) -> dict:
    """The camera of sub-view ``i`` of explorer ``k``, once the kernel has handled every event
    (two reads in a row agree)."""
    previous = kernel_eval(page, CAMERA.format(k=k, i=i))
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        page.wait_for_timeout(150)
        current = kernel_eval(page, CAMERA.format(k=k, i=i))
        if current == previous:
            return current
        previous = current
    raise AssertionError(f"the camera of explorer {k} view {i} kept moving")


def turned(before: dict, after: dict) -> tuple[float, float]:
    """(degrees the camera turned about its view-up, change of its height along that up).

    The offset of the camera from its focus, before and after, projected on the plane
    perpendicular to the (orthogonal) view-up the turn was made about.
    """
    up = np.array(after["up"]) / np.linalg.norm(after["up"])
    offsets = [np.subtract(c["position"], c["focus"]) for c in (before, after)]
    a, b = (o - (o @ up) * up for o in offsets)
    angle = np.degrees(np.arctan2(up @ np.cross(a, b), a @ b))
    return float(angle), float(offsets[1] @ up - offsets[0] @ up)


def drag(page, x: float, y: float, dx: float) -> float:
    """Press at (x, y), move ``dx`` pixels right in STEPS steps, release; the seconds it took."""
    page.mouse.move(x, y)
    started = time.monotonic()
    page.mouse.down()
    for step in range(1, STEPS + 1):
        page.mouse.move(x + dx * step / STEPS, y)
        page.wait_for_timeout(STEP_MS)
    page.mouse.up()
    return time.monotonic() - started


def changed_fraction(before: np.ndarray, after: np.ndarray) -> float:
    difference = np.abs(before[..., :3].astype(int) - after[..., :3].astype(int)).max(axis=-1)
    return float(np.mean(difference > 24))


def drive_views(page, shots, names: list[str], expected: list[str]) -> list[str]:
    """Every 3D explorer of the open notebook: drag each sub-view, then the edge drag, the
    wheel and the double click on its first sub-view. Returns the measurements (printed)."""
    for name in set(expected):
        assert kernel_eval(page, find_explorer_source(name)) >= 1, name
    since = min(notebook_state(page)["counts"])  # the first cell of this Run All
    found = kernel_eval(page, FIND_3D.format(names=names, since=since))
    assert found["degrees_per_pixel"] == DEGREES_PER_PIXEL
    assert [v["class"] for v in found["views"]] == expected
    viewport = page.viewport_size["width"]
    report = []
    for k, info in enumerate(found["views"]):
        canvas = page.locator(f".kfanim-3d-{k} .kfanim-scene canvas").first
        canvas.scroll_into_view_if_needed()
        wait_until_stable(canvas)
        rows, columns = info["shape"]
        box = canvas.bounding_box()
        assert box["width"] == pytest.approx(info["size"][0], abs=1)
        width, height = box["width"] / columns, box["height"] / rows
        home = camera(page, k, 0)
        for i in range(rows * columns):
            row, column = divmod(i, columns)
            x = box["x"] + (column + 0.3) * width
            y = box["y"] + (row + 0.5) * height
            dx = DRAG if x + DRAG < viewport - 4 else -DRAG
            before, pixels, frames = camera(page, k, i), canvas_pixels(canvas), frames_drawn(canvas)
            seconds = drag(page, x, y, dx)
            after = camera(page, k, i)
            angle, rise = turned(before, after)
            drawn = frames_drawn(canvas) - frames
            wait_until_stable(canvas)
            change = changed_fraction(pixels, canvas_pixels(canvas))
            line = (f"{info['class']} #{k} view {i}: {dx:+d} px -> {angle:+.2f} deg, "
                    f"{drawn} frames in {seconds:.2f} s ({drawn / seconds:.0f}/s), "
                    f"{change:.0%} of the pixels changed")  # fmt: skip
            report.append(line)
            print(line)
            assert angle == pytest.approx(-DEGREES_PER_PIXEL * dx, abs=TOLERANCE), line
            assert abs(rise) < 1e-6 * np.linalg.norm(before["position"]) + 1e-9, line
            assert not after["dragging"] and after["cursor"] == "grab", line
            assert drawn >= 5, line
            assert change > 0.005, line
        shots.take(canvas, f"{k}-{info['class']}-after-drags")

        # A drag that ends outside the picture: it keeps turning, and the release is seen.
        x = box["x"] + box["width"] - 20
        dx = DRAG if x + DRAG < viewport - 4 else -DRAG
        if dx < 0:
            x = box["x"] + 20
        view = min(columns - 1, int((x - box["x"]) / width))
        before = camera(page, k, view)
        drag(page, x, box["y"] + height / 2, dx)
        after = camera(page, k, view)
        angle, _ = turned(before, after)
        assert angle == pytest.approx(-DEGREES_PER_PIXEL * dx, abs=TOLERANCE), (k, angle)
        assert not after["dragging"] and after["cursor"] == "grab"
        page.mouse.move(box["x"] + width / 2, box["y"] + height / 2, steps=5)  # no button
        page.mouse.move(box["x"] + width / 2 + 60, box["y"] + height / 2, steps=5)
        assert camera(page, k, view) == after, "a move after the release turned the camera"
        report.append(f"{info['class']} #{k}: a drag ending outside turned {angle:+.2f} deg")

        # The wheel zooms in the view under the pointer; a double click puts it back.
        page.mouse.move(box["x"] + width / 2, box["y"] + height / 2)
        zoom_from = camera(page, k, 0)
        for _ in range(3):
            page.mouse.wheel(0, -120)
            page.wait_for_timeout(60)
        zoomed = camera(page, k, 0)
        assert zoomed["angle"] < zoom_from["angle"] * 0.85, (zoom_from["angle"], zoomed["angle"])
        shots.take(canvas, f"{k}-{info['class']}-zoomed")
        page.mouse.dblclick(box["x"] + width / 2, box["y"] + height / 2)
        reset = camera(page, k, 0)
        for field in ("position", "focus"):
            np.testing.assert_allclose(reset[field], home[field], atol=1e-6, err_msg=field)
        assert reset["angle"] == pytest.approx(home["angle"])
        shots.take(canvas, f"{k}-{info['class']}-reset")

        # What the page shows is what the kernel rendered: the JPEG frame decoded in the page
        # (ImageDecoder in Chromium) against the kernel's own pixels, within JPEG's error.
        wait_until_stable(canvas)
        shown = canvas_pixels(canvas)[..., :3].astype(int)
        rendered = kernel_pixels(page, k)
        assert shown.shape == rendered.shape, (shown.shape, rendered.shape)
        error = np.abs(shown - rendered)
        assert error.mean() < 2.0 and np.percentile(error, 99.9) < 40, (
            f"{info['class']} #{k}: the page's picture differs from the kernel's render: "
            f"mean {error.mean():.2f}, 99.9th percentile {np.percentile(error, 99.9):.0f}"
        )
    assert errors_on_page(page) == []
    return report


def run_notebook(page, jupyterlab, notebook: str, shots):
    """Open and run ``notebook`` as a student does; no errors, and every label readable."""
    if not (REPO / "notebooks" / f"{notebook}.ipynb").exists():
        pytest.skip(f"notebooks/{notebook}.ipynb is not written yet")
    open_notebook(page, jupyterlab, notebook)
    run_all_cells(page)
    assert errors_on_page(page) == []
    assert_readable(page, shots, notebook)


def test_lesson_05_drag_turns_the_rigid_transform_view(jupyterlab, page, shots):
    run_notebook(page, jupyterlab, "06_rotation_matrices", shots)
    drive_views(page, shots, ["RigidTransformExplorer"], ["RigidTransformExplorer"])


def test_lesson_06_drag_turns_the_matrix_interpolation_views(jupyterlab, page, shots):
    run_notebook(page, jupyterlab, "07_matrix_interpolation", shots)
    drive_views(page, shots, ["MatrixLerpExplorer"], ["MatrixLerpExplorer"])


def test_lesson_07_drag_turns_every_angles_view(jupyterlab, page, shots):
    run_notebook(page, jupyterlab, "08_fixed_and_euler_angles", shots)
    names = ["AnglesExplorer", "FixedEulerExplorer"]
    drive_views(page, shots, names, ["AnglesExplorer", "AnglesExplorer", "FixedEulerExplorer"])


def test_lesson_08_drag_turns_the_euler_interpolation_views(jupyterlab, page, shots):
    run_notebook(page, jupyterlab, "09_gimbal_lock", shots)
    drive_views(page, shots, ["EulerInterpolationExplorer"], ["EulerInterpolationExplorer"])


def test_lesson_09_drag_turns_the_interpolation_comparison_views(jupyterlab, page, shots):
    run_notebook(page, jupyterlab, "10_quaternions_and_slerp", shots)
    names = ["InterpolationComparisonExplorer"]
    drive_views(page, shots, names, names)
