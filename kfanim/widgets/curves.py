"""The explorers of lessons 01-04: avars on a timeline, local and global interpolation.

Each explorer is one class (state + ``update()``) and a factory function that a notebook calls
as the last expression of a cell, e.g. ``kf.widgets.hermite_explorer()``. The figure is built
once (``kfanim.plot.new_figure``); ``update()`` sets artist data in place and blits
(``kfanim.plot.Blitter``); only a change of axis limits costs a full redraw. Every number shown
is computed by :mod:`kfanim.curves`. Every callback is ``@guarded``: a bad state (say, a key
dragged past its neighbour) shows the core's message in ``explorer.status`` and keeps the last
good state.

Under every curve explorer its velocity (and, where it tells something, acceleration) is drawn
over time with the keys as dashed lines, so C0 / C1 / C2 continuity at the keys can be seen.

Controls are in ``explorer.controls`` (name -> ipywidget) and the moving artists in
``explorer.artists`` (name -> matplotlib artist), which is what the tests and benchmarks use.
"""

from __future__ import annotations

import functools
import html
from contextlib import contextmanager

import ipywidgets as widgets
import matplotlib.ticker
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from .._validate import check_choice, check_parameter
from ..plot import BASIS_COLORS, COLORS, LEVEL_COLORS
from ._base import Explorer, guarded

__all__ = [
    "AvarsExplorer",
    "avars_explorer",
    "LinearExplorer",
    "linear_explorer",
    "HermiteExplorer",
    "hermite_explorer",
    "CatmullRomExplorer",
    "catmull_rom_explorer",
    "PolynomialExplorer",
    "polynomial_explorer",
    "BezierExplorer",
    "bezier_explorer",
    "BSplineExplorer",
    "bspline_explorer",
    "LocalGlobalExplorer",
    "local_global_explorer",
]

DPI = 80  # small canvases: fast blits, room for the controls
SAMPLES = 360  # samples per drawn curve
DRAG_RADIUS = 10.0  # pixels: how close a press must be to a handle to pick it


# -- small helpers ------------------------------------------------------------------------


def _num(x: float, digits: int = 3) -> str:
    """A number for display: rounded, never '-0.000'."""
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


def _float_slider(description, value, low, high, step=0.01, fmt=".2f", width="320px"):
    return widgets.FloatSlider(
        value=float(value),
        min=float(low),
        max=float(high),
        step=step,
        description=description,
        readout_format=fmt,
        continuous_update=True,
        layout=widgets.Layout(width=width),
        style={"description_width": "100px"},
    )


def _int_slider(description, value, low, high, width="320px"):
    return widgets.IntSlider(
        value=int(value),
        min=int(low),
        max=int(high),
        description=description,
        continuous_update=True,
        layout=widgets.Layout(width=width),
        style={"description_width": "100px"},
    )


def _dropdown(description, options, value, width="220px"):
    return widgets.Dropdown(
        options=options,
        value=value,
        description=description,
        layout=widgets.Layout(width=width),
        style={"description_width": "60px"},
    )


def _row(children) -> widgets.HBox:
    """Controls side by side, wrapping onto the next line in a narrow notebook."""
    return widgets.HBox(children, layout=widgets.Layout(flex_flow="row wrap"))


def _one_dimensional(name: str, curve) -> None:
    if np.ndim(curve.values) != 1:
        raise ValueError(
            f"{name} must hold one number per key (shape (n,)) for this explorer; "
            f"got shape {np.shape(curve.values)}"
        )


def _planar(name: str, points: ArrayLike) -> np.ndarray:
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"{name} must have shape (n, 2) (points in the plane); got {array.shape}")
    return array


def _span_range(low: float, high: float, room: float = 0.5):
    """Slider bounds around [low, high] with ``room`` of its span on both sides."""
    span = max(high - low, 1.0)
    low, high = low - room * span, high + room * span
    step = 10.0 ** np.floor(np.log10(span / 100.0))
    return float(np.floor(low / step) * step), float(np.ceil(high / step) * step), float(step)


def _callback(method):
    """A control's callback: ``@guarded``, and skipped while controls are set from code."""

    @functools.wraps(method)
    def skip_when_quiet(self, change):
        if self._quiet:
            return None
        return method(self, change)

    return guarded(skip_when_quiet)


def _empty_line(ax, *fmt, **style):
    """A line artist without data yet (``update()`` sets it)."""
    return ax.plot([], [], *fmt, **style)[0]


def _key_dots(ax, markersize: float = 7, zorder: float = 6):
    """The keys as red dots."""
    return _empty_line(ax, "o", color=COLORS["key"], markersize=markersize, zorder=zorder)


def _ring(ax, markersize: float = 12):
    """A black ring around the chosen key."""
    style = {"markerfacecolor": "none", "markeredgecolor": "black", "zorder": 6}
    return _empty_line(ax, "o", markersize=markersize, **style)


# -- the common frame ---------------------------------------------------------------------


class _FigureExplorer(Explorer):
    """One figure, its Blitter, named controls and artists, and a way to set controls quietly."""

    figsize: tuple[float, float] = (7.5, 5.0)

    def __init__(self) -> None:
        super().__init__()
        self.controls: dict[str, widgets.Widget] = {}
        self.artists: dict[str, object] = {}
        self._quiet_depth = 0
        with plot.lesson_style():
            self.figure = plot.new_figure(self.figsize, dpi=DPI)
        self.blitter: plot.Blitter | None = None

    @contextmanager
    def _quietly(self):
        """Change controls from code without running their callbacks."""
        self._quiet_depth += 1
        try:
            yield
        finally:
            self._quiet_depth -= 1

    @property
    def _quiet(self) -> bool:
        return self._quiet_depth > 0

    def _control(self, name: str, widget: widgets.Widget, handler) -> widgets.Widget:
        self.controls[name] = widget
        widget.observe(handler, names="value")
        return widget

    def _show_on(self, name: str, value) -> None:
        """Show ``value`` on a control (widening a slider when needed), without its callback."""
        widget = self.controls[name]
        with self._quietly():
            if isinstance(widget, widgets.FloatSlider | widgets.IntSlider):
                if value < widget.min:
                    widget.min = value
                if value > widget.max:
                    widget.max = value
            widget.value = value

    def _finish(self, moving, rows) -> None:
        """Create the Blitter and the view, then draw the first state (a full draw)."""
        self.blitter = plot.Blitter(self.figure, moving)
        self.view = widgets.VBox([*rows, self.figure.canvas, self.status])
        self.update(full=True)

    def redraw(self) -> None:
        """Draw the whole state again (after a rolled-back edit)."""
        self.update(full=True)

    def _draw(self, full: bool) -> None:
        if full:
            self.blitter.full_redraw()
        else:
            self.blitter.update()

    def _good_state(self) -> None:
        """A change went through: an old error message no longer applies."""
        if self.last_error is not None:
            self.clear_message()

    # -- captions: text drawn only into the static picture -------------------------------------
    # Text is the slowest thing to blit (~1.5 ms a line), so the live readouts are HTML widgets
    # next to the canvas; the static picture (GitHub, nbviewer) gets them drawn into the axes.
    def _caption_text(self, ax, x: float = 0.01, y: float = 0.97, **style):
        """An invisible text box in ``ax`` that only ``snapshot_png`` shows."""
        style = {"va": "top", "fontsize": 7.5, **style}
        text = ax.text(
            x,
            y,
            "",
            transform=ax.transAxes,
            zorder=10,
            bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none"},
            **style,
        )
        text.set_visible(False)
        return text

    def captions(self) -> list:
        """``(text artist, string)`` pairs describing the current state (for the picture)."""
        return []

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = super()._repr_mimebundle_(include=include, exclude=exclude)
        # The same picture as the canvas' saved state: a front-end that restores the widgets
        # without a kernel (nbviewer, JupyterLab before running) then shows it in the canvas.
        canvas = self.figure.canvas
        if hasattr(canvas, "syncing_data_url"):
            canvas.syncing_data_url = True
            canvas._data_url = "data:image/png;base64," + bundle["image/png"]
            canvas.syncing_data_url = False
        return bundle

    def snapshot_png(self) -> bytes:
        shown = self.captions()
        for text, value in shown:
            text.set_text(value)
            text.set_visible(True)
        try:
            return super().snapshot_png()
        finally:
            for text, _ in shown:
                text.set_visible(False)

    def update(self, full: bool = False) -> None:  # pragma: no cover - every explorer has one
        raise NotImplementedError


