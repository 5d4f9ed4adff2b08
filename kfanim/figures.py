"""The static figures the lesson notebooks show (view layer: matplotlib over the core).

One function a figure, each drawn once on a plain Agg canvas (no widget), in lesson order:
``inbetween_figure`` (lesson 1); ``linear_figure``, ``hermite_basis_figure`` and
``tangent_length_figure`` (lesson 2); ``catmull_rom_figure``, ``tangent_rules_figure``,
``continuity_figure`` and ``catmull_rom_paths_figure`` (lesson 3); ``runge_figure`` and
``de_casteljau_figure`` (lesson 4). Every number drawn comes from :mod:`kfanim.curves`;
colours and style are the explorers' (:mod:`kfanim.plot`), which also offers these functions
under the same names.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from .plot import (
    BASIS_COLORS,
    COLORS,
    LEVEL_COLORS,
    TEXT_PX,
    PiecewiseSamples,
    lesson_style,
    readable_text,
    style_axes,
)
from .plot import points as font_points

__all__ = [
    "inbetween_figure",
    "linear_figure",
    "hermite_basis_figure",
    "tangent_length_figure",
    "catmull_rom_figure",
    "tangent_rules_figure",
    "runge_figure",
    "de_casteljau_figure",
    "continuity_figure",
    "catmull_rom_paths_figure",
]


def _static_figure(
    figsize: tuple[float, float], dpi: float = 100, constrained: bool = True
) -> Figure:
    """A plain Agg figure for the notebooks' static pictures (no widget)."""
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained" if constrained else None)
    FigureCanvasAgg(fig)
    return fig


def _curves():
    from . import curves

    return curves


def _mark_keys(ax: Axes, times, values, **style) -> None:
    style = {"color": COLORS["key"], "s": 26, "zorder": 5, **style}
    ax.scatter(times, values, **style)


def linear_figure(
    times: ArrayLike, values: ArrayLike, points: ArrayLike, t: float | None = None
) -> Figure:
    """Linear interpolation in 1D (a value over time) and 2D (a point in the plane).

    ``P(u) = (1 - u) P_i + u P_{i+1}`` with ``u = (t - t_i) / (t_{i+1} - t_i)``; with ``t``
    given, the segment holding it and its local parameter u are marked.
    """
    curves = _curves()
    times = np.asarray(times, dtype=float)
    line1 = curves.Linear(times, values)
    line2 = curves.Linear(times, points)
    grid = np.linspace(times[0], times[-1], 300)
    with lesson_style():
        fig = _static_figure((8.0, 3.2))
        ax1, ax2 = fig.subplots(1, 2)
        ax1.plot(grid, line1(grid), color=COLORS["curve"])
        _mark_keys(ax1, times, line1(times))
        style_axes(ax1, "1D: a value over time", "time t", "P(t)")
        xy = line2(grid)
        ax2.plot(xy[:, 0], xy[:, 1], color=COLORS["curve"])
        keys = line2(times)
        _mark_keys(ax2, keys[:, 0], keys[:, 1])
        for i, (x, y) in enumerate(keys):
            ax2.annotate(
                f"P{i} (t={times[i]:g})",
                (x, y),
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=font_points(TEXT_PX["text"], fig),
            )
        style_axes(ax2, "2D: a point in the plane", "x", "y")
        ax2.set_aspect("equal", adjustable="datalim")
        if t is not None:
            index, u = line1.segment(t)
            index, u = int(index), float(u)
            ax1.axvspan(times[index], times[index + 1], color=COLORS["shade"], alpha=0.4)
            ax1.plot([t], [line1(t)], "o", color=COLORS["segment"], zorder=6)
            ax1.annotate(
                f"segment {index}, u = {u:.2f}",
                (t, float(line1(t))),
                textcoords="offset points",
                xytext=(8, 6),
                fontsize=font_points(TEXT_PX["text"], fig),
            )
            p = line2(t)
            ax2.plot(*keys[index : index + 2].T, color=COLORS["segment"], linewidth=3, alpha=0.6)
            ax2.plot([p[0]], [p[1]], "o", color=COLORS["segment"], zorder=6)
    return fig


