"""A whole class at once: N student kernels on one machine, what each costs, how fast it stays.

    python -m benchmarks --only classroom

For N = 1, 2, 4, 8, 16, 32 (past 8 only while the previous N met the target, and only while
free memory would stay above 1 GiB), N kernels are started with
``jupyter_client``, each runs one lesson's code cells (Run All, ``KFANIM_3D_BACKEND=image``, as
nbval runs them), every widget canvas of the notebook gets a page that draws and acknowledges
each frame at once (so pictures are encoded and sent as in JupyterLab), and then the kernels
rest for a while (the idle cost: a student reading) and then drive one explorer as a student
does, all at the same time: a slider change every 200 ms, and for the 3D lesson a drag that
turns the view (``Viewer.handle_mouse`` down, moves, up).

Measured per kernel, from the outside: memory (``VmRSS`` and ``VmHWM`` in ``/proc/PID/status``)
and CPU seconds (``utime + stime`` in ``/proc/PID/stat``); inside the kernel: the update latency,
``time.perf_counter`` around the assignment to the control (the explorer's update runs
synchronously in it; for a turn, around ``handle_mouse``), and the same until the picture has
been encoded and handed to the comm (the event loop's next turn).

The capacity rule: the largest N measured whose median update stays under 50 ms (and every
smaller N's too), divided by the cores, is the students per core (a lower bound: the next N
measured missed); 1 GiB divided by the peak memory of one kernel is the students per
GiB. Every student dragging at once is the worst case of a class, so the rule is conservative.
"""

from __future__ import annotations

import ast
import json
import os
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from subprocess import DEVNULL
from typing import ClassVar

from ._harness import median, percentile

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
TARGET_MS = 50.0
STEP_S = 0.2  # a slider change every 200 ms
RESERVE_MIB = 1024.0  # never start kernels that would leave less free memory than this
COUNTS = (1, 2, 4, 8, 16, 32)  # 32 kernels: about two minutes of Run All on 2 cores
MIB = 1024.0 * 1024.0
TICK = os.sysconf("SC_CLK_TCK")


@dataclass(frozen=True)
class Scenario:
    name: str
    notebook: str
    explorer: str  # the class in kfanim.widgets whose first instance (by cell order) is driven
    control: str  # the slider changed every STEP_S
    turn: bool  # also turn the 3D view with a drag


SCENARIOS = (
    Scenario("2D", "02_linear_and_hermite", "HermiteExplorer", "value", False),
    Scenario("3D", "07_matrix_interpolation", "MatrixLerpExplorer", "u", True),
)

# Kernel side, after Run All: give every widget canvas a page that keeps up (each frame sent is
# acknowledged at once, as a JupyterLab view that draws it does), find the explorer to drive.
CONNECT = """
import gc as _gc
from kfanim.canvas import FrameCanvas as _FrameCanvas
from kfanim.widgets import {explorer} as _Explorer

def _kfanim_page(canvas):
    real = canvas.send

    def send(message, buffers=None):
        real(message, buffers)
        if isinstance(message, dict) and message.get("type") == "frame":
            canvas._on_frame_message(canvas, {{"type": "ack", "seq": message["seq"]}}, [])

    canvas.send = send
    canvas._on_frame_message(canvas, {{"type": "ready"}}, [])

_kfanim_canvases = [o for o in _gc.get_objects() if isinstance(o, _FrameCanvas)]
for _c in _kfanim_canvases:
    _kfanim_page(_c)
_found = [v for _, v in sorted(Out.items()) if isinstance(v, _Explorer)]
_kfanim_explorer = _found[0]
del _c, _found
"""