class _MouseDrag:
    """Mouse dragging for an explorer: press picks the nearest handle, motion moves it.

    Subclasses give ``_handles()`` -> list of ``(kind, axes, points (k, 2))`` in data
    coordinates and ``_dragged(kind, index, x, y)``; ``_picked(kind, index)`` is optional.
    """

    _drag: tuple | None = None
    _grab = np.zeros(2)

    def _connect_mouse(self) -> None:
        canvas = self.figure.canvas
        canvas.mpl_connect("button_press_event", self._on_press)
        canvas.mpl_connect("motion_notify_event", self._on_motion)
        canvas.mpl_connect("button_release_event", self._on_release)

    def _handles(self) -> list:
        return []

    def _picked(self, kind: str, index: int) -> None:
        pass

    def pick(self, x_pixel: float, y_pixel: float):
        """``(kind, index, axes)`` of the handle nearest to a pixel, within DRAG_RADIUS."""
        best = None
        for kind, ax, points in self._handles():
            if not ax.bbox.contains(x_pixel, y_pixel):
                continue
            distance = plot.pixel_distance(ax, points, x_pixel, y_pixel)
            if distance.size == 0:
                continue
            index = int(np.argmin(distance))
            if distance[index] <= DRAG_RADIUS and (best is None or distance[index] < best[0]):
                best = (float(distance[index]), kind, index, ax)
        return None if best is None else best[1:]

    @guarded
    def _on_press(self, event) -> None:
        if event.button != 1:
            return
        self._drag = self.pick(event.x, event.y)
        if self._drag is not None:
            kind, index, ax = self._drag
            points = dict((k, p) for k, a, p in self._handles() if a is ax)[kind]
            # keep the offset between the press and the handle: the handle does not jump
            self._grab = np.asarray(points, dtype=float).reshape(-1, 2)[index] - (
                ax.transData.inverted().transform((event.x, event.y))
            )
            self._picked(kind, index)

    @guarded
    def _on_motion(self, event) -> None:
        if self._drag is None or event.x is None or event.y is None:
            return
        kind, index, ax = self._drag
        x, y = ax.transData.inverted().transform((event.x, event.y)) + self._grab
        self._dragged(kind, index, float(x), float(y))

    @guarded
    def _on_release(self, event) -> None:
        self._drag = None


class _KeyedCurve:
    """For explorers of key-framed curves ``(self.times, self.values)``: the chosen key
    ``self.key`` and its controls, dragging a key, and the velocity / acceleration panels.

    ``_key_fields`` names the controls that show the chosen key's entries, as
    ``(control, array attribute)`` pairs; ``_apply(name=new value, ...)`` validates an edit.
    """

    _key_fields: tuple = (("value", "values"),)

    def _show_key(self) -> None:
        """Show the chosen key and its entries on the controls, without their callbacks."""
        self._show_on("key", self.key)
        for control, array in self._key_fields:
            self._show_on(control, float(getattr(self, array)[self.key]))

    @_callback
    def _on_key(self, change) -> None:
        self.key = int(change["new"])
        self._show_key()
        self.update()

    def _apply(self, **changes) -> None:
        """Build the curve of the changed state first (the core validates it), then keep the
        state; ``_state`` names its attributes, ``_curve_for(**state)`` builds the curve."""
        state = {name: changes.get(name, getattr(self, name)) for name in self._state}
        curve = self._curve_for(**state)
        for name, value in state.items():
            setattr(self, name, value)
        self.curve = curve
        self._good_state()
        self.update()

    def _edited(self, array: str, value: float) -> np.ndarray:
        """A copy of ``self.<array>`` with the chosen key's entry set to ``value``."""
        edited = getattr(self, array).copy()
        edited[self.key] = float(value)
        return edited

    def _move_key(self, index: int, t: float, value: float) -> None:
        """Move key ``index`` to ``(t, value)``; the core's message says why it cannot."""
        times, values = self.times.copy(), self.values.copy()
        times[index], values[index] = t, value
        try:
            self._apply(times=times, values=values)
        except ValueError as error:
            raise ValueError(f"key {index} cannot move to t = {t:.2f}: {error}") from error

    def _derivative_panels(self, ax, vel_spec, acc_spec) -> tuple:
        """Velocity and acceleration axes under ``ax`` (same time axis), with key lines."""
        fig = self.figure
        vel = plot.style_axes(fig.add_subplot(vel_spec, sharex=ax), None, None, "velocity")
        acc = plot.style_axes(fig.add_subplot(acc_spec, sharex=ax), None, "time t", "acceleration")
        vel.tick_params(labelbottom=False)
        self.vel = plot.DerivativeAxes(vel, key_times=self.times)
        self.acc = plot.DerivativeAxes(acc, colors=(COLORS["acceleration"],), key_times=self.times)
        return vel, acc

    def _set_derivatives(self) -> None:
        """Sample ``self.curve``'s first and second derivatives into the two panels."""
        samples = plot.PiecewiseSamples(self.times, SAMPLES)
        gapped_times = samples.gapped_times
        for order, panel in enumerate((self.vel, self.acc), start=1):
            derivative = self.curve.derivative(samples.times, order)
            panel.set_data(gapped_times, samples.gapped(derivative))
            panel.keys.set_times(self.times)


class _ControlPoints:
    """For explorers of a curve on control points ``self.points`` (n, 2) in
    ``self.axes["curve"]``: the mouse drags a point; ``_curve_on(points)`` builds the curve."""

    def _curve_on(self, points: np.ndarray):  # pragma: no cover - each explorer has one
        raise NotImplementedError

    def _handles(self) -> list:
        return [("point", self.axes["curve"], self.points)]

    def _dragged(self, kind: str, index: int, x: float, y: float) -> None:
        points = self.points.copy()
        points[index] = (x, y)
        self.curve = self._curve_on(points)
        self.points = points
        self._good_state()
        self.update()


# =========================================================================================
# 02: linear interpolation in 1D and 2D
# =========================================================================================


class LinearExplorer(_FigureExplorer):
    """Linear interpolation of a value (1D) and of a point (2D) at one time slider.

    Shows which segment holds t, its local parameter ``u = (t - t_i)/(t_{i+1} - t_i)`` and
    ``P = (1 - u) P_i + u P_{i+1}``; below, the velocity: constant on each segment, jumping at
    the keys (linear interpolation is C0, not C1).
    """

    figsize = (7.4, 4.6)

    def __init__(self, times: ArrayLike, values: ArrayLike, points: ArrayLike, t: float):
        super().__init__()
        self.line1 = curves.Linear(times, values)
        _one_dimensional("values", self.line1)
        self.line2 = curves.Linear(times, _planar("points", points))
        self.times = np.asarray(self.line1.times)
        self.t = float(check_parameter("t", t, self.times[0], self.times[-1]))
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        slider = _float_slider("time t", self.t, self.times[0], self.times[-1], 0.01)
        self._control("t", slider, self._on_time)
        self._finish(moving, [_row([slider, self.readout])])

    def _build(self) -> list:
        fig, times = self.figure, self.times
        grid = fig.add_gridspec(
            2,
            2,
            height_ratios=[2.1, 1.0],
            hspace=0.45,
            wspace=0.25,
            left=0.07,
            right=0.98,
            top=0.93,
            bottom=0.1,
        )
        ax1 = plot.style_axes(fig.add_subplot(grid[0, 0]), "1D: P(t)", None, "value")
        ax2 = plot.style_axes(fig.add_subplot(grid[0, 1]), "2D: P(t) in the plane", "x", "y")
        vel1 = plot.style_axes(
            fig.add_subplot(grid[1, 0], sharex=ax1), None, "time t", "velocity dP/dt"
        )
        vel2 = plot.style_axes(fig.add_subplot(grid[1, 1]), None, "time t", "dx/dt, dy/dt")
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
        vel2.legend(loc="upper right", ncols=2)
        samples = plot.PiecewiseSamples(times, SAMPLES)
        self.vel1.set_data(
            samples.gapped_times, samples.gapped(self.line1.derivative(samples.times))
        )
        self.vel2.set_data(
            samples.gapped_times, samples.gapped(self.line2.derivative(samples.times))
        )
        self.vel1.fit()
        self.vel2.fit(x=times)
        a = self.artists
        a["span"] = plot.axes_span(ax1)
        a["segment1"] = _empty_line(ax1, color=COLORS["segment"], linewidth=4, alpha=0.7)
        a["segment2"] = _empty_line(ax2, color=COLORS["segment"], linewidth=4, alpha=0.7)
        a["point1"] = _empty_line(ax1, "o", color=COLORS["segment"], markersize=8, zorder=6)
        a["point2"] = _empty_line(ax2, "o", color=COLORS["segment"], markersize=8, zorder=6)
        a["label"] = self._caption_text(ax1, fontsize=8)
        self.axes = {"1d": ax1, "2d": ax2, "velocity1": vel1, "velocity2": vel2}
        return [
            a["span"],
            a["segment1"],
            a["segment2"],
            a["point1"],
            a["point2"],
            self.vel1.cursor,
            self.vel2.cursor,
        ]

    @_callback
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
        return f"t = {self.t:.2f}: segment {index}, u = {u:.2f}"

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]

    def _formula(self, index: int, u: float, value: float, point: np.ndarray) -> str:
        t, times = self.t, self.times
        p0, p1 = self.line1.values[index], self.line1.values[index + 1]
        q0, q1 = self.line2.values[index], self.line2.values[index + 1]
        return (
            f"<div style='font-family:monospace;font-size:12px;line-height:1.4'>"
            f"<b>segment {index}</b>, u = {_num(u, 2)}<br>"
            f"t<sub>{index}</sub> = {_num(times[index], 2)} &le; t = {_num(t, 2)} &le; "
            f"t<sub>{index + 1}</sub> = {_num(times[index + 1], 2)}<br>"
            f"u = (t &minus; t<sub>{index}</sub>)/(t<sub>{index + 1}</sub> &minus; "
            f"t<sub>{index}</sub>) = {_num(u)}<br>"
            f"1D: (1&minus;u)&middot;{_num(p0, 2)} + u&middot;{_num(p1, 2)} = {_num(value)}<br>"
            f"2D: (1&minus;u)&middot;({_num(q0[0], 2)}, {_num(q0[1], 2)}) + "
            f"u&middot;({_num(q1[0], 2)}, {_num(q1[1], 2)}) = "
            f"({_num(point[0])}, {_num(point[1])})</div>"
        )


