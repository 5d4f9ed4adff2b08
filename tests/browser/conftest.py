"""Real-browser harness: JupyterLab (or Voila) on 127.0.0.1, driven by Debian's chromium.

Fixtures
--------
``chromium_path``  Debian's chromium (``/usr/bin/chromium`` or on PATH). Missing: the test fails
                   when ``CI=true``, and is skipped with the reason everywhere else.
``jupyterlab``     a JupyterLab server on a free port with a token, rooted at the repository, with
                   its own empty config/workspace folders (no old tabs reopen); a ``Server``.
``voila``          Voila serving notebooks/studio.ipynb on a free port; a ``Server``.
``browser``        a headless chromium (Playwright, sync API) for the whole session.
``page``           a fresh browser context and page for one test (nothing kept between tests).
``shots``          saves numbered screenshots of each step of a test; they are copied to
                   ``$KFANIM_SHOTS_DIR/<test>/`` (default: ``<pytest basetemp>/shots``).

Helpers
-------
``open_notebook(page, server, path)``, ``run_all_cells(page)``, ``errors_on_page(page)`` (error
outputs, stderr tracebacks, ``.kfanim-error`` messages, broken widgets, a kernel that died),
``wait_until_stable(locator)``, ``wait_until_changed(locator, before)``,
``screenshot_changes(before, after)``, ``kernel_eval(page, code)`` (ask the notebook's kernel,
e.g. where an explorer draws a key), and ``canvas_pixels(locator)``, ``png_pixels(png)``,
``pixel_mismatch(shown, expected)`` (compare what a live canvas shows with the kernel's figure),
``frames_drawn(locator)``.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
# A student's JupyterLab is JupyterLab's defaults; these are for any test server: never save
# the lesson notebooks (their stored outputs are the repository's), no "get notified about
# Jupyter news?" prompt over the page.
STUDENT_LAB_SETTINGS = {
    "@jupyterlab/docmanager-extension/plugin": {"autosave": False},
    "@jupyterlab/apputils-extension/notification": {"fetchNews": "false"},
}
# The tests' JupyterLab adds: every cell laid out in the page ("none": with windowing, a cell
# scrolled out of view may not be in the DOM or not laid out, so an explorer far down a long
# lesson could not be found, marked or measured by the tests). python -m benchmarks measures a
# student's page, with JupyterLab's default windowing ("contentVisibility").
LAB_SETTINGS = {
    **STUDENT_LAB_SETTINGS,
    "@jupyterlab/notebook-extension/tracker": {"windowingMode": "none"},
}
SERVER_START_TIMEOUT = 90.0  # seconds: a cold JupyterLab on a busy 2-core machine is slow
RUN_ALL_TIMEOUT = 120.0


def pytest_collection_modifyitems(items):
    here = Path(__file__).parent
    for item in items:
        if here in Path(item.path).parents:
            item.add_marker(pytest.mark.browser)


def skip_or_fail(reason: str):
    """In CI a missing browser (or Playwright) fails the test; elsewhere it is skipped."""
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true and {reason}", pytrace=False)
    pytest.skip(reason)


def find_chromium() -> str | None:
    for candidate in ("/usr/bin/chromium", "chromium", "chromium-browser"):
        path = shutil.which(candidate)
        if path:
            return path
    return None


@pytest.fixture(scope="session")
def chromium_path() -> str:
    path = find_chromium()
    if path is None:
        skip_or_fail(
            "Debian's chromium is not installed (apt-get install chromium); "
            "the browser tests drive it through Playwright"
        )
    return path


# -- servers ----------------------------------------------------------------------------------
@dataclass
class Server:
    """A server started for the tests: its base URL, its token and its log file."""

    base_url: str
    token: str
    log: Path

    def url(self, path: str = "/", query: str = "") -> str:
        """An address on the server, with the token so the browser is let in."""
        parts = [part for part in (query, f"token={self.token}" if self.token else "") if part]
        return f"{self.base_url}{path}" + ("?" + "&".join(parts) if parts else "")


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_for_http(url: str, process: subprocess.Popen, log: Path, timeout: float) -> None:
    """Poll ``url`` until it answers 200; fail with the server's log if it dies or times out."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"the server exited ({process.returncode}):\n{log.read_text()[-4000:]}")
        try:
            with urllib.request.urlopen(url, timeout=5) as response:
                if response.status == 200:
                    return
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass
        time.sleep(0.3)
    pytest.fail(f"the server did not answer {url} in {timeout:.0f} s:\n{log.read_text()[-4000:]}")


