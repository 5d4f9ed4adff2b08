"""Lesson 02, Hermite interpolation: keys and tangents by slider and by mouse, the basis
functions H0..H3, their weighted sum and the matrix form.
"""

from __future__ import annotations

import html
import itertools
from collections.abc import Callable

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from .._validate import check_parameter
from ..plot import BASIS_COLORS, COLORS
from ._check import CheckResult, _call, _fmt, _name, register_solution
from ._drag import MouseDrag
from ._figure import SAMPLES, callback, empty_line, key_dots, one_dimensional, ring, span_range
from ._keys import KeyedExplorer, derivative_panels
from ._layout import (
    Grid,
    Panel,
    arrange,
    dropdown,
    float_slider,
    int_slider,
    num,
    place,
    signed_sum,
)

__all__ = ["HermiteExplorer", "hermite_explorer", "check_hermite_basis"]


_TERM_LABELS = ("$P_0H_0$", "$hm_0H_1$", "$hm_1H_2$", "$P_1H_3$", "$P(u)$")


class HermiteExplorer(KeyedExplorer):
    """Cubic Hermite interpolation: keys and tangents by slider and by mouse.

    Top left the curve with its keys (red) and tangent handles (green, at the ends of each
    tangent line); drag either with the mouse. Right: the basis functions H0..H3 at the chosen
    u and the weighted sum ``P(u) = P0 H0 + h m0 H1 + h m1 H2 + P1 H3`` as a waterfall of
    bars (h = segment length, m = dP/dt: the slide's P'(u) is h m). Below: velocity
    (continuous at the keys: C1) and acceleration (jumps: not C2). The matrix form
    ``[u^3, u^2, u, 1] @ M @ G`` is shown as numbers next to the controls.
    """

    figsize = (7.8, 5.2)
    _key_fields = (("value", "values"), ("tangent", "tangents"))
    _shown_attributes = (("scale", "scale"), ("segment", "segment"), ("u", "u"))

    def __init__(
        self, times, values, tangents, segment: int = 1, u: float = 0.4, tangent_scale: float = 1.0
    ):
        super().__init__()
        curve = curves.Hermite(times, values, tangents)
        one_dimensional("values", curve)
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
        self._mouse = MouseDrag(self, self._handles, self._dragged, self._picked)
        self._finish(moving, rows)

    # -- building ---------------------------------------------------------------------------
    GRID = Grid(
        3,
        2,
        heights=(2.0, 0.9, 0.9),
        widths=(1.55, 1.0),
        hspace=0.62,  # the basis panel's x label "u" clear of the title below it
        wspace=0.28,
        left=0.07,
        right=0.98,
        top=0.94,
        bottom=0.08,
    )
    PANELS = {
        "curve": Panel((0, 0), "Hermite curve (drag keys and tangent handles)", ylabel="P(t)"),
        **derivative_panels((1, 0), (2, 0)),
        "basis": Panel((0, 1), "basis $H_i(u)$", "u"),
        "bars": Panel((slice(1, None), 1), "weighted sum at u"),
    }

    def _build(self) -> list:
        self.axes = place(self.figure, self.GRID, self.PANELS)
        self._derivative_axes(self.axes["velocity"], self.axes["acceleration"])
        ax, a = self.axes["curve"], self.artists
        a["span"] = plot.axes_span(ax)
        a["curve"] = empty_line(ax, color=COLORS["curve"], zorder=3)
        a["segment"] = empty_line(
            ax, color=COLORS["segment"], linewidth=3.5, alpha=0.55, zorder=3.5
        )
        a["tangent_lines"] = empty_line(ax, color=COLORS["tangent"], linewidth=1.2, zorder=4)
        a["handles"] = empty_line(ax, "s", color=COLORS["handle"], markersize=6, zorder=5)
        a["keys"] = key_dots(ax)
        a["selected"] = ring(ax)
        a["point"] = empty_line(ax, "o", color=COLORS["segment"], markersize=7, zorder=7)
        a["label"] = self._caption_text(ax)
        self._build_basis()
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

    def _build_basis(self) -> None:
        """The basis functions (fixed), the u cursor, the four dots and the bars of the sum."""
        a, basis_ax, bars = self.artists, self.axes["basis"], self.axes["bars"]
        # the basis functions do not move; the cursor and the four dots do
        u = np.linspace(0.0, 1.0, 201)
        basis = curves.hermite_basis(u)
        for k in range(4):
            basis_ax.plot(u, basis[:, k], color=BASIS_COLORS[k], label=f"$H_{k}$")
        # outside, right of the panel: inside it covers H0..H3 wherever it goes
        basis_ax.legend(
            loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, handlelength=1.2
        )
        basis_ax.set_xlim(-0.03, 1.03)
        basis_ax.set_ylim(-0.2, 1.1)  # min H2 = -4/27; no tick at the corner by x's 0.00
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

    def _build_controls(self) -> list:
        n = self.times.size
        low, high, step = span_range(self.values.min(), self.values.max())
        steep = float(np.max(np.abs(np.diff(self.values) / np.diff(self.times))))
        limit = float(np.ceil(3.0 * max(1.0, steep, np.abs(self.tangents).max())))
        key = dropdown("key", [(f"key {i}", i) for i in range(n)], self.key)
        value = float_slider("value P", self.values[self.key], low, high, step)
        tangent = float_slider("tangent m", self.tangents[self.key], -limit, limit, 0.01)
        scale = float_slider("tangent scale", self.scale, 0.0, 3.0, 0.05)
        segment = int_slider("segment i", self.segment, 0, n - 2)
        u = float_slider("u", self.u, 0.0, 1.0, 0.01)
        self._control("key", key, self._on_key)
        self._control("value", value, self._on_value)
        self._control("tangent", tangent, self._on_tangent)
        self._control("scale", scale, self._on_scale)
        self._control("segment", segment, self._on_segment)
        self._control("u", u, self._on_u)
        return arrange([(key, value, tangent, scale), (segment, u), self.matrix])

    # -- state changes ----------------------------------------------------------------------
    _state = ("times", "values", "tangents", "scale")

    def _curve_for(self, times, values, tangents, scale):
        return curves.Hermite(times, values, scale * tangents)

    @callback
    def _on_value(self, change) -> None:
        self._apply(values=self._edited("values", change["new"]))

    @callback
    def _on_tangent(self, change) -> None:
        self._apply(tangents=self._edited("tangents", change["new"]))

    @callback
    def _on_scale(self, change) -> None:
        self._apply(scale=float(change["new"]))

    @callback
    def _on_segment(self, change) -> None:
        self.segment = int(change["new"])
        self.update()

    @callback
    def _on_u(self, change) -> None:
        self.u = float(change["new"])
        self.update()

    # -- mouse ------------------------------------------------------------------------------
    def handle_points(self) -> np.ndarray:
        """Tangent handles: key ± reach * (1, m), right ones first, shape (2n, 2)."""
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
        """``[P_i, h m_i, h m_{i+1}, P_{i+1}]`` of the chosen segment (the order of H0..H3):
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
            f"segment {i}: t = {num(t, 2)} in [{num(times[i], 2)}, {num(times[i + 1], 2)}], "
            f"u = {num(u, 2)}, P = {num(self.curve(t))}"
        )

    def captions(self) -> list:
        terms = curves.hermite_basis(self.u) * self.segment_geometry()
        heights = np.append(terms, terms.sum())
        bars = [
            (text, num(height, 2))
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

        names = ["P<sub>0</sub>", "hm<sub>0</sub>", "P<sub>1</sub>", "hm<sub>1</sub>"]
        terms = curves.hermite_basis(u) * self.segment_geometry()
        sums = signed_sum(terms)
        left = table([[num(x) for x in row]])
        middle = table([[f"{int(x):d}" for x in r] for r in matrix])
        right = table([[f"{name} = {num(x)}"] for name, x in zip(names, column, strict=True)])
        return (
            "<div style='font-family:monospace;font-size:11px'>"
            f"<b>{html.escape(self.caption())}</b><br>"
            f"P<sub>0</sub>H<sub>0</sub> + hm<sub>0</sub>H<sub>1</sub> + "
            f"hm<sub>1</sub>H<sub>2</sub> + P<sub>1</sub>H<sub>3</sub> = {sums} = "
            f"{num(terms.sum())}<br>"
            "<b>matrix form</b> [u<sup>3</sup> u<sup>2</sup> u 1] &middot; M &middot; G<br>"
            f"<div style='display:flex;align-items:center'>{left}{middle}{right}</div>"
            f"= {num(product)} &nbsp; (curve: P(t) = {num(value)})<br>"
            "<span style='color:#666'>h = t<sub>i+1</sub> &minus; t<sub>i</sub>; "
            "m = dP/dt at a key; h m = dP/du</span></div>"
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


# -- the exercise: write the Hermite basis -----------------------------------------------------
_WEIGHS = ("P_i", "h_i m_i", "h_i m_(i+1)", "P_(i+1)")  # what H0, H1, H2, H3 weigh


def check_hermite_basis(fn: Callable) -> CheckResult:
    """Check the exercise of lesson 02: ``fn(u)`` returns the lesson's ``[H0, H1, H2, H3](u)``,
    shape ``u.shape + (4,)`` like ``kf.hermite_basis``.

    Runs it on one u and on an array of u in [0, 1], compares with ``kf.hermite_basis`` and
    names the typical mistakes: the weights in the matrix form's order (H2 and H3 swapped, the
    slide's mix-up) or tangent weights swapped with value weights, a sign error in a tangent
    weight, value weights H0 + H3 that do not sum to 1, no array support.
    """
    name = _name(fn)
    result = CheckResult(f"Exercise, {name}(u)")
    ran, got = _call(result, f"{name}(0.3)", fn, 0.3)
    if not ran:
        return result
    one = _weights(result, got, (4,), f"{name}(0.3)")
    if one is None or not _compare(result, one, np.array(0.3), "u = 0.3"):
        return result
    result.ok(f"one u: {name}(0.3) = {_fmt(one)}, the lesson's [H0, H1, H2, H3]")
    u = np.linspace(0.0, 1.0, 21)
    try:
        got = fn(u.copy())
    except Exception as exc:  # noqa: BLE001 - a check reports the student's error, never raises
        return result.fail(
            f"{name}(u) works for one u but raised {type(exc).__name__} for an array of 21 u: "
            f"{exc}. Write it with numpy operations that work on a whole array (u**3, "
            f"np.stack([...], axis=-1)), without math.*, float(u) or an if on u"
        )
    many = _weights(result, got, (21, 4), f"{name}(u) for an array of 21 u")
    if many is None or not _compare(result, many, u, "u in [0, 1]"):
        return result
    result.ok("an array of 21 u in [0, 1]: shape (21, 4), equal to kf.hermite_basis(u)")
    return result


def _weights(result: CheckResult, got, shape: tuple, call: str) -> np.ndarray | None:
    """The student's weights as a float array of ``shape``, or None with the problem noted."""
    if got is None:
        result.fail(f"{call} returned None: return the four weights")
        return None
    try:
        array = np.asarray(got, dtype=float)
    except (TypeError, ValueError, OverflowError):
        result.fail(f"{call} returned {type(got).__name__}, not an array of numbers")
        return None
    if array.shape == shape[::-1] and len(shape) == 2:
        result.fail(
            f"{call} has shape {array.shape}, the weights along the first axis; like "
            f"kf.hermite_basis, put them last, shape u.shape + (4,) = {shape}: "
            f"np.stack([h0, h1, h2, h3], axis=-1)"
        )
        return None
    if array.shape != shape:
        hint = " (one u gave 4 weights: is it vectorized?)" if len(shape) == 2 else ""
        result.fail(f"{call} has shape {array.shape}; expected {shape}{hint}")
        return None
    if not np.isfinite(array).all():
        result.fail(f"{call} contains NaN or infinity")
        return None
    return array