def linear_explorer(
    times: ArrayLike = (0.0, 1.0, 2.5, 3.0, 4.0),
    values: ArrayLike = (0.5, 2.0, 1.0, 2.4, 1.6),
    points: ArrayLike = ((0.0, 0.0), (2.0, 1.6), (3.6, 0.4), (3.2, 2.4), (5.0, 2.0)),
    t: float = 1.6,
) -> LinearExplorer:
    """Linear interpolation in 1D and 2D with its local parameter u, at a time slider."""
    return LinearExplorer(times, values, points, t)


# =========================================================================================
# 02: Hermite interpolation
# =========================================================================================

_TERM_LABELS = ("$P_0H_0$", "$hP_0'H_1$", "$hP_1'H_2$", "$P_1H_3$", "$P(u)$")


class HermiteExplorer(_KeyedCurve, _MouseDrag, _FigureExplorer):
    """Cubic Hermite interpolation: keys and tangents by slider and by mouse.

    Top left the curve with its keys (red) and tangent handles (green, at the ends of each
    tangent line); drag either with the mouse. Right: the basis functions H0..H3 at the chosen
    u and the weighted sum ``P(u) = P0 H0 + h P0' H1 + h P1' H2 + P1 H3`` as a waterfall of
    bars (h = segment length, P' = dP/dt: the slide's P'(u) is h P'). Below: velocity
    (continuous at the keys: C1) and acceleration (jumps: not C2). The matrix form
    ``[u^3, u^2, u, 1] @ M @ G`` is shown as numbers next to the controls.
    """

    figsize = (7.8, 5.2)
    _key_fields = (("value", "values"), ("tangent", "tangents"))

    def __init__(
        self, times, values, tangents, segment: int = 1, u: float = 0.4, tangent_scale: float = 1.0
    ):
        super().__init__()
        curve = curves.Hermite(times, values, tangents)
        _one_dimensional("values", curve)
        self.times = np.array(curve.times)
        self.values = np.array(curve.values)
        self.tangents = np.array(curve.tangents)
        n = self.times.size
        if not 0 <= int(segment) <= n - 2:
            raise ValueError(f"segment must be in 0..{n - 2}; got segment = {segment!r}")
        self.segment = int(segment)
        self.u = float(check_parameter("u", u))
        self.scale = float(tangent_scale)
        self.key = 0
        self.reach = 0.3 * float(np.min(np.diff(self.times)))  # handle offset in time
        self.curve = curves.Hermite(self.times, self.values, self.scale * self.tangents)
        self.matrix = widgets.HTML(layout=widgets.Layout(margin="0 0 0 12px"))
        with plot.lesson_style():
            moving = self._build()
        rows = self._build_controls()
        self._connect_mouse()
        self._finish(moving, rows)

    # -- building ---------------------------------------------------------------------------
    def _build(self) -> list:
        fig = self.figure
        grid = fig.add_gridspec(
            3,
            2,
            width_ratios=[1.55, 1.0],
            height_ratios=[2.0, 0.9, 0.9],
            hspace=0.5,
            wspace=0.28,
            left=0.07,
            right=0.98,
            top=0.94,
            bottom=0.08,
        )
        ax = plot.style_axes(
            fig.add_subplot(grid[0, 0]),
            "Hermite curve (drag keys and tangent handles)",
            None,
            "P(t)",
        )
        vel, acc = self._derivative_panels(ax, grid[1, 0], grid[2, 0])
        basis_ax = plot.style_axes(fig.add_subplot(grid[0, 1]), "basis $H_i(u)$", "u", None)
        bars = plot.style_axes(fig.add_subplot(grid[1:, 1]), "weighted sum at u", None, None)
        a = self.artists
        a["span"] = plot.axes_span(ax)
        a["curve"] = _empty_line(ax, color=COLORS["curve"], zorder=3)
        a["segment"] = _empty_line(
            ax, color=COLORS["segment"], linewidth=3.5, alpha=0.55, zorder=3.5
        )
        a["tangent_lines"] = _empty_line(ax, color=COLORS["tangent"], linewidth=1.2, zorder=4)
        a["handles"] = _empty_line(ax, "s", color=COLORS["handle"], markersize=6, zorder=5)
        a["keys"] = _key_dots(ax)
        a["selected"] = _ring(ax)
        a["point"] = _empty_line(ax, "o", color=COLORS["segment"], markersize=7, zorder=7)
        a["label"] = self._caption_text(ax)
        # the basis functions do not move; the cursor and the four dots do
        u = np.linspace(0.0, 1.0, 201)
        basis = curves.hermite_basis(u)
        for k in range(4):
            basis_ax.plot(u, basis[:, k], color=BASIS_COLORS[k], label=f"$H_{k}$")
        basis_ax.legend(loc="center right", ncols=1, handlelength=1.2)
        basis_ax.set_xlim(-0.03, 1.03)
        basis_ax.set_ylim(-0.25, 1.1)
        a["u_cursor"] = basis_ax.axvline(self.u, color=COLORS["cursor"], linewidth=1)
        a["basis_dots"] = basis_ax.scatter(np.zeros(4), np.zeros(4), c=BASIS_COLORS, s=28, zorder=5)
        colors = [*BASIS_COLORS, "#333333"]
        a["bars"] = bars.bar(np.arange(5), np.zeros(5), color=colors, width=0.7)
        a["bar_text"] = [
            bars.text(k, 0.0, "", ha="center", va="bottom", fontsize=7, visible=False)
            for k in range(5)
        ]
        bars.set_xticks(np.arange(5), _TERM_LABELS, fontsize=7.5)
        bars.axhline(0.0, color="#444444", linewidth=0.6)
        bars.set_xlim(-0.6, 4.6)
        self.axes = {
            "curve": ax,
            "velocity": vel,
            "acceleration": acc,
            "basis": basis_ax,
            "bars": bars,
        }
        return [
            a["span"],
            a["curve"],
            a["segment"],
            a["tangent_lines"],
            a["handles"],
            a["keys"],
            a["selected"],
            a["point"],
            *self.vel.artists,
            *self.acc.artists,
            a["u_cursor"],
            a["basis_dots"],
            *a["bars"],
        ]

    def _build_controls(self) -> list:
        n = self.times.size
        low, high, step = _span_range(self.values.min(), self.values.max())
        steep = float(np.max(np.abs(np.diff(self.values) / np.diff(self.times))))
        limit = float(np.ceil(3.0 * max(1.0, steep, np.abs(self.tangents).max())))
        key = _dropdown("key", [(f"key {i}", i) for i in range(n)], self.key)
        value = _float_slider("value P", self.values[self.key], low, high, step)
        tangent = _float_slider("tangent P'", self.tangents[self.key], -limit, limit, 0.01)
        scale = _float_slider("tangent scale", self.scale, 0.0, 3.0, 0.05)
        segment = _int_slider("segment i", self.segment, 0, n - 2)
        u = _float_slider("u", self.u, 0.0, 1.0, 0.01)
        self._control("key", key, self._on_key)
        self._control("value", value, self._on_value)
        self._control("tangent", tangent, self._on_tangent)
        self._control("scale", scale, self._on_scale)
        self._control("segment", segment, self._on_segment)
        self._control("u", u, self._on_u)
        left = widgets.VBox([key, value, tangent, scale])
        right = widgets.VBox([segment, u])
        return [_row([left, right, self.matrix])]

    # -- state changes ----------------------------------------------------------------------
    _state = ("times", "values", "tangents", "scale")

    def _curve_for(self, times, values, tangents, scale):
        return curves.Hermite(times, values, scale * tangents)

    @_callback
    def _on_value(self, change) -> None:
        self._apply(values=self._edited("values", change["new"]))

    @_callback
    def _on_tangent(self, change) -> None:
        self._apply(tangents=self._edited("tangents", change["new"]))

    @_callback
    def _on_scale(self, change) -> None:
        self._apply(scale=float(change["new"]))

    @_callback
    def _on_segment(self, change) -> None:
        self.segment = int(change["new"])
        self.update()

    @_callback
    def _on_u(self, change) -> None:
        self.u = float(change["new"])
        self.update()

    # -- mouse ------------------------------------------------------------------------------
    def handle_points(self) -> np.ndarray:
        """Tangent handles: key ± reach * (1, P'), right ones first, shape (2n, 2)."""
        slopes = self.curve.tangents
        right = np.column_stack([self.times + self.reach, self.values + self.reach * slopes])
        left = np.column_stack([self.times - self.reach, self.values - self.reach * slopes])
        return np.vstack([right, left])

    def _handles(self) -> list:
        ax = self.axes["curve"]
        keys = np.column_stack([self.times, self.values])
        return [("key", ax, keys), ("tangent", ax, self.handle_points())]

    def _picked(self, kind: str, index: int) -> None:
        self.key = index % self.times.size
        self._show_key()

    def _dragged(self, kind: str, index: int, x: float, y: float) -> None:
        i = index % self.times.size
        if kind == "key":
            self._move_key(i, x, y)
        else:
            ax = self.axes["curve"]
            dx_pixels = abs(
                ax.transData.transform((x, y))[0]
                - ax.transData.transform((self.times[i], self.values[i]))[0]
            )
            if dx_pixels < 3.0:
                return  # too close to the key to give a slope
            if self.scale == 0.0:
                raise ValueError(
                    "tangent scale is 0, so a dragged handle cannot set a tangent;"
                    " raise the tangent-scale slider first"
                )
            tangents = self.tangents.copy()
            tangents[i] = (y - self.values[i]) / (x - self.times[i]) / self.scale
            self._apply(tangents=tangents)
        self._show_key()

    # -- drawing ----------------------------------------------------------------------------
    def segment_geometry(self) -> np.ndarray:
        """``[P_i, h P'_i, h P'_{i+1}, P_{i+1}]`` of the chosen segment (the order of H0..H3):
        the core's ``Hermite.segment_geometry`` (``hermite_matrix()`` order) reordered."""
        return self.curve.segment_geometry(self.segment)[[0, 1, 3, 2]]

    def update(self, full: bool = False) -> None:
        """Redraw curve, handles, derivatives, basis dots, bars and the matrix form."""
        curve, times, a = self.curve, self.times, self.artists
        i, u = self.segment, self.u
        t = times[i] + u * (times[i + 1] - times[i])
        grid = np.linspace(times[0], times[-1], SAMPLES)
        a["curve"].set_data(grid, curve(grid))
        piece = np.linspace(times[i], times[i + 1], 80)
        a["segment"].set_data(piece, curve(piece))
        plot.set_span(a["span"], times[i], times[i + 1])
        a["keys"].set_data(times, self.values)
        a["selected"].set_data([times[self.key]], [self.values[self.key]])
        handles = self.handle_points()
        n = times.size
        lines = np.full((3 * n, 2), np.nan)  # left handle -> right handle, NaN between keys
        lines[0::3], lines[1::3] = handles[n:], handles[:n]
        a["tangent_lines"].set_data(lines[:, 0], lines[:, 1])
        a["handles"].set_data(handles[:, 0], handles[:, 1])
        value = float(curve(t))
        a["point"].set_data([t], [value])
        self._set_derivatives()
        self.vel.set_cursor(t)
        self.acc.set_cursor(t)
        basis = curves.hermite_basis(u)
        a["u_cursor"].set_xdata([u, u])
        a["basis_dots"].set_offsets(np.column_stack([np.full(4, u), basis]))
        self._set_bars(basis * self.segment_geometry(), value)
        self.matrix.value = self._matrix_html(u, value)
        ax = self.axes["curve"]
        changed = plot.fit_limits(
            ax,
            x=np.concatenate([grid, handles[:, 0]]),
            y=np.concatenate([a["curve"].get_ydata(), handles[:, 1]]),
        )
        changed |= self.vel.fit() | self.acc.fit()
        # bar limits that hold for every u of this segment, so the u slider only blits
        every_u = curves.hermite_basis(np.linspace(0.0, 1.0, 21)) * self.segment_geometry()
        changed |= plot.fit_limits(self.axes["bars"], y=np.append(np.cumsum(every_u, axis=1), 0.0))
        self._draw(full or changed)

    def _set_bars(self, terms: np.ndarray, value: float) -> None:
        bottoms = np.concatenate([[0.0], np.cumsum(terms)[:-1], [0.0]])
        heights = np.append(terms, value)
        for bar, text, bottom, height in zip(
            self.artists["bars"], self.artists["bar_text"], bottoms, heights, strict=True
        ):
            bar.set_y(bottom)
            bar.set_height(height)
            text.set_position((bar.get_x() + bar.get_width() / 2, max(bottom, bottom + height)))

    def caption(self) -> str:
        times, i, u = self.times, self.segment, self.u
        t = times[i] + u * (times[i + 1] - times[i])
        return (
            f"segment {i}: t = {t:.2f} in [{times[i]:.2f}, {times[i + 1]:.2f}], "
            f"u = {u:.2f}, P = {float(self.curve(t)):.3f}"
        )

    def captions(self) -> list:
        terms = curves.hermite_basis(self.u) * self.segment_geometry()
        heights = np.append(terms, terms.sum())
        bars = [
            (text, _num(height, 2))
            for text, height in zip(self.artists["bar_text"], heights, strict=True)
        ]
        return [(self.artists["label"], self.caption()), *bars]

    def _matrix_html(self, u: float, value: float) -> str:
        """``[u^3, u^2, u, 1] @ M @ [P0, P0', P1, P1']`` with numbers (M from the core)."""
        matrix = curves.hermite_matrix()
        p0, d0, d1, p1 = self.segment_geometry()
        row = np.array([u**3, u**2, u, 1.0])
        column = np.array([p0, d0, p1, d1])
        product = float(row @ matrix @ column)
        cell = "style='padding:0 5px;text-align:right;line-height:1.25;border:none'"

        def table(rows):
            body = "".join(
                "<tr>" + "".join(f"<td {cell}>{entry}</td>" for entry in r) + "</tr>" for r in rows
            )
            return (
                "<table style='display:inline-table;border-collapse:collapse;border-spacing:0;"
                "border-left:1px solid #444;border-right:1px solid #444;margin:0 3px'>"
                f"{body}</table>"
            )

        names = ["P<sub>0</sub>", "hP'<sub>0</sub>", "P<sub>1</sub>", "hP'<sub>1</sub>"]
        terms = curves.hermite_basis(u) * self.segment_geometry()
        sums = " + ".join(_num(term) for term in terms)
        left = table([[_num(x) for x in row]])
        middle = table([[f"{int(x):d}" for x in r] for r in matrix])
        right = table([[f"{name} = {_num(x)}"] for name, x in zip(names, column, strict=True)])
        return (
            "<div style='font-family:monospace;font-size:11px'>"
            f"<b>{html.escape(self.caption())}</b><br>"
            f"P<sub>0</sub>H<sub>0</sub> + hP'<sub>0</sub>H<sub>1</sub> + "
            f"hP'<sub>1</sub>H<sub>2</sub> + P<sub>1</sub>H<sub>3</sub> = {sums} = "
            f"{_num(terms.sum())}<br>"
            "<b>matrix form</b> [u<sup>3</sup> u<sup>2</sup> u 1] &middot; M &middot; G<br>"
            f"<div style='display:flex;align-items:center'>{left}{middle}{right}</div>"
            f"= {_num(product)} &nbsp; (curve: P(t) = {_num(value)})<br>"
            "<span style='color:#666'>h = t<sub>i+1</sub> &minus; t<sub>i</sub>; "
            "hP' is the u-derivative</span></div>"
        )


