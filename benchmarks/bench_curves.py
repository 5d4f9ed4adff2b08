"""Curve evaluation, kfanim against scipy.interpolate, side by side.

Evaluation only (both sides are constructed before timing), on sorted samples: 10^6 of them
(``quick=True``: 10^4). Target: ratio kfanim / scipy at or below 1.0.
"""

from __future__ import annotations

import numpy as np
from scipy import interpolate

from kfanim import curves

from ._harness import Comparison, compare

KEYS = 50  # key frames of the Hermite and Catmull-Rom curves, control points of the B-spline


def _keys(rng: np.random.Generator, dim: int | None):
    times = np.cumsum(rng.uniform(0.5, 1.5, KEYS))
    shape = (KEYS,) if dim is None else (KEYS, dim)
    return times, rng.normal(size=shape)


def _catmull_rom_tangents(times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Catmull-Rom's tangents (the quadratic through three keys; one-sided at the ends), for the
    scipy side, so that both sides build the same curve."""
    v = values if values.ndim == 2 else values[:, None]
    out = np.empty_like(v)
    h = np.diff(times)[:, None]
    slopes = np.diff(v, axis=0) / h
    out[1:-1] = (h[1:] * slopes[:-1] + h[:-1] * slopes[1:]) / (h[:-1] + h[1:])
    out[0] = (v[1] - v[0]) / (times[1] - times[0])
    out[-1] = (v[-1] - v[-2]) / (times[-1] - times[-2])
    return out if values.ndim == 2 else out[:, 0]


def _row(name: str, ours, reference: str, ref, x: np.ndarray, repeat: int) -> Comparison:
    return compare(name, lambda: ours(x), reference, lambda: ref(x), repeat)


def run(quick: bool = False) -> list[Comparison]:
    """Rows: Hermite and Catmull-Rom (1-D and 3-D values), Bezier degree 5, cubic B-spline."""
    count = 10**4 if quick else 10**6
    repeat = 3 if quick else 7
    samples = f"{count:.0e} samples"
    rng = np.random.default_rng(2024)
    rows = []
    for dim, label in ((None, "1-D"), (3, "3-D")):
        times, values = _keys(rng, dim)
        t = np.linspace(times[0], times[-1], count)
        tangents = rng.normal(size=values.shape)
        ours = curves.Hermite(times, values, tangents)
        ref = interpolate.CubicHermiteSpline(times, values, tangents)
        name = f"Hermite {KEYS} keys {label}, {samples}"
        rows.append(_row(name, ours, "scipy CubicHermiteSpline", ref, t, repeat))
        ours = curves.CatmullRom(times, values)
        ref = interpolate.CubicHermiteSpline(times, values, _catmull_rom_tangents(times, values))
        name = f"CatmullRom {KEYS} keys {label}, {samples}"
        rows.append(_row(name, ours, "scipy CubicHermiteSpline", ref, t, repeat))
    u = np.linspace(0.0, 1.0, count)
    points = rng.normal(size=(6, 3))
    ours = curves.Bezier(points)
    ref = interpolate.BPoly(points[:, None, :], [0.0, 1.0])
    rows.append(_row(f"Bezier degree 5 3-D, {samples}", ours, "scipy BPoly", ref, u, repeat))
    points = rng.normal(size=(KEYS, 3))
    ours = curves.BSpline(points, 3)
    ref = interpolate.BSpline(ours.knots, points, 3)
    name = f"BSpline cubic {KEYS} points 3-D, {samples}"
    rows.append(_row(name, ours, "scipy BSpline", ref, u, repeat))
    return rows


if __name__ == "__main__":
    for row in run():
        status = "ok" if row.met else "MISSED"
        print(
            f"{row.name:45s} {row.kfanim_s * 1e3:8.2f} ms  {row.reference:26s} "
            f"{row.reference_s * 1e3:8.2f} ms  ratio {row.ratio:5.2f}  {status}"
        )