def _compare(result: CheckResult, got: np.ndarray, u: np.ndarray, where: str) -> bool:
    """True when got equals the lesson's basis at u; otherwise note the mistake that explains
    the difference."""
    want = curves.hermite_basis(u)
    if _close(got, want):
        return True
    for order in itertools.permutations(range(4)):
        if order != (0, 1, 2, 3) and _close(got, want[..., order]):
            result.fail(_order_message(order, where))
            return False
    for flipped in ((1,), (2,), (1, 2)):
        signs = np.ones(4)
        signs[list(flipped)] = -1.0
        if _close(got * signs, want):
            names = " and ".join(f"H{k}" for k in flipped)
            result.fail(
                f"at {where}: sign error in the tangent weight {names}: yours is -{names}. "
                f"H1 = u^3 - 2u^2 + u >= 0 and H2 = u^3 - u^2 <= 0 on [0, 1] "
                f"(dH1/du(0) = 1, dH2/du(1) = 1)"
            )
            return False
    flat_u, flat_got, flat_want = u.reshape(-1), got.reshape(-1, 4), want.reshape(-1, 4)
    values = flat_got[:, 0] + flat_got[:, 3]
    if not _close(values, 1.0):
        j = int(np.argmax(np.abs(values - 1.0)))
        result.fail(
            f"at {where}: the value weights must sum to 1, H0 + H3 = 1 for every u (equal "
            f"values with zero tangents give a constant curve); at u = {flat_u[j]:g} yours "
            f"sum to {values[j]:.3f}"
        )
    for k in range(4):
        error = np.abs(flat_got[:, k] - flat_want[:, k])
        if not _close(flat_got[:, k], flat_want[:, k]):
            j = int(np.argmax(error))
            result.fail(
                f"at {where}: H{k} (the weight of {_WEIGHS[k]}) is off: at u = {flat_u[j]:g} "
                f"yours is {flat_got[j, k]:.4g}, the lesson's {flat_want[j, k]:.4g}"
            )
    return False


