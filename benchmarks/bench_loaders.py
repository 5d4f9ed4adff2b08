"""Loading files: time and peak memory against file size, for every mesh format and animations.

Each mesh format (OBJ, PLY ascii, PLY binary, STL ascii, STL binary) and the animation JSON
(``load_animation``) is loaded at about 10 KB, 100 KB, 1 MB and 4 MB (``quick=True``: 10 KB and
100 KB): a grid mesh of seeded random heights, an animation of one position track of
seeded random keys. Time is the median of a few loads; peak memory is what ``tracemalloc``
traces during one more load (numpy's arrays included). Then the adversarial files, whose
header claims far more than the body holds (or than any lesson needs): each must be refused
from the header, at once.

Targets: at most ``SECONDS_PER_MB`` seconds per MB of file and a peak of at most
``MEMORY_RATIO`` times the file's size (a loader's cost grows in proportion to its input);
an adversarial header is refused within ``REFUSE_SECONDS`` and ``REFUSE_BYTES`` of memory
beyond the file's own size (an OBJ face of 10^6 corners is body, not header: it has the
per-size targets).
"""

from __future__ import annotations

import gc
import statistics
import struct
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

import kfanim as kf
from kfanim import mesh as km

SIZES = (10_000, 100_000, 1_000_000, 4_000_000)
QUICK_SIZES = (10_000, 100_000)
SECONDS_PER_MB = 1.0
MEMORY_RATIO = 16.0
REFUSE_SECONDS = 0.01
REFUSE_BYTES = 1_000_000
MB = 1e6


@dataclass
class LoadCost:
    """One file loaded (or refused): its size, the median time and the traced peak memory."""

    name: str
    size_bytes: int
    seconds: float
    peak_bytes: int
    refused: bool = False  # an adversarial file: it must raise ValueError
    at_once: bool = False  # refused from its header: absolute targets instead of per-size ones

    HEADER: ClassVar[tuple[str, ...]] = (
        "file load", "size", "time", "time per MB", "peak memory", "peak / size", "target",
    )  # fmt: skip

    @property
    def met(self) -> bool:
        if self.at_once:
            extra = self.peak_bytes - self.size_bytes
            return self.seconds <= REFUSE_SECONDS and extra <= REFUSE_BYTES
        return (
            self.seconds / (self.size_bytes / MB) <= SECONDS_PER_MB
            and self.peak_bytes <= MEMORY_RATIO * self.size_bytes
        )

    def cells(self) -> list[str]:
        from benchmarks.__main__ import format_duration

        target = (
            f"refused <= {REFUSE_SECONDS * 1e3:g} ms, <= size + {REFUSE_BYTES / MB:g} MB"
            if self.at_once
            else f"{'refused, ' if self.refused else ''}<= {SECONDS_PER_MB:g} s/MB, "
            f"<= {MEMORY_RATIO:g}x"
        )
        return [
            self.name,
            _bytes(self.size_bytes),
            format_duration(self.seconds),
            format_duration(self.seconds / (self.size_bytes / MB)),
            _bytes(self.peak_bytes),
            f"{self.peak_bytes / self.size_bytes:.2f}",
            target,
        ]


def _bytes(n: float) -> str:
    for unit, scale in (("GB", 1e9), ("MB", 1e6), ("KB", 1e3)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def measure(name: str, load: Callable[[], object], size: int, refused=False, at_once=False):
    """Median time of a few loads (fewer for big files), then the peak of one traced load."""
    repeat = 5 if size < 1_000_000 else 2
    times = []
    for _ in range(repeat):
        gc.collect()
        start = time.perf_counter()
        _call(load, refused)
        times.append(time.perf_counter() - start)
    gc.collect()
    tracemalloc.start()
    try:
        _call(load, refused)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return LoadCost(name, size, statistics.median(times), peak, refused, at_once)


def _call(load: Callable[[], object], refused: bool) -> None:
    try:
        load()
    except ValueError:
        if not refused:
            raise
    else:
        if refused:
            raise AssertionError("an adversarial file was loaded instead of refused")


# -- the files ------------------------------------------------------------------------------
MESH_FORMATS = {  # row name: (suffix, binary)
    "OBJ": (".obj", False),
    "PLY ascii": (".ply", False),
    "PLY binary": (".ply", True),
    "STL ascii": (".stl", False),
    "STL binary": (".stl", True),
}


def grid_mesh(n: int, seed: int = 7) -> km.Mesh:
    """An n x n grid of seeded random heights: n^2 vertices, 2 (n - 1)^2 triangles."""
    rng = np.random.default_rng(seed)
    u, v = np.meshgrid(np.linspace(0.0, 1.0, n), np.linspace(0.0, 1.0, n))
    points = np.stack([u.ravel(), v.ravel(), rng.uniform(0.0, 0.1, n * n)], axis=1)
    index = np.arange(n * n).reshape(n, n)
    a, b, c, d = index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]
    faces = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).reshape(-1, 3)
    return km.Mesh(points, faces, name="grid")


