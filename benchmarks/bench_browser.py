"""What a student feels in a real browser: every explorer in JupyterLab, driven by chromium.

One JupyterLab serves the lessons, one headless chromium (Playwright, the harness of
``tests/browser/conftest.py``) opens each notebook once, runs all its cells, and for each
explorer measures, from the page's own clock (``performance.now()``). The JupyterLab is a
student's: JupyterLab's default settings (its default windowing mode, not the tests' "none")
and this environment's page config (``jupyter-config/labconfig``: no busy favicon).

- **slider step**: a slider handle has the focus, ArrowRight/ArrowLeft is pressed; the time from
  just before the key press to the first new picture drawn in that explorer. Steps that leave the
  slider where it was (at an end) are not counted; a step with no picture within a second counts
  as a second and as missed. Targets: median <= 50 ms, p90 <= 100 ms.
- **drags**, 3 s of pointer moves generated in the page, one per animation frame (as Chromium
  delivers a real mouse's moves; a driver round trip per move would be slower than the page):
  (a) a slider handle, swept at constant speed over 90 % of its track, (b) in lessons 02-04 a
  key or control point on the figure, (c) in the 3D views a drag-to-turn on the scene (both a
  sine). Pictures per second drawn during the drag (targets: 30 for 2D, 20 for 3D) and the lag,
  from the release to the last picture. A slider drag also counts the new values the slider
  showed ("values"): a drag cannot draw more pictures than that, so a slider is swept fast
  enough to offer a new value on nearly every move (03's tension slider has steps of 0.05: the
  sine over two thirds of its track used before offered ~34 new values a second, and its row
  measured that ceiling more than the explorer). Each drag is made three
  times in a row; the row is the median one (by pictures per second), and "range" shows the
  slowest and the fastest: on a shared 2-core machine one drag can be slowed by a third by
  something else that ran meanwhile, which a single drag would report as the explorer's rate.

A "picture" is a frame drawn on the explorer's ``kfanim.canvas.FrameCanvas`` (its window event
``kfanim-frame``). To compare with an older checkout, set ``KFANIM_BENCH_ROOT`` to its folder:
its notebooks are served and it comes first on the kernel's ``PYTHONPATH``; its pictures are
then found as they were drawn there (an ipympl canvas: ``drawImage`` calls on it; an
``ipywidgets.Image``: ``load`` events of the ``<img>``). Draws less than 2 ms apart count as one
picture. ``KFANIM_BENCH_CASES="02 hermite,06,studio"`` measures only the cases whose names start
so. This is a benchmark, not a test: targets not met are reported in the table. Before the rows it
prints two probes of the machine (the page's frame rate while idle, and the time of a fixed
Python loop): on a shared 2-core machine a whole run can be a third slower on another day, and
the probes tell that from a change of the code.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import re
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import ClassVar

from ._harness import median, percentile

REPO = Path(__file__).resolve().parents[1]
ROOT_ENV = "KFANIM_BENCH_ROOT"  # another checkout to measure (its notebooks and its kfanim)
CASES_ENV = "KFANIM_BENCH_CASES"  # only these cases: names, or their starts, comma-separated

STEP_MEDIAN_MS = 50.0
STEP_P90_MS = 100.0
FPS_2D = 30.0
FPS_3D = 20.0
STEP_TIMEOUT_MS = 1000.0
STEP_SPACING_MS = 300.0
DRAG_REPEATS = 3  # drags per row (the median one is reported; ``quick`` makes one)
SAME_PICTURE_MS = 2.0  # draws closer than this are one picture (a display cannot tell them apart)


def pictures(times, gap_ms: float = SAME_PICTURE_MS) -> list[float]:
    """Draw times (ms) merged into pictures: a draw within ``gap_ms`` of the previous one is the
    same picture."""
    merged: list[float] = []
    for t in sorted(times):
        if not merged or t - merged[-1] >= gap_ms:
            merged.append(t)
    return merged


@dataclass
class StepLatency:
    """Slider step -> new picture, in one explorer."""

    name: str
    times_ms: list[float]
    missed: int = 0
    picture: str = "canvas"  # what drew it: canvas (FrameCanvas), ipympl, image
    HEADER: ClassVar[tuple[str, ...]] = (
        "browser: slider step",
        "picture",
        "steps",
        "median ms",
        "p90 ms",
        "missed",
        "target",
    )

    @property
    def median_ms(self) -> float:
        return median(self.times_ms)

    @property
    def p90_ms(self) -> float:
        return percentile(self.times_ms, 0.9)

    @property
    def met(self) -> bool:
        return (
            bool(self.times_ms) and self.median_ms <= STEP_MEDIAN_MS and self.p90_ms <= STEP_P90_MS
        )

    def cells(self) -> list[str]:
        return [
            self.name,
            self.picture,
            str(len(self.times_ms)),
            f"{self.median_ms:.0f}",
            f"{self.p90_ms:.0f}",
            str(self.missed),
            f"<= {STEP_MEDIAN_MS:g} / {STEP_P90_MS:g} ms",
        ]


@dataclass
class DragRate:
    """Pictures per second drawn during a continuous mouse drag, and the lag after it."""

    name: str
    frames: int  # pictures drawn while the mouse was down
    seconds: float  # how long it was down
    lag_ms: float  # mouse release -> last picture (0 if none came after)
    target_fps: float
    moves: int = 0
    picture: str = "canvas"
    rates: tuple[float, ...] = ()  # pictures per second of each drag made for this row
    values: int | None = None  # new values a dragged slider showed (None: not a slider)
    HEADER: ClassVar[tuple[str, ...]] = (
        "browser: drag",
        "picture",
        "moves",
        "values",
        "pictures",
        "per s",
        "range",
        "lag ms",
        "target",
    )

    @property
    def fps(self) -> float:
        return self.frames / self.seconds if self.seconds > 0 else 0.0

    @property
    def met(self) -> bool:
        return self.fps >= self.target_fps

    def cells(self) -> list[str]:
        return [
            self.name,
            self.picture,
            str(self.moves),
            "" if self.values is None else str(self.values),
            str(self.frames),
            f"{self.fps:.1f}",
            f"{min(self.rates):.1f}-{max(self.rates):.1f}" if len(self.rates) > 1 else "",
            f"{self.lag_ms:.0f}",
            f">= {self.target_fps:g} /s",
        ]


def median_drag(drags: list[DragRate]) -> DragRate:
    """The median of drags made the same way (by pictures per second; of an even number, the
    slower middle one), with the rates of them all."""
    if not drags:
        raise ValueError("median_drag needs at least one drag")
    ranked = sorted(drags, key=lambda drag: drag.fps)
    middle = ranked[(len(ranked) - 1) // 2]
    return replace(middle, rates=tuple(drag.fps for drag in drags))


def drag_rate(
    name: str, draws, start_ms: float, end_ms: float, target_fps: float, moves: int, picture: str
) -> DragRate:
    """The row of a drag from the page's draw times: pictures while the mouse was down, and the
    lag from the release to the last picture after it."""
    merged = pictures(draws)
    during = [t for t in merged if start_ms <= t <= end_ms]
    after = [t for t in merged if t > end_ms]
    lag = max(after) - end_ms if after else 0.0
    return DragRate(
        name, len(during), (end_ms - start_ms) / 1000.0, lag, target_fps, moves, picture
    )


# -- the cases ------------------------------------------------------------------------------
@dataclass
class Case:
    """One explorer: its notebook, its class, and what to drag."""

    name: str
    notebook: str
    cls: str
    slider: str = ""  # the label of the slider to step and drag ("" for the first one)
    key: bool = False  # drag a key (or control point) on the figure
    scene: bool = False  # drag-to-turn on the 3D view
    avoid: str = ""  # not a slider with this label (a few positions only, nothing to drag)
    setup: str = ""  # kernel code run first (``_e`` is the explorer)


CASES = [
    Case("01 avars", "01_keyframes_and_avars", "AvarsExplorer", "time t"),
    Case("02 linear", "02_linear_and_hermite", "LinearExplorer", "time t"),
    Case("02 hermite", "02_linear_and_hermite", "HermiteExplorer", "value P", key=True),
    Case("03 catmull-rom", "03_catmull_rom", "CatmullRomExplorer", "tension", key=True),
    Case("04 bezier", "04_global_methods", "BezierExplorer", "u", key=True),
    Case(
        "04 bspline",
        "04_global_methods",
        "BSplineExplorer",
        "inner knot",
        key=True,
        setup='_e.controls["mode"].value = "moved"',
    ),  # fmt: skip
    Case("04 local-global", "04_global_methods", "LocalGlobalExplorer", "its value"),
    Case("05 timing", "05_timing", "TimingExplorer", "time t", key=True),
    Case("06 rigid", "06_rotation_matrices", "RigidTransformExplorer", scene=True),
    Case("07 matrix-lerp", "07_matrix_interpolation", "MatrixLerpExplorer", "u", scene=True),
    Case(
        "08 angles", "08_fixed_and_euler_angles", "AnglesExplorer", scene=True, avoid="rotations"
    ),  # fmt: skip
    Case("09 gimbal", "09_gimbal_lock", "GimbalExplorer", scene=True),
    Case(
        "10 slerp comparison",
        "10_quaternions_and_slerp",
        "InterpolationComparisonExplorer",
        "u",
        scene=True,
    ),  # fmt: skip
    Case("11 keypress", "11_application", "KeyPressExplorer", scene=True),
]

# -- the page side --------------------------------------------------------------------------
# Installed before any page script runs: every picture drawn inside the explorer under test (the
# element with the harness' MARK class) is logged as [time, "2d" | "3d", what drew it].
HOOKS_JS = """
(() => {
    const MARK = '.%(mark)s';
    window.kfBench = [];
    const inMark = (node) => {
        const mark = document.querySelector(MARK);
        return Boolean(mark && node && mark.contains(node));
    };
    window.addEventListener('kfanim-frame', (event) => {
        const canvas = event.detail && event.detail.canvas;
        if (inMark(canvas)) {
            const kind = canvas.closest('.kfanim-scene') ? '3d' : '2d';
            window.kfBench.push([performance.now(), kind, 'canvas']);
        }
    });
    const drawImage = CanvasRenderingContext2D.prototype.drawImage;
    CanvasRenderingContext2D.prototype.drawImage = function (...args) {
        const canvas = this.canvas;
        if (canvas && canvas.isConnected && !canvas.classList.contains('kfanim-canvas')
            && inMark(canvas)) {
            window.kfBench.push([performance.now(), '2d', 'ipympl']);
        }
        return drawImage.apply(this, args);
    };
    document.addEventListener('load', (event) => {
        const node = event.target;
        if (node && node.tagName === 'IMG' && node.classList.contains('widget-image')
            && inMark(node)) {
            window.kfBench.push([performance.now(), '3d', 'image']);
        }
    }, true);
})();
"""

# Kernel side: where the explorer under test draws its keys (or control points), as fractions
# of the figure from the top left.
KEYS = """
import json as _json
_e = _kfanim_under_test
_fig = _e.figure
_ax = _e.axes["curve"] if "curve" in _e.axes else _e.axes["curves"][0]  # local-global: 4 panels
_xy = _e.points if hasattr(_e, "points") else list(zip(_e.times, _e.values))
_px = _ax.transData.transform([[float(a), float(b)] for a, b in _xy])
print(_json.dumps([[x / _fig.bbox.width, 1.0 - y / _fig.bbox.height] for x, y in _px]))
"""
SHUT_DOWN_JS = """async () => {
    await window.jupyterapp.shell.currentWidget.sessionContext.shutdown();
}"""
UNMARK = """
_kfanim_under_test.view.remove_class("{mark}")
print(1)
"""


def _harness():
    """tests/browser/conftest.py, the real-browser harness the browser tests use."""
    path = REPO / "tests" / "browser" / "conftest.py"
    spec = importlib.util.spec_from_file_location("kfanim_browser_harness", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def _draws(page, since: float, kind: str | None = None) -> list[tuple[float, str]]:
    log = page.evaluate("(since) => window.kfBench.filter(entry => entry[0] > since)", since)
    return [(t, what) for t, k, what in log if kind is None or k == kind]


def _now(page) -> float:
    return page.evaluate("performance.now()")


def _slider(explorer, case: Case):
    """The case's slider (its ``.widget-slider``)."""
    sliders = explorer.locator(".widget-slider")
    if case.slider:
        label = re.compile("^" + re.escape(case.slider))  # "time t" is "time t (s)" in 01
        sliders = sliders.filter(has=explorer.page.locator(".widget-label", has_text=label))
    if case.avoid:
        sliders = sliders.filter(has_not_text=case.avoid)
    return sliders.first