# Kernel side: the student. One change every STEP_S on a fixed schedule; the event loop runs
# between changes (``await``), so frames are encoded and sent as in a live notebook.
DRIVE = """
import asyncio as _asyncio, json as _json, time as _time
import numpy as _np

async def _kfanim_drive(steps, step_s, control, turn):
    explorer = _kfanim_explorer
    slider = explorer.controls[control]
    low, high = float(slider.min), float(slider.max)
    there = _np.linspace(low + 0.25 * (high - low), low + 0.75 * (high - low), 12)
    sweep = _np.concatenate([there, there[-2:0:-1]])  # to and fro, as a slider is dragged
    path = _np.concatenate([_np.arange(1, 13), _np.arange(11, -1, -1)])  # right, then back
    slides = steps // 2 if turn else steps
    viewer = explorer.viewer if turn else None
    update, frame = [], []
    sent = sum(c.frames_sent for c in _kfanim_canvases)
    start = _time.perf_counter()
    for i in range(steps):
        delay = start + i * step_s - _time.perf_counter()
        if delay > 0:
            await _asyncio.sleep(delay)
        t0 = _time.perf_counter()
        if i < slides:
            slider.value = float(sweep[i % sweep.size])
        else:
            k = i - slides
            width, height = viewer.size
            if k == 0:
                viewer.handle_mouse({{"type": "down", "x": width / 6, "y": height / 2}})
            x = width / 6 + 8.0 * float(path[k % path.size])  # 8 px = 4 degrees a move
            viewer.handle_mouse({{"type": "move", "x": x, "y": height / 2, "buttons": 1}})
        t1 = _time.perf_counter()
        await _asyncio.sleep(0)  # the loop's turn: the new picture is encoded and sent
        t2 = _time.perf_counter()
        update.append((t1 - t0) * 1000.0)
        frame.append((t2 - t0) * 1000.0)
    if turn:
        viewer.handle_mouse({{"type": "up", "x": 0.0, "y": 0.0}})
    error = getattr(explorer, "last_error", None)
    return _json.dumps({{"update": update, "frame": frame,
                        "frames": sum(c.frames_sent for c in _kfanim_canvases) - sent,
                        "error": None if error is None else str(error)}})

_kfanim_result = await _kfanim_drive({steps}, {step_s}, {control!r}, {turn})
"""


def memory_available_mib() -> float:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemAvailable:"):
            return float(line.split()[1]) / 1024.0
    raise RuntimeError("/proc/meminfo has no MemAvailable line")


def memory_mib(pid: int) -> tuple[float, float]:
    """(VmRSS, VmHWM) of process ``pid`` in MiB."""
    fields = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, rest = line.partition(":")
        if key in ("VmRSS", "VmHWM"):
            fields[key] = float(rest.split()[0]) / 1024.0
    return fields["VmRSS"], fields["VmHWM"]


def cpu_seconds(pid: int) -> float:
    """utime + stime of process ``pid`` (and of its waited-for children) in seconds."""
    text = Path(f"/proc/{pid}/stat").read_text()
    rest = text[text.rindex(")") + 2 :].split()  # the fields after "(comm)", from field 3 on
    utime, stime, cutime, cstime = (int(value) for value in rest[11:15])
    return (utime + stime + cutime + cstime) / TICK


@dataclass
class ClassroomRow:
    """One scenario at one N: cost per kernel and the update latency over all kernels."""

    scenario: str
    n: int
    idle_mib: float  # mean VmRSS after Run All, pages connected, at rest
    mean_mib: float  # mean VmRSS after the drive
    peak_mib: float  # the largest VmHWM of any kernel
    idle_cpu_ms: float  # mean CPU per kernel over the rest period, scaled to 10 s
    drive_cpu_s: float  # mean CPU seconds per kernel during the drive
    drive_s: float  # wall time of the drive
    update_ms: list[float] = field(repr=False)
    frame_ms: list[float] = field(repr=False)
    target_ms: float = TARGET_MS
    HEADER: ClassVar[tuple[str, ...]] = (
        "classroom: lesson, N kernels",
        "idle MiB",
        "mean MiB",
        "peak MiB",
        "idle CPU ms/10 s",
        "drive CPU s",
        "core share",
        "update median ms",
        "p95 ms",
        "+frame median ms",
        "target",
    )

    @property
    def name(self) -> str:
        return f"{self.scenario}, N = {self.n}"

    @property
    def median_ms(self) -> float:
        return median(self.update_ms)

    @property
    def p95_ms(self) -> float:
        return percentile(self.update_ms, 0.95)

    @property
    def frame_median_ms(self) -> float:
        return median(self.frame_ms)

    @property
    def met(self) -> bool:
        return bool(self.update_ms) and self.median_ms <= self.target_ms

    def cells(self) -> list[str]:
        return [
            self.name,
            f"{self.idle_mib:.0f}",
            f"{self.mean_mib:.0f}",
            f"{self.peak_mib:.0f}",
            f"{self.idle_cpu_ms:.0f}",
            f"{self.drive_cpu_s:.2f}",
            f"{self.drive_cpu_s / self.drive_s:.2f}",
            f"{self.median_ms:.1f}",
            f"{self.p95_ms:.1f}",
            f"{self.frame_median_ms:.1f}",
            f"<= {self.target_ms:g} ms",
        ]