def mesh_file(folder: Path, fmt: str, size: int) -> Path:
    """A grid mesh file of about ``size`` bytes in format ``fmt``."""
    suffix, binary = MESH_FORMATS[fmt]
    path = folder / f"{fmt.replace(' ', '-')}-{size}{suffix}"
    writer = {".obj": km._obj_bytes, ".ply": km._ply_bytes, ".stl": km._stl_bytes}[suffix]
    n = 30
    for _ in range(2):  # the size grows as n^2: two corrections get within a few per cent
        n = max(3, round(n * (size / len(writer(grid_mesh(n), binary))) ** 0.5))
    path.write_bytes(writer(grid_mesh(n), binary))
    return path


def animation_file(folder: Path, size: int) -> Path:
    """An animation file of about ``size`` bytes: tracks of seeded random 3-D keys (as many
    tracks as the per-track key limit needs)."""
    path = folder / f"animation-{size}.json"
    per_track = min(5_000, getattr(kf.keyframes, "MAX_KEYS", 5_000))

    def write(keys: int) -> int:
        rng = np.random.default_rng(11)
        tracks = []
        for k in range(0, keys, per_track):
            n = min(per_track, keys - k)
            times = np.cumsum(rng.uniform(0.5, 1.5, n))
            name = "position" if k == 0 else f"avar-{k // per_track}"
            tracks.append(kf.Track(name, times, rng.normal(size=(n, 3)), "catmull-rom"))
        kf.save_animation(kf.Animation(tracks, fps=30.0, name="bench"), path)
        return path.stat().st_size

    write(max(4, round(100 * size / write(100))))
    return path


PLY_HEAD = (
    "ply\nformat {fmt} 1.0\n{extra}element vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face {faces}\nproperty list uchar int vertex_indices\nend_header\n"
)


def adversarial_files() -> dict[str, bytes]:
    """Headers that claim far more than their body holds or than any lesson needs."""
    vertices = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    rows = struct.pack("<B3i", 3, 0, 1, 2) * (4_000_000 // 13)  # a 4 MB body of triangles
    binary = PLY_HEAD.replace("{fmt}", "binary_little_endian").replace("{extra}", "")
    junk = PLY_HEAD.format(fmt="ascii", extra="element junk 1000000000\n", faces=1)
    return {
        "PLY ascii, 10^9 rows of no property": (junk + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").encode(),
        "PLY binary, 10^9 faces, 4 MB body": binary.format(faces=10**9).encode() + vertices + rows,
        "PLY binary, 3.8 x 10^6 faces, 4 MB body": (
            binary.format(faces=3_800_000).encode() + vertices + rows
        ),
        "STL binary, 2^32 - 1 triangles, 4 MB body": (
            b"adversarial".ljust(80) + struct.pack("<I", 2**32 - 1) + b"\0" * 4_000_000
        ),
        "OBJ, one face of 10^6 corners (4 MB)": (
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf" + b" 1 2 3" * 666_666 + b"\n"
        ),
    }


def run(quick: bool = False) -> list[LoadCost]:
    rows = []
    sizes = QUICK_SIZES if quick else SIZES
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        for fmt in MESH_FORMATS:
            for size in sizes:
                path = mesh_file(folder, fmt, size)
                mesh = km.load_mesh(path)
                name = f"{fmt}, {mesh.n_faces:,} triangles"
                rows.append(measure(name, lambda p=path: km.load_mesh(p), path.stat().st_size))
        for size in sizes:
            path = animation_file(folder, size)
            keys = sum(t.times.size for t in kf.load_animation(path).tracks.values())
            name = f"animation JSON, {keys:,} keys"
            rows.append(measure(name, lambda p=path: kf.load_animation(p), path.stat().st_size))
    suffixes = {"PLY": "a.ply", "STL": "a.stl", "OBJ": "a.obj"}
    for name, data in adversarial_files().items():
        source = suffixes[name[:3]]
        load = lambda d=data, s=source: km.loads_mesh(d, s)  # noqa: E731
        # A face of 10^6 corners is in the body, not a claim: refused in proportion to its size.
        rows.append(measure(name, load, len(data), refused=True, at_once=source != "a.obj"))
    return rows


if __name__ == "__main__":
    from benchmarks.__main__ import format_table

    print(format_table(run(quick=True)))
