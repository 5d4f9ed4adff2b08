"""The lessons' sliders (kfanim.widgets._slider) in a real JupyterLab and chromium, driven as a
student drives them: the real mouse on the handle and on the track (and past its end), the
keyboard on the focused handle, numbers typed into the readout. Asserted: the handle is under
the pointer and shows the value on the slider's steps, the readout, the handle's
``aria-valuenow`` and the kernel's value agree, the explorer shows it, and what cannot be a
value (text, a number past the end) changes nothing or is clipped to the range, as on an
ipywidgets slider. The slider looks like the ipywidgets slider it replaces (same elements and
classes: the page's ipywidgets styles draw it). While a slider is dragged, the kernel goes busy
and idle for every value, and the page's icon stays as it is (the environment's JupyterLab page
config turns off the busy favicon, ``jupyter-config/labconfig``).

Both tests use one run of lesson 04 (``lesson_04``: a Run All is most of a browser test's time);
the first only reads the slider's looks.
"""

from __future__ import annotations

import pytest

from .conftest import errors_on_page, new_page
from .test_lab_2d import (
    ask,
    eventually,
    mark_explorer,
    needs,
    press,
    readout,
    run_notebook,
    settle,
    slider,
    type_into,
)

HANDLE_TOLERANCE_PX = 1.5  # the handle's centre is this close to the pointer holding it


def handle_value(control) -> float:
    return float(control.locator(".noUi-handle").first.get_attribute("aria-valuenow"))


def track(control) -> dict:
    return control.locator(".noUi-base").first.bounding_box()


def handle_centre(control) -> float:
    box = control.locator(".noUi-handle").first.bounding_box()
    return box["x"] + box["width"] / 2


# Counts, from now on, the kernel's busy periods and the swaps of the page's icon (JupyterLab's
# busy favicon moves rel="icon" from one <link> to another).
WATCH_ICON_JS = """() => {
    const watch = window.kfIconWatch = {busy: 0, swaps: 0};
    new MutationObserver((changes) => {
        watch.swaps += changes.filter((c) => c.target.tagName === 'LINK').length;
    }).observe(document.head, {attributes: true, attributeFilter: ['rel'], subtree: true});
    window.jupyterapp.shell.currentWidget.sessionContext.statusChanged.connect((_, status) => {
        if (status === 'busy') watch.busy += 1;
    });
}"""


@pytest.fixture(scope="module")
def lesson_04(browser, jupyterlab):
    """A page with lesson 04 run once (Run All Cells) for this file's tests."""
    page = new_page(browser)
    run_notebook(page, jupyterlab, "04_global_methods")
    yield page
    page.context.close()


def wait_for_u(page, expected: float) -> None:
    assert eventually(page, lambda: abs(ask(page, "_e.u") - expected) < 1e-9), (
        ask(page, "_e.u"),
        expected,
    )


def agrees(page, control, expected: float) -> None:
    """Page and kernel hold ``expected``: the handle, the readout, the slider, the explorer."""
    wait_for_u(page, expected)
    assert handle_value(control) == pytest.approx(expected, abs=1e-12)
    assert readout(control) == f"{expected:.2f}"
    assert ask(page, "_e.controls['u'].value") == pytest.approx(expected, abs=1e-12)