# Where a slider is: aria-valuenow is rounded to 1 decimal, the readout is not.
POSITION_JS = """(slider) => [
    slider.querySelector('.noUi-handle').getAttribute('aria-valuenow'),
    (slider.querySelector('.widget-readout') || {}).textContent,
]"""


def _slider_steps(page, case: Case, slider, steps: int) -> StepLatency:
    handle = slider.locator(".noUi-handle")
    handle.scroll_into_view_if_needed()
    handle.focus()
    times, missed, kinds = [], 0, set()
    direction = "ArrowRight"
    tries = 0
    while len(times) < steps and tries < 2 * steps + 4:
        tries += 1
        before = slider.evaluate(POSITION_JS)
        start = _now(page)
        page.keyboard.press(direction)
        try:
            page.wait_for_function(
                "(since) => window.kfBench.some(entry => entry[0] > since)",
                arg=start,
                timeout=STEP_TIMEOUT_MS,
            )
        except Exception:  # noqa: BLE001 - no picture within the timeout: a miss (if it moved)
            pass
        moved = slider.evaluate(POSITION_JS) != before
        if not moved:  # at the end of the slider: turn round, not a step
            direction = "ArrowLeft" if direction == "ArrowRight" else "ArrowRight"
        draws = _draws(page, start)
        if moved:
            if draws:
                times.append(draws[0][0] - start)
                kinds.add(draws[0][1])
            else:
                times.append(STEP_TIMEOUT_MS)
                missed += 1
            direction = "ArrowLeft" if direction == "ArrowRight" else "ArrowRight"
        rest = STEP_SPACING_MS - (_now(page) - start)
        if rest > 0:
            page.wait_for_timeout(rest)
    return StepLatency(case.name, times, missed, "/".join(sorted(kinds)) or "none")