@dataclass
class CapacityRule:
    """Students per core and per GiB for one lesson, derived from its ClassroomRows."""

    scenario: str
    n: int  # the largest N measured whose median update met the target (0: none)
    cores: int
    peak_mib: float  # the largest VmHWM of one kernel over every N
    HEADER: ClassVar[tuple[str, ...]] = (
        "capacity rule: lesson",
        "largest N, median <= 50 ms",
        "cores",
        "students per core",
        "kernel peak MiB",
        "students per GiB",
    )

    @property
    def name(self) -> str:
        return self.scenario

    @classmethod
    def from_rows(cls, rows: list[ClassroomRow], cores: int) -> CapacityRule:
        n = 0
        for row in sorted(rows, key=lambda row: row.n):  # up to the first class that missed
            if not row.met:
                break
            n = row.n
        return cls(rows[0].scenario, n, cores, max(row.peak_mib for row in rows))

    @property
    def per_core(self) -> float:
        return self.n / self.cores

    @property
    def per_gib(self) -> float:
        return 1024.0 / self.peak_mib

    @property
    def met(self) -> bool:
        return self.n > 0

    def cells(self) -> list[str]:
        return [
            self.name,
            f"{self.n}",
            f"{self.cores}",
            f"{self.per_core:g}",
            f"{self.peak_mib:.0f}",
            f"{self.per_gib:.1f}",
        ]


class Kernels:
    """N kernels started at once, each with a blocking client; shut down on exit."""

    def __init__(self, n: int, env: dict[str, str], cwd: Path) -> None:
        from jupyter_client import KernelManager

        self.managers, self.clients = [], []
        try:
            for _ in range(n):
                manager = KernelManager(kernel_name="python3")
                manager.start_kernel(env=env, cwd=str(cwd), stdout=DEVNULL, stderr=DEVNULL)
                self.managers.append(manager)
            for manager in self.managers:
                client = manager.client()
                client.start_channels()
                client.wait_for_ready(timeout=120)
                self.clients.append(client)
        except BaseException:
            self.close()
            raise

    @property
    def pids(self) -> list[int]:
        return [manager.provisioner.process.pid for manager in self.managers]

    def run(self, cells: list[str], timeout: float = 600.0) -> None:
        """Queue ``cells`` on every kernel at once, then wait until each has run them all."""
        sent = [
            [client.execute(code, store_history=True) for code in cells] for client in self.clients
        ]
        deadline = time.monotonic() + timeout
        for client, ids in zip(self.clients, sent, strict=True):
            waiting = set(ids)
            while waiting:
                reply = client.get_shell_msg(timeout=max(1.0, deadline - time.monotonic()))
                msg_id = reply["parent_header"].get("msg_id")
                if msg_id not in waiting:
                    continue
                waiting.discard(msg_id)
                content = reply["content"]
                if content["status"] != "ok":
                    error = f"{content.get('ename')}: {content.get('evalue')}"
                    raise RuntimeError(f"a cell failed in a kernel: {error}")

    def value(self, client, expression: str) -> str:
        """The text of ``expression`` evaluated in ``client``'s kernel (a ``str`` literal)."""
        msg_id = client.execute("", silent=True, user_expressions={"x": expression})
        while True:
            reply = client.get_shell_msg(timeout=60)
            if reply["parent_header"].get("msg_id") == msg_id:
                break
        result = reply["content"]["user_expressions"]["x"]
        if result.get("status") != "ok":
            raise RuntimeError(f"{expression}: {result.get('ename')}: {result.get('evalue')}")
        return ast.literal_eval(result["data"]["text/plain"])

    def close(self) -> None:
        for client in self.clients:
            client.stop_channels()
        for manager in self.managers:
            try:
                manager.shutdown_kernel(now=True)
            except Exception:  # noqa: BLE001 - the other kernels must still be shut down
                pass
        self.clients, self.managers = [], []

    def __enter__(self) -> Kernels:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def code_cells(notebook: str) -> list[str]:
    import nbformat

    book = nbformat.read(NOTEBOOKS / f"{notebook}.ipynb", as_version=4)
    return [cell.source for cell in book.cells if cell.cell_type == "code"]


