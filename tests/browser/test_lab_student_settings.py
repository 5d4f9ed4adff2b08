"""The lessons in a student's JupyterLab: JupyterLab's own settings, not the tests'.

The other browser tests lay out every cell of a notebook (``windowingMode: "none"``), so that an
explorer far down a lesson can always be found. A student's JupyterLab has JupyterLab's default
windowing ("contentVisibility": cells out of view are in the page but not rendered), and
``python -m benchmarks --only browser`` measures that page. Here, in that JupyterLab: the
environment's page config is in force (no busy favicon), and an explorer far down lesson 04 is
driven as a student drives it: a control point dragged under the pointer, a slider stepped with
the keyboard, the picture following both.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from .conftest import STUDENT_LAB_SETTINGS, running_jupyterlab
from .test_lab_2d import (
    ask,
    assert_drag_follows,
    eventually,
    key_expressions,
    mark_explorer,
    needs,
    no_errors,
    press,
    readout,
    run_notebook,
    settle,
    slider,
)
from .test_lab_sliders import WATCH_ICON_JS

PAGE_CONFIG_JS = "() => document.getElementById('jupyter-config-data').textContent"
WINDOWING_JS = "() => window.jupyterapp.shell.currentWidget.content.notebookConfig.windowingMode"
DEFAULT_WINDOWING = "contentVisibility"  # JupyterLab 4.2 and later
REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def student_jupyterlab(chromium_path, tmp_path_factory):
    home = tmp_path_factory.mktemp("student-jupyterlab")
    with running_jupyterlab(REPO, home, STUDENT_LAB_SETTINGS) as server:
        yield server


@needs("04_global_methods")
def test_a_students_jupyterlab_runs_lesson_04_and_follows_the_mouse(
    page, student_jupyterlab, shots
):
    run_notebook(page, student_jupyterlab, "04_global_methods")
    assert page.evaluate(WINDOWING_JS) == DEFAULT_WINDOWING
    config = json.loads(page.evaluate(PAGE_CONFIG_JS))
    assert "@jupyterlab/application-extension:faviconbusy" in config["disabledExtensions"]

    explorer, canvas = mark_explorer(page, "BezierExplorer")
    before = settle(page, canvas)
    page.evaluate(WATCH_ICON_JS)
    u = slider(explorer, "u")
    u0 = ask(page, "_e.u")
    press(u, "ArrowLeft", 5)
    assert eventually(page, lambda: abs(ask(page, "_e.u") - (u0 - 0.05)) < 1e-9)
    assert readout(u) == f"{u0 - 0.05:.2f}"
    after_steps = settle(page, canvas)
    assert after_steps != before  # the picture followed the keyboard
    _, pixel, _ = key_expressions("curve", "_e.points", 2)
    assert_drag_follows(page, canvas, pixel, ask(page, pixel), (25, 15), shots, "student-bezier")
    watch = page.evaluate("window.kfIconWatch")
    assert watch["busy"] >= 3 and watch["swaps"] == 0, watch
    no_errors(page, explorer)
    shots.take(explorer, "student-bezier-after")
