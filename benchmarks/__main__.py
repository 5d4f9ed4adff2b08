"""Run every benchmark module and print one side-by-side table.

    python -m benchmarks [--quick] [--only NAME ...]

Each ``benchmarks/bench_<topic>.py`` defines ``run(quick: bool = False)`` returning rows made by
``_harness.compare`` (kfanim against a reference library) or ``_harness.latency`` (an explorer's
update, slider change to finished redraw), or rows of its own kind that describe themselves: a
class attribute ``HEADER`` (the column names), a method ``cells()`` (one string per column) and
a property ``met``; each such kind gets a table of its own. A module that fails is reported and
the others still run; the exit status is then 1. Targets not met are reported in the table, not
in the exit status.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from benchmarks._harness import Comparison, Latency

PACKAGE = "benchmarks"
DIRECTORY = Path(__file__).resolve().parent


def is_row(row) -> bool:
    """A Comparison, a Latency, or a row that describes itself (HEADER, cells(), met)."""
    if isinstance(row, Comparison | Latency):
        return True
    header = getattr(type(row), "HEADER", None)
    return (
        isinstance(header, tuple) and callable(getattr(row, "cells", None)) and hasattr(row, "met")
    )


@dataclass
class Failure:
    module: str
    error: str  # the exception's last line, e.g. "ValueError: times must be ..."


def discover(directory: Path = DIRECTORY) -> list[str]:
    """Names of the benchmark modules in ``directory``: ``bench_*.py``, sorted."""
    return sorted(path.stem for path in Path(directory).glob("bench_*.py"))


def select(names: Sequence[str], only: Iterable[str] | None) -> list[str]:
    """Keep the modules named in ``only`` (with or without the ``bench_`` prefix)."""
    if not only:
        return list(names)
    wanted = {name if name.startswith("bench_") else f"bench_{name}" for name in only}
    unknown = sorted(wanted - set(names))
    if unknown:
        raise ValueError(f"--only names unknown benchmark(s) {unknown}; expected one of {names}")
    return [name for name in names if name in wanted]


def run_modules(
    names: Sequence[str], quick: bool = False, package: str = PACKAGE, log=None
) -> tuple[list[Comparison | Latency], list[Failure]]:
    """Import and run each module; a failing module becomes a Failure, the others go on."""
    log = log or sys.stderr
    rows: list = []
    failures: list[Failure] = []
    for name in names:
        print(f"running {name} ...", file=log, flush=True)
        start = time.perf_counter()
        try:
            module = importlib.import_module(f"{package}.{name}")
            result = list(module.run(quick=quick))
            bad = [row for row in result if not is_row(row)]
            if bad:
                raise TypeError(
                    f"run() returned {bad[0]!r}; expected Comparison or Latency rows (or rows "
                    "with HEADER, cells() and met)"
                )
        except Exception as exc:  # noqa: BLE001 - report it and run the other modules
            traceback.print_exc(file=log)
            failures.append(Failure(name, traceback.format_exception_only(exc)[-1].strip()))
            continue
        rows.extend(result)
        print(f"  {len(result)} rows in {time.perf_counter() - start:.1f} s", file=log, flush=True)
    return rows, failures


def format_duration(seconds: float) -> str:
    """A time with a readable unit: 850 ns, 12.3 us, 4.56 ms, 1.23 s."""
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def _table(
    header: Sequence[str], body: list[list[str]], name_width: int, left: set[int] = frozenset()
) -> list[str]:
    """Columns padded to their widest cell, the first one to ``name_width``; text columns (the
    first and those in ``left``) flush left, numbers flush right."""
    rows = [list(header), *body]
    widths = [name_width] + [max(len(row[i]) for row in rows) for i in range(1, len(header))]
    left = {0, *left}
    lines = [
        " | ".join(
            cell.ljust(width) if i in left else cell.rjust(width)
            for i, (cell, width) in enumerate(zip(row, widths, strict=True))
        )
        for row in rows
    ]
    lines.insert(1, "-+-".join("-" * w for w in widths))
    return lines


def _met(row: Comparison | Latency) -> str:
    return "yes" if row.met else "NO"


def format_table(rows: Sequence[Comparison | Latency], failures: Sequence[Failure] = ()) -> str:
    """One table: comparisons against the reference libraries, then update latencies."""
    comparisons = [row for row in rows if isinstance(row, Comparison)]
    latencies = [row for row in rows if isinstance(row, Latency)]
    others: dict[type, list] = {}
    for row in rows:
        if not isinstance(row, Comparison | Latency):
            others.setdefault(type(row), []).append(row)
    name_width = max(
        [len("update latency"), *(len(row.name) for row in rows)]
        + [len(kind.HEADER[0]) for kind in others]
    )
    lines: list[str] = []
    if comparisons:
        header = ["benchmark", "kfanim median", "reference", "reference median", "ratio"]
        body = [
            [
                r.name,
                format_duration(r.kfanim_s),
                r.reference,
                format_duration(r.reference_s),
                f"{r.ratio:.2f}",
                f"<= {r.target:g}",
                _met(r),
            ]
            for r in comparisons
        ]
        lines += _table([*header, "target", "met"], body, name_width, left={2})
    if latencies:
        if lines:
            lines.append("")
        body = [
            [r.name, f"{r.median_ms:.1f}", f"{r.p95_ms:.1f}", f"<= {r.target_ms:g} ms", _met(r)]
            for r in latencies
        ]
        lines += _table(
            ["update latency", "median ms", "p95 ms", "target", "met"], body, name_width
        )
    for kind, group in others.items():
        if lines:
            lines.append("")
        body = [[*row.cells(), _met(row)] for row in group]
        text_columns = {i for i, cell in enumerate(body[0]) if not cell[:1].isdigit()}
        lines += _table(
            [*kind.HEADER, "met"], body, name_width, left=text_columns - {len(body[0]) - 1}
        )
    if not rows:
        lines.append("no benchmark rows")
    for failure in failures:
        lines.append(f"FAILED {failure.module}: {failure.error}")
    n_met = sum(row.met for row in rows)
    summary = f"targets met: {n_met}, not met: {len(rows) - n_met}"
    if failures:
        summary += f", modules failed: {len(failures)}"
    lines += ["", summary]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--quick", action="store_true", help="small sizes, a few seconds")
    parser.add_argument(
        "--only", action="append", metavar="NAME", help="run only this module (repeatable)"
    )
    args = parser.parse_args(argv)
    try:
        names = select(discover(DIRECTORY), args.only)
    except ValueError as exc:
        parser.error(str(exc))
    rows, failures = run_modules(names, quick=args.quick, package=PACKAGE)
    print(format_table(rows, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
