"""Lesson 04, global methods: the interpolating polynomial (Runge's phenomenon), Bezier
curves with de Casteljau's construction, and B-splines with their knots.
"""

from __future__ import annotations

import html
from collections.abc import Callable

import ipywidgets as widgets
import matplotlib.ticker
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from .._validate import check_choice, check_parameter
from ..plot import COLORS, LEVEL_COLORS
from ._check import CheckResult, _call, _fmt, _name, register_solution
from ._drag import drag_control_points
from ._figure import SAMPLES, FigureExplorer, callback, empty_line, legend_below, planar
from ._layout import (
    Grid,
    Panel,
    arrange,
    float_slider,
    int_slider,
    num,
    place,
    toggle_buttons,
)

__all__ = [
    "PolynomialExplorer",
    "polynomial_explorer",
    "BezierExplorer",
    "bezier_explorer",
    "BSplineExplorer",
    "bspline_explorer",
    "check_de_casteljau_level",
]


def runge_function(x: ArrayLike) -> np.ndarray:
    """Runge's example ``f(x) = 1 / (1 + 25 x^2)`` (the function the keys are taken from)."""
    x = np.asarray(x, dtype=float)
    return 1.0 / (1.0 + 25.0 * x * x)


class PolynomialExplorer(FigureExplorer):
    """The interpolating polynomial through more and more keys of Runge's function.

    With equally spaced keys the polynomial swings ever wider near the ends (Runge's
    phenomenon); Catmull-Rom through the same keys (dashed) stays tame, because it is local.
    Chebyshev spacing (keys crowded towards the ends) tames the polynomial as well. Below: the
    velocity of both.
    """

    figsize = (7.2, 4.6)
    VALUE_LIMITS = (-1.2, 2.2)

    def __init__(
        self,
        count: int = 7,
        max_count: int = 15,
        spacing: str = "equal",
        interval: tuple[float, float] = (-1.0, 1.0),
    ):
        super().__init__()
        check_choice("spacing", spacing, ("equal", "chebyshev"))
        if not 2 <= int(count) <= int(max_count):
            raise ValueError(f"count must be in 2..max_count = {max_count}; got {count!r}")
        low, high = (float(v) for v in interval)
        if not low < high:
            raise ValueError(f"interval must be (low, high) with low < high; got {interval!r}")
        self.interval = (low, high)
        self.count, self.spacing = int(count), spacing
        self.grid = np.linspace(low, high, SAMPLES)
        self._set_keys()
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        count_slider = int_slider("number of keys", self.count, 2, max_count)
        spacing_buttons = toggle_buttons(
            [("equally spaced", "equal"), ("Chebyshev", "chebyshev")], spacing
        )
        self._control("count", count_slider, self._on_change)
        self._control("spacing", spacing_buttons, self._on_change)
        self._finish(moving, arrange([count_slider, spacing_buttons, self.readout]))

    def key_times(self, count: int | None = None, spacing: str | None = None) -> np.ndarray:
        """Equally spaced keys, or Chebyshev points ``(a+b)/2 - (b-a)/2 cos(k pi/(n-1))``.

        (The Chebyshev extreme points, k = 0..n-1: they include both ends of the interval.)
        """
        count = self.count if count is None else count
        spacing = self.spacing if spacing is None else spacing
        low, high = self.interval
        if spacing == "equal":
            return np.linspace(low, high, count)
        k = np.arange(count)
        return 0.5 * (low + high) - 0.5 * (high - low) * np.cos(k * np.pi / (count - 1))

    def _set_keys(self) -> None:
        self.times = self.key_times()
        self.values = runge_function(self.times)
        self.polynomial = curves.Polynomial(self.times, self.values)
        self.catmull_rom = curves.CatmullRom(self.times, self.values)

    GRID = Grid(2, 1, heights=(2.0, 1.0), hspace=0.3, left=0.09, right=0.98, top=0.94, bottom=0.1)
    PANELS = {
        "curve": Panel(0, "Polynomial interpolation (Runge)", ylabel="P(x)", xticklabels=False),
        "velocity": Panel(1, xlabel="x (time)", ylabel="velocity", sharex="curve"),
    }

    def _build(self) -> list:
        self.axes = place(self.figure, self.GRID, self.PANELS)
        ax, vel = self.axes["curve"], self.axes["velocity"]
        ax.plot(
            self.grid,
            runge_function(self.grid),
            color="black",
            linewidth=2.4,
            alpha=0.25,
            label="$f(x) = 1/(1+25x^2)$",
        )
        a = self.artists
        a["catmull_rom"] = empty_line(
            ax, color=COLORS["tangent"], linestyle="--", linewidth=1.2, label="Catmull-Rom (local)"
        )
        a["curve"] = empty_line(ax, color=COLORS["curve"], label="polynomial (global)")
        a["keys"] = empty_line(ax, "o", color=COLORS["key"], markersize=5, zorder=6)
        a["label"] = self._caption_text(ax, 0.5, 0.97, ha="center", fontsize=8)
        ax.legend(loc="lower center", ncols=3)
        ax.set_xlim(*plot.padded_limits(*self.interval, 0.03))
        # fixed limits: the swings of many keys leave the frame (the readout gives the size)
        ax.set_ylim(*self.VALUE_LIMITS)
        self.vel = plot.DerivativeAxes(
            vel,
            colors=(COLORS["curve"], COLORS["tangent"]),
            labels=("polynomial", "Catmull-Rom"),
            linestyles=("-", "--"),
            key_times=self.times,
        )
        self.vel.cursor.set_visible(False)
        vel.set_yscale("symlog", linthresh=1.0)  # slopes grow from ~1 to ~500 with the keys
        vel.set_ylim(-1000.0, 1000.0)
        ticks = [-1000, -100, -10, -1, 0, 1, 10, 100, 1000]
        vel.set_yticks(ticks, [str(tick) for tick in ticks])
        vel.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        vel.set_ylabel("velocity (symlog)", fontsize=8, labelpad=1)
        vel.legend(loc="upper center", ncols=2)
        return [a["catmull_rom"], a["curve"], a["keys"], *self.vel.artists]

    def caption(self) -> str:
        error = float(np.max(np.abs(self.polynomial(self.grid) - runge_function(self.grid))))
        return f"{self.count} keys, degree {self.count - 1}: max |P(x) - f(x)| = {num(error)}"

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]

    def _sync_controls(self) -> None:
        """The controls from the state (after a refused edit)."""
        self._show_on("count", self.count)
        self._show_on("spacing", self.spacing)

    @callback
    def _on_change(self, change) -> None:
        self.count = int(self.controls["count"].value)
        self.spacing = str(self.controls["spacing"].value)
        self._set_keys()
        self.update()

    def update(self, full: bool = False) -> None:
        """Redraw the polynomial, Catmull-Rom, keys, the largest error and the velocities."""
        a, x = self.artists, self.grid
        poly = self.polynomial(x)
        a["curve"].set_data(x, poly)
        a["catmull_rom"].set_data(x, self.catmull_rom(x))
        a["keys"].set_data(self.times, self.values)
        self.readout.value = f"<div style='font-family:monospace'>{self.caption()}</div>"
        samples = plot.PiecewiseSamples(self.times, SAMPLES)
        velocity = np.column_stack(
            [self.polynomial.derivative(samples.times), self.catmull_rom.derivative(samples.times)]
        )
        self.vel.set_data(samples.gapped_times, samples.gapped(velocity))
        self.vel.keys.set_times(self.times)
        self._draw(full)