def _close(got, want) -> bool:
    return bool(np.allclose(got, want, rtol=1e-9, atol=1e-9))


def _order_message(order: tuple, where: str) -> str:
    yours = ", ".join(f"H{k}" for k in order)
    if order == (0, 1, 3, 2):
        return (
            f"at {where}: H2 and H3 are swapped: you return [{yours}], the order of the matrix "
            f"form's G = [P_i, h_i m_i, P_(i+1), h_i m_(i+1)] (the slide's column mix-up); the "
            f"lesson's weighted sum P_i H0 + h_i m_i H1 + h_i m_(i+1) H2 + P_(i+1) H3 takes "
            f"[H0, H1, H2, H3]"
        )
    if {order[0], order[3]} & {1, 2}:
        return (
            f"at {where}: tangent weights swapped with value weights: you return [{yours}]. "
            f"H0 and H3 weigh the values P_i, P_(i+1) (1 at one end, 0 at the other), H1 and "
            f"H2 the tangents h_i m_i, h_i m_(i+1) (0 at both ends); return [H0, H1, H2, H3]"
        )
    return f"at {where}: the right weights in the wrong order [{yours}]; return [H0, H1, H2, H3]"


register_solution(
    "hermite_basis",
    '''
def hermite_basis(u):
    """[H0, H1, H2, H3](u): the weights of P_i, h_i m_i, h_i m_(i+1), P_(i+1)."""
    u = np.asarray(u, dtype=float)
    h0 = 2 * u**3 - 3 * u**2 + 1
    h1 = u**3 - 2 * u**2 + u
    h2 = u**3 - u**2
    h3 = -2 * u**3 + 3 * u**2
    return np.stack([h0, h1, h2, h3], axis=-1)  # weights last: shape u.shape + (4,)
''',
)