def start_server(command: list[str], env: dict, log: Path, cwd: Path = REPO) -> subprocess.Popen:
    handle = log.open("w")
    process = subprocess.Popen(
        command, cwd=cwd, env=env, stdout=handle, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
    )
    handle.close()
    return process


def stop_server(process: subprocess.Popen) -> None:
    process.terminate()
    try:
        process.wait(timeout=20)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait(timeout=10)


def server_env(home: Path, lab_settings: dict | None = None) -> dict:
    """The environment of a test server: its own Jupyter config, runtime and data folders, and
    JupyterLab settings (``LAB_SETTINGS`` unless given)."""
    env = dict(os.environ)
    for name in ("JUPYTER_CONFIG_DIR", "JUPYTER_RUNTIME_DIR", "IPYTHONDIR"):
        folder = home / name.lower()
        folder.mkdir(parents=True, exist_ok=True)
        env[name] = str(folder)
    for plugin, setting in (LAB_SETTINGS if lab_settings is None else lab_settings).items():
        path = home / "lab-settings" / f"{plugin}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(setting))
    env["JUPYTERLAB_SETTINGS_DIR"] = str(home / "lab-settings")
    env["PYTHONUNBUFFERED"] = "1"
    return env


def root_flag() -> list[str]:
    return ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []


@contextlib.contextmanager
def running_jupyterlab(
    root: Path, home: Path, lab_settings: dict | None = None
) -> Iterator[Server]:
    """JupyterLab on 127.0.0.1:<free port> serving ``root``; ``home`` holds its config and log;
    its settings are ``lab_settings`` (default ``LAB_SETTINGS``)."""
    port, token = free_port(), secrets.token_hex(16)
    workspaces = home / "workspaces"
    workspaces.mkdir(parents=True, exist_ok=True)
    command = [
        sys.executable, "-m", "jupyterlab", "--no-browser",
        "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
        f"--ServerApp.token={token}", f"--ServerApp.root_dir={root}",
        f"--LabApp.workspaces_dir={workspaces}", "--LabApp.expose_app_in_browser=True",
        f"--FileCheckpoints.checkpoint_dir={home / 'checkpoints'}",
        "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        *root_flag(),
    ]  # fmt: skip
    log = home / "jupyterlab.log"
    process = start_server(command, server_env(home, lab_settings), log, cwd=root)
    server = Server(f"http://127.0.0.1:{port}", token, log)
    try:
        wait_for_http(server.url("/api/status"), process, log, SERVER_START_TIMEOUT)
        yield server
    finally:
        stop_server(process)


@pytest.fixture(scope="session")
def jupyterlab(chromium_path, tmp_path_factory) -> Iterator[Server]:
    """JupyterLab serving the repository, for the whole session."""
    with running_jupyterlab(REPO, tmp_path_factory.mktemp("jupyterlab")) as server:
        yield server


@pytest.fixture(scope="session")
def voila(chromium_path, tmp_path_factory) -> Iterator[Server]:
    """Voila serving the Keyframe Studio (notebooks/studio.ipynb) on a free port."""
    notebook = REPO / "notebooks" / "studio.ipynb"
    if not notebook.exists():
        pytest.skip("notebooks/studio.ipynb is not written yet")
    home = tmp_path_factory.mktemp("voila")
    port = free_port()
    command = [
        # as `make app` serves it: through kfanim.nodelay (websockets without Nagle's delay)
        sys.executable, "-m", "kfanim.nodelay", "voila", str(notebook.relative_to(REPO)),
        "--no-browser",
        f"--port={port}", "--Voila.ip=127.0.0.1", "--Voila.port_retries=0",
        "--VoilaConfiguration.show_tracebacks=True",
    ]  # fmt: skip
    log = home / "voila.log"
    process = start_server(command, server_env(home), log)
    server = Server(f"http://127.0.0.1:{port}", "", log)
    try:
        # Any static file answers once the server listens (GET / would run the notebook).
        wait_for_http(server.url("/voila/static/voila.js"), process, log, SERVER_START_TIMEOUT)
        yield server
    finally:
        stop_server(process)


# -- browser ----------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def browser(chromium_path):
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        skip_or_fail("Playwright is not installed (pip install -e '.[test]')")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


