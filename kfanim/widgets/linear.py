"""Lesson 02, linear interpolation: a value (1D) and a point (2D) between keys, with the
local parameter u of the segment that holds t and the velocity (C0: it jumps at the keys).
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from .._validate import check_parameter
from ..plot import COLORS
from ._figure import (
    SAMPLES,
    FigureExplorer,
    callback,
    empty_line,
    legend_below,
    one_dimensional,
    planar,
)
from ._layout import Grid, Panel, arrange, factor, float_slider, num, place

__all__ = ["LinearExplorer", "linear_explorer"]


class LinearExplorer(FigureExplorer):
    """Linear interpolation of a value (1D) and of a point (2D) at one time slider.

    Shows which segment holds t, its local parameter ``u = (t - t_i)/(t_{i+1} - t_i)`` and
    ``P = (1 - u) P_i + u P_{i+1}``; below, the velocity: constant on each segment, jumping at
    the keys (linear interpolation is C0, not C1).
    """

    figsize = (7.4, 4.6)

    def __init__(self, times: ArrayLike, values: ArrayLike, points: ArrayLike, t: float):
        super().__init__()
        self.line1 = curves.Linear(times, values)
        one_dimensional("values", self.line1)
        self.line2 = curves.Linear(times, planar("points", points))
        self.times = np.asarray(self.line1.times)
        self.t = float(check_parameter("t", t, self.times[0], self.times[-1]))
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        slider = float_slider("time t", self.t, self.times[0], self.times[-1], 0.01)
        self._control("t", slider, self._on_time)
        self._finish(moving, arrange([slider, self.readout]))

    GRID = Grid(
        2,
        2,
        heights=(2.1, 1.0),
        hspace=0.45,
        wspace=0.25,
        left=0.07,
        right=0.98,
        top=0.93,
        bottom=0.1,
    )
    PANELS = {
        "1d": Panel((0, 0), "1D: P(t)", ylabel="value"),
        "2d": Panel((0, 1), "2D: P(t) in the plane", "x", "y"),
        "velocity1": Panel((1, 0), xlabel="time t", ylabel="velocity dP/dt", sharex="1d"),
        "velocity2": Panel((1, 1), xlabel="time t", ylabel="dx/dt, dy/dt"),
    }

    def _build(self) -> list:
        self.axes = place(self.figure, self.GRID, self.PANELS)
        self._draw_keys()
        a, ax1, ax2 = self.artists, self.axes["1d"], self.axes["2d"]
        a["span"] = plot.axes_span(ax1)
        a["segment1"] = empty_line(ax1, color=COLORS["segment"], linewidth=4, alpha=0.7)
        a["segment2"] = empty_line(ax2, color=COLORS["segment"], linewidth=4, alpha=0.7)
        a["point1"] = empty_line(ax1, "o", color=COLORS["segment"], markersize=8, zorder=6)
        a["point2"] = empty_line(ax2, "o", color=COLORS["segment"], markersize=8, zorder=6)
        a["label"] = self._caption_text(ax1, fontsize=8)
        return [
            a["span"],
            a["segment1"],
            a["segment2"],
            a["point1"],
            a["point2"],
            self.vel1.cursor,
            self.vel2.cursor,
        ]

    def _draw_keys(self) -> None:
        """The fixed part: both polylines with their keys, and both velocities."""
        times, ax1, ax2 = self.times, self.axes["1d"], self.axes["2d"]
        vel1, vel2 = self.axes["velocity1"], self.axes["velocity2"]
        values, points = self.line1(times), self.line2(times)
        ax1.plot(times, values, color=COLORS["curve"])
        ax1.plot(times, values, "o", color=COLORS["key"], markersize=6, zorder=5)
        ax2.plot(points[:, 0], points[:, 1], color=COLORS["curve"])
        ax2.plot(points[:, 0], points[:, 1], "o", color=COLORS["key"], markersize=6, zorder=5)
        for i, (x, y) in enumerate(points):
            ax2.annotate(f"$P_{i}$", (x, y), textcoords="offset points", xytext=(5, 3), fontsize=8)
        ax1.set_xlim(*plot.padded_limits(times[0], times[-1], 0.04))
        ax1.set_ylim(*plot.padded_limits(values.min(), values.max(), 0.15))
        ax2.set_xlim(*plot.padded_limits(points[:, 0].min(), points[:, 0].max(), 0.12))
        ax2.set_ylim(*plot.padded_limits(points[:, 1].min(), points[:, 1].max(), 0.12))
        self.vel1 = plot.DerivativeAxes(vel1, key_times=times)
        self.vel2 = plot.DerivativeAxes(
            vel2,
            colors=(COLORS["curve"], COLORS["acceleration"]),
            labels=("dx/dt", "dy/dt"),
            key_times=times,
        )
        legend_below(vel2, ncols=2)  # inside, it covers dy/dt
        samples = plot.PiecewiseSamples(times, SAMPLES)
        self.vel1.set_data(
            samples.gapped_times, samples.gapped(self.line1.derivative(samples.times))
        )
        self.vel2.set_data(
            samples.gapped_times, samples.gapped(self.line2.derivative(samples.times))
        )
        self.vel1.fit()
        self.vel2.fit(x=times)

    def _sync_controls(self) -> None:
        """The time slider from the state (after a refused edit)."""
        self._show_on("t", self.t)

    @callback
    def _on_time(self, change) -> None:
        self.t = float(change["new"])
        self.update()

    def update(self, full: bool = False) -> None:
        """Draw the segment that holds t, the point P(t) in 1D and 2D, and the cursors."""
        t, times, a = self.t, self.times, self.artists
        index, u = self.line1.segment(t)
        value, point = float(self.line1(t)), self.line2(t)
        plot.set_span(a["span"], times[index], times[index + 1])
        a["segment1"].set_data(times[index : index + 2], self.line1(times[index : index + 2]))
        ends = self.line2(times[index : index + 2])
        a["segment2"].set_data(ends[:, 0], ends[:, 1])
        a["point1"].set_data([t], [value])
        a["point2"].set_data([point[0]], [point[1]])
        self.vel1.set_cursor(t)
        self.vel2.set_cursor(t)
        self.readout.value = self._formula(index, u, value, point)
        self._draw(full)

    def caption(self) -> str:
        index, u = self.line1.segment(self.t)
        return f"t = {num(self.t, 2)}: segment {index}, u = {num(u, 2)}"

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]

    def _formula(self, index: int, u: float, value: float, point: np.ndarray) -> str:
        t, times = self.t, self.times
        p0, p1 = self.line1.values[index], self.line1.values[index + 1]
        q0, q1 = self.line2.values[index], self.line2.values[index + 1]
        return (
            f"<div style='font-family:monospace;font-size:12px;line-height:1.4'>"
            f"<b>segment {index}</b>, u = {num(u, 2)}<br>"
            f"t<sub>{index}</sub> = {num(times[index], 2)} &le; t = {num(t, 2)} &le; "
            f"t<sub>{index + 1}</sub> = {num(times[index + 1], 2)}<br>"
            f"u = (t &minus; t<sub>{index}</sub>)/(t<sub>{index + 1}</sub> &minus; "
            f"t<sub>{index}</sub>) = {num(u)}<br>"
            f"1D: (1&minus;u)&middot;{factor(p0, 2)} + u&middot;{factor(p1, 2)} = {num(value)}<br>"
            f"2D: (1&minus;u)&middot;({num(q0[0], 2)}, {num(q0[1], 2)}) + "
            f"u&middot;({num(q1[0], 2)}, {num(q1[1], 2)}) = "
            f"({num(point[0])}, {num(point[1])})</div>"
        )


def linear_explorer(
    times: ArrayLike = (0.0, 1.0, 2.5, 3.0, 4.0),
    values: ArrayLike = (0.5, 2.0, 1.0, 2.4, 1.6),
    points: ArrayLike = ((0.0, 0.0), (2.0, 1.6), (3.6, 0.4), (3.2, 2.4), (5.0, 2.0)),
    t: float = 1.6,
) -> LinearExplorer:
    """Linear interpolation in 1D and 2D with its local parameter u, at a time slider."""
    return LinearExplorer(times, values, points, t)