def inbetween_figure(
    times: ArrayLike, values: ArrayLike, fps: float = 10.0, label: str = "avar"
) -> Figure:
    """Key frames and in-betweens: the keys (red) and every frame at ``fps`` (small dots) on
    the Catmull-Rom curve through the keys."""
    curves = _curves()
    times = np.asarray(times, dtype=float)
    curve = curves.CatmullRom(times, values)
    frames = np.arange(times[0], times[-1] + 0.5 / fps, 1.0 / fps)
    grid = np.linspace(times[0], times[-1], 400)
    with lesson_style():
        fig = _static_figure((6.4, 2.6))
        ax = fig.subplots()
        ax.plot(grid, curve(grid), color=COLORS["curve"], linewidth=1.0, alpha=0.6)
        ax.plot(
            frames,
            curve(frames),
            "o",
            color=COLORS["curve"],
            markersize=3,
            label=f"in-betweens ({fps:g} frames per second)",
        )
        ax.plot(
            times,
            curve(times),
            "o",
            color=COLORS["key"],
            markersize=7,
            zorder=5,
            label="key frames",
        )
        style_axes(
            ax, "Key frames are given; the frames in between are interpolated", "time t (s)", label
        )
        ax.legend(fontsize=font_points(TEXT_PX["legend"], fig), loc="best")
    return fig


def hermite_basis_figure() -> Figure:
    """The four Hermite basis functions H0..H3 on [0, 1] with their boundary values/slopes."""
    curves = _curves()
    u = np.linspace(0.0, 1.0, 201)
    basis = curves.hermite_basis(u)
    labels = ("$H_0 = 2u^3-3u^2+1$", "$H_1 = u^3-2u^2+u$", "$H_2 = u^3-u^2$", "$H_3 = -2u^3+3u^2$")
    with lesson_style():
        fig = _static_figure((5.6, 3.2))
        ax = fig.subplots()
        for k in range(4):
            ax.plot(u, basis[:, k], color=BASIS_COLORS[k], label=labels[k])
        style_axes(ax, "Hermite basis functions", "local parameter u", "$H_i(u)$")
        ax.legend(
            fontsize=font_points(TEXT_PX["legend"], fig),
            loc="center left",
            bbox_to_anchor=(1.0, 0.5),
        )
        ax.set_xlim(-0.02, 1.02)
    return fig


def tangent_length_figure(
    times: ArrayLike = (0.0, 1.0),
    values: ArrayLike = ((0.0, 0.0), (1.0, 0.0)),
    tangents: ArrayLike = ((1.0, 1.5), (1.0, -1.5)),
    scales: Sequence[float] = (0.5, 1, 2, 4),
) -> Figure:
    """Same tangent directions, different lengths: a 2D Hermite segment for each scale."""
    curves = _curves()
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    tangents = np.asarray(tangents, dtype=float)
    grid = np.linspace(times[0], times[-1], 200)
    cmap = matplotlib.colormaps["viridis"]
    with lesson_style():
        fig = _static_figure((5.6, 3.4))
        ax = fig.subplots()
        for j, scale in enumerate(scales):
            curve = curves.Hermite(times, values, scale * tangents)
            xy = curve(grid)
            color = cmap(j / max(1, len(scales) - 1) * 0.85)
            ax.plot(xy[:, 0], xy[:, 1], color=color, label=f"tangents x {scale:g}")
        for k, (point, tangent) in enumerate(zip(values, tangents, strict=True)):
            start = point if k < len(values) - 1 else point - 0.25 * tangent  # arrives at end
            ax.annotate(
                "",
                start + 0.25 * tangent,
                start,
                zorder=6,
                arrowprops={
                    "arrowstyle": "-|>",
                    "color": "#1b5e20",
                    "lw": 2.2,
                    "mutation_scale": 14,
                },
            )
        _mark_keys(ax, values[:, 0], values[:, 1])
        style_axes(ax, "Longer tangents pull the curve further along them", "x", "y")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=font_points(TEXT_PX["legend"], fig), loc="upper right")
    return fig


def catmull_rom_figure(times: ArrayLike, values: ArrayLike) -> Figure:
    """Catmull-Rom: each key's tangent is parallel to the chord between its two neighbours."""
    curves = _curves()
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    curve = curves.CatmullRom(times, values)
    grid = np.linspace(times[0], times[-1], 400)
    tangents = np.asarray(curve.tangents, dtype=float).reshape(times.size)
    reach = 0.3 * float(np.min(np.diff(times)))
    with lesson_style():
        fig = _static_figure((6.4, 3.2))
        ax = fig.subplots()
        ax.plot(grid, curve(grid), color=COLORS["curve"], label="Catmull-Rom")
        ax.plot(
            times,
            values,
            color=COLORS["polygon"],
            linewidth=0.8,
            linestyle=":",
            label="keys joined",
        )
        for i in range(1, times.size - 1):
            ax.plot(
                times[[i - 1, i + 1]],
                values[[i - 1, i + 1]],
                color=COLORS["tangent"],
                linewidth=0.7,
                linestyle="--",
                alpha=0.7,
            )
        ax.quiver(
            times,
            values,
            np.full(times.size, reach),
            reach * tangents,
            angles="xy",
            scale_units="xy",
            scale=1,
            color=COLORS["tangent"],
            width=0.005,
            zorder=4,
            label="tangent $m_i$",
        )
        _mark_keys(ax, times, values)
        style_axes(
            ax, "Tangents by finite differences (dashed: the chord they copy)", "time t", "P(t)"
        )
        ax.legend(fontsize=font_points(TEXT_PX["legend"], fig), loc="best")
    return fig