def polynomial_explorer(
    count: int = 7, max_count: int = 15, spacing: str = "equal"
) -> PolynomialExplorer:
    """Polynomial interpolation of Runge's function with a slider for the number of keys."""
    return PolynomialExplorer(count, max_count, spacing)


class BezierExplorer(FigureExplorer):
    """A Bezier curve with de Casteljau's construction drawn level by level at a u slider.

    Level 0 is the control polygon (drag its points with the mouse); level r joins the points
    ``(1 - u) P^(r-1)_i + u P^(r-1)_(i+1)``; the last level is the curve point. The last
    segment is tangent to the curve there. Right: the Bernstein weights ``B_{i,n}(u)`` of the
    control points, and the velocity ``dP/du`` (smooth: one polynomial, no keys inside).
    """

    figsize = (7.6, 4.6)

    def __init__(self, points: ArrayLike, u: float = 0.4):
        super().__init__()
        self.points = planar("points", points).copy()
        self.curve = curves.Bezier(self.points)
        self.u = float(check_parameter("u", u))
        self.grid = np.linspace(0.0, 1.0, SAMPLES)
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        slider = float_slider("u", self.u, 0.0, 1.0, 0.01)
        self._control("u", slider, self._on_u)
        self._mouse = drag_control_points(self, self._curve_on)
        self._finish(moving, arrange([slider, self.readout]))

    GRID = Grid(
        2,
        2,
        widths=(1.5, 1.0),
        hspace=0.4,
        wspace=0.22,
        left=0.06,
        right=0.98,
        top=0.93,
        bottom=0.1,
    )

    def _build(self) -> list:
        degree = self.curve.degree
        panels = {
            "curve": Panel(
                (slice(None), 0),
                f"Bezier curve of degree {degree} (drag the control points)",
                "x",
                "y",
            ),
            "basis": Panel((0, 1), "Bernstein weights $B_{i,n}(u)$"),
            "velocity": Panel((1, 1), xlabel="u", ylabel="velocity dP/du", sharex="basis"),
        }
        self.axes = place(self.figure, self.GRID, panels)
        ax, basis, vel = self.axes["curve"], self.axes["basis"], self.axes["velocity"]
        a = self.artists
        a["curve"] = empty_line(ax, color=COLORS["curve"], linewidth=2.0, zorder=3)
        a["levels"] = []
        for k in range(degree):
            color = LEVEL_COLORS[k % len(LEVEL_COLORS)]
            style = {"markersize": 7 if k == 0 else 4.5, "linewidth": 1.3 if k == 0 else 1.0}
            a["levels"].append(
                empty_line(
                    ax,
                    "o-",
                    color=color,
                    zorder=4 + 0.1 * k,
                    label="control polygon" if k == 0 else f"level {k}",
                    **style,
                )
            )
        a["point"] = empty_line(ax, "o", color=COLORS["key"], markersize=8, zorder=6, label="P(u)")
        a["label"] = self._caption_text(ax, 0.01, 0.99)
        self._fit_plane(ax)
        legend_below(ax, ncols=3)
        for i in range(degree + 1):
            basis.plot(
                self.grid,
                curves.bernstein(degree, i, self.grid),
                linewidth=1.2,
                color=plot.basis_color(i, degree + 1),
            )
        basis.set_xlim(-0.02, 1.02)
        basis.set_ylim(-0.05, 1.08)
        a["u_cursor"] = basis.axvline(self.u, color=COLORS["cursor"], linewidth=1)
        colors = [plot.basis_color(i, degree + 1) for i in range(degree + 1)]
        a["weights"] = basis.scatter(
            np.zeros(degree + 1), np.zeros(degree + 1), c=colors, s=22, zorder=5
        )
        self.vel = plot.DerivativeAxes(
            vel, colors=(COLORS["curve"], COLORS["acceleration"]), labels=("dx/du", "dy/du")
        )
        vel.legend(loc="upper right", ncols=2)
        return [
            a["curve"],
            *a["levels"],
            a["point"],
            a["u_cursor"],
            a["weights"],
            *self.vel.artists,
        ]

    def _fit_plane(self, ax) -> bool:
        xy = np.vstack([self.points, self.curve(self.grid)])
        return plot.fit_limits(ax, x=xy[:, 0], y=xy[:, 1], margin=0.1)

    @callback
    def _on_u(self, change) -> None:
        self.u = float(change["new"])
        self.update()

    def _sync_controls(self) -> None:
        """The u slider from the state (after a refused edit)."""
        self._show_on("u", self.u)

    def caption(self) -> str:
        point = curves.de_casteljau(self.points, self.u)[-1][0]
        return (
            f"u = {num(self.u, 2)}: P(u) = ({num(point[0])}, {num(point[1])})\n"
            f"{self.curve.degree} levels of linear interpolation"
        )

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]

    def _curve_on(self, points: np.ndarray):
        return curves.Bezier(points)

    def update(self, full: bool = False) -> None:
        """Redraw the curve, every level of de Casteljau at u, the weights and the velocity."""
        a, u, degree = self.artists, self.u, self.curve.degree
        xy = self.curve(self.grid)
        a["curve"].set_data(xy[:, 0], xy[:, 1])
        levels = curves.de_casteljau(self.points, u)
        for line, level in zip(a["levels"], levels[:-1], strict=False):
            line.set_data(level[:, 0], level[:, 1])
        point = levels[-1][0]
        a["point"].set_data([point[0]], [point[1]])
        self.readout.value = (
            f"<div style='font-family:monospace'>"
            f"{html.escape(self.caption()).replace(chr(10), '; ')}</div>"
        )
        a["u_cursor"].set_xdata([u, u])
        weights = [float(curves.bernstein(degree, i, u)) for i in range(degree + 1)]
        a["weights"].set_offsets(np.column_stack([np.full(degree + 1, u), weights]))
        self.vel.set_data(self.grid, self.curve.derivative(self.grid))
        self.vel.set_cursor(u)
        changed = self._fit_plane(self.axes["curve"]) | self.vel.fit()
        self._draw(full or changed)


