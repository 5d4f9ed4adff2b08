"""The Keyframe Studio served by Voila, in Debian's chromium: play, scrub, no error on the page.

The ``voila`` fixture starts Voila on 127.0.0.1 (a free port) on notebooks/studio.ipynb. The test
presses Play, checks the 3D view changes while it plays, pauses, drags the time slider and checks
the view and the frame readout change. Screenshots of each step are kept (``shots``).
"""

from __future__ import annotations

import time

from .conftest import screenshot_changes, wait_until_changed, wait_until_stable

VOILA_ERRORS_JS = """() => {
    const problems = [];
    const selectors = ['.kfanim-error', '.jupyter-widgets-error-widget',
                       '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]'];
    for (const selector of selectors) {
        document.querySelectorAll(selector).forEach(node => {
            problems.push(`${selector}: ${node.textContent.trim().slice(0, 300)}`);
        });
    }
    const text = document.body.innerText;
    for (const word of ['Traceback', 'Error displaying widget', 'model not found',
                        'Failed to load model class']) {
        if (text.includes(word)) problems.push(`page text contains "${word}"`);
    }
    return problems;
}"""


def voila_errors(page, uncaught) -> list[str]:
    return page.evaluate(VOILA_ERRORS_JS) + [f"uncaught: {e}" for e in uncaught]


def looks_rendered(png: bytes) -> bool:
    """A real scene: mostly the white background (a broken GL context gives black noise)."""
    import io

    import numpy as np
    from PIL import Image

    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("L"))
    return float(np.mean(pixels > 230)) > 0.5


def drag_slider(page, slider, dx: float) -> None:
    handle = slider.locator(".noUi-handle").first
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    for step in range(1, 9):
        page.mouse.move(x + dx * step / 8, y)
        page.wait_for_timeout(40)
    page.mouse.up()


def readout(slider) -> str:
    return slider.locator(".widget-readout").first.inner_text().strip()


def play_pause_and_scrub(page, root, view, start: bytes, shots, shot_of, dx: float) -> bytes:
    """Press Play in ``root``: the 3D ``view`` changes and stays a real scene; pause; drag the
    time slider by ``dx`` pixels: the frame readout and the view change. Returns the picture."""
    play = root.locator(".widget-play").first
    play.locator("button:has(.fa-play)").click()
    deadline, changed = time.monotonic() + 20, 0.0
    while time.monotonic() < deadline and changed == 0.0:
        page.wait_for_timeout(500)
        changed = screenshot_changes(start, view.screenshot())
    shots.take(shot_of, "playing")
    assert changed > 0.0, "the 3D view did not change while playing"
    # JupyterLab and Voila may send widget messages to a kernel subshell: still a real scene
    assert looks_rendered(view.screenshot())
    play.locator("button:has(.fa-pause)").click()
    paused = wait_until_stable(view, timeout=15)
    slider = root.locator(".widget-slider").first
    frame_before = readout(slider)
    drag_slider(page, slider, dx)
    scrubbed = wait_until_changed(view, paused)
    shots.take(shot_of, "scrubbed")
    assert readout(slider) != frame_before
    assert screenshot_changes(paused, scrubbed) > 0.0
    assert looks_rendered(scrubbed)
    return scrubbed


def test_studio_plays_and_scrubs_in_voila(voila, page, shots):
    uncaught: list[str] = []
    page.on("pageerror", lambda error: uncaught.append(str(error)))
    page.goto(voila.url("/"))
    studio = page.locator(".kfanim-studio")
    studio.wait_for(timeout=180_000)
    view = studio.locator(".kfanim-scene").first
    view.wait_for()
    page.wait_for_function(  # the first frame of the 3D view is drawn
        "() => { const c = document.querySelector('.kfanim-studio .kfanim-scene canvas');"
        " return c && Number(c.dataset.frames) > 0; }"
    )
    start = wait_until_stable(view)
    shots.take(page, "opened")
    assert voila_errors(page, uncaught) == []

    play_pause_and_scrub(page, studio, view, start, shots, page, dx=150)
    assert voila_errors(page, uncaught) == []


