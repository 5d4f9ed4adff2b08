"""Small figures with one or two controls, placed at the sentence they illustrate.

The lessons first show one idea at a time, with a control or two (a point sliding along the
Hermite basis, the in-betweens at another frame rate), and the full explorer at the end of the
section. Each small figure is an explorer like the others: built once, updated in place, one
picture for GitHub and nbviewer.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot, timing
from .._validate import check_parameter
from ..plot import BASIS_COLORS, COLORS, LEVEL_COLORS
from ._figure import FigureExplorer, callback, empty_line, key_dots
from ._layout import Grid, Panel, float_slider, int_slider, num, place, toggle_buttons

__all__ = [
    "inbetweens_inline",
    "hermite_basis_inline",
    "tension_inline",
    "de_casteljau_inline",
    "easing_inline",
    "InlineFigure",
    "InbetweensInline",
    "HermiteBasisInline",
    "TensionInline",
    "DeCasteljauInline",
    "EasingInline",
]

_GRID = Grid(1, 1, left=0.12, right=0.97, top=0.86, bottom=0.2)


class InlineFigure(FigureExplorer):
    """A small explorer: one axes, a control or two above it and a one-line readout."""

    figsize = (5.2, 2.7)
    title = ""
    xlabel = ylabel = None

    def _start(self, controls: list) -> None:
        self.readout = widgets.HTML()
        with plot.lesson_style():
            self.axes = place(
                self.figure, _GRID, {"main": Panel(0, self.title, self.xlabel, self.ylabel)}
            )
            moving = self._build(self.axes["main"])
        row = widgets.HBox([*controls, self.readout], layout=widgets.Layout(flex_flow="row wrap"))
        self._finish(moving, [row])

    def _slider(self, name: str, widget, attribute: str, cast=float) -> widgets.Widget:
        """Control ``name`` sets ``self.<attribute>`` (``cast`` of its value), then updates."""
        self.__dict__.setdefault("_setters", {})[name] = (attribute, cast)
        self._control(name, widget, self._on_change)
        return widget

    @callback
    def _on_change(self, change) -> None:
        name = next(n for n, w in self.controls.items() if w is change["owner"])
        attribute, cast = self._setters[name]
        setattr(self, attribute, cast(change["new"]))
        self.update()

    def _sync_controls(self) -> None:
        for name, (attribute, _) in self._setters.items():
            self._show_on(name, getattr(self, attribute))

    def _build(self, ax) -> list:  # pragma: no cover - each one has its own
        raise NotImplementedError


# -- 01: key frames and in-betweens ------------------------------------------------------------
class InbetweensInline(InlineFigure):
    """The keys of one avar and every frame at ``fps`` on the curve through them."""

    title = "key frames and in-betweens"
    xlabel, ylabel = "time t (s)", "avar"

    def __init__(self, times, values, fps: int) -> None:
        super().__init__()
        self.curve = curves.CatmullRom(times, values)
        self.fps = int(fps)
        if not 1 <= self.fps <= 30:
            raise ValueError(f"fps must be a whole number from 1 to 30; got {fps!r}")
        slider = int_slider("frames per s", self.fps, 1, 30)
        self._start([self._slider("fps", slider, "fps", int)])

    def _build(self, ax) -> list:
        times = self.curve.times
        grid = np.linspace(times[0], times[-1], 400)
        values = self.curve(grid)
        ax.plot(grid, values, color=COLORS["curve"], linewidth=1.0, alpha=0.5)
        ax.plot(times, self.curve(times), "o", color=COLORS["key"], markersize=7, zorder=5)
        ax.set_xlim(*plot.padded_limits(times[0], times[-1], 0.03))
        ax.set_ylim(*plot.padded_limits(values.min(), values.max(), 0.12))
        self.artists["frames"] = empty_line(ax, "o", color=COLORS["curve"], markersize=3)
        return [self.artists["frames"]]

    def frames(self) -> np.ndarray:
        """The frame times: one every 1/fps seconds from the first key to the last."""
        times = self.curve.times
        count = int(np.floor((times[-1] - times[0]) * self.fps + 1e-9)) + 1
        return times[0] + np.arange(count) / self.fps

    def update(self, full: bool = False) -> None:
        frames = self.frames()
        self.artists["frames"].set_data(frames, self.curve(frames))
        keys = self.curve.times.size
        self.readout.value = (
            f"{keys} key frames given, {frames.size - keys} frames in between "
            f"({frames.size} frames in {num(self.curve.times[-1] - self.curve.times[0], 1)} s)"
        )
        self._draw(full)


def inbetweens_inline(
    times: ArrayLike = (0, 1, 2, 3, 4, 5),
    values: ArrayLike = (0.0, 1.5, 3.5, 5.5, 7.0, 8.0),
    fps: int = 4,
) -> InbetweensInline:
    """Lesson 01: the keys and the in-betweens at a frame rate you choose."""
    return InbetweensInline(times, values, fps)


# -- 02: the Hermite basis at u ----------------------------------------------------------------
class HermiteBasisInline(InlineFigure):
    """The four Hermite basis functions and their values at one u."""

    title = "Hermite basis functions at u"
    xlabel, ylabel = "local parameter u", "$H_k(u)$"

    def __init__(self, u: float) -> None:
        super().__init__()
        self.u = float(check_parameter("u", u))
        self._start([self._slider("u", float_slider("u", self.u, 0.0, 1.0, 0.01), "u")])

    def _build(self, ax) -> list:
        u = np.linspace(0.0, 1.0, 201)
        basis = curves.hermite_basis(u)
        for k in range(4):
            ax.plot(u, basis[:, k], color=BASIS_COLORS[k], label=f"$H_{k}$")
        size = plot.points(plot.TEXT_PX["legend"], self.figure)
        ax.legend(ncols=4, loc="upper center", fontsize=size, frameon=False)
        ax.set_xlim(-0.02, 1.02)
        ax.set_ylim(-0.25, 1.3)
        self.artists["cursor"] = ax.axvline(self.u, color="#455a64", linewidth=1)
        self.artists["dots"] = ax.scatter(np.zeros(4), np.zeros(4), c=BASIS_COLORS, s=40, zorder=5)
        return [self.artists["cursor"], self.artists["dots"]]

    def update(self, full: bool = False) -> None:
        values = curves.hermite_basis(self.u)
        self.artists["cursor"].set_xdata([self.u, self.u])
        self.artists["dots"].set_offsets(np.column_stack([np.full(4, self.u), values]))
        shown = ", ".join(f"H<sub>{k}</sub> = {num(v)}" for k, v in enumerate(values))
        self.readout.value = f"<span style='font-family:monospace'>{shown}</span>"
        self._draw(full)


def hermite_basis_inline(u: float = 0.3) -> HermiteBasisInline:
    """Lesson 02: slide u and read the four weights of the Hermite form."""
    return HermiteBasisInline(u)


# -- 03: tension --------------------------------------------------------------------------------
class TensionInline(InlineFigure):
    """Kochanek-Bartels with one tension for every key, against Catmull-Rom."""

    title = "tension: the same keys, tangents scaled by (1 - τ)"
    xlabel, ylabel = "time t", "P(t)"

    def __init__(self, times, values, tension: float) -> None:
        super().__init__()
        self.times, self.values = np.asarray(times, float), np.asarray(values, float)
        self.curve = curves.KochanekBartels(self.times, self.values, tension)
        self.tension = float(tension)
        slider = float_slider("tension τ", self.tension, -1.0, 1.0, 0.05)
        self._start([self._slider("tension", slider, "tension")])

    def _build(self, ax) -> list:
        grid = np.linspace(self.times[0], self.times[-1], 400)
        reference = curves.CatmullRom(self.times, self.values)(grid)
        ax.plot(grid, reference, color=COLORS["reference"], linestyle="--", linewidth=1.2)
        key_dots(ax).set_data(self.times, self.values)
        ax.set_xlim(*plot.padded_limits(self.times[0], self.times[-1], 0.03))
        span = np.ptp(self.values)
        ax.set_ylim(self.values.min() - 0.45 * span, self.values.max() + 0.45 * span)
        self.artists["curve"] = empty_line(ax, color=COLORS["curve"], zorder=3)
        self._grid = grid
        return [self.artists["curve"]]

    def update(self, full: bool = False) -> None:
        self.curve = curves.KochanekBartels(self.times, self.values, self.tension)
        self.artists["curve"].set_data(self._grid, self.curve(self._grid))
        scale = 1.0 - self.tension
        self.readout.value = (
            f"every tangent &times; (1 &minus; τ) = {num(scale, 2)}: "
            + (
                "flat at the keys"
                if scale == 0
                else "shorter"
                if scale < 1
                else "Catmull-Rom (dashed)"
                if scale == 1
                else "longer, overshooting"
            )  # fmt: skip
        )
        self._draw(full)


def tension_inline(
    times: ArrayLike = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0),
    values: ArrayLike = (0.0, 1.8, 0.9, 2.6, 0.6, 1.4),
    tension: float = 0.5,
) -> TensionInline:
    """Lesson 03: one tension slider on a Kochanek-Bartels curve (dashed: Catmull-Rom)."""
    return TensionInline(times, values, tension)


# -- 04: de Casteljau at u ----------------------------------------------------------------------
class DeCasteljauInline(InlineFigure):
    """De Casteljau's construction at one u, level by level."""

    figsize = (5.2, 3.0)
    title = "de Casteljau's construction"
    xlabel, ylabel = "x", "y"

    def __init__(self, points, u: float) -> None:
        super().__init__()
        self.bezier = curves.Bezier(points)
        self.points = np.asarray(self.bezier.points, dtype=float).reshape(len(points), -1)
        if self.points.shape[1] != 2:
            raise ValueError(f"points must be 2D, shape (n, 2); got {np.shape(points)}")
        self.u = float(check_parameter("u", u))
        self._start([self._slider("u", float_slider("u", self.u, 0.0, 1.0, 0.01), "u")])

    def _build(self, ax) -> list:
        xy = self.bezier(np.linspace(0.0, 1.0, 300))
        ax.plot(xy[:, 0], xy[:, 1], color=COLORS["curve"])
        ax.plot(*self.points.T, "o-", color=LEVEL_COLORS[0], markersize=4, linewidth=1)
        ax.set_aspect("equal", adjustable="datalim")
        pad = 0.08 * np.ptp(self.points, axis=0).max()
        ax.update_datalim([self.points.min(axis=0) - pad, self.points.max(axis=0) + pad])
        ax.autoscale_view()
        n = len(self.points)
        self.artists["levels"] = [
            empty_line(
                ax, "o-", color=LEVEL_COLORS[k % len(LEVEL_COLORS)], markersize=4, linewidth=1
            )  # fmt: skip
            for k in range(1, n - 1)
        ]
        self.artists["point"] = empty_line(ax, "o", color=COLORS["key"], markersize=8, zorder=6)
        return [*self.artists["levels"], self.artists["point"]]

    def update(self, full: bool = False) -> None:
        levels = curves.de_casteljau(self.points, self.u)
        for line, level in zip(self.artists["levels"], levels[1:-1], strict=True):
            level = np.asarray(level).reshape(-1, 2)
            line.set_data(level[:, 0], level[:, 1])
        point = np.asarray(levels[-1]).reshape(-1, 2)[0]
        self.artists["point"].set_data([point[0]], [point[1]])
        self.readout.value = (
            f"u = {num(self.u, 2)}: {len(levels) - 1} levels of (1 &minus; u)&middot;P<sub>k</sub>"
            f" + u&middot;P<sub>k+1</sub>, the last one is P(u) = ({num(point[0])}, "
            f"{num(point[1])})"
        )
        self._draw(full)