def bezier_explorer(
    points: ArrayLike = ((0.0, 0.0), (0.8, 2.2), (2.8, 2.8), (4.0, 0.3), (5.4, 1.8)),
    u: float = 0.4,
) -> BezierExplorer:
    """A Bezier curve with de Casteljau's construction at a u slider; drag the points."""
    return BezierExplorer(points, u)


class BSplineExplorer(FigureExplorer):
    """A B-spline curve with degree and knot controls, its basis functions and derivatives.

    Default knots are clamped and uniform (the core's default); "move a knot" lets a slider move
    the middle inner knot, even onto a neighbour (a double knot). The basis functions
    ``N_{i,p}(u)`` and the knots are drawn on the parameter axis; below them velocity and
    acceleration over u with the knots as dashed lines: at a simple knot a degree-p spline is
    C^(p-1) (degree 1: velocity jumps; degree 2: acceleration jumps; degree 3: both
    continuous), and each repetition of a knot takes one order of continuity away.
    """

    figsize = (7.6, 5.0)

    def __init__(self, points: ArrayLike, degree: int = 3):
        super().__init__()
        self.points = planar("points", points).copy()
        self.degree = int(degree)
        self.curve = curves.BSpline(self.points, self.degree)
        self.mode = "uniform"
        self.knot_value = float(self.curve.knots[self.moved_index()]) if self.has_inner() else 0.5
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        rows = self._build_controls()
        self._mouse = drag_control_points(self, self._curve_on)
        self._finish(moving, rows)

    # -- knots ------------------------------------------------------------------------------
    def has_inner(self, degree: int | None = None) -> bool:
        """Whether the clamped knot vector has an inner knot (fewer points than degree + 2:
        none, the curve is then a Bezier curve)."""
        degree = self.degree if degree is None else degree
        return self.points.shape[0] - degree - 1 > 0

    def moved_index(self, degree: int | None = None) -> int:
        """Index in the knot vector of the middle inner knot (the one the slider moves)."""
        degree = self.degree if degree is None else degree
        inner = self.points.shape[0] - degree - 1
        return degree + 1 + (inner - 1) // 2

    def knots_for(self, degree: int, mode: str, value: float) -> np.ndarray | None:
        """The knot vector for the controls: None (the core's clamped uniform) or a copy of it
        with the middle inner knot at ``value``."""
        if mode == "uniform":
            return None
        if not self.has_inner(degree):
            raise ValueError(
                f"degree {degree} with {self.points.shape[0]} points leaves no inner knot to "
                f"move (the curve is a Bezier curve); lower the degree"
            )
        knots = np.array(curves.BSpline(self.points, degree).knots)
        index = self.moved_index(degree)
        low, high = float(knots[index - 1]), float(knots[index + 1])
        if not low <= value <= high:
            raise ValueError(
                f"the inner knot must stay between its neighbours {num(low, 2)} and "
                f"{num(high, 2)} (knots never decrease); got {num(value, 2)}"
            )
        knots[index] = value
        return knots

    # -- building ---------------------------------------------------------------------------
    GRID = Grid(
        3,
        2,
        heights=(1.3, 1.0, 1.0),
        widths=(1.3, 1.0),
        hspace=0.45,
        wspace=0.22,
        left=0.06,
        right=0.98,
        top=0.94,
        bottom=0.08,
    )
    PANELS = {
        "curve": Panel((slice(None), 0), "B-spline (drag the control points)", "x", "y"),
        "basis": Panel((0, 1), "basis $N_{i,p}(u)$ and knots", xticklabels=False),
        "velocity": Panel((1, 1), ylabel="velocity", sharex="basis", xticklabels=False),
        "acceleration": Panel((2, 1), xlabel="u", ylabel="acceleration", sharex="basis"),
    }

    def _build(self) -> list:
        self.axes = place(self.figure, self.GRID, self.PANELS)
        ax, basis = self.axes["curve"], self.axes["basis"]
        vel, acc = self.axes["velocity"], self.axes["acceleration"]
        a = self.artists
        count = self.points.shape[0]
        a["polygon"] = empty_line(
            ax,
            "o-",
            color=COLORS["polygon"],
            linewidth=1.0,
            markersize=7,
            zorder=4,
            label="control points",
        )
        a["curve"] = empty_line(ax, color=COLORS["curve"], linewidth=2.0, zorder=3, label="curve")
        a["knot_points"] = empty_line(
            ax, "D", color="black", markersize=4, zorder=5, label="P(knot)"
        )
        legend_below(ax, ncols=3)
        a["basis"] = [
            empty_line(basis, linewidth=1.2, color=plot.basis_color(i, count)) for i in range(count)
        ]
        a["knot_marks"] = empty_line(
            basis, "^", color="black", markersize=5, zorder=5, clip_on=False
        )
        a["moved_knot"] = empty_line(
            basis, "^", color=COLORS["key"], markersize=8, zorder=6, clip_on=False
        )
        a["knot_lines"] = plot.KeyLines(basis, [])
        basis.set_ylim(-0.06, 1.08)
        self.vel = plot.DerivativeAxes(
            vel, colors=(COLORS["curve"], COLORS["acceleration"]), labels=("x", "y")
        )
        self.acc = plot.DerivativeAxes(
            acc, colors=(COLORS["curve"], COLORS["acceleration"]), labels=("x", "y")
        )
        vel.legend(loc="upper right", ncols=2)
        for panel in (self.vel, self.acc):
            panel.cursor.set_visible(False)
        return [
            a["polygon"],
            a["curve"],
            a["knot_points"],
            *a["basis"],
            a["knot_marks"],
            a["moved_knot"],
            a["knot_lines"].collection,
            *self.vel.artists,
            *self.acc.artists,
        ]

    def _build_controls(self) -> list:
        count = self.points.shape[0]
        degree = int_slider("degree p", self.degree, 1, min(5, count - 1))
        mode = toggle_buttons([("clamped uniform", "uniform"), ("move a knot", "moved")], self.mode)
        knot = float_slider("inner knot", self.knot_value, 0.0, 1.0, 0.01)
        knot.disabled = True
        self._control("degree", degree, self._on_change)
        self._control("mode", mode, self._on_change)
        self._control("knot", knot, self._on_change)
        return arrange([(degree, mode, knot), self.readout])

    # -- state ------------------------------------------------------------------------------
    def _sync_controls(self) -> None:
        """The controls from the state (after a refused edit)."""
        self._show_on("degree", self.degree)
        self._show_on("mode", self.mode)
        self._show_on("knot", self.knot_value)
        self.controls["knot"].disabled = self.mode == "uniform"

    @callback
    def _on_change(self, change) -> None:
        degree = int(self.controls["degree"].value)
        mode = str(self.controls["mode"].value)
        value = float(self.controls["knot"].value)
        if degree != self.degree and self.has_inner(degree):
            value = float(curves.BSpline(self.points, degree).knots[self.moved_index(degree)])
        curve = curves.BSpline(self.points, degree, self.knots_for(degree, mode, value))
        self.curve, self.degree, self.mode, self.knot_value = curve, degree, mode, value
        self._show_on("knot", value)
        self.controls["knot"].disabled = mode == "uniform"
        self._good_state()
        self.update()

    def _curve_on(self, points: np.ndarray):
        return curves.BSpline(points, self.degree, self.curve.knots)

    # -- drawing ----------------------------------------------------------------------------
    def update(self, full: bool = False) -> None:
        """Redraw curve, control polygon, knot points, basis functions and derivatives."""
        a, curve = self.artists, self.curve
        knots = np.asarray(curve.knots)
        start, end = curve.domain
        breaks = np.unique(knots[(knots >= start) & (knots <= end)])
        samples = plot.PiecewiseSamples(breaks, SAMPLES)
        u = samples.times
        xy = curve(u)
        a["curve"].set_data(xy[:, 0], xy[:, 1])
        a["polygon"].set_data(self.points[:, 0], self.points[:, 1])
        inner = breaks[1:-1]
        knot_xy = curve(inner) if inner.size else np.empty((0, 2))
        a["knot_points"].set_data(knot_xy[:, 0], knot_xy[:, 1])
        basis = samples.gapped(curve.basis(u))
        gapped_u = samples.gapped_times
        for line, column in zip(a["basis"], basis.T, strict=True):
            line.set_data(gapped_u, column)
        a["knot_marks"].set_data(knots, np.zeros(knots.size))
        if self.mode == "moved":
            a["moved_knot"].set_data([self.knot_value], [0.0])
        else:
            a["moved_knot"].set_data([], [])
        a["knot_lines"].set_times(breaks)
        self.vel.set_data(gapped_u, samples.gapped(curve.derivative(u, 1)))
        self.acc.set_data(gapped_u, samples.gapped(curve.derivative(u, 2)))
        self.vel.keys.set_times(breaks)
        self.acc.keys.set_times(breaks)
        self.readout.value = self._knots_html(knots)
        ax = self.axes["curve"]
        points = np.vstack([self.points, xy])
        changed = plot.fit_limits(ax, x=points[:, 0], y=points[:, 1], margin=0.1)
        changed |= plot.fit_limits(self.axes["basis"], x=[start, end], margin=0.03)
        changed |= self.vel.fit() | self.acc.fit()
        self._draw(full or changed)

    def _knots_html(self, knots: np.ndarray) -> str:
        moved = self.moved_index() if self.mode == "moved" else -1
        entries = [
            f"<b style='color:{COLORS['key']}'>{num(k, 2)}</b>" if i == moved else num(k, 2)
            for i, k in enumerate(knots)
        ]
        values, repeats = np.unique(
            knots[self.degree + 1 : knots.size - self.degree - 1], return_counts=True
        )
        p = self.degree
        joins = ", ".join(
            f"u = {num(v, 2)}: C{p - m}" if p - m >= 0 else f"u = {num(v, 2)}: not continuous"
            for v, m in zip(values, repeats, strict=True)
        )
        return (
            "<div style='font-family:monospace;font-size:11px;line-height:1.5'>"
            f"degree p = {p}, {self.points.shape[0]} points, {knots.size} knots:<br>"
            f"[{', '.join(entries)}]<br>"
            f"continuity at the inner knots: {joins or 'none (no inner knot: a Bezier curve)'}"
            "<br><span style='color:#666'>a knot of multiplicity m joins the pieces with "
            "C<sup>p&minus;m</sup></span></div>"
        )