# A mouse drag generated in the page, one move per animation frame (as Chromium delivers a real
# mouse's moves): press at (px, py), move along (cx + dx w, cy + dy w) with w a wave of the time
# in [-1, 1] (a sine, or a triangle: constant speed, as a hand sweeps a slider), release.
# Each event is sent as a pointer event and as its mouse event (the explorers of older
# checkouts listen to mouse events), all to the element pressed (as a captured pointer).
# In a slider, the values it showed are counted: a new readout after a move is a new value.
DRAG_JS = """async ([px, py, cx, cy, dx, dy, period, duration, triangle]) => {
    const target = document.elementFromPoint(px, py);
    const slider = target.closest('.widget-slider');
    const readout = slider && slider.querySelector('.widget-readout');
    const reading = () => (readout ? readout.textContent : null);
    const fire = (kind, x, y, buttons) => {
        const common = {
            clientX: x, clientY: y, bubbles: true, cancelable: true, composed: true,
            button: 0, buttons, view: window,
        };
        target.dispatchEvent(new PointerEvent('pointer' + kind, {
            ...common, pointerId: 1, pointerType: 'mouse', isPrimary: true,
        }));
        target.dispatchEvent(new MouseEvent('mouse' + kind, common));
    };
    const wave = (t) => {
        if (!triangle) return Math.sin(2 * Math.PI * t / period);
        const phase = (t / period + 0.25) % 1;  // 0 at t = 0, rising
        return phase < 0.5 ? 4 * phase - 1 : 3 - 4 * phase;
    };
    const start = performance.now();
    fire('down', px, py, 1);
    let [x, y, moves, values, last] = [px, py, 0, 0, reading()];
    await new Promise((done) => {
        const step = () => {
            const t = performance.now() - start;
            if (t >= duration) { done(); return; }
            const w = wave(t);
            [x, y] = [cx + dx * w, cy + dy * w];
            fire('move', x, y, 1);
            moves += 1;
            const now = reading();
            if (now !== last) { values += 1; last = now; }
            requestAnimationFrame(step);
        };
        requestAnimationFrame(step);
    });
    fire('up', x, y, 0);
    return [start, performance.now(), moves, readout ? values : -1];
}"""
DRAG_PERIOD_MS = 1500.0  # one to-and-fro of the pointer
SLIDER_SWING = 0.45  # of the track's width, each side of its middle