def kernel_env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("JPY_", "JUPYTERHUB_"))}
    env["KFANIM_3D_BACKEND"] = "image"
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
    return env


def measure(scenario: Scenario, n: int, rest_s: float, drive_s: float) -> ClassroomRow:
    """Start ``n`` kernels, Run All, rest, drive; the costs and latencies of that class."""
    steps = max(2, round(drive_s / STEP_S))
    with Kernels(n, kernel_env(), NOTEBOOKS) as kernels:
        kernels.run(code_cells(scenario.notebook))
        kernels.run([CONNECT.format(explorer=scenario.explorer)])
        time.sleep(min(1.0, rest_s))  # the first full frames for the new pages go out
        pids = kernels.pids
        before = [cpu_seconds(pid) for pid in pids]
        start = time.monotonic()
        time.sleep(rest_s)
        idle_cpu = [cpu_seconds(pid) - b for pid, b in zip(pids, before, strict=True)]
        rested = time.monotonic() - start
        idle_mib = [memory_mib(pid)[0] for pid in pids]
        drive = DRIVE.format(
            steps=steps, step_s=STEP_S, control=scenario.control, turn=scenario.turn
        )
        before = [cpu_seconds(pid) for pid in pids]
        start = time.monotonic()
        kernels.run([drive])
        driven = time.monotonic() - start
        drive_cpu = [cpu_seconds(pid) - b for pid, b in zip(pids, before, strict=True)]
        memory = [memory_mib(pid) for pid in pids]
        update, frame = [], []
        for client in kernels.clients:
            result = json.loads(kernels.value(client, "_kfanim_result"))
            if result["error"]:
                raise RuntimeError(f"{scenario.name}: the explorer showed {result['error']!r}")
            if result["frames"] < steps // 2:  # a drive that showed nothing measured nothing
                raise RuntimeError(f"{scenario.name}: {result['frames']} frames sent in {steps}")
            update += result["update"]
            frame += result["frame"]
    return ClassroomRow(
        scenario.name,
        n,
        idle_mib=statistics.fmean(idle_mib),
        mean_mib=statistics.fmean(rss for rss, _ in memory),
        peak_mib=max(hwm for _, hwm in memory),
        idle_cpu_ms=statistics.fmean(idle_cpu) * 1000.0 * 10.0 / rested,
        drive_cpu_s=statistics.fmean(drive_cpu),
        drive_s=driven,
        update_ms=update,
        frame_ms=frame,
    )


def counts(previous: ClassroomRow | None, n: int) -> bool:
    """Whether to measure ``n`` kernels after ``previous``: past 8 only while the previous
    class met the target (past the capacity the rule learns nothing more) and while the
    machine's free memory stays above RESERVE_MIB with ``n`` kernels of the peak seen."""
    if previous is None:
        return True
    if n > 8 and not previous.met:
        return False
    return memory_available_mib() - n * previous.peak_mib >= RESERVE_MIB


def run(quick: bool = False) -> list:
    """One ClassroomRow per lesson and N, then one CapacityRule per lesson."""
    rest_s, drive_s, sizes = (1.0, 2.0, (1,)) if quick else (10.0, 10.0, COUNTS)
    cores = os.cpu_count() or 1
    rows, rules = [], []
    for scenario in SCENARIOS:
        measured: list[ClassroomRow] = []
        for n in sizes:
            if not counts(measured[-1] if measured else None, n):
                break
            print(f"  classroom {scenario.name}: {n} kernels ...", file=sys.stderr, flush=True)
            measured.append(measure(scenario, n, rest_s, drive_s))
        rows += measured
        rules.append(CapacityRule.from_rows(measured, cores))
    return rows + rules


if __name__ == "__main__":  # pragma: no cover
    from benchmarks.__main__ import format_table

    print(format_table(run(quick="--quick" in sys.argv)))