def bspline_explorer(
    points: ArrayLike = (
        (0.0, 0.0),
        (0.6, 2.0),
        (2.0, 2.6),
        (3.0, 0.6),
        (4.2, 0.2),
        (5.0, 2.2),
        (6.2, 1.8),
    ),
    degree: int = 3,
) -> BSplineExplorer:
    """A B-spline with degree and knot controls, basis functions and derivatives."""
    return BSplineExplorer(points, degree)


# -- the exercise: one level of de Casteljau's construction ----------------------------------
_DE_CASTELJAU_LEVEL = '''
def de_casteljau_level(points, u):
    """One level of de Casteljau: the n points (1 - u) P_k + u P_{k+1} between n + 1 points."""
    points = np.asarray(points, dtype=float)
    return (1.0 - u) * points[:-1] + u * points[1:]
'''
register_solution("de_casteljau_level", _DE_CASTELJAU_LEVEL)

_LEVEL_CASES = (  # (what, points, u): numbers, then 2D and 3D points
    ("5 numbers", (0.0, 2.0, -1.0, 3.0, 1.5), 0.3),
    ("4 points in 2D", ((0.0, 0.0), (0.8, 2.2), (2.8, 2.8), (4.0, 0.3)), 0.3),
    ("3 points in 3D", ((0.0, 0.0, 0.0), (1.0, 2.0, -1.0), (3.0, 0.5, 2.0)), 0.7),
)
_ONLY_NUMBERS = (
    "it works for numbers but not for points: a loop that fills np.zeros(n - 1) holds one "
    "number per entry; keep the coordinates, e.g. compute whole rows at once, "
    "(1 - u) * points[:-1] + u * points[1:]"
)