# The machine, printed before the rows: the same two probes on every run, so that runs on
# different days (or beside other work) can be told apart from changes of the code.
IDLE_FRAMES_JS = """async (ms) => {
    const start = performance.now();
    let frames = 0;
    await new Promise((done) => {
        const tick = () => {
            frames += 1;
            if (performance.now() - start < ms) requestAnimationFrame(tick); else done();
        };
        requestAnimationFrame(tick);
    });
    return frames * 1000 / (performance.now() - start);
}"""


def cpu_loop_ms(n: int = 1_000_000, repeats: int = 5) -> float:
    """The median time (ms) of a fixed pure-Python loop of ``n`` steps: slower when the CPU is
    slower or shared."""
    times = []
    for _ in range(repeats):
        start, total = time.perf_counter(), 0
        for i in range(n):
            total += i * i
        times.append(time.perf_counter() - start)
    return 1000.0 * median(times)


def _drag_row(page, name, kind, aim, seconds, target, triangle: bool = False) -> DragRate:
    """Drag ``DRAG_REPEATS`` times (once for ``quick``); the row of the median drag. Before
    each, ``aim()`` gives where to press, and the centre and swing of the moves: a slider's
    handle is pressed where it is now (a press beside the handle of an ipywidgets slider moves
    it there and drags nothing)."""
    drags = []
    for _ in range(DRAG_REPEATS if seconds >= 3.0 else 1):
        press, center, swing = aim()
        args = [*press, *center, *swing, DRAG_PERIOD_MS, seconds * 1000.0, triangle]
        start, end, moves, values = page.evaluate(DRAG_JS, args)
        page.wait_for_timeout(1500)  # the pictures still on their way
        draws = _draws(page, start, kind)
        what = "/".join(sorted({w for _, w in draws})) or "none"
        drag = drag_rate(name, [t for t, _ in draws], start, end, target, moves, what)
        drags.append(replace(drag, values=values if values >= 0 else None))
    return median_drag(drags)


