"""The benchmark runner: discovery, one table, failures reported (not the speed itself)."""

from __future__ import annotations

import math
import sys
import textwrap
from dataclasses import dataclass, replace
from pathlib import Path
from typing import ClassVar

import pytest

from benchmarks import __main__ as runner
from benchmarks._harness import Comparison, Latency

REPO = Path(__file__).resolve().parents[1]


def fake_rows():
    return [
        Comparison("hermite 10^6", 0.010, "scipy CubicHermiteSpline", 0.020),  # ratio 0.5
        Comparison("bspline 10^6", 0.030, "scipy BSpline", 0.020),  # ratio 1.5: not met
        Latency("hermite explorer", 4.2, 7.9, 16.0),
        Latency("gimbal explorer", 61.0, 80.5, 50.0),  # not met
    ]


def test_table_puts_comparisons_side_by_side():
    table = runner.format_table(fake_rows())
    lines = table.splitlines()
    header = next(line for line in lines if line.startswith("benchmark"))
    assert [c.strip() for c in header.split("|")] == [
        "benchmark", "kfanim median", "reference", "reference median", "ratio", "target", "met",
    ]  # fmt: skip
    row = next(line for line in lines if line.startswith("hermite 10^6"))
    assert [c.strip() for c in row.split("|")] == [
        "hermite 10^6", "10 ms", "scipy CubicHermiteSpline", "20 ms", "0.50", "<= 1", "yes",
    ]  # fmt: skip
    row = next(line for line in lines if line.startswith("bspline 10^6"))
    assert row.split("|")[-1].strip() == "NO"
    assert row.split("|")[4].strip() == "1.50"


def test_table_shows_latency_median_and_p95():
    lines = runner.format_table(fake_rows()).splitlines()
    header = next(line for line in lines if line.startswith("update latency"))
    assert [c.strip() for c in header.split("|")] == [
        "update latency", "median ms", "p95 ms", "target", "met",
    ]  # fmt: skip
    row = next(line for line in lines if line.startswith("gimbal explorer"))
    assert [c.strip() for c in row.split("|")] == [
        "gimbal explorer",
        "61.0",
        "80.5",
        "<= 50 ms",
        "NO",
    ]


def test_table_columns_line_up_and_counts_targets():
    lines = runner.format_table(fake_rows()).splitlines()
    rows = [line for line in lines if "|" in line]
    # The name column has one width in both parts of the table.
    assert len({line.index("|") for line in rows}) == 1
    assert lines[-1] == "targets met: 2, not met: 2"


def test_table_reports_failed_modules():
    failures = [runner.Failure("bench_broken", "RuntimeError: boom")]
    table = runner.format_table(fake_rows()[:1], failures)
    assert "FAILED bench_broken: RuntimeError: boom" in table
    assert table.splitlines()[-1] == "targets met: 1, not met: 0, modules failed: 1"
    assert "no benchmark rows" in runner.format_table([], failures)


@pytest.mark.parametrize(
    ("seconds", "text"),
    [(2.5, "2.5 s"), (0.0123, "12.3 ms"), (4.56e-5, "45.6 us"), (8.5e-7, "850 ns")],
)
def test_durations_have_readable_units(seconds, text):
    assert runner.format_duration(seconds) == text


def test_discovery_finds_every_bench_module_of_the_repository():
    expected = sorted(path.stem for path in (REPO / "benchmarks").glob("bench_*.py"))
    assert runner.discover() == expected
    assert all(name.startswith("bench_") for name in runner.discover())