def de_casteljau_inline(
    points: ArrayLike = ((0.0, 0.0), (0.8, 2.2), (2.8, 2.8), (4.0, 0.3), (5.4, 1.8)),
    u: float = 0.4,
) -> DeCasteljauInline:
    """Lesson 04: slide u and watch the levels of de Casteljau's construction."""
    return DeCasteljauInline(points, u)


# -- 05: easing ---------------------------------------------------------------------------------
class EasingInline(InlineFigure):
    """An easing curve E(u) and the spacing it gives: an object at nine equal time steps."""

    title = "easing: the share of the way covered at time u"
    xlabel, ylabel = "normalized time u", "E(u)"
    EASINGS = ("linear", "ease-in", "ease-out", "ease-in-out")

    def __init__(self, easing: str) -> None:
        super().__init__()
        if easing not in self.EASINGS:
            raise ValueError(f"easing must be one of {', '.join(self.EASINGS)}; got {easing!r}")
        self.easing = easing
        buttons = toggle_buttons(list(self.EASINGS), easing)
        self._start([self._slider("easing", buttons, "easing", str)])

    def _build(self, ax) -> list:
        ax.set_xlim(-0.05, 1.05)
        ax.set_ylim(-0.22, 1.08)
        ax.axhline(-0.12, color="#bdbdbd", linewidth=6, solid_capstyle="round", zorder=1)
        self.artists["curve"] = empty_line(ax, color=COLORS["curve"])
        self.artists["steps"] = empty_line(ax, "o", color=COLORS["curve"], markersize=4)
        self.artists["spacing"] = empty_line(ax, "o", color=COLORS["key"], markersize=6, zorder=5)
        return [self.artists["curve"], self.artists["steps"], self.artists["spacing"]]

    def update(self, full: bool = False) -> None:
        easing = timing.EASINGS[self.easing]
        u = np.linspace(0.0, 1.0, 201)
        steps = np.linspace(0.0, 1.0, 9)
        self.artists["curve"].set_data(u, easing(u))
        self.artists["steps"].set_data(steps, easing(steps))
        self.artists["spacing"].set_data(easing(steps), np.full(steps.size, -0.12))
        gaps = np.diff(easing(steps))
        self.readout.value = (
            f"E(u) = {easing.formula}; the 8 steps cover from {num(gaps.min(), 3)} to "
            f"{num(gaps.max(), 3)} of the way (red: where the object is, below)"
        )
        self._draw(full)


def easing_inline(easing: str = "ease-in-out") -> EasingInline:
    """Lesson 05: pick an easing curve; the dots below are the object at equal time steps."""
    return EasingInline(easing)