def runge_figure(counts: Sequence[int] = (5, 9, 13)) -> Figure:
    """The interpolating polynomial of 1/(1+25x^2) at equally spaced keys, for a few counts."""
    curves = _curves()
    x = np.linspace(-1.0, 1.0, 400)
    cmap = matplotlib.colormaps["plasma"]
    with lesson_style():
        fig = _static_figure((6.0, 3.4))
        ax = fig.subplots()
        ax.plot(
            x,
            1.0 / (1.0 + 25.0 * x**2),
            color="black",
            linewidth=2.2,
            alpha=0.35,
            label="$f(x) = 1/(1+25x^2)$",
        )
        for j, count in enumerate(counts):
            keys = np.linspace(-1.0, 1.0, count)
            poly = curves.Polynomial(keys, 1.0 / (1.0 + 25.0 * keys**2))
            color = cmap(0.15 + 0.7 * j / max(1, len(counts) - 1))
            ax.plot(x, poly(x), color=color, label=f"{count} keys")
            ax.plot(keys, poly(keys), "o", color=color, markersize=3)
        style_axes(
            ax, "Runge: more equally spaced keys, wilder oscillation at the ends", "x", "P(x)"
        )
        ax.set_ylim(-1.0, 2.2)
        ax.legend(fontsize=font_points(TEXT_PX["legend"], fig), loc="upper center", ncols=2)
    return fig


def de_casteljau_figure(points: ArrayLike, u: float = 0.4) -> Figure:
    """De Casteljau's construction at one u: each level in its own colour, then the point."""
    curves = _curves()
    points = np.asarray(points, dtype=float)
    levels = curves.de_casteljau(points, u)
    grid = np.linspace(0.0, 1.0, 300)
    xy = curves.Bezier(points)(grid)
    with lesson_style():
        fig = _static_figure((6.6, 3.6))
        ax = fig.subplots()
        ax.plot(xy[:, 0], xy[:, 1], color=COLORS["curve"], label="Bezier curve")
        for k, level in enumerate(levels[:-1]):
            level = np.asarray(level).reshape(-1, 2)
            color = LEVEL_COLORS[k % len(LEVEL_COLORS)]
            ax.plot(
                level[:, 0],
                level[:, 1],
                "o-",
                color=color,
                markersize=4,
                linewidth=1,
                label="control polygon" if k == 0 else f"level {k}",
            )
        point = np.asarray(levels[-1]).reshape(-1, 2)[0]
        ax.plot(
            [point[0]],
            [point[1]],
            "o",
            color=COLORS["key"],
            markersize=7,
            zorder=6,
            label=f"P(u = {u:g})",
        )
        style_axes(ax, f"de Casteljau at u = {u:g}", "x", "y")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(
            fontsize=font_points(TEXT_PX["legend"], fig),
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
        )  # beside the construction
    return fig