@pytest.fixture
def fake_package(tmp_path, monkeypatch):
    """A package with two benchmark modules (one broken) and two files that are not ones."""
    package = tmp_path / "fakebench"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "_harness.py").write_text("")
    (package / "helpers.py").write_text("")
    (package / "bench_ok.py").write_text(
        textwrap.dedent(
            """
            from benchmarks._harness import Comparison, Latency

            def run(quick=False):
                assert quick
                return [Comparison("ok", 1.0, "ref", 2.0), Latency("ok view", 1.0, 2.0, 16.0)]
            """
        )
    )
    (package / "bench_broken.py").write_text(
        "def run(quick=False):\n    raise RuntimeError('boom')\n"
    )
    (package / "bench_wrong.py").write_text("def run(quick=False):\n    return [42]\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield package
    for name in [name for name in sys.modules if name.split(".")[0] == "fakebench"]:
        del sys.modules[name]


def test_discovery_takes_only_bench_modules(fake_package):
    assert runner.discover(fake_package) == ["bench_broken", "bench_ok", "bench_wrong"]


def test_select_by_name_with_or_without_prefix():
    names = ["bench_curves", "bench_rotations"]
    assert runner.select(names, None) == names
    assert runner.select(names, ["rotations"]) == ["bench_rotations"]
    assert runner.select(names, ["bench_curves"]) == ["bench_curves"]
    with pytest.raises(ValueError, match=r"unknown benchmark\(s\) \['bench_nope'\]"):
        runner.select(names, ["nope"])


def test_a_failing_module_is_reported_and_the_others_still_run(fake_package, capsys):
    names = runner.discover(fake_package)
    rows, failures = runner.run_modules(names, quick=True, package="fakebench")
    assert [row.name for row in rows] == ["ok", "ok view"]
    assert [(f.module, f.error) for f in failures] == [
        ("bench_broken", "RuntimeError: boom"),
        (
            "bench_wrong",
            "TypeError: run() returned 42; expected Comparison or Latency rows (or "
            "rows with HEADER, cells() and met)",
        ),
    ]
    assert "Traceback" in capsys.readouterr().err


def test_main_exits_non_zero_when_a_module_fails(fake_package, monkeypatch, capsys):
    monkeypatch.setattr(runner, "PACKAGE", "fakebench")
    monkeypatch.setattr(runner, "DIRECTORY", fake_package)
    assert runner.main(["--quick", "--only", "ok"]) == 0
    assert runner.main(["--quick"]) == 1
    out = capsys.readouterr().out
    assert "FAILED bench_broken: RuntimeError: boom" in out


@dataclass
class FakeCost:
    """A row kind of a module's own: it names its columns and formats its cells."""

    name: str
    seconds: float
    HEADER: ClassVar[tuple[str, ...]] = ("file load", "size", "time", "target")

    @property
    def met(self) -> bool:
        return self.seconds <= 1.0

    def cells(self) -> list[str]:
        return [self.name, "4 MB", runner.format_duration(self.seconds), "<= 1 s"]


def test_rows_that_describe_themselves_get_a_table_of_their_own():
    rows = [*fake_rows()[:1], FakeCost("obj 4 MB", 0.5), FakeCost("ply 4 MB", 2.0)]
    assert all(runner.is_row(row) for row in rows) and not runner.is_row(42)
    lines = runner.format_table(rows).splitlines()
    header = next(line for line in lines if line.startswith("file load"))
    assert [c.strip() for c in header.split("|")] == ["file load", "size", "time", "target", "met"]
    row = next(line for line in lines if line.startswith("ply 4 MB"))
    assert [c.strip() for c in row.split("|")] == ["ply 4 MB", "4 MB", "2 s", "<= 1 s", "NO"]
    assert len({line.index("|") for line in lines if "|" in line}) == 1
    assert lines[-1] == "targets met: 2, not met: 1"


def test_the_loader_benchmark_rows_and_its_adversarial_files():
    """Not the speed: the targets' logic, and that every adversarial file is refused."""
    from benchmarks import bench_loaders as bl
    from kfanim.mesh import loads_mesh

    fast = bl.LoadCost("ply", 4_000_000, 0.1, 20_000_000)
    assert fast.met and not bl.LoadCost("ply", 4_000_000, 8.0, 20_000_000).met
    assert not bl.LoadCost("ply", 1_000_000, 0.1, 900_000_000).met  # memory beyond 16x
    assert bl.LoadCost("claim", 204, 1e-4, 5_000, True, True).met
    assert not bl.LoadCost("claim", 204, 17.0, 2.9e9, True, True).met
    assert fast.cells()[:3] == ["ply", "4 MB", "100 ms"]
    suffixes = {"PLY": ".ply", "STL": ".stl", "OBJ": ".obj"}
    for name, data in bl.adversarial_files().items():
        with pytest.raises(ValueError):
            loads_mesh(data, f"x{suffixes[name[:3]]}")
    mesh = bl.grid_mesh(4)
    assert (mesh.n_vertices, mesh.n_faces) == (16, 18)


def test_the_browser_benchmark_rows_and_targets():
    """Not the speed (that needs a browser): the module is discovered, its percentiles, its
    merging of draws into pictures and its targets are right, and it covers every lesson's
    explorers."""
    from benchmarks import bench_browser as bb

    assert "bench_browser" in runner.discover()
    # Nearest rank: p90 of 1..20 is 18, of 1..10 is 9; the median is the usual one.
    assert bb.percentile(range(20, 0, -1), 0.9) == 18
    assert bb.percentile(range(1, 11), 0.9) == 9
    assert math.isnan(bb.percentile([], 0.9))
    fast = bb.StepLatency("02 hermite", [float(t) for t in range(30, 50)])  # median 39.5, p90 47
    assert (fast.median_ms, fast.p90_ms) == (39.5, 47.0) and fast.met
    slow_tail = bb.StepLatency("08 gimbal", [40.0] * 17 + [120.0] * 3)  # median 40, p90 120
    assert slow_tail.median_ms == 40.0 and not slow_tail.met
    assert not bb.StepLatency("05 rigid", [60.0] * 20).met
    assert not bb.StepLatency("06 matrix-lerp", []).met  # no step measured is not a target met
    assert fast.cells()[2:5] == ["20", "40", "47"]
    # Two draws 1 ms apart are one picture; the lag runs from the release to the last one.
    assert bb.pictures([10.0, 11.0, 30.0, 29.5]) == [10.0, 29.5]
    drag = bb.drag_rate(
        "x", [5.0, 110.0, 110.5, 400.0, 1000.0, 1080.0], 100.0, 1100.0, 2.0, 60, "c"
    )
    assert (drag.frames, drag.seconds, drag.lag_ms) == (4, 1.0, 0.0) and drag.fps == 4.0
    assert drag.met and not bb.drag_rate("y", [900.0, 1250.0], 0.0, 1000.0, 30.0, 60, "c").met
    assert bb.drag_rate("y", [900.0, 1250.0], 0.0, 1000.0, 30.0, 60, "c").lag_ms == 250.0
    # Three drags: the row is the median one, whatever their order, with the range of all.
    runs = [bb.drag_rate("z", [float(t) for t in range(0, 1000, step)], 0.0, 1000.0, 30.0, 60, "c")
            for step in (40, 20, 30)]  # fmt: skip
    for order in (runs, runs[::-1], runs[1:] + runs[:1]):
        middle = bb.median_drag(order)
        assert middle.frames == 34 and middle.fps == 34.0 and middle.met
        assert sorted(middle.rates) == [25.0, 34.0, 50.0]
        assert middle.cells()[6] == "25.0-50.0"
    assert bb.median_drag(runs[:2]).fps == 25.0  # of two, the slower
    assert bb.median_drag([runs[0]]).cells()[6] == ""  # one drag: no range
    # A slider drag shows the new values the slider offered; another drag leaves it empty.
    assert middle.cells()[3] == "" and replace(middle, values=41).cells()[3] == "41"
    assert bb.DragRate.HEADER[3] == "values" and len(bb.DragRate.HEADER) == len(middle.cells())
    with pytest.raises(ValueError, match="at least one"):
        bb.median_drag([])
    lines = runner.format_table([fast, drag]).splitlines()
    assert any(line.startswith("browser: slider step") for line in lines)
    assert next(line for line in lines if line.startswith("x ")).split("|")[-1].strip() == "yes"
    # Every lesson with an explorer is measured, each explorer class exists.
    from kfanim import widgets

    lessons = {case.notebook[:2] for case in bb.CASES}
    numbered = {path.name[:2] for path in (REPO / "notebooks").glob("[0-9][0-9]_*.ipynb")}
    assert lessons == numbered - {"00"}  # every lesson but the lesson map
    for case in bb.CASES:
        assert (REPO / "notebooks" / f"{case.notebook}.ipynb").exists(), case
        assert isinstance(getattr(widgets, case.cls), type), case


def test_the_gltf_benchmark_rows_in_quick_mode():
    """Quick mode plays every interpolation's file in three.js (node): one row each, every
    target met, then the export and import times of the default animation."""
    import shutil

    from benchmarks import bench_gltf as bg
    from kfanim.keyframes import Track

    if shutil.which("node") is None or not (REPO / "tests" / "node_modules" / "three").is_dir():
        pytest.skip("node and tests/node_modules/three (npm ci --prefix tests) are needed")
    rows = bg.run(quick=True)
    expected = [f"vector {n}" for n in Track.INTERPOLATIONS["vector"]] + [
        f"orientation {n}" for n in Track.INTERPOLATIONS["orientation"]
    ]
    differences = [row for row in rows if isinstance(row, bg.PlaybackDifference)]
    assert [row.name for row in differences] == expected
    assert all(row.met for row in differences), [row.cells() for row in differences if not row.met]
    samplers = {row.name: row.sampler for row in differences}
    assert samplers["vector hermite"] == "CUBICSPLINE" and samplers["vector step"] == "STEP"
    assert samplers["orientation slerp"] == "LINEAR"
    times = [row for row in rows if isinstance(row, bg.FileTime)]
    assert [row.name.split("(")[0] for row in times] == ["save_gltf", "load_gltf"]
    lines = runner.format_table(rows).splitlines()
    assert any(line.startswith("glTF in three.js vs kfanim pose") for line in lines)
    assert not bg.PlaybackDifference("x", "LINEAR", 1.0, 0, 0, 0, 0.5, 1, 1).met


def test_the_classroom_benchmark_rows_in_quick_mode():
    """Quick mode starts one kernel per lesson (2D and 3D), runs the notebook, drives its
    explorer for two seconds: one row per lesson with positive, finite costs and latencies,
    then one capacity rule per lesson. Not the speed: no threshold on the timings."""
    from benchmarks import bench_classroom as bc

    rows = bc.run(quick=True)
    classes = [row for row in rows if isinstance(row, bc.ClassroomRow)]
    rules = [row for row in rows if isinstance(row, bc.CapacityRule)]
    assert [(row.scenario, row.n) for row in classes] == [("2D", 1), ("3D", 1)]
    assert [rule.scenario for rule in rules] == ["2D", "3D"]
    for row in classes:
        steps = round(2.0 / bc.STEP_S)
        assert len(row.update_ms) == len(row.frame_ms) == steps
        for value in (row.idle_mib, row.mean_mib, row.peak_mib, row.drive_cpu_s, row.drive_s):
            assert math.isfinite(value) and value > 0, row
        assert row.peak_mib >= row.mean_mib * 0.99  # VmHWM is the high-water mark of VmRSS
        assert math.isfinite(row.idle_cpu_ms) and row.idle_cpu_ms >= 0
        assert all(math.isfinite(t) and t > 0 for t in row.update_ms + row.frame_ms)
        assert 0 < row.median_ms <= row.p95_ms
        assert len(row.cells()) == len(bc.ClassroomRow.HEADER)
    for rule in rules:
        assert rule.n in (0, 1) and rule.cores >= 1
        assert math.isfinite(rule.per_gib) and rule.per_gib > 0
        assert len(rule.cells()) == len(bc.CapacityRule.HEADER)
    lines = runner.format_table(rows).splitlines()
    header = next(line for line in lines if line.startswith("classroom: lesson, N kernels"))
    assert [c.strip() for c in header.split("|")] == [*bc.ClassroomRow.HEADER, "met"]
    assert any(line.startswith("capacity rule: lesson") for line in lines)
    assert any(line.startswith("3D, N = 1 ") for line in lines)