def hermite_explorer(
    times: ArrayLike = (0.0, 1.0, 2.5, 3.5),
    values: ArrayLike = (0.0, 1.6, 0.6, 1.4),
    tangents: ArrayLike = (1.5, 0.0, -0.5, 1.0),
    segment: int = 1,
    u: float = 0.4,
    tangent_scale: float = 1.0,
) -> HermiteExplorer:
    """Hermite interpolation: drag keys and tangents, see the basis and the matrix form."""
    return HermiteExplorer(times, values, tangents, segment, u, tangent_scale)


# =========================================================================================
# 03: Catmull-Rom and Kochanek-Bartels
# =========================================================================================


class CatmullRomExplorer(_KeyedCurve, _MouseDrag, _FigureExplorer):
    """Catmull-Rom tangents by finite differences, uniform or not, and Kochanek-Bartels.

    Arrows: the outgoing tangent after each key and the incoming one before it (equal, so one
    straight line, unless continuity != 0); dashed: the chord ``P_{i-1} P_{i+1}`` whose slope
    the Catmull-Rom tangent copies. A slider (or the mouse) moves one key's time; sliders set
    tension, continuity and bias for all keys. Below: velocity (continuous: C1) and
    acceleration (jumps at the keys: not C2).
    """

    figsize = (7.4, 5.0)
    _key_fields = (("time", "times"),)

    def __init__(self, times, values, key: int = 2):
        super().__init__()
        curve = curves.CatmullRom(times, values)
        _one_dimensional("values", curve)
        self.times = np.array(curve.times)
        self.values = np.array(curve.values)
        n = self.times.size
        if n < 3:
            raise ValueError(f"times needs at least 3 keys for this explorer; got {n}")
        if not 1 <= int(key) <= n - 2:
            raise ValueError(f"key must be an inner key in 1..{n - 2}; got key = {key!r}")
        self.key = int(key)
        self.uniform_times = np.linspace(self.times[0], self.times[-1], n)
        self.tension = self.continuity = self.bias = 0.0
        self.reach = 0.35 * float(np.min(np.diff(self.times)))
        self.curve = curve
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        rows = self._build_controls()
        self._connect_mouse()
        self._finish(moving, rows)

    def _build(self) -> list:
        fig = self.figure
        grid = fig.add_gridspec(
            3,
            1,
            height_ratios=[2.0, 0.9, 0.9],
            hspace=0.35,
            left=0.08,
            right=0.98,
            top=0.9,
            bottom=0.08,
        )
        ax = plot.style_axes(
            fig.add_subplot(grid[0]), "Catmull-Rom / Kochanek-Bartels", None, "P(t)"
        )
        vel, acc = self._derivative_panels(ax, grid[1], grid[2])
        ax.tick_params(labelbottom=False)
        a = self.artists
        n = self.times.size
        a["uniform"] = _empty_line(
            ax,
            color=COLORS["reference"],
            linestyle=":",
            linewidth=1.4,
            label="Catmull-Rom, uniform times",
        )
        a["reference"] = _empty_line(
            ax,
            color=COLORS["reference"],
            linestyle="--",
            linewidth=1.2,
            label="Catmull-Rom (t = c = b = 0)",
        )
        a["chords"] = _empty_line(
            ax,
            color=COLORS["tangent"],
            linestyle="--",
            linewidth=0.7,
            alpha=0.7,
            label="chord $P_{i-1}P_{i+1}$",
        )
        a["curve"] = _empty_line(ax, color=COLORS["curve"], zorder=3, label="curve")
        quiver = {
            "angles": "xy",
            "scale_units": "xy",
            "scale": 1.0,
            "width": 0.004,
            "headwidth": 4.0,
            "headlength": 5.0,
            "zorder": 4,
        }
        zeros = np.zeros(n - 1)
        a["outgoing"] = ax.quiver(zeros, zeros, zeros, zeros, color=COLORS["tangent"], **quiver)
        a["incoming"] = ax.quiver(zeros, zeros, zeros, zeros, color="#66bb6a", **quiver)
        a["keys"] = _key_dots(ax)
        a["selected"] = _ring(ax)
        a["label"] = self._caption_text(ax)
        fig.legend(
            handles=[a["curve"], a["chords"], a["reference"], a["uniform"]],
            loc="upper right",
            bbox_to_anchor=(0.985, 0.995),
            ncols=4,
            fontsize=6.5,
            frameon=False,
        )
        for panel in (self.vel, self.acc):
            panel.cursor.set_visible(False)
        self.axes = {"curve": ax, "velocity": vel, "acceleration": acc}
        return [
            a["uniform"],
            a["reference"],
            a["chords"],
            a["curve"],
            a["outgoing"],
            a["incoming"],
            a["keys"],
            a["selected"],
            *self.vel.artists,
            *self.acc.artists,
        ]

    def _build_controls(self) -> list:
        n = self.times.size
        t0, t1 = float(self.times[0]), float(self.times[-1])
        key = _dropdown("key", [(f"key {i}", i) for i in range(1, n - 1)], self.key)
        time = _float_slider("its time", self.times[self.key], t0, t1, 0.01)
        uniform = widgets.Button(description="uniform times", layout=widgets.Layout(width="130px"))
        uniform.on_click(self._on_uniform)
        self.controls["uniform"] = uniform
        tension = _float_slider("tension", 0.0, -1.0, 1.0, 0.05)
        continuity = _float_slider("continuity", 0.0, -1.0, 1.0, 0.05)
        bias = _float_slider("bias", 0.0, -1.0, 1.0, 0.05)
        self._control("key", key, self._on_key)
        self._control("time", time, self._on_time)
        for name, slider in (("tension", tension), ("continuity", continuity), ("bias", bias)):
            self._control(name, slider, self._on_tcb)
        hint = widgets.HTML(
            "<i style='color:#666'>drag the keys with the mouse (time and value)</i>"
        )
        return [
            _row(
                [
                    widgets.VBox([_row([key, uniform]), time, hint]),
                    widgets.VBox([tension, continuity, bias]),
                ]
            ),
            self.readout,
        ]

    # -- state ------------------------------------------------------------------------------
    _state = ("times", "values", "tension", "continuity", "bias")

    def _curve_for(self, times, values, tension, continuity, bias):
        return curves.KochanekBartels(times, values, tension, continuity, bias)

    @_callback
    def _on_time(self, change) -> None:
        self._apply(times=self._edited("times", change["new"]))

    @guarded
    def _on_uniform(self, button) -> None:
        self._apply(times=self.uniform_times.copy())
        self._show_key()

    @_callback
    def _on_tcb(self, change) -> None:
        self._apply(
            **{name: float(self.controls[name].value) for name in ("tension", "continuity", "bias")}
        )

    # -- mouse ------------------------------------------------------------------------------
    def _handles(self) -> list:
        return [("key", self.axes["curve"], np.column_stack([self.times, self.values]))]

    def _picked(self, kind: str, index: int) -> None:
        if 1 <= index <= self.times.size - 2:
            self.key = index
            self._show_key()

    def _dragged(self, kind: str, index: int, x: float, y: float) -> None:
        self._move_key(index, x, y)
        if index == self.key:
            self._show_key()

    # -- drawing ----------------------------------------------------------------------------
    def caption(self) -> str:
        times, values, k, curve = self.times, self.values, self.key, self.curve
        text = (
            f"key {k} at t = {times[k]:.2f}:  $P'_{{{k}}}$ = ({values[k + 1]:.2f} - "
            f"{values[k - 1]:.2f}) / ({times[k + 1]:.2f} - {times[k - 1]:.2f}) = "
            f"{float(curves.catmull_rom_tangents(times, values)[k]):.3f}"
        )
        if not self.tension == self.continuity == self.bias == 0.0:
            text += (
                f"\nKochanek-Bartels tangents: in {float(curve.incoming_tangents[k]):.3f},"
                f" out {float(curve.outgoing_tangents[k]):.3f}"
            )
        return text

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]

    def update(self, full: bool = False) -> None:
        """Redraw the curve, its tangent arrows and chords, references and derivatives."""
        curve, times, values, a = self.curve, self.times, self.values, self.artists
        grid = np.linspace(times[0], times[-1], SAMPLES)
        a["curve"].set_data(grid, curve(grid))
        classic = self.tension == self.continuity == self.bias == 0.0
        a["reference"].set_visible(not classic)
        if not classic:
            a["reference"].set_data(grid, curves.CatmullRom(times, values)(grid))
        uniform = bool(np.allclose(times, self.uniform_times))
        a["uniform"].set_visible(not uniform)
        if not uniform:
            a["uniform"].set_data(grid, curves.CatmullRom(self.uniform_times, values)(grid))
        chords = np.full((3 * (times.size - 2), 2), np.nan)
        chords[0::3] = np.column_stack([times[:-2], values[:-2]])
        chords[1::3] = np.column_stack([times[2:], values[2:]])
        a["chords"].set_data(chords[:, 0], chords[:, 1])
        r = self.reach
        outgoing, incoming = curve.outgoing_tangents, curve.incoming_tangents
        a["outgoing"].set_offsets(np.column_stack([times[:-1], values[:-1]]))
        a["outgoing"].set_UVC(np.full(times.size - 1, r), r * outgoing[:-1])
        a["incoming"].set_offsets(np.column_stack([times[1:] - r, values[1:] - r * incoming[1:]]))
        a["incoming"].set_UVC(np.full(times.size - 1, r), r * incoming[1:])
        a["keys"].set_data(times, values)
        a["selected"].set_data([times[self.key]], [values[self.key]])
        text = html.escape(self.caption()).replace(chr(10), "<br>")
        text = text.replace(f"$P&#x27;_{{{self.key}}}$", f"P&#x27;<sub>{self.key}</sub>")
        self.readout.value = f"<div style='font-family:monospace;font-size:12px'>{text}</div>"
        self._set_derivatives()
        ax = self.axes["curve"]
        ends = np.concatenate([times[:-1] + r, times[1:] - r])
        tips = np.concatenate([values[:-1] + r * outgoing[:-1], values[1:] - r * incoming[1:]])
        changed = plot.fit_limits(
            ax, x=np.concatenate([grid, ends]), y=np.concatenate([a["curve"].get_ydata(), tips])
        )
        changed |= self.vel.fit() | self.acc.fit()
        self._draw(full or changed)