def tangent_rules_figure(times: ArrayLike, values: ArrayLike) -> Figure:
    """Catmull-Rom on the same keys with the two tangent rules of lesson 03: the quadratic
    (Barry-Goldman) tangent and the slide's finite-difference one."""
    curves = _curves()
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    grid = np.linspace(times[0], times[-1], 400)
    quadratic = curves.CatmullRom(times, values)
    finite = curves.CatmullRom(times, values, tangents="finite-difference")
    with lesson_style():
        fig = _static_figure((7.0, 3.2))
        ax = fig.subplots()
        ax.plot(grid, quadratic(grid), color=COLORS["curve"], label="quadratic tangents")
        ax.plot(grid, finite(grid), "--", color=COLORS["segment"],
                label="finite-difference tangents (slide)")  # fmt: skip
        ax.plot(times, values, "o", color=COLORS["key"], label="keys", zorder=3)
        style_axes(ax, "Catmull-Rom on non-uniform times: two tangent rules", "time t", "P(t)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return fig


def continuity_figure(times: ArrayLike, values: ArrayLike) -> Figure:
    """Position, velocity and acceleration of Linear, Catmull-Rom and a cubic B-spline.

    Columns are the methods, rows the derivatives of order 0, 1, 2, keys as dashed lines: a
    jump in a row means the curve is not continuous in that derivative at the key.
    """
    curves = _curves()
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    samples = PiecewiseSamples(times, 360)
    methods = (
        ("Linear (C0)", curves.Linear(times, values), times),
        ("Catmull-Rom (C1)", curves.CatmullRom(times, values), times),
    )
    spline = curves.BSpline(np.column_stack([times, values]), degree=3)
    knots = np.unique(np.asarray(spline.knots, dtype=float))
    with lesson_style():
        fig = _static_figure((8.0, 4.6), constrained=False)  # many axes: fixed margins, faster
        fig.subplots_adjust(left=0.08, right=0.99, top=0.94, bottom=0.1, wspace=0.22, hspace=0.12)
        axes = fig.subplots(3, 3, sharex="col")
        names = ("position", "velocity", "acceleration")
        for col, (title, curve, keys) in enumerate(methods):
            for order in range(3):
                ax = axes[order, col]
                y = curve(samples.times) if order == 0 else curve.derivative(samples.times, order)
                ax.plot(samples.gapped_times, samples.gapped(y), color=COLORS["curve"])
                for key in keys:
                    ax.axvline(key, color="#999999", linewidth=0.7, linestyle="--")
                style_axes(
                    ax,
                    title if order == 0 else None,
                    "time t" if order == 2 else None,
                    names[order] if col == 0 else None,
                )
        knot_samples = PiecewiseSamples(knots, 360)
        for order in range(3):
            ax = axes[order, 2]
            u = knot_samples.times
            y = spline(u)[:, 1] if order == 0 else spline.derivative(u, order)[:, 1]
            ax.plot(knot_samples.gapped_times, knot_samples.gapped(y), color=COLORS["curve"])
            for knot in knots:
                ax.axvline(knot, color="#999999", linewidth=0.7, linestyle="--")
            style_axes(
                ax,
                "cubic B-spline (C2), y over u" if order == 0 else None,
                "parameter u (knots dashed)" if order == 2 else None,
            )
    return fig


def catmull_rom_paths_figure(points: ArrayLike) -> Figure:
    """One 2D path, three parametrisations of Catmull-Rom: uniform, centripetal and chordal
    (``kf.CatmullRom(points, alpha=α)`` with α = 0, 1/2, 1).

    Top: the whole path with the three curves, keys marked. Below: one panel per curve, zoomed
    on the shortest step of the path (where a sharp turn makes the uniform curve loop).
    """
    curves = _curves()
    points = np.asarray(points, dtype=float)
    kinds = (("uniform", 0.0, COLORS["segment"]), ("centripetal", 0.5, COLORS["curve"]),
             ("chordal", 1.0, COLORS["velocity"]))  # fmt: skip
    short = int(np.argmin(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    with lesson_style():
        fig = _static_figure((8.4, 5.6))
        grid = fig.add_gridspec(2, 3, height_ratios=(1.1, 1.0))
        whole = fig.add_subplot(grid[0, :])
        zooms = [fig.add_subplot(grid[1, k]) for k in range(3)]
        near = []
        for (name, alpha, color), ax in zip(kinds, zooms, strict=True):
            curve = curves.CatmullRom(points, alpha=alpha)
            xy = curve(np.linspace(*curve.domain, 800))
            whole.plot(*xy.T, color=color, label=f"{name}, α = {alpha:g}")
            turn = curve(np.linspace(curve.times[short], curve.times[short + 1], 200))
            near.append(turn)
            ax.plot(*points.T, color=COLORS["polygon"], linewidth=0.8, linestyle=":")
            ax.plot(*xy.T, color=color)
            _mark_keys(ax, points[:, 0], points[:, 1])
            style_axes(ax, f"{name}, zoomed", "x", "y" if alpha == 0 else None)
        whole.plot(*points.T, color=COLORS["polygon"], linewidth=0.8, linestyle=":")
        _mark_keys(whole, points[:, 0], points[:, 1])
        whole.set_aspect("equal", adjustable="datalim")
        style_axes(whole, "Catmull-Rom through the same points, three knot sequences", "x", "y")
        whole.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        low, high = np.vstack(near).min(axis=0), np.vstack(near).max(axis=0)
        middle, half = (low + high) / 2, 0.65 * max(high - low)
        for ax in zooms:
            ax.set_xlim(middle[0] - half, middle[0] + half)
            ax.set_ylim(middle[1] - half, middle[1] + half)
            ax.set_aspect("equal", adjustable="box")
    readable_text(fig)
    return fig