@needs("04_global_methods")
def test_the_lesson_sliders_are_drawn_as_ipywidgets_sliders(lesson_04, shots):
    """Same elements and classes as an ipywidgets slider, so the page's ipywidgets styles give
    the same look: the label column as wide as the style says, the readout after the track, a
    round handle as tall as the track's ipywidgets handle, centred on the track."""
    page = lesson_04
    explorer, _ = mark_explorer(page, "BezierExplorer")
    u = slider(explorer, "u")
    u.scroll_into_view_if_needed()
    looks = u.evaluate(
        """(el) => {
            const handle = el.querySelector('.noUi-handle');
            const style = getComputedStyle(handle);
            const box = (q) => el.querySelector(q).getBoundingClientRect();
            const size = getComputedStyle(document.body)
                .getPropertyValue('--jp-widgets-slider-handle-size').trim();
            return {
                classes: [...el.classList],
                label: box('.widget-label').width, track: box('.noUi-base'),
                readout: box('.widget-readout'), handle: box('.noUi-handle'),
                radius: style.borderRadius, size, width: el.getBoundingClientRect().width,
                labelWidth: el.querySelector('.widget-label').style.width,
            };
        }"""
    )
    shots.take(u, "u-slider")
    for name in ("widget-slider", "widget-hslider", "widget-inline-hbox"):
        assert name in looks["classes"]
    assert looks["labelWidth"] == ask(page, "_e.controls['u'].style.description_width")
    assert looks["label"] == pytest.approx(float(looks["labelWidth"].removesuffix("px")), abs=1)
    assert looks["readout"]["x"] >= looks["track"]["x"] + looks["track"]["width"]
    assert looks["radius"] == "50%"
    assert looks["handle"]["height"] == pytest.approx(float(looks["size"].removesuffix("px")))
    track_middle = looks["track"]["y"] + looks["track"]["height"] / 2
    handle_middle = looks["handle"]["y"] + looks["handle"]["height"] / 2
    assert handle_middle == pytest.approx(track_middle, abs=1.0)
    assert looks["width"] == pytest.approx(
        float(ask(page, "_e.controls['u'].layout.width").removesuffix("px")), abs=1
    )


@needs("04_global_methods")
def test_the_u_slider_follows_the_mouse_the_keys_and_the_readout(lesson_04, shots):
    page = lesson_04
    explorer, canvas = mark_explorer(page, "BezierExplorer")
    u = slider(explorer, "u")
    u.scroll_into_view_if_needed()
    settle(page, canvas)
    start = ask(page, "_e.u")
    assert handle_value(u) == pytest.approx(start)
    shots.take(u, "start")

    # 1. the handle grabbed and dragged with the mouse to 0.30 of the track: it stays under the
    # pointer, the value is on the slider's steps (0.01), everybody agrees on it; the kernel
    # went busy for the values, and the page's icon never changed
    page.evaluate(WATCH_ICON_JS)
    box = track(u)
    y = box["y"] + box["height"] / 2
    page.mouse.move(handle_centre(u), y)
    page.mouse.down()
    target = box["x"] + 0.3 * box["width"]
    for i in range(1, 13):
        page.mouse.move(handle_centre(u) + (target - handle_centre(u)) * i / 12, y)
        page.wait_for_timeout(30)
    assert abs(handle_centre(u) - target) <= HANDLE_TOLERANCE_PX
    page.mouse.up()
    agrees(page, u, 0.3)
    watch = page.evaluate("window.kfIconWatch")
    assert watch["busy"] >= 3 and watch["swaps"] == 0, watch
    shots.take(explorer, "dragged-to-0.30")

    # 2. a press on the track moves the handle there; dragged on past the end it stops at 1
    page.mouse.move(box["x"] + 0.8 * box["width"], y)
    page.mouse.down()
    page.wait_for_timeout(100)
    assert abs(handle_centre(u) - (box["x"] + 0.8 * box["width"])) <= HANDLE_TOLERANCE_PX
    page.mouse.move(box["x"] + box["width"] + 60, y + 25, steps=6)  # past the end, off the track
    assert abs(handle_centre(u) - (box["x"] + box["width"])) <= HANDLE_TOLERANCE_PX
    page.mouse.up()
    agrees(page, u, 1.0)

    # 3. the keyboard on the handle: arrows one step, PageDown five, Home and End the ends
    press(u, "ArrowLeft", 3)
    agrees(page, u, 0.97)
    press(u, "PageDown")
    agrees(page, u, 0.92)
    press(u, "Home")
    agrees(page, u, 0.0)
    press(u, "ArrowLeft")  # at the start: nothing moves
    page.wait_for_timeout(300)
    agrees(page, u, 0.0)
    press(u, "End")
    agrees(page, u, 1.0)

    # 4. the readout: a number typed is taken as typed (not rounded to the steps), shown with
    # the slider's format; a number past the end is clipped; text changes nothing
    type_into(u, "0.337")
    wait_for_u(page, 0.337)
    assert handle_value(u) == pytest.approx(0.337)
    assert readout(u) == "0.34"
    type_into(u, "7")
    agrees(page, u, 1.0)
    type_into(u, "-0.5")
    agrees(page, u, 0.0)
    type_into(u, "half")
    page.wait_for_timeout(300)
    agrees(page, u, 0.0)
    assert errors_on_page(page) == []
    shots.take(explorer, "after-typing")
