"""The few helpers every benchmark module shares.

A benchmark module ``benchmarks/bench_<topic>.py`` defines ``run(quick: bool = False)`` that
returns a list of rows made by ``compare`` (kfanim against a reference, as a ratio) or
``latency`` (an interactive update, median and 95th percentile). ``python -m benchmarks``
runs every module and prints one table.
"""

from __future__ import annotations

import gc
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass


@dataclass
class Comparison:
    name: str
    kfanim_s: float
    reference: str
    reference_s: float
    target: float = 1.0  # ratio kfanim / reference at or below this

    @property
    def ratio(self) -> float:
        return self.kfanim_s / self.reference_s

    @property
    def met(self) -> bool:
        return self.ratio <= self.target


@dataclass
class Latency:
    name: str
    median_ms: float
    p95_ms: float
    target_ms: float

    @property
    def met(self) -> bool:
        return self.median_ms <= self.target_ms


def percentile(values, fraction: float) -> float:
    """Nearest-rank percentile: the smallest value with at least ``fraction`` (0..1) of them at
    or below it (p90 of 20 values is the 18th smallest); NaN for none."""
    ordered = sorted(values)
    if not ordered:
        return math.nan
    rank = max(1, math.ceil(fraction * len(ordered)))
    return ordered[rank - 1]


def median(values) -> float:
    """The median of ``values``; NaN for none (a row with nothing measured)."""
    values = list(values)
    return statistics.median(values) if values else math.nan


def median_time(fn: Callable[[], object], repeat: int = 7, warmup: int = 1) -> float:
    """Median wall time of ``fn()`` in seconds over ``repeat`` runs (after ``warmup``)."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        gc.collect()
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def compare(
    name: str,
    kfanim_fn: Callable[[], object],
    reference: str,
    reference_fn: Callable[[], object],
    repeat: int = 7,
    target: float = 1.0,
) -> Comparison:
    """Time both in alternation (so drift of the machine's speed hits both alike)."""
    kfanim_fn()
    reference_fn()
    ours, theirs = [], []
    for _ in range(repeat):
        for fn, bucket in ((kfanim_fn, ours), (reference_fn, theirs)):
            gc.collect()
            start = time.perf_counter()
            fn()
            bucket.append(time.perf_counter() - start)
    return Comparison(name, statistics.median(ours), reference, statistics.median(theirs), target)


def latency(
    name: str, step: Callable[[int], object], n: int = 60, target_ms: float = 16.0, warmup: int = 3
) -> Latency:
    """Median and 95th percentile of ``step(i)`` for i in range(n), in milliseconds."""
    for i in range(warmup):
        step(i)
    times = []
    for i in range(n):
        start = time.perf_counter()
        step(i)
        times.append((time.perf_counter() - start) * 1000.0)
    times.sort()
    p95 = times[min(len(times) - 1, int(round(0.95 * (len(times) - 1))))]
    return Latency(name, statistics.median(times), p95, target_ms)


def connect_page(widget) -> None:
    """Act as a browser view of a ``kfanim.canvas.FrameCanvas``: it appears (and gets a full
    frame), and every frame sent is drawn and acknowledged at once, so each picture pushed is
    encoded and sent as in a page that keeps up. The frames are dropped."""

    def send(message, buffers=None):
        if isinstance(message, dict) and message.get("type") == "frame":
            widget._on_frame_message(widget, {"type": "ack", "seq": message["seq"]}, [])

    widget.send = send
    widget._on_frame_message(widget, {"type": "ready"}, [])