def _slider_drag(page, case: Case, slider, seconds: float) -> DragRate:
    handle = slider.locator(".noUi-handle")
    track = slider.locator(".noUi-target")

    def aim():
        box, handle_box = track.bounding_box(), handle.bounding_box()
        x0 = handle_box["x"] + handle_box["width"] / 2
        y0 = handle_box["y"] + handle_box["height"] / 2
        middle = box["x"] + box["width"] / 2
        return (x0, y0), (middle, y0), (SLIDER_SWING * box["width"], 0.0)

    kind, target = ("3d", FPS_3D) if case.scene else ("2d", FPS_2D)  # the picture it moves
    return _drag_row(page, f"{case.name}: slider", kind, aim, seconds, target, triangle=True)


def _key_drag(page, case: Case, explorer, harness, seconds: float) -> DragRate:
    keys = harness.kernel_eval(page, KEYS)
    canvas = explorer.locator(".kfanim-canvas, .jupyter-matplotlib-canvas-div canvas").first
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    fx, fy = keys[len(keys) // 2]
    key = (box["x"] + fx * box["width"], box["y"] + fy * box["height"])

    def aim():  # the same each time: a swing ends where it began
        return key, key, (0.0, -25.0)

    return _drag_row(page, f"{case.name}: key", "2d", aim, seconds, FPS_2D)


def _scene_drag(page, case: Case, explorer, seconds: float) -> DragRate:
    view = explorer.locator(".kfanim-scene canvas, img.widget-image").first
    view.scroll_into_view_if_needed()
    box = view.bounding_box()
    middle = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)

    def aim():
        return middle, middle, (80.0, 0.0)

    return _drag_row(page, f"{case.name}: turn", "3d", aim, seconds, FPS_3D)


