"""The Studio's 3D view in Voila, in Debian's chromium: drag to turn, wheel zoom, double click.

Voila gives the page no way to ask the kernel, so the turn is measured on the picture itself:
at 0.5 degrees per pixel (``kfanim.scene.DEGREES_PER_PIXEL``) a 300 px drag turns the camera
150 degrees (the picture changes), and 420 px more, in a second drag that ends outside the
picture (the pointer is captured), complete a full turn: the picture is the one the Studio
opened with. A drag of 300 + 400 px (350 degrees) does not come back. The wheel zooms; a double
click puts the camera back (the opening picture again).
"""

from __future__ import annotations

import time

import numpy as np

from .conftest import canvas_pixels, frames_drawn, wait_until_stable
from .test_voila_studio import voila_errors

STEPS = 30
STEP_MS = 20


def drag(page, x: float, y: float, dx: float) -> tuple[float, int]:
    page.mouse.move(x, y)
    started = time.monotonic()
    page.mouse.down()
    for step in range(1, STEPS + 1):
        page.mouse.move(x + dx * step / STEPS, y)
        page.wait_for_timeout(STEP_MS)
    page.mouse.up()
    return time.monotonic() - started


def far(before: np.ndarray, after: np.ndarray) -> float:
    """Fraction of pixels that differ by more than JPEG noise (24 of 255 in some channel)."""
    difference = np.abs(before[..., :3].astype(int) - after[..., :3].astype(int)).max(axis=-1)
    return float(np.mean(difference > 24))


def settled(page, canvas) -> np.ndarray:
    """The canvas' pixels once the kernel has sent every frame (no new frame for 0.6 s)."""
    frames = -1
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and frames != frames_drawn(canvas):
        frames = frames_drawn(canvas)
        page.wait_for_timeout(600)
    wait_until_stable(canvas)
    return canvas_pixels(canvas)


def test_the_studio_view_turns_half_a_degree_per_pixel_zooms_and_resets(voila, page, shots):
    uncaught: list[str] = []
    page.on("pageerror", lambda error: uncaught.append(str(error)))
    page.goto(voila.url("/"))
    studio = page.locator(".kfanim-studio")
    studio.wait_for(timeout=180_000)
    canvas = studio.locator(".kfanim-scene canvas").first
    canvas.wait_for()
    page.wait_for_function(
        "() => { const c = document.querySelector('.kfanim-studio .kfanim-scene canvas');"
        " return c && Number(c.dataset.frames) > 0; }"
    )
    canvas.scroll_into_view_if_needed()
    opened = settled(page, canvas)
    shots.take(canvas, "opened")
    box = canvas.bounding_box()
    width = page.viewport_size["width"]
    y = box["y"] + box["height"] / 2
    sign = 1 if box["x"] + box["width"] + 340 < width else -1  # room to end outside the picture
    start = box["x"] + box["width"] * (0.2 if sign > 0 else 0.8)

    frames = frames_drawn(canvas)
    seconds = drag(page, start, y, sign * 300)
    half = settled(page, canvas)
    drawn = frames_drawn(canvas) - frames
    print(f"Studio: 300 px drag, {drawn} frames in {seconds:.2f} s ({drawn / seconds:.0f}/s)")
    shots.take(canvas, "turned-150")
    assert drawn >= 5
    assert far(opened, half) > 0.01, "a 300 px drag did not turn the view"

    # 420 px more, ending 320 px outside the picture: 720 px in all, a full turn.
    edge = box["x"] + (box["width"] - 100 if sign > 0 else 100)
    drag(page, edge, y, sign * 420)
    full = settled(page, canvas)
    shots.take(canvas, "turned-360")
    assert far(opened, full) < 0.002, f"720 px did not make a full turn: {far(opened, full):.3f}"
    # Released outside: moving over the picture without a button turns nothing.
    page.mouse.move(box["x"] + box["width"] / 2, y, steps=6)
    page.mouse.move(box["x"] + box["width"] / 2 + 80, y, steps=6)
    assert far(full, settled(page, canvas)) < 0.002, "a move after the release turned the view"

    drag(page, start, y, sign * 300)
    drag(page, edge, y, sign * 400)  # 700 px: 350 degrees, not a full turn
    short = settled(page, canvas)
    assert far(opened, short) > 0.005, "700 px came back: the turn is not 0.5 degrees per pixel"

    page.mouse.move(box["x"] + box["width"] / 2, y)
    for _ in range(3):
        page.mouse.wheel(0, -120)
        page.wait_for_timeout(60)
    zoomed = settled(page, canvas)
    shots.take(canvas, "zoomed")
    assert far(short, zoomed) > 0.01, "the wheel did not zoom"
    page.mouse.dblclick(box["x"] + box["width"] / 2, y)
    reset = settled(page, canvas)
    shots.take(canvas, "double-click")
    assert far(opened, reset) < 0.002, "a double click did not put the camera back"
    assert voila_errors(page, uncaught) == []