PROGRESS_JS = """() => {
    const bar = document.querySelector('.kfanim-studio .kfanim-render-progress .progress-bar');
    return bar ? parseFloat(bar.style.width || bar.style.height || '0') : -1;
}"""


def clock_text(studio) -> str:
    return studio.get_by_text("fps)").inner_text()


def gif_delays_in_link(page, name: str) -> list[int]:
    """The per-frame delays (ms) of the GIF the page offers, read by Pillow; every 30th frame
    must look like a real scene (the render ran beside the live view's OpenGL context)."""
    import base64
    import io

    from PIL import Image

    href = page.locator(f'a.kfanim-download[download="{name}"]').get_attribute("href")
    data = base64.b64decode(href.split(",", 1)[1])
    durations = []
    with Image.open(io.BytesIO(data)) as image:
        for index in range(image.n_frames):
            image.seek(index)
            durations.append(image.info["duration"])
            if index % 30 == 0:
                frame = io.BytesIO()
                image.convert("RGB").save(frame, format="png")
                assert looks_rendered(frame.getvalue()), f"frame {index} of the GIF"
    return durations


def test_the_studio_stays_live_while_it_renders_a_gif(voila, page, shots):
    """Render starts a background render: a slider step shows up at once (the kernel's clock
    and the 3D view follow in well under a second), Cancel stops it and offers no file; a
    render left to finish offers a GIF whose frame delays average 1/fps."""
    uncaught: list[str] = []
    page.on("pageerror", lambda error: uncaught.append(str(error)))
    page.goto(voila.url("/"))
    studio = page.locator(".kfanim-studio")
    studio.wait_for(timeout=180_000)
    view = studio.locator(".kfanim-scene").first
    wait_until_stable(view)
    render = studio.get_by_role("button", name="Render")
    cancel = studio.locator(".kfanim-render-cancel")
    assert not cancel.is_visible()
    render.click()
    page.wait_for_function(f"() => ({PROGRESS_JS})() > 0")
    assert cancel.is_visible() and render.is_disabled()
    shots.take(page, "rendering")

    handle = studio.locator(".widget-slider .noUi-handle").first
    latencies = []
    for _ in range(4):
        before, picture = clock_text(studio), view.screenshot()
        handle.focus()
        start = time.monotonic()
        page.keyboard.press("ArrowRight")
        page.wait_for_function(
            "(before) => [...document.querySelectorAll('.kfanim-studio .widget-html')]"
            ".some(n => n.textContent.includes('fps)') && !n.textContent.includes(before))",
            arg=before.split(" of ")[0],
            timeout=10_000,
        )
        latencies.append(time.monotonic() - start)
        assert looks_rendered(wait_until_changed(view, picture, timeout=5))
        assert 0 < page.evaluate(PROGRESS_JS) < 100, "the render ended before the test"
    print(f"slider step during the render -> kernel's clock: {[round(t, 3) for t in latencies]} s")
    assert max(latencies) < 1.0, latencies
    assert clock_text(studio).startswith("t = 0.13 s")  # 4 frames at 30 fps
    shots.take(page, "scrubbed-while-rendering")

    start = time.monotonic()
    cancel.click()
    studio.get_by_text("render cancelled: no file was written").wait_for(timeout=10_000)
    print(f"cancel -> message: {time.monotonic() - start:.2f} s")
    assert time.monotonic() - start < 3.0
    assert page.locator('a.kfanim-download[download$=".gif"]').count() == 0
    assert not render.is_disabled() and not cancel.is_visible()
    shots.take(page, "cancelled")

    render.click()
    link = page.locator('a.kfanim-download[download="loop-the-loop.gif"]')
    link.wait_for(timeout=120_000)
    shots.take(page, "rendered")
    delays = gif_delays_in_link(page, "loop-the-loop.gif")
    assert len(delays) == 180 and sum(delays) == 6000  # 6 s at 30 fps, exactly
    assert set(delays) == {30, 40}
    assert voila_errors(page, uncaught) == []