def catmull_rom_explorer(
    times: ArrayLike = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0),
    values: ArrayLike = (0.0, 1.8, 0.9, 2.6, 0.6, 1.4),
    key: int = 2,
) -> CatmullRomExplorer:
    """Catmull-Rom with finite-difference tangents; move a key's time; Kochanek-Bartels."""
    return CatmullRomExplorer(times, values, key)


# =========================================================================================
# 04: global methods
# =========================================================================================


def runge_function(x: ArrayLike) -> np.ndarray:
    """Runge's example ``f(x) = 1 / (1 + 25 x^2)`` (the function the keys are taken from)."""
    x = np.asarray(x, dtype=float)
    return 1.0 / (1.0 + 25.0 * x * x)


class PolynomialExplorer(_FigureExplorer):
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
        count_slider = _int_slider("number of keys", self.count, 2, max_count)
        spacing_buttons = widgets.ToggleButtons(
            options=[("equally spaced", "equal"), ("Chebyshev", "chebyshev")],
            value=spacing,
            style={"button_width": "110px"},
        )
        self._control("count", count_slider, self._on_change)
        self._control("spacing", spacing_buttons, self._on_change)
        self._finish(moving, [_row([count_slider, spacing_buttons, self.readout])])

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

    def _build(self) -> list:
        fig = self.figure
        grid = fig.add_gridspec(
            2, 1, height_ratios=[2.0, 1.0], hspace=0.3, left=0.09, right=0.98, top=0.94, bottom=0.1
        )
        ax = plot.style_axes(
            fig.add_subplot(grid[0]), "Polynomial interpolation (Runge)", None, "P(x)"
        )
        vel = plot.style_axes(fig.add_subplot(grid[1], sharex=ax), None, "x (time)", "velocity")
        ax.tick_params(labelbottom=False)
        ax.plot(
            self.grid,
            runge_function(self.grid),
            color="black",
            linewidth=2.4,
            alpha=0.25,
            label="$f(x) = 1/(1+25x^2)$",
        )
        a = self.artists
        a["catmull_rom"] = _empty_line(
            ax, color=COLORS["tangent"], linestyle="--", linewidth=1.2, label="Catmull-Rom (local)"
        )
        a["curve"] = _empty_line(ax, color=COLORS["curve"], label="polynomial (global)")
        a["keys"] = _empty_line(ax, "o", color=COLORS["key"], markersize=5, zorder=6)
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
        self.axes = {"curve": ax, "velocity": vel}
        return [a["catmull_rom"], a["curve"], a["keys"], *self.vel.artists]

    def caption(self) -> str:
        error = float(np.max(np.abs(self.polynomial(self.grid) - runge_function(self.grid))))
        return f"{self.count} keys, degree {self.count - 1}: max |P(x) - f(x)| = {error:.3f}"

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]

    @_callback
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


