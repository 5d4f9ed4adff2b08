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
    page.wait_for_function(
        "() => { const img = document.querySelector('.kfanim-studio .kfanim-scene');"
        " return img && img.complete && img.naturalWidth > 0; }"
    )
    start = wait_until_stable(view)
    shots.take(page, "opened")
    assert voila_errors(page, uncaught) == []

    play_pause_and_scrub(page, studio, view, start, shots, page, dx=150)
    assert voila_errors(page, uncaught) == []