def _level_case(result: CheckResult, fn: Callable, what: str, points: np.ndarray, u: float):
    """Run ``fn`` on one case; the level as an array, or None with the mistake named."""
    given = points.copy()
    label = f"{_name(fn)}(points, u = {u:g}) with {what}"
    probe = CheckResult(label)
    ran, got = _call(probe, label, fn, given, u)
    points_given = points.ndim > 1
    if not ran:
        kind, text = probe.lines[0]
        if kind == "fail" and points_given:
            result.fail(f"{text}. {_ONLY_NUMBERS}")
        else:
            result.add(kind, text)
        return None
    if not np.array_equal(given, points):
        result.fail(
            f"{label} changed the points it was given (in place): the caller's control points "
            f"must stay as they are (de Casteljau needs them again at the next u); build a new "
            f"array instead"
        )
        return None
    if got is None:
        result.fail(f"{label} returns None: return the new level, an array of points")
        return None
    try:
        got = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        result.fail(f"{label} returns a {type(got).__name__}, not an array of points")
        return None
    count = points.shape[0]
    expected = (count - 1, *points.shape[1:])
    if got.ndim >= 1 and got.shape[0] in (count, count + 1):
        result.fail(
            f"{label} returns {got.shape[0]} points for {count} given: one level has one "
            f"point fewer, {count - 1}, one between each pair of neighbours P_k, P_k+1"
        )
        return None
    if got.shape != expected:
        if points_given and got.shape == (count - 1,):
            result.fail(f"{label} returns shape {got.shape}, expected {expected}: {_ONLY_NUMBERS}")
        else:
            result.fail(f"{label} returns shape {got.shape}; expected {expected}")
        return None
    right = (1.0 - u) * points[:-1] + u * points[1:]
    if np.allclose(got, right, atol=1e-12):
        return got
    if np.allclose(got, u * points[:-1] + (1.0 - u) * points[1:], atol=1e-12):
        result.fail(
            f"{label}: u and 1 - u are swapped (you computed u P_k + (1 - u) P_k+1). At u = 0 "
            f"the level must start at the first point, so P_k gets the weight 1 - u. Swapped, "
            f"the curve runs backwards, mirrored: it is right only at u = 1/2"
        )
        return None
    flat_got, flat_right = got.reshape(count - 1, -1), right.reshape(count - 1, -1)
    worst = int(np.argmax(np.abs(flat_got - flat_right).max(axis=1)))
    result.fail(
        f"{label}: point {worst} is {_fmt(got[worst])}; (1 - u) P_{worst} + u P_{worst + 1} "
        f"is {_fmt(right[worst])}"
    )
    return None