class BezierExplorer(_ControlPoints, _MouseDrag, _FigureExplorer):
    """A Bezier curve with de Casteljau's construction drawn level by level at a u slider.

    Level 0 is the control polygon (drag its points with the mouse); level r joins the points
    ``(1 - u) P^(r-1)_i + u P^(r-1)_(i+1)``; the last level is the curve point. The last
    segment is tangent to the curve there. Right: the Bernstein weights ``B_{i,n}(u)`` of the
    control points, and the velocity ``dP/du`` (smooth: one polynomial, no keys inside).
    """

    figsize = (7.6, 4.6)

    def __init__(self, points: ArrayLike, u: float = 0.4):
        super().__init__()
        self.points = _planar("points", points).copy()
        self.curve = curves.Bezier(self.points)
        self.u = float(check_parameter("u", u))
        self.grid = np.linspace(0.0, 1.0, SAMPLES)
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        slider = _float_slider("u", self.u, 0.0, 1.0, 0.01)
        self._control("u", slider, self._on_u)
        self._connect_mouse()
        self._finish(moving, [_row([slider, self.readout])])

    def _build(self) -> list:
        fig = self.figure
        degree = self.curve.degree
        grid = fig.add_gridspec(
            2,
            2,
            width_ratios=[1.5, 1.0],
            hspace=0.4,
            wspace=0.22,
            left=0.06,
            right=0.98,
            top=0.93,
            bottom=0.1,
        )
        ax = plot.style_axes(
            fig.add_subplot(grid[:, 0]),
            f"Bezier curve of degree {degree} (drag the control points)",
            "x",
            "y",
        )
        basis = plot.style_axes(
            fig.add_subplot(grid[0, 1]), "Bernstein weights $B_{i,n}(u)$", None, None
        )
        vel = plot.style_axes(
            fig.add_subplot(grid[1, 1], sharex=basis), None, "u", "velocity dP/du"
        )
        a = self.artists
        a["curve"] = _empty_line(ax, color=COLORS["curve"], linewidth=2.0, zorder=3)
        a["levels"] = []
        for k in range(degree):
            color = LEVEL_COLORS[k % len(LEVEL_COLORS)]
            style = {"markersize": 7 if k == 0 else 4.5, "linewidth": 1.3 if k == 0 else 1.0}
            a["levels"].append(
                _empty_line(
                    ax,
                    "o-",
                    color=color,
                    zorder=4 + 0.1 * k,
                    label="control polygon" if k == 0 else f"level {k}",
                    **style,
                )
            )
        a["point"] = _empty_line(ax, "o", color=COLORS["key"], markersize=8, zorder=6, label="P(u)")
        a["label"] = self._caption_text(ax, 0.01, 0.99)
        ax.legend(loc="lower right", fontsize=6.5)
        self._fit_plane(ax)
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
        self.axes = {"curve": ax, "basis": basis, "velocity": vel}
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

    @_callback
    def _on_u(self, change) -> None:
        self.u = float(change["new"])
        self.update()

    def caption(self) -> str:
        point = curves.de_casteljau(self.points, self.u)[-1][0]
        return (
            f"u = {self.u:.2f}: P(u) = ({point[0]:.3f}, {point[1]:.3f})\n"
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


class BSplineExplorer(_ControlPoints, _MouseDrag, _FigureExplorer):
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
        self.points = _planar("points", points).copy()
        self.degree = int(degree)
        self.curve = curves.BSpline(self.points, self.degree)
        self.mode = "uniform"
        self.knot_value = float(self.curve.knots[self.moved_index()]) if self.has_inner() else 0.5
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        rows = self._build_controls()
        self._connect_mouse()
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
        knots[self.moved_index(degree)] = value
        return knots

    # -- building ---------------------------------------------------------------------------
    def _build(self) -> list:
        fig = self.figure
        grid = fig.add_gridspec(
            3,
            2,
            width_ratios=[1.3, 1.0],
            height_ratios=[1.3, 1.0, 1.0],
            hspace=0.45,
            wspace=0.22,
            left=0.06,
            right=0.98,
            top=0.94,
            bottom=0.08,
        )
        ax = plot.style_axes(
            fig.add_subplot(grid[:, 0]), "B-spline (drag the control points)", "x", "y"
        )
        basis = plot.style_axes(
            fig.add_subplot(grid[0, 1]), "basis $N_{i,p}(u)$ and knots", None, None
        )
        vel = plot.style_axes(fig.add_subplot(grid[1, 1], sharex=basis), None, None, "velocity")
        acc = plot.style_axes(fig.add_subplot(grid[2, 1], sharex=basis), None, "u", "acceleration")
        basis.tick_params(labelbottom=False)
        vel.tick_params(labelbottom=False)
        a = self.artists
        count = self.points.shape[0]
        a["polygon"] = _empty_line(
            ax,
            "o-",
            color=COLORS["polygon"],
            linewidth=1.0,
            markersize=7,
            zorder=4,
            label="control points",
        )
        a["curve"] = _empty_line(ax, color=COLORS["curve"], linewidth=2.0, zorder=3, label="curve")
        a["knot_points"] = _empty_line(
            ax, "D", color="black", markersize=4, zorder=5, label="P(knot)"
        )
        ax.legend(loc="lower right", fontsize=6.5)
        a["basis"] = [
            _empty_line(basis, linewidth=1.2, color=plot.basis_color(i, count))
            for i in range(count)
        ]
        a["knot_marks"] = _empty_line(
            basis, "^", color="black", markersize=5, zorder=5, clip_on=False
        )
        a["moved_knot"] = _empty_line(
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
        self.axes = {"curve": ax, "basis": basis, "velocity": vel, "acceleration": acc}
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
        degree = _int_slider("degree p", self.degree, 1, min(5, count - 1))
        mode = widgets.ToggleButtons(
            options=[("clamped uniform", "uniform"), ("move a knot", "moved")],
            value=self.mode,
            style={"button_width": "110px"},
        )
        knot = _float_slider("inner knot", self.knot_value, 0.0, 1.0, 0.01)
        knot.disabled = True
        self._control("degree", degree, self._on_change)
        self._control("mode", mode, self._on_change)
        self._control("knot", knot, self._on_change)
        return [_row([widgets.VBox([degree, mode, knot]), self.readout])]

    # -- state ------------------------------------------------------------------------------
    @_callback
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
            f"<b style='color:{COLORS['key']}'>{_num(k, 2)}</b>" if i == moved else _num(k, 2)
            for i, k in enumerate(knots)
        ]
        values, repeats = np.unique(
            knots[self.degree + 1 : knots.size - self.degree - 1], return_counts=True
        )
        p = self.degree
        joins = ", ".join(
            f"u = {_num(v, 2)}: C{p - m}" if p - m >= 0 else f"u = {_num(v, 2)}: not continuous"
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


class LocalGlobalExplorer(_KeyedCurve, _FigureExplorer):
    """Move one key and see which part of each curve changes: local versus global methods.

    The same keys feed Catmull-Rom and the interpolating polynomial (curves through the keys)
    and a Bezier curve and a cubic B-spline (the keys as control points). Grey dashed: the
    curves before the move; shaded: where the curve changed. Catmull-Rom changes only between
    the keys two before and two after the moved one, the B-spline only where the moved point's
    basis function is non-zero, the polynomial and the Bezier curve everywhere. Below: the
    velocities (dP/dt, or dy/du for the two parametric curves), before and after.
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
        _one_dimensional("values", curve)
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
        self.old = self.evaluate(self.original)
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

    def _build(self) -> list:
        fig = self.figure
        grid = fig.add_gridspec(
            2,
            4,
            height_ratios=[1.6, 1.0],
            hspace=0.38,
            wspace=0.28,
            left=0.06,
            right=0.99,
            top=0.93,
            bottom=0.1,
        )
        a = self.artists
        self.axes = {"curves": [], "velocities": []}
        moving = []
        names = ("catmull-rom", "polynomial", "bezier", "bspline")
        for col, name in enumerate(names):
            ax = plot.style_axes(
                fig.add_subplot(grid[0, col]), self.TITLES[col], None, "P" if col == 0 else None
            )
            parametric = name in ("bezier", "bspline")
            vel = plot.style_axes(
                fig.add_subplot(grid[1, col]),
                None,
                "u" if parametric else "time t",
                "dy/du" if parametric else "dP/dt",
            )
            old = self.old[name]
            ax.plot(old["x"], old["y"], color=COLORS["old"], linestyle="--", linewidth=1.2)
            vel.plot(old["vx"], old["vy"], color=COLORS["old"], linestyle="--", linewidth=1.0)
            band = plot.axes_span(ax)
            line = _empty_line(ax, color=COLORS["curve"], zorder=3)
            if parametric:
                polygon = _empty_line(ax, color=COLORS["polygon"], linewidth=0.7, zorder=2)
                moving.append(polygon)
                a[f"{name}_polygon"] = polygon
            keys = _key_dots(ax, markersize=4.5, zorder=5)
            ring = _ring(ax, markersize=10)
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
            a[f"{name}_keys"], a[f"{name}_ring"], a[f"{name}_label"] = keys, ring, label
            a[f"{name}_velocity"] = panel
            ax.set_xlim(*plot.padded_limits(self.times[0], self.times[-1], 0.04))
            self.axes["curves"].append(ax)
            self.axes["velocities"].append(vel)
            moving += [band, line, keys, ring, *panel.artists]
        return moving

    def _build_controls(self) -> list:
        n = self.times.size
        low, high = self.original.min() - 0.6, self.original.max() + 1.2
        step = 0.01
        key = _dropdown("key", [(f"key {i}", i) for i in range(n)], self.key)
        value = _float_slider("its value", self.values[self.key], low, high, step)
        reset = widgets.Button(description="reset keys", layout=widgets.Layout(width="110px"))
        reset.on_click(self._on_reset)
        self.controls["reset"] = reset
        self._control("key", key, self._on_key)
        self._control("value", value, self._on_value)
        return [_row([key, value, reset]), self.readout]

    @_callback
    def _on_value(self, change) -> None:
        self.values = self._edited("values", change["new"])
        self.update()

    @guarded
    def _on_reset(self, button) -> None:
        self.values = self.original.copy()
        self._show_key()
        self.update()

    def update(self, full: bool = False) -> None:
        """Evaluate the four curves, shade where they changed, redraw."""
        new, a = self.evaluate(self.values), self.artists
        changed = self._fit_reach() if self._reach_key != self.key else False
        scale = 1e-9 * (1.0 + float(np.max(np.abs(self.values))))
        for col, name in enumerate(("catmull-rom", "polynomial", "bezier", "bspline")):
            data, old = new[name], self.old[name]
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
            changed |= plot.fit_limits(ax, y=np.concatenate([data["y"], self.values]), shrink=0)
            changed |= plot.fit_limits(panel.axes, y=data["vy"], shrink=0)
        self.readout.value = (
            f"<div style='font-family:monospace'>key {self.key} moved from "
            f"{_num(self.original[self.key], 2)} to {_num(self.values[self.key], 2)}: "
            + "; ".join(
                f"{title.split(' (')[0]} {self.changes[name].replace('<', '&lt;')}"
                for title, name in zip(self.TITLES, self.changes, strict=True)
            )
            + "</div>"
        )
        self._draw(full or changed)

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
                y=np.concatenate([r["y"] for r in both] + [self.values]),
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


# =========================================================================================
# 01: key frames and avars
# =========================================================================================

DEFAULT_AVARS = {
    # name: (times, values, interpolation); a car drives, jumps, lands, its lights dim
    "x": ((0, 1, 2, 3, 4, 5), (0.0, 1.5, 3.5, 5.5, 7.0, 8.0), "catmull-rom"),
    "y": ((0, 1, 2, 3, 4, 5), (0.0, 0.0, 1.4, 0.2, 0.0, 0.0), "catmull-rom"),
    "angle": ((0, 1, 2, 3, 4, 5), (0.0, 0.0, 12.0, -15.0, 0.0, 0.0), "catmull-rom"),
    "squash": ((0, 1, 2, 3, 4, 5), (1.0, 1.0, 1.08, 0.8, 1.0, 1.0), "catmull-rom"),
    "light": ((0, 1, 2, 3, 4, 5), (0.0, 1.0, 1.0, 0.4, 0.4, 1.0), "linear"),
    "camera": ((0, 1, 2, 3, 4, 5), (2.5, 2.5, 4.0, 5.5, 6.5, 6.5), "catmull-rom"),
}
AVAR_LABELS = {
    "x": "position x (m)",
    "y": "position y (m)",
    "angle": "orientation (deg)",
    "squash": "shape: squash",
    "light": "light (0..1)",
    "camera": "camera x (m)",
}
_INTERPOLATIONS = {"linear": curves.Linear, "catmull-rom": curves.CatmullRom}


def _car_parts():
    """The car's patches in its own frame (origin between the wheels on the ground)."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    return {
        "cone": Polygon(
            [(0.9, 0.5), (2.6, 1.0), (2.6, 0.0)],
            closed=True,
            facecolor="#ffd54f",
            edgecolor="none",
            alpha=0.0,
            zorder=2,
        ),
        "body": Rectangle(
            (-0.95, 0.22),
            1.9,
            0.45,
            facecolor="#c62828",
            edgecolor="#5d1010",
            linewidth=1.0,
            zorder=3,
        ),
        "cabin": Polygon(
            [(-0.55, 0.67), (-0.3, 1.02), (0.35, 1.02), (0.6, 0.67)],
            closed=True,
            facecolor="#90caf9",
            edgecolor="#5d1010",
            linewidth=1.0,
            zorder=3,
        ),
        "rear": Circle((-0.55, 0.2), 0.2, facecolor="#212121", zorder=4),
        "front": Circle((0.55, 0.2), 0.2, facecolor="#212121", zorder=4),
        "lamp": Circle((0.9, 0.5), 0.08, facecolor="#fff59d", edgecolor="#795548", zorder=4),
    }


class AvarsExplorer(_FigureExplorer):
    """A small scene whose state is a snapshot of its avars, each key-framed on a timeline.

    Avars: the car's position x, y, its orientation (degrees), its shape (squash: height
    times s, length divided by s), the light of its lamp, and the camera's x (the dashed
    frame). Each avar is one ``kfanim.curves`` curve through its keys; the timeline shows them
    with their keys and a time cursor. Scrub the time slider (or press play) and the scene
    moves.
    """

    figsize = (7.6, 5.2)

    def __init__(self, avars: dict | None = None, t: float = 1.5, interpolation: str = "keyed"):
        super().__init__()
        check_choice("interpolation", interpolation, ("keyed", "linear", "catmull-rom"))
        spec = DEFAULT_AVARS if avars is None else avars
        missing = [name for name in DEFAULT_AVARS if name not in spec]
        if missing:
            raise ValueError(f"avars must give keys for {list(DEFAULT_AVARS)}; missing {missing}")
        self.keys = {}
        for name in DEFAULT_AVARS:
            times, values, method = spec[name]
            check_choice(f"avars[{name!r}] interpolation", method, tuple(_INTERPOLATIONS))
            curve = curves.Linear(times, values)  # validates the keys
            self.keys[name] = (np.array(curve.times), np.array(curve.values), method)
        self.interpolation = interpolation
        self.curves = self._make_curves()
        self.start = min(float(keys[0][0]) for keys in self.keys.values())
        self.end = max(float(keys[0][-1]) for keys in self.keys.values())
        self.t = float(check_parameter("t", t, self.start, self.end))
        self.fps = 25.0
        self.readout = widgets.HTML()
        with plot.lesson_style():
            moving = self._build()
        self._finish(moving, self._build_controls())

    def _make_curves(self) -> dict:
        made = {}
        for name, (times, values, method) in self.keys.items():
            method = method if self.interpolation == "keyed" else self.interpolation
            made[name] = _INTERPOLATIONS[method](times, values)
        return made

    def snapshot(self, t: float) -> dict:
        """The object state at time t: every avar's value (a float each)."""
        return {name: float(curve(t)) for name, curve in self.curves.items()}

    # -- building ---------------------------------------------------------------------------
    def _build(self) -> list:
        from matplotlib.patches import Rectangle

        fig = self.figure
        grid = fig.add_gridspec(
            4,
            2,
            height_ratios=[2.3, 1.0, 1.0, 1.0],
            hspace=0.55,
            wspace=0.18,
            left=0.07,
            right=0.98,
            top=0.95,
            bottom=0.07,
        )
        scene = fig.add_subplot(grid[0, :])
        plot.style_axes(scene, "scene: the object state is a snapshot of its avars")
        scene.grid(False)
        box = scene.get_position()  # equal scales on x and y without shrinking the axes
        width, height = box.width * fig.get_figwidth(), box.height * fig.get_figheight()
        scene.set_xlim(-1.6, 11.0)
        scene.set_ylim(-0.45, -0.45 + 12.6 * height / width)
        scene.axhline(0.0, color="#6d4c41", linewidth=2.0, zorder=1)
        scene.fill_between([-2, 12], -1, 0, color="#d7ccc8", zorder=0.5)
        a = self.artists
        self.parts = _car_parts()
        for patch in self.parts.values():
            scene.add_patch(patch)
        a.update({f"car_{name}": patch for name, patch in self.parts.items()})
        top = scene.get_ylim()[1]
        a["camera"] = Rectangle(
            (0.0, -0.3),
            6.0,
            top - 0.12 + 0.3,
            fill=False,
            edgecolor="#455a64",
            linestyle="--",
            linewidth=1.2,
            zorder=5,
        )
        scene.add_patch(a["camera"])
        a["clock"] = self._caption_text(scene, 0.01, 0.95, fontsize=8)
        self.axes = {"scene": scene}
        self.timeline = {}
        names = list(DEFAULT_AVARS)
        grid_t = np.linspace(self.start, self.end, SAMPLES)
        self.grid_t = grid_t
        for k, name in enumerate(names):
            row, col = 1 + k // 2, k % 2
            ax = plot.style_axes(fig.add_subplot(grid[row, col]))
            ax.set_ylabel(AVAR_LABELS[name], fontsize=7)
            times, values, _ = self.keys[name]
            ax.plot(times, values, "o", color=COLORS["key"], markersize=4, zorder=5)
            line = _empty_line(ax, color=COLORS["curve"], linewidth=1.3)
            cursor = ax.axvline(self.t, color=COLORS["cursor"], linewidth=1.0)
            dot = _empty_line(ax, "o", color=COLORS["segment"], markersize=5, zorder=6)
            ax.set_xlim(*plot.padded_limits(self.start, self.end, 0.02))
            if row < 3:
                ax.tick_params(labelbottom=False)
            else:
                ax.set_xlabel("time t (s)", fontsize=7)
            self.timeline[name] = {"axes": ax, "curve": line, "cursor": cursor, "dot": dot}
            self.axes[name] = ax
            a[f"{name}_curve"], a[f"{name}_cursor"], a[f"{name}_dot"] = line, cursor, dot
        moving = [*self.parts.values(), a["camera"]]
        for entry in self.timeline.values():
            moving += [entry["curve"], entry["cursor"], entry["dot"]]
        self._draw_curves()
        return moving

    def _draw_curves(self) -> bool:
        changed = False
        for name, entry in self.timeline.items():
            y = self.curves[name](self.grid_t)
            entry["curve"].set_data(self.grid_t, y)
            changed |= plot.fit_limits(
                entry["axes"], y=np.append(y, self.keys[name][1]), margin=0.18
            )
        return changed

    def _build_controls(self) -> list:
        step = 1.0 / self.fps
        time = _float_slider("time t (s)", self.t, self.start, self.end, step, width="420px")
        frames = int(round((self.end - self.start) * self.fps))
        play = widgets.Play(
            value=int(round((self.t - self.start) * self.fps)),
            min=0,
            max=frames,
            step=1,
            interval=int(1000 / self.fps),
            description="play",
        )
        method = _dropdown(
            "interpolate",
            [("as keyed", "keyed"), ("all linear", "linear"), ("all Catmull-Rom", "catmull-rom")],
            self.interpolation,
            width="260px",
        )
        method.style = {"description_width": "75px"}
        self._control("t", time, self._on_time)
        self._control("play", play, self._on_play)
        self._control("interpolation", method, self._on_interpolation)
        return [_row([play, time, method]), self.readout]

    # -- callbacks --------------------------------------------------------------------------
    @_callback
    def _on_time(self, change) -> None:
        self.t = float(change["new"])
        self.update()

    @_callback
    def _on_play(self, change) -> None:
        self.controls["t"].value = self.start + int(change["new"]) / self.fps

    @_callback
    def _on_interpolation(self, change) -> None:
        self.interpolation = str(change["new"])
        self.curves = self._make_curves()
        full = self._draw_curves()
        self.update(full=full)

    # -- drawing ----------------------------------------------------------------------------
    def car_transform(self, state: dict):
        """Car frame -> scene: squash (length / s, height * s), rotate, translate to (x, y)."""
        from matplotlib.transforms import Affine2D

        squash = max(state["squash"], 1e-3)
        return (
            Affine2D()
            .scale(1.0 / squash, squash)
            .rotate_deg(state["angle"])
            .translate(state["x"], state["y"])
        )

    def update(self, full: bool = False) -> None:
        """Place the car, its light and the camera frame at time t; move the cursors."""
        t, a = self.t, self.artists
        state = self.snapshot(t)
        transform = self.car_transform(state) + self.axes["scene"].transData
        for patch in self.parts.values():
            patch.set_transform(transform)
        light = min(max(state["light"], 0.0), 1.0)
        self.parts["cone"].set_alpha(0.65 * light)
        self.parts["lamp"].set_facecolor((1.0, 0.96 - 0.3 * (1 - light), 0.6 * light + 0.2))
        a["camera"].set_x(state["camera"] - 3.0)
        for name, entry in self.timeline.items():
            entry["cursor"].set_xdata([t, t])
            entry["dot"].set_data([t], [state[name]])
        self.readout.value = self._state_html(t, state)
        self._draw(full)

    def captions(self) -> list:
        return [(self.artists["clock"], f"t = {self.t:.2f} s")]

    def _state_html(self, t: float, state: dict) -> str:
        units = {"x": " m", "y": " m", "angle": "&deg;", "squash": "", "light": "", "camera": " m"}
        cells = "".join(
            f"<td style='padding:0 8px'><b>{html.escape(name)}</b> = {_num(value, 2)}"
            f"{units[name]}</td>"
            for name, value in state.items()
        )
        return (
            "<div style='font-family:monospace;font-size:12px'>state at t = "
            f"{_num(t, 2)} s: <table style='display:inline-table'><tr>{cells}</tr></table>"
            "</div>"
        )


def avars_explorer(
    t: float = 1.5, interpolation: str = "keyed", avars: dict | None = None
) -> AvarsExplorer:
    """A small scene whose avars (position, orientation, shape, light, camera) are key-framed
    and shown on a timeline; a time slider scrubs and the scene moves."""
    return AvarsExplorer(avars, t, interpolation)
