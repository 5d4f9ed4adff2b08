"""Lesson 04, local versus global: move one key and see which part of Catmull-Rom, the
polynomial, a Bezier curve and a B-spline changes.
"""

from __future__ import annotations

import html

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from ..plot import COLORS
from ._base import guarded
from ._figure import SAMPLES, callback, empty_line, key_dots, one_dimensional, ring
from ._keys import KeyedExplorer
from ._layout import Grid, Panel, arrange, dropdown, float_slider, num, place

__all__ = ["LocalGlobalExplorer", "local_global_explorer"]


class LocalGlobalExplorer(KeyedExplorer):
    """Move one key and see which part of each curve changes: local versus global methods.

    The same keys feed Catmull-Rom and the interpolating polynomial (curves through the keys)
    and a Bezier curve and a cubic B-spline (the keys as control points). Grey dashed: the
    curves before the move; shaded: where the curve changed. Catmull-Rom changes only between
    the keys two before and two after the moved one, the B-spline only where the moved point's
    basis function is non-zero, the polynomial and the Bezier curve everywhere. Below: the
    velocities (dP/dt, or dy/du for the two parametric curves), before and after.

    "Before" is the state before this edit of this key (``before``): choosing another key
    makes the current curves the new "before", so a readout never reports another key's move.
    """

    figsize = (9.0, 4.5)
    TITLES = (
        "Catmull-Rom (local)",
        "polynomial (global)",
        "Bezier (global)",
        "cubic B-spline (local support)",
    )

    def __init__(self, times, values, key: int = 3, value: float | None = None):
        super().__init__()
        curve = curves.CatmullRom(times, values)
        one_dimensional("values", curve)
        self.times = np.array(curve.times)
        self.original = np.array(curve.values)
        self.values = self.original.copy()
        n = self.times.size
        if n < 5:
            raise ValueError(f"times needs at least 5 keys for this explorer; got {n}")
        if not 0 <= int(key) < n:
            raise ValueError(f"key must be in 0..{n - 1}; got key = {key!r}")
        self.key = int(key)
        self.grid_t = np.linspace(self.times[0], self.times[-1], SAMPLES)
        self.grid_u = np.linspace(0.0, 1.0, SAMPLES)
        self._samples_t = plot.PiecewiseSamples(self.times, SAMPLES)
        self.before = self.original.copy()  # the values before this edit of this key
        self.old = self.evaluate(self.before)
        self.changes = dict.fromkeys(("catmull-rom", "polynomial", "bezier", "bspline"), "")
        self._reach_key = None
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        rows = self._build_controls()
        if value is not None:
            self.values[self.key] = float(value)
            self._show_on("value", float(value))
        self._finish(moving, rows)

    def evaluate(self, values: np.ndarray) -> dict:
        """Samples of the four curves and their velocities for these key values."""
        times = self.times
        control = np.column_stack([times, values])
        methods = {
            "catmull-rom": curves.CatmullRom(times, values),
            "polynomial": curves.Polynomial(times, values),
            "bezier": curves.Bezier(control),
            "bspline": curves.BSpline(control, 3),
        }
        st = self._samples_t
        result = {}
        for name in ("catmull-rom", "polynomial"):
            curve = methods[name]
            result[name] = {
                "x": self.grid_t,
                "y": curve(self.grid_t),
                "vx": st.gapped_times,
                "vy": st.gapped(curve.derivative(st.times)),
            }
        bspline = methods["bspline"]
        knots = np.unique(np.asarray(bspline.knots))
        su = plot.PiecewiseSamples(knots, SAMPLES)
        for name, samples in (("bezier", None), ("bspline", su)):
            curve = methods[name]
            xy = curve(self.grid_u)
            u = self.grid_u if samples is None else samples.times
            velocity = curve.derivative(u)[:, 1]
            result[name] = {
                "x": xy[:, 0],
                "y": xy[:, 1],
                "vx": u if samples is None else samples.gapped_times,
                "vy": velocity if samples is None else samples.gapped(velocity),
            }
        result["bspline"]["knots"] = knots
        return result

    GRID = Grid(
        2,
        4,
        heights=(1.6, 1.0),
        hspace=0.38,
        wspace=0.28,
        left=0.06,
        right=0.99,
        top=0.93,
        bottom=0.1,
    )
    NAMES = ("catmull-rom", "polynomial", "bezier", "bspline")

    def _panels(self) -> dict[str, Panel]:
        """Each method's curve above its velocity, one column each."""
        panels = {}
        for col, name in enumerate(self.NAMES):
            parametric = name in ("bezier", "bspline")
            panels[name] = Panel((0, col), self.TITLES[col], ylabel="P" if col == 0 else None)
            panels[f"{name} velocity"] = Panel(
                (1, col),
                xlabel="u" if parametric else "time t",
                ylabel="dy/du" if parametric else "dP/dt",
            )
        return panels

    def _build(self) -> list:
        placed = place(self.figure, self.GRID, self._panels())
        a = self.artists
        self.axes = {"curves": [], "velocities": []}
        moving = []
        for name in self.NAMES:
            ax, vel = placed[name], placed[f"{name} velocity"]
            parametric = name in ("bezier", "bspline")
            old = self.old[name]
            (a[f"{name}_old"],) = ax.plot(
                old["x"], old["y"], color=COLORS["old"], linestyle="--", linewidth=1.2
            )
            (a[f"{name}_old_velocity"],) = vel.plot(
                old["vx"], old["vy"], color=COLORS["old"], linestyle="--", linewidth=1.0
            )
            band = plot.axes_span(ax)
            line = empty_line(ax, color=COLORS["curve"], zorder=3)
            if parametric:
                polygon = empty_line(ax, color=COLORS["polygon"], linewidth=0.7, zorder=2)
                moving.append(polygon)
                a[f"{name}_polygon"] = polygon
            keys = key_dots(ax, markersize=4.5, zorder=5)
            selected = ring(ax, markersize=10)
            label = self._caption_text(ax, 0.02, 0.97, fontsize=7)
            panel = plot.DerivativeAxes(
                vel,
                key_times=(
                    self.old["bspline"]["knots"]
                    if name == "bspline"
                    else ()
                    if name == "bezier"
                    else self.times
                ),
            )
            panel.cursor.set_visible(False)
            a[f"{name}_band"], a[f"{name}_curve"] = band, line
            a[f"{name}_keys"], a[f"{name}_ring"], a[f"{name}_label"] = keys, selected, label
            a[f"{name}_velocity"] = panel
            ax.set_xlim(*plot.padded_limits(self.times[0], self.times[-1], 0.04))
            self.axes["curves"].append(ax)
            self.axes["velocities"].append(vel)
            moving += [band, line, keys, selected, *panel.artists]
        return moving

    def _build_controls(self) -> list:
        n = self.times.size
        low, high = self.original.min() - 0.6, self.original.max() + 1.2
        step = 0.01
        key = dropdown("key", [(f"key {i}", i) for i in range(n)], self.key)
        value = float_slider("its value", self.values[self.key], low, high, step)
        reset = widgets.Button(description="reset keys", layout=widgets.Layout(width="110px"))
        reset.on_click(self._on_reset)
        self.controls["reset"] = reset
        self._control("key", key, self._on_key)
        self._control("value", value, self._on_value)
        return arrange([key, value, reset], self.readout)

    def _start_edit(self, before: np.ndarray) -> None:
        """Make ``before`` the state the readout and the dashed curves compare with (the
        curves drawn before this edit of this key); a full redraw follows."""
        self.before = np.array(before, dtype=float)
        self.old = self.evaluate(self.before)
        self._reach_key = None  # fit the limits to the new "before" and now

    @callback
    def _on_key(self, change) -> None:
        self.key = int(change["new"])
        self._start_edit(self.values)
        self._show_key()
        self.update(full=True)

    @callback
    def _on_value(self, change) -> None:
        self.values = self._edited("values", change["new"])
        self.update()

    @guarded
    def _on_reset(self, button) -> None:
        self.values = self.original.copy()
        self._start_edit(self.original)
        self._show_key()
        self.update(full=True)

    def update(self, full: bool = False) -> None:
        """Evaluate the four curves, shade where they changed, redraw."""
        new, a = self.evaluate(self.values), self.artists
        changed = self._fit_reach() if self._reach_key != self.key else False
        scale = 1e-9 * (1.0 + float(np.max(np.abs(self.values))))
        for col, name in enumerate(("catmull-rom", "polynomial", "bezier", "bspline")):
            data, old = new[name], self.old[name]
            a[f"{name}_old"].set_data(old["x"], old["y"])  # static: shown by a full redraw
            a[f"{name}_old_velocity"].set_data(old["vx"], old["vy"])
            a[f"{name}_curve"].set_data(data["x"], data["y"])
            a[f"{name}_keys"].set_data(self.times, self.values)
            a[f"{name}_ring"].set_data([self.times[self.key]], [self.values[self.key]])
            if f"{name}_polygon" in a:
                a[f"{name}_polygon"].set_data(self.times, self.values)
            moved = np.abs(data["y"] - old["y"]) > scale
            if moved.any():
                x0, x1 = float(old["x"][moved].min()), float(old["x"][moved].max())
                plot.set_span(a[f"{name}_band"], x0, x1)
                everywhere = moved.mean() > 0.97
                self.changes[name] = (
                    "changed: everywhere" if everywhere else f"changed: {x0:.1f} < t < {x1:.1f}"
                )
            else:
                plot.set_span(a[f"{name}_band"], None, None)
                self.changes[name] = "unchanged"
            panel = a[f"{name}_velocity"]
            panel.set_data(data["vx"], data["vy"])
            ax = self.axes["curves"][col]
            drawn = np.concatenate([data["y"], old["y"], self.values, self.before])
            changed |= plot.fit_limits(ax, y=drawn, shrink=0)
            changed |= plot.fit_limits(
                panel.axes, y=np.concatenate([data["vy"], old["vy"]]), shrink=0
            )
        self.readout.value = (
            f"<div style='font-family:monospace'>{html.escape(self.report())}</div>"
        )
        self._draw(full or changed)

    def report(self) -> str:
        """The readout: how the chosen key moved since this edit began, and what changed."""
        key, before, now = self.key, float(self.before[self.key]), float(self.values[self.key])
        if np.array_equal(self.values, self.before):
            return f"key {key} at {num(now, 2)}, not moved: no curve changed"
        if before == now:
            start = f"key {key} at {num(now, 2)}"  # another key moved (a script)
        else:
            start = f"key {key} moved from {num(before, 2)} to {num(now, 2)}"
        return f"{start}: " + "; ".join(
            f"{title.split(' (')[0]} {self.changes[name]}"
            for title, name in zip(self.TITLES, self.NAMES, strict=True)
        )

    def captions(self) -> list:
        return [
            (self.artists[f"{name}_label"], text.replace(": ", ":\n"))
            for name, text in self.changes.items()
        ]

    def _fit_reach(self) -> bool:
        """Fit the limits to the curves before and now (when another key is chosen); then
        slider moves only grow them, with head room, so most moves only blit."""
        now = self.evaluate(self.values)
        for col, name in enumerate(("catmull-rom", "polynomial", "bezier", "bspline")):
            both = (self.old[name], now[name])
            plot.set_limits(
                self.axes["curves"][col],
                y=np.concatenate([r["y"] for r in both] + [self.values, self.before]),
                margin=0.22,
            )
            plot.set_limits(
                self.axes["velocities"][col],
                x=both[0]["vx"],
                y=np.concatenate([r["vy"] for r in both]),
            )
        self._reach_key = self.key
        return True


def local_global_explorer(
    times: ArrayLike = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0),
    values: ArrayLike = (0.6, 1.2, 0.9, 1.4, 1.0, 1.5, 1.1, 0.8, 1.3),
    key: int = 4,
    value: float | None = 2.2,
) -> LocalGlobalExplorer:
    """Move one key; see which part of Catmull-Rom, polynomial, Bezier, B-spline changes."""
    return LocalGlobalExplorer(times, values, key, value)