def _measure(page, harness, case: Case, steps: int, seconds: float, log) -> list:
    if harness.kernel_eval(page, harness.find_explorer_source(case.cls)) < 1:
        raise RuntimeError(f"no {case.cls} in notebooks/{case.notebook}.ipynb")
    explorer = page.locator(f".{harness.MARK}")
    explorer.scroll_into_view_if_needed()
    if case.setup:
        harness.kernel_eval(page, f"_e = _kfanim_under_test\n{case.setup}\nprint(1)")
    page.wait_for_timeout(300)
    slider = _slider(explorer, case)
    rows: list = [_slider_steps(page, case, slider, steps)]
    rows.append(_slider_drag(page, case, slider, seconds))
    if case.key:
        rows.append(_key_drag(page, case, explorer, harness, seconds))
    if case.scene:
        rows.append(_scene_drag(page, case, explorer, seconds))
    harness.kernel_eval(page, UNMARK.format(mark=harness.MARK))
    for row in rows:
        print("   ", " | ".join(row.cells()), file=log, flush=True)
    return rows


@contextlib.contextmanager
def _running_voila(harness, root: Path, home: Path):
    """Voila serving ``root``'s notebooks/studio.ipynb on a free port (as the browser tests'
    ``voila`` fixture does)."""
    port = harness.free_port()
    # As `make app` serves it: through kfanim.nodelay where the checkout has it (an older one
    # may not: it is then measured as it was).
    has_launcher = (root / "kfanim" / "nodelay.py").exists()
    module = ["-m", "kfanim.nodelay", "voila"] if has_launcher else ["-m", "voila"]
    command = [
        sys.executable, *module,
        "notebooks/studio.ipynb", "--no-browser",
        f"--port={port}", "--Voila.ip=127.0.0.1", "--Voila.port_retries=0",
    ]  # fmt: skip
    log = home / "voila.log"
    process = harness.start_server(command, harness.server_env(home), log, cwd=root)
    server = harness.Server(f"http://127.0.0.1:{port}", "", log)
    try:
        url = server.url("/voila/static/voila.js")
        harness.wait_for_http(url, process, log, harness.SERVER_START_TIMEOUT)
        yield server
    finally:
        harness.stop_server(process)


STUDIO = Case("studio (Voila)", "studio", "Studio", scene=True)


def _measure_studio(page, harness, server, steps: int, seconds: float, log) -> list:
    """The Studio's time slider (steps and a drag) and a drag-to-turn of its 3D view."""
    page.goto(server.url("/"))
    studio = page.locator(".kfanim-studio").first
    studio.wait_for(timeout=harness.SERVER_START_TIMEOUT * 1000)
    view = studio.locator(".kfanim-scene canvas, img.widget-image").first
    view.wait_for()
    page.wait_for_timeout(2000)  # the first pictures
    studio.evaluate(f"(node) => node.classList.add('{harness.MARK}')")
    slider = studio.locator(".widget-slider").first
    rows = [
        _slider_steps(page, STUDIO, slider, steps),
        _slider_drag(page, STUDIO, slider, seconds),
        _scene_drag(page, STUDIO, studio, seconds),
    ]
    for row in rows:
        print("   ", " | ".join(row.cells()), file=log, flush=True)
    return rows


@contextlib.contextmanager
def _kernel_path(root: Path):
    """The checkout ``root`` first on the kernel's PYTHONPATH (the server passes its
    environment on to the kernels it starts)."""
    old = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = os.pathsep.join([str(root), *([old] if old else [])])
    try:
        yield
    finally:
        if old is None:
            del os.environ["PYTHONPATH"]
        else:
            os.environ["PYTHONPATH"] = old


