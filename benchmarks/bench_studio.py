"""The Keyframe Studio's latency: a time-slider change until the picture is finished.

One step sets the studio's frame slider (as a browser message does), and the studio poses the
mesh, renders the 3D view off-screen, encodes it for the image widget, moves both time cursors
and blits the timeline figure. Target: median at or below 50 ms. The parts are timed too, and
the notebook 11 key press (transform the original vertices, update the render model, render).

The figure canvas and the 3D view are given a page that draws and acknowledges every frame at
once (``_harness.connect_page``), so every picture is encoded and sent as in a browser.

The last row sends the slider change from another thread (as ipykernel 7's subshell does) and
waits until the studio's own thread, running its event loop, has rendered the new picture.
"""

from __future__ import annotations

import asyncio
import os
import threading

from ._harness import Latency, connect_page, latency

TARGET_MS = 50.0


def _connected(studio) -> None:
    for widget in (studio.figure.canvas, studio.viewer.widget):
        if hasattr(widget, "_on_frame_message"):
            connect_page(widget)


def _from_another_thread(n: int) -> Latency:
    """A slider change on another thread -> the deferred render in the studio's thread."""
    from kfanim.studio import Studio

    loop = asyncio.new_event_loop()

    async def make() -> Studio:  # made inside the loop: its viewer defers to this loop
        return Studio()

    studio = loop.run_until_complete(make())
    try:
        _connected(studio)
        last = studio.frame.max

        async def rendered(before: int) -> None:
            while studio.viewer.renders == before:
                await asyncio.sleep(0)

        def scrub(i: int) -> None:
            before = studio.viewer.renders
            frame = (7 * i + 2) % (last + 1)
            sender = threading.Thread(target=setattr, args=(studio.frame, "value", frame))
            sender.start()
            sender.join()
            loop.run_until_complete(asyncio.wait_for(rendered(before), timeout=5.0))

        return latency(
            "studio: slider on another thread -> render in the scene's thread",
            scrub,
            n=n,
            target_ms=TARGET_MS,
        )
    finally:
        studio.viewer.close()
        loop.close()


def run(quick: bool = False) -> list[Latency]:
    """Rows: slider -> finished render, its 3D and timeline parts, a notebook 11 key press."""
    os.environ.setdefault("KFANIM_3D_BACKEND", "image")
    from kfanim.studio import Studio
    from kfanim.widgets.application import keypress_explorer

    n = 12 if quick else 120
    studio = Studio()
    explorer = keypress_explorer()
    try:
        _connected(studio)
        last = studio.frame.max

        def scrub(i: int) -> None:  # a new frame each step, jumping as a dragged slider does
            studio.frame.value = (7 * i + 1) % (last + 1)

        def scene_only(i: int) -> None:
            studio.time = ((7 * i + 3) % (last + 1)) / studio.animation.fps
            pose = studio.animation.pose(studio.time)
            studio.mesh.transformed(pose[:3, :3], pose[:3, 3], out=studio._body_points)
            studio.viewer.set_points(studio.body, studio._body_points)
            studio.viewer.render()

        def cursors_only(i: int) -> None:
            x = ((7 * i + 5) % (last + 1)) / studio.animation.fps
            for cursor in (studio.timeline_cursor, studio.graph_cursor):
                cursor.set_xdata([x, x])
            studio.blitter.update()

        def key_press(i: int) -> None:
            explorer.on_key({"type": "keydown", "key": "ArrowRight" if i % 8 < 4 else "ArrowLeft"})

        return [
            latency("studio: time slider -> 3D view + timeline", scrub, n=n, target_ms=TARGET_MS),
            latency(
                "studio: 3D view only (pose, render, encode)", scene_only, n=n, target_ms=TARGET_MS
            ),
            latency("studio: timeline cursors only (blit)", cursors_only, n=n, target_ms=TARGET_MS),
            latency(
                "notebook 11: key press -> render model + render",
                key_press,
                n=n,
                target_ms=TARGET_MS,
            ),
            _from_another_thread(n),
        ]
    finally:
        studio.viewer.close()
        explorer.viewer.close()