def new_page(browser):
    """A page in a new, empty browser context (no cookies, no storage); close its
    ``page.context`` when done."""
    context = browser.new_context(viewport={"width": 1280, "height": 1000}, device_scale_factor=1)
    context.set_default_timeout(30_000)
    return context.new_page()


@pytest.fixture
def page(browser):
    """A new, empty browser context (no cookies, no storage) and one page in it."""
    page = new_page(browser)
    yield page
    page.context.close()


class Shots:
    """Numbered screenshots of a test's steps: ``shots.take(page_or_locator, "after-drag")``."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.paths: list[Path] = []

    def take(self, target, name: str) -> bytes:
        path = self.folder / f"{len(self.paths) + 1:02d}-{name}.png"
        png = target.screenshot(path=str(path))
        self.paths.append(path)
        return png

    def save(self, png: bytes, name: str) -> None:
        """Keep a picture made by the test itself (e.g. the kernel's figure) among the shots."""
        path = self.folder / f"{len(self.paths) + 1:02d}-{name}.png"
        path.write_bytes(png)
        self.paths.append(path)


@pytest.fixture
def shots(request, tmp_path, tmp_path_factory):
    shots = Shots(tmp_path)
    yield shots
    if shots.paths:
        root = os.environ.get("KFANIM_SHOTS_DIR") or tmp_path_factory.getbasetemp() / "shots"
        target = Path(root) / request.node.name
        shutil.rmtree(target, ignore_errors=True)
        target.mkdir(parents=True)
        for path in shots.paths:
            shutil.copy2(path, target / path.name)
        print(f"\nscreenshots of {request.node.name}: {target}")


# -- helpers ----------------------------------------------------------------------------------
def open_notebook(page, server: Server, path: str) -> None:
    """Open ``notebooks/<path>`` in JupyterLab in a fresh workspace (``?reset``)."""
    name = path if path.endswith(".ipynb") else f"{path}.ipynb"
    page.goto(server.url(f"/lab/tree/notebooks/{name}", "reset"))
    page.wait_for_function(
        """() => {
            const app = window.jupyterapp;
            const panel = app && app.shell.currentWidget;
            return panel && panel.content && panel.content.model && panel.sessionContext
                && panel.sessionContext.session && panel.sessionContext.session.kernel
                && panel.sessionContext.session.kernel.connectionStatus === 'connected'
                && panel.sessionContext.session.kernel.status === 'idle';
        }""",
        timeout=SERVER_START_TIMEOUT * 1000,
    )
    # The server keeps a notebook's kernel between tests: a test that opens a notebook an
    # earlier test ran would find that run's explorers (no longer on the page) first.
    outputs = "print(len(get_ipython().user_ns.get('Out', {})))"
    if page.evaluate(KERNEL_EVAL_JS, outputs).strip() != "0":
        page.evaluate(RESTART_KERNEL_JS)
        page.wait_for_function(KERNEL_IDLE_JS, timeout=SERVER_START_TIMEOUT * 1000)
    page.evaluate(WATCH_KERNEL_JS)


RESTART_KERNEL_JS = """async () => {
    await window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.restart();
}"""
KERNEL_IDLE_JS = """() => {
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    return kernel.connectionStatus === 'connected' && kernel.status === 'idle';
}"""


# Remember every time the kernel dies or restarts: the notebook would then look fine again
# (idle, outputs shown) while its widgets are dead.
WATCH_KERNEL_JS = """() => {
    window.kfanimKernelTrouble = [];
    const context = window.jupyterapp.shell.currentWidget.sessionContext;
    context.statusChanged.connect((_, status) => {
        if (['dead', 'restarting', 'autorestarting'].includes(status)) {
            window.kfanimKernelTrouble.push(status);
        }
    });
}"""


def notebook_state(page) -> dict:
    """Kernel status and the execution count of every code cell of the current notebook."""
    return page.evaluate(
        """() => {
            const panel = window.jupyterapp.shell.currentWidget;
            const cells = Array.from(panel.content.model.cells);
            const code = cells.filter(cell => cell.type === 'code');
            return {
                kernel: panel.sessionContext.session.kernel.status,
                counts: code.map(cell => cell.executionCount),
            };
        }"""
    )


def run_all_cells(page, timeout: float = RUN_ALL_TIMEOUT) -> dict:
    """Run > Run All Cells, as a student would; wait for an idle kernel and every cell counted.

    A cell that raises stops the run: that fails at once, with the errors on the page.
    """
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
    page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
    deadline = time.monotonic() + timeout
    idle_since = None
    page.wait_for_timeout(500)
    while time.monotonic() < deadline:
        state = notebook_state(page)
        if state["kernel"] == "idle" and all(count for count in state["counts"]):
            page.wait_for_timeout(500)  # let the last outputs and widget views render
            return state
        if state["kernel"] != "idle":
            idle_since = None
        elif idle_since is None:
            idle_since = time.monotonic()
        elif time.monotonic() - idle_since > 3.0 and (errors := errors_on_page(page)):
            raise AssertionError(f"Run All Cells stopped: {state}; errors: {errors}")
        page.wait_for_timeout(250)
    raise AssertionError(f"Run All Cells did not finish in {timeout:.0f} s: {notebook_state(page)}")


KERNEL_EVAL_JS = """async (code) => {
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const future = kernel.requestExecute({code, silent: false, store_history: false});
    let text = '';
    future.onIOPub = msg => {
        if (msg.header.msg_type === 'stream') text += msg.content.text;
        if (msg.header.msg_type === 'error') {
            text += `KERNEL-ERROR ${msg.content.ename}: ${msg.content.evalue}`;
        }
    };
    await future.done;
    return text;
}"""


def kernel_eval(page, code: str):
    """Run ``code`` in the open notebook's kernel (no cell, no history); its printed JSON.

    For what a test cannot see on the page, e.g. where an explorer draws a key. The code must
    ``print(json.dumps(...))`` one value.
    """
    text = page.evaluate(KERNEL_EVAL_JS, code)
    if "KERNEL-ERROR" in text:
        raise AssertionError(f"kernel code failed: {text}")
    return json.loads(text)


ERRORS_JS = """() => {
    const problems = [];
    const app = window.jupyterapp;  // JupyterLab; Voila has no app: the DOM alone is read
    const panel = app && app.shell.currentWidget;
    const cells = panel && panel.content && panel.content.model
        ? Array.from(panel.content.model.cells) : [];
    cells.forEach((cell, index) => {
        if (cell.type !== 'code') return;
        for (let i = 0; i < cell.outputs.length; i++) {
            const output = cell.outputs.get(i).toJSON();
            if (output.output_type === 'error') {
                problems.push(`cell ${index}: ${output.ename}: ${output.evalue}`);
            } else if (output.output_type === 'stream' && output.name === 'stderr'
                       && /Traceback|Error/.test(output.text)) {
                problems.push(`cell ${index} stderr: ${String(output.text).slice(0, 500)}`);
            }
        }
    });
    for (const status of window.kfanimKernelTrouble || []) {
        problems.push(`kernel: ${status} (the kernel died or was restarted)`);
    }
    if (!app) {
        const stderr = '[data-mime-type="application/vnd.jupyter.stderr"]';
        document.querySelectorAll(stderr).forEach(node => {
            if (/Traceback|Error/.test(node.textContent)) {
                problems.push(`stderr: ${node.textContent.trim().slice(0, 500)}`);
            }
        });
    }
    for (const selector of ['.kfanim-error', '.jupyter-widgets-error-widget']) {
        document.querySelectorAll(selector).forEach(node => {
            problems.push(`${selector}: ${node.textContent.trim().slice(0, 300)}`);
        });
    }
    document.querySelectorAll('.jp-OutputArea-output').forEach(node => {
        const text = node.textContent;
        if (/Error displaying widget|model not found|Failed to load model class/.test(text)) {
            problems.push(`widget: ${text.trim().slice(0, 300)}`);
        }
    });
    return problems;
}"""


def errors_on_page(page) -> list[str]:
    """Every error a student would see: tracebacks, stderr errors, broken or failing widgets."""
    return page.evaluate(ERRORS_JS)


def wait_until_stable(locator, timeout: float = 10.0, interval: float = 0.25) -> bytes:
    """Screenshots of ``locator`` until two successive ones are equal; the last one."""
    deadline = time.monotonic() + timeout
    previous = locator.screenshot()
    while time.monotonic() < deadline:
        time.sleep(interval)
        current = locator.screenshot()
        if current == previous:
            return current
        previous = current
    raise AssertionError(f"{locator} kept changing for {timeout:.0f} s")


def wait_until_changed(locator, before: bytes, timeout: float = 15.0) -> bytes:
    """Screenshots of ``locator`` until one differs from ``before``, then until it is stable."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if screenshot_changes(before, locator.screenshot()) > 0:
            return wait_until_stable(locator)
        time.sleep(0.2)
    raise AssertionError(f"{locator} did not change in {timeout:.0f} s")


def screenshot_changes(before: bytes, after: bytes) -> float:
    """Fraction of pixels that differ between two PNG screenshots (1.0 if the sizes differ)."""
    import numpy as np
    from PIL import Image

    first = np.asarray(Image.open(io.BytesIO(before)).convert("RGB"), dtype=np.int16)
    second = np.asarray(Image.open(io.BytesIO(after)).convert("RGB"), dtype=np.int16)
    if first.shape != second.shape:
        return 1.0
    return float(np.mean(np.any(np.abs(first - second) > 8, axis=-1)))


# Every live picture (figure or 3D scene) is a kfanim.canvas.FrameCanvas: one <canvas
# class="kfanim-canvas"> drawn one pixel per pixel (devicePixelRatio is 1 in the ``page``
# fixture), with the number of frames drawn in its ``data-frames`` attribute.
FIGURE = ".kfanim-canvas"
CANVAS_PNG_JS = """(node) => {
    const canvas = node.matches('canvas') ? node : node.querySelector('canvas');
    return canvas ? canvas.toDataURL('image/png') : '';
}"""


def frames_drawn(locator) -> int:
    """How many frames the page has drawn on a FrameCanvas (``locator``: its <canvas>)."""
    return int(locator.get_attribute("data-frames") or 0)


def png_pixels(png: bytes):
    """The RGBA pixels of a PNG, as a (height, width, 4) uint8 array."""
    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def canvas_pixels(locator):
    """The RGBA pixels a FrameCanvas shows, at the canvas' own resolution.

    ``locator`` is the ``.kfanim-canvas`` (or an element holding it). Unlike a screenshot, this
    is the canvas' backing store: exactly the pixels composed from the frames the kernel sent,
    with no scaling, so they can be compared with the kernel's Agg buffer.
    """
    import base64

    url = locator.evaluate(CANVAS_PNG_JS)
    prefix = "data:image/png;base64,"
    if not url.startswith(prefix):
        raise AssertionError(f"{locator} holds no canvas with a picture: {url[:80]!r}")
    return png_pixels(base64.b64decode(url[len(prefix) :]))


def pixel_mismatch(shown, expected, slack: int = 64) -> float:
    """Fraction of pixels where two RGBA arrays disagree (1.0 if sizes differ).

    A figure's moving artists are drawn by the page's canvas, the rest by Agg: the two
    antialias a line's edge a little differently. So a pixel disagrees only where it lies
    outside the range of ``expected``'s 3 x 3 neighbourhood by more than ``slack`` in some
    channel: an edge drawn a fraction of a pixel away agrees, a stale piece of a curve (or a
    curve missing) does not.
    """
    import numpy as np

    if shown.shape != expected.shape:
        return 1.0
    shown, expected = shown.astype(np.int16), expected.astype(np.int16)
    padded = np.pad(expected, ((1, 1), (1, 1), (0, 0)), mode="edge")
    height, width = expected.shape[:2]
    around = [padded[dy : dy + height, dx : dx + width] for dy in range(3) for dx in range(3)]
    low, high = np.min(around, axis=0) - slack, np.max(around, axis=0) + slack
    return float(np.mean(np.any((shown < low) | (shown > high), axis=-1)))


MARK = "kfanim-under-test"  # a CSS class the tests put on the explorer's view


def find_explorer_source(class_name: str) -> str:
    """Kernel code: mark the notebook's first ``kfanim.widgets.<class_name>`` (by cell order)
    as ``_kfanim_under_test``, add MARK to its view so the page can find it, print the count."""
    return f"""
import gc as _gc, json as _json
from IPython import get_ipython as _ip
from kfanim.widgets import {class_name} as _Explorer
_out = _ip().user_ns.get("Out", {{}})
_found = [v for _, v in sorted(_out.items()) if isinstance(v, _Explorer)]
_found = _found or [o for o in _gc.get_objects() if isinstance(o, _Explorer)]
_kfanim_under_test = _found[0]
_kfanim_under_test.view.add_class("{MARK}")
print(_json.dumps(len(_found)))
"""