def check_de_casteljau_level(fn: Callable) -> CheckResult:
    """Check the exercise of lesson 04: ``fn(points, u)`` returns one level of de Casteljau's
    construction, the n points ``(1 - u) P_k + u P_{k+1}`` between n + 1 points.

    Runs it on numbers, 2D and 3D points (u = 0.3 and 0.7, where a swap of u and 1 - u shows),
    and reports: not done yet, an error, None returned, as many (or one more) points as given,
    a result that works for numbers only, u and 1 - u swapped, the given points changed in
    place, or the first point that is off. Passed, it repeats ``fn`` level after level and
    compares the last point with ``kf.Bezier(points)(u)``.
    """
    result = CheckResult(f"Exercise, {_name(fn)}(points, u)")
    for what, points, u in _LEVEL_CASES:
        if _level_case(result, fn, what, np.array(points, dtype=float), u) is None:
            return result
        result.ok(f"{what} at u = {u:g}: {len(points) - 1} points (1 - u) P_k + u P_k+1")
    points, u = np.array(_LEVEL_CASES[1][1], dtype=float), 0.4
    level = points
    while level.shape[0] > 1:
        ran, level = _call(result, f"{_name(fn)} repeated", fn, level, u)
        if not ran:
            return result
        level = np.asarray(level, dtype=float).reshape(-1, points.shape[1])
    expected = curves.Bezier(points)(u)
    if np.allclose(level[0], expected, atol=1e-12):
        result.ok(
            f"repeated level after level it ends in one point, {_fmt(level[0])} = "
            f"kf.Bezier(points)({u:g}): the curve point"
        )
    else:
        result.fail(
            f"repeated, it ends in {_fmt(level[0])}; kf.Bezier(points)({u:g}) = {_fmt(expected)}"
        )
    return result