def run(quick: bool = False, root: str | os.PathLike | None = None, log=None) -> list:
    log = log or sys.stderr
    root = Path(root or os.environ.get(ROOT_ENV) or REPO).resolve()
    if not (root / "notebooks").is_dir():
        raise ValueError(f"{ROOT_ENV}={root} has no notebooks folder: not a kfanim checkout")
    harness = _harness()
    chromium = harness.find_chromium()
    if chromium is None:
        raise RuntimeError("Debian's chromium is not installed (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as exc:
        raise RuntimeError("Playwright is not installed (pip install -e '.[test]')") from exc
    import pytest

    steps, seconds = (6, 1.5) if quick else (20, 3.0)
    wanted = [w.strip() for w in os.environ.get(CASES_ENV, "").split(",") if w.strip()]

    def chosen(name: str) -> bool:
        return not wanted or any(name.startswith(w) for w in wanted)

    rows: list = []
    print(f"  measuring the notebooks of {root}", file=log, flush=True)
    with tempfile.TemporaryDirectory(prefix="kfanim-bench-browser-") as home:
        try:
            with (
                _kernel_path(root),
                harness.running_jupyterlab(
                    root, Path(home), harness.STUDENT_LAB_SETTINGS
                ) as server,
                sync_playwright() as playwright,
            ):
                browser = playwright.chromium.launch(
                    executable_path=chromium, args=harness.CHROMIUM_ARGS
                )
                context = browser.new_context(
                    viewport={"width": 1280, "height": 1000}, device_scale_factor=1
                )
                context.set_default_timeout(30_000)
                context.add_init_script(HOOKS_JS % {"mark": harness.MARK})
                page = context.new_page()  # one page: key presses go to the page in front
                opened = None
                for case in CASES:
                    if not (root / "notebooks" / f"{case.notebook}.ipynb").exists():
                        continue
                    if not chosen(case.name):
                        continue
                    if case.notebook != opened:
                        if opened is not None:
                            page.evaluate(SHUT_DOWN_JS)  # its kernel: only one runs at a time
                        harness.open_notebook(page, server, case.notebook)
                        harness.run_all_cells(page)
                        if opened is None:
                            where = harness.kernel_eval(
                                page, "import json, kfanim; print(json.dumps(kfanim.__file__))"
                            )
                            print(f"  the kernel's kfanim: {where}", file=log, flush=True)
                            idle = page.evaluate(IDLE_FRAMES_JS, 1000)
                            print(
                                f"  the machine: the page idles at {idle:.1f} frames/s; a fixed"
                                f" Python loop takes {cpu_loop_ms():.0f} ms",
                                file=log, flush=True,
                            )  # fmt: skip
                        opened = case.notebook
                    print(f"  {case.name} ({case.cls})", file=log, flush=True)
                    try:
                        rows += _measure(page, harness, case, steps, seconds, log)
                    except Exception as exc:  # noqa: BLE001 - one explorer: the others go on
                        print(f"    FAILED: {exc!r}"[:2000], file=log, flush=True)
                        rows.append(StepLatency(case.name, [], picture="failed"))
                if (root / "notebooks" / "studio.ipynb").exists() and chosen(STUDIO.name):
                    if opened is not None:
                        page.evaluate(SHUT_DOWN_JS)
                    print(f"  {STUDIO.name}", file=log, flush=True)
                    try:
                        with _running_voila(harness, root, Path(home)) as voila:
                            rows += _measure_studio(page, harness, voila, steps, seconds, log)
                    except (Exception, pytest.fail.Exception) as exc:  # noqa: BLE001 - reported
                        print(f"    FAILED: {exc!r}"[:2000], file=log, flush=True)
                        rows.append(StepLatency(STUDIO.name, [], picture="failed"))
                browser.close()
        except pytest.fail.Exception as exc:  # the harness fails like a test: not here
            raise RuntimeError(str(exc)) from None
    return rows
