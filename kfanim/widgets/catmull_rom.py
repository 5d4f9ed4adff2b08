"""Lesson 03, Catmull-Rom and Kochanek-Bartels: tangents from the neighbouring keys (the
quadratic through three keys, and the slide's finite difference for comparison), uniform or
non-uniform key times, tension, continuity and bias.
"""

from __future__ import annotations

import html

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from ..plot import COLORS
from ._base import guarded
from ._check import CheckResult, _call, _fmt, _name, register_solution
from ._drag import MouseDrag
from ._figure import SAMPLES, callback, empty_line, key_dots, one_dimensional, ring
from ._keys import KeyedExplorer, derivative_panels
from ._layout import Grid, Panel, arrange, dropdown, factor, float_slider, num, place

__all__ = ["CatmullRomExplorer", "catmull_rom_explorer", "check_catmull_rom_tangent"]


class CatmullRomExplorer(KeyedExplorer):
    """Catmull-Rom tangents on uniform or non-uniform times, and Kochanek-Bartels.

    Arrows: the outgoing tangent after each key and the incoming one before it (equal, so one
    straight line, unless continuity != 0): the derivative at the key of the quadratic through
    it and its two neighbours. Thin dashed: the chord ``P_{i-1} P_{i+1}``, whose slope is the
    slide's finite-difference tangent; dashed orange (non-uniform times only): the curve with
    those finite-difference tangents. A slider (or the mouse) moves one key's time; sliders set
    tension, continuity and bias for all keys. Below: velocity (continuous: C1) and
    acceleration (jumps at the keys: not C2).
    """

    figsize = (7.4, 5.0)
    _key_fields = (("time", "times"),)
    _shown_attributes = (("tension", "tension"), ("continuity", "continuity"), ("bias", "bias"))

    def __init__(self, times, values, key: int = 2):
        super().__init__()
        curve = curves.CatmullRom(times, values)
        one_dimensional("values", curve)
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
        self._mouse = MouseDrag(self, self._handles, self._dragged, self._picked)
        self._finish(moving, rows)

    GRID = Grid(
        3, 1, heights=(2.0, 0.9, 0.9), hspace=0.35, left=0.08, right=0.98, top=0.9, bottom=0.08
    )
    PANELS = {
        "curve": Panel(0, "Catmull-Rom / Kochanek-Bartels", ylabel="P(t)", xticklabels=False),
        **derivative_panels(1, 2),
    }

    def _build(self) -> list:
        self.axes = place(self.figure, self.GRID, self.PANELS)
        self._derivative_axes(self.axes["velocity"], self.axes["acceleration"])
        ax = self.axes["curve"]
        a = self.artists
        n = self.times.size
        a["uniform"] = empty_line(
            ax,
            color=COLORS["reference"],
            linestyle=":",
            linewidth=1.4,
            label="uniform times",
        )
        a["reference"] = empty_line(
            ax,
            color=COLORS["reference"],
            linestyle="--",
            linewidth=1.2,
            label="Catmull-Rom ($\\tau$=c=b=0)",
        )
        a["slide"] = empty_line(
            ax,
            color=COLORS["segment"],
            linestyle="--",
            linewidth=1.2,
            label="slide's tangents",
        )
        a["chords"] = empty_line(
            ax,
            color=COLORS["tangent"],
            linestyle="--",
            linewidth=0.7,
            alpha=0.7,
            label="chord $P_{i-1}P_{i+1}$",
        )
        a["curve"] = empty_line(ax, color=COLORS["curve"], zorder=3, label="curve")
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
        a["keys"] = key_dots(ax)
        a["selected"] = ring(ax)
        a["label"] = self._caption_text(ax)
        self.figure.legend(
            handles=[a["curve"], a["chords"], a["slide"], a["reference"], a["uniform"]],
            loc="upper right",
            bbox_to_anchor=(0.985, 0.995),
            ncols=5,
            fontsize=6.5,
            frameon=False,
        )
        for panel in (self.vel, self.acc):
            panel.cursor.set_visible(False)
        return [
            a["uniform"],
            a["reference"],
            a["slide"],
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
        key = dropdown("key", [(f"key {i}", i) for i in range(1, n - 1)], self.key)
        time = float_slider("its time", self.times[self.key], t0, t1, 0.01)
        uniform = widgets.Button(description="uniform times", layout=widgets.Layout(width="130px"))
        uniform.on_click(self._on_uniform)
        self.controls["uniform"] = uniform
        tension = float_slider("tension", 0.0, -1.0, 1.0, 0.05)
        continuity = float_slider("continuity", 0.0, -1.0, 1.0, 0.05)
        bias = float_slider("bias", 0.0, -1.0, 1.0, 0.05)
        self._control("key", key, self._on_key)
        self._control("time", time, self._on_time)
        for name, slider in (("tension", tension), ("continuity", continuity), ("bias", bias)):
            self._control(name, slider, self._on_tcb)
        hint = widgets.HTML(
            "<i style='color:#666'>drag the keys with the mouse (time and value)</i>"
        )
        return arrange([([key, uniform], time, hint), (tension, continuity, bias)], self.readout)

    # -- state ------------------------------------------------------------------------------
    _state = ("times", "values", "tension", "continuity", "bias")

    def _curve_for(self, times, values, tension, continuity, bias):
        return curves.KochanekBartels(times, values, tension, continuity, bias)

    @callback
    def _on_time(self, change) -> None:
        self._move_key(self.key, float(change["new"]), float(self.values[self.key]))

    @guarded
    def _on_uniform(self, button) -> None:
        self._apply(times=self.uniform_times.copy())
        self._show_key()

    @callback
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
        before, after = times[k] - times[k - 1], times[k + 1] - times[k]
        slope_before = (values[k] - values[k - 1]) / before
        slope_after = (values[k + 1] - values[k]) / after
        quadratic = curves.catmull_rom_tangents(times, values)[k]
        slide = curves.catmull_rom_tangents(times, values, tangents="finite-difference")[k]
        text = (
            f"key {k} at t = {num(times[k], 2)}:  $m_{{{k}}}$ = (h{k}·v{k - 1} + h{k - 1}·v{k})"
            f" / (h{k - 1} + h{k}) = {num(quadratic)}\n"
            f"h{k - 1} = {num(before, 2)}, h{k} = {num(after, 2)}, v{k - 1} = {num(slope_before)}, "
            f"v{k} = {num(slope_after)};  slide: ({num(values[k + 1], 2)} - "
            f"{factor(values[k - 1], 2)}) / ({num(times[k + 1], 2)} - "
            f"{factor(times[k - 1], 2)}) = {num(slide)}"
        )
        if not self.tension == self.continuity == self.bias == 0.0:
            text += (
                f"\nKochanek-Bartels tangents: in {num(curve.incoming_tangents[k])},"
                f" out {num(curve.outgoing_tangents[k])}"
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
        a["slide"].set_visible(not uniform)  # on uniform times it is the curve itself
        if not uniform:
            a["uniform"].set_data(grid, curves.CatmullRom(self.uniform_times, values)(grid))
            slide = curves.CatmullRom(times, values, tangents="finite-difference")
            a["slide"].set_data(grid, slide(grid))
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
        text = text.replace(f"$m_{{{self.key}}}$", f"m<sub>{self.key}</sub>")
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
    """Catmull-Rom (and the slide's finite-difference tangents); move a key's time; KB."""
    return CatmullRomExplorer(times, values, key)


# -- the exercise: the Catmull-Rom tangent on non-uniform keys --------------------------------
#: (t_prev, t, t_next, p_prev, p, p_next): uneven steps first, then uniform ones, then points
_TANGENT_CASES = (
    (1.0, 2.6, 3.0, 1.8, 0.9, 2.6),
    (0.0, 0.5, 2.5, 1.0, 3.0, 2.0),
    (-1.0, 1.5, 2.0, 2.0, 0.5, -1.5),
    (2.0, 2.5, 3.0, 0.4, 1.9, 1.1),
    (0.0, 0.3, 1.5, np.array([0.0, 0.0]), np.array([1.0, 2.0]), np.array([3.0, 1.0])),
)


def _case_text(case) -> str:
    times = ", ".join(f"{x:g}" for x in case[:3])
    points = ", ".join(_fmt(x) if np.ndim(x) else f"{x:g}" for x in case[3:])
    return f"times ({times}), values ({points})"


def _tangent_candidates(t_prev, t, t_next, p_prev, p, p_next) -> dict:
    """The right tangent and the typical wrong ones, by name."""
    p_prev, p, p_next = (np.asarray(x, dtype=float) for x in (p_prev, p, p_next))
    h_prev, h_next = t - t_prev, t_next - t
    v_prev, v_next = (p - p_prev) / h_prev, (p_next - p) / h_next
    right = (h_next * v_prev + h_prev * v_next) / (h_prev + h_next)
    return {
        "right": right,
        "finite-difference": (p_next - p_prev) / (t_next - t_prev),
        "mean": (v_prev + v_next) / 2,
        "undivided": h_next * v_prev + h_prev * v_next,
        "per-u after": h_next * right,
        "per-u before": h_prev * right,
    }


_TANGENT_MISTAKES = {
    "finite-difference": (
        "that is the slide's finite-difference formula (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1}), "
        "right on uniform times only. It is also what you get with the chord weights swapped "
        "(h_{i-1} with v_{i-1}: h_{i-1} v_{i-1} + h_i v_i = P_{i+1} - P_{i-1}). Weight each chord "
        "slope by the other step (v_{i-1} by h_i): (h_i v_{i-1} + h_{i-1} v_i) / (h_{i-1} + h_i)"
    ),
    "mean": (
        "that is the plain mean (v_{i-1} + v_i) / 2 of the chord slopes, right on uniform times "
        "only: weight v_{i-1} by h_i and v_i by h_{i-1}, then divide by h_{i-1} + h_i"
    ),
    "undivided": (
        "the weights are right, but you forgot to divide by h_{i-1} + h_i (dividing makes the two "
        "weights h_i / (h_{i-1} + h_i) and h_{i-1} / (h_{i-1} + h_i) add up to 1)"
    ),
    "per-u after": (
        "that is h_i times the tangent: a per-u tangent dP/du of the segment after the key. "
        "Return dP/dt (the Hermite curve multiplies by h itself)"
    ),
    "per-u before": (
        "that is h_{i-1} times the tangent: a per-u tangent dP/du of the segment before the "
        "key. Return dP/dt (the Hermite curve multiplies by h itself)"
    ),
}


def check_catmull_rom_tangent(fn) -> CheckResult:
    """Check the exercise of lesson 03: ``fn(t_prev, t, t_next, p_prev, p, p_next)`` returns
    the Catmull-Rom tangent dP/dt at the middle key,
    ``(h_i v_{i-1} + h_{i-1} v_i) / (h_{i-1} + h_i)``.

    Runs it on uneven and uniform key times and on 2D points, and names the typical mistakes:
    the slide's finite-difference formula (the same as the chord weights swapped), the plain
    mean of the chord slopes, the sum not divided by ``h_{i-1} + h_i``, a per-u tangent (times
    h). Never raises: the student's errors are reported in the result.
    """
    result = CheckResult(f"Exercise, {_name(fn)}(t_prev, t, t_next, p_prev, p, p_next)")
    got = []
    for case in _TANGENT_CASES:
        label = f"{_name(fn)} on {_case_text(case)}"
        ran, value = _call(result, label, fn, *(np.copy(x) if np.ndim(x) else x for x in case))
        if not ran:
            return result
        if value is None:
            return result.fail("it returns None: return the tangent (a number, or an array for "
                               "points)")  # fmt: skip
        try:
            value = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return result.fail(f"{label} returns a {type(value).__name__}, not a number")
        expected = _tangent_candidates(*case)["right"]
        if value.shape != expected.shape:
            return result.fail(
                f"{label} returns shape {value.shape}; expected {expected.shape} (for points, "
                f"the tangent is a vector like the points: use numpy arithmetic on them)"
            )
        got.append(value)
    candidates = [_tangent_candidates(*case) for case in _TANGENT_CASES]
    matches = {
        name: all(np.allclose(g, c[name], atol=1e-9) for g, c in zip(got, candidates, strict=True))
        for name in candidates[0]
    }
    if matches["right"]:
        result.ok("uneven key times: the derivative at t of the quadratic through the three keys")
        result.ok("uniform key times: (P_{i+1} - P_{i-1}) / (2h), the slide's formula there")
        return result.ok("2D points: the same formula for each coordinate")
    for name, message in _TANGENT_MISTAKES.items():
        if matches[name]:
            return result.fail(message)
    for case, value, candidate in zip(_TANGENT_CASES, got, candidates, strict=True):
        if not np.allclose(value, candidate["right"], atol=1e-9):
            result.fail(
                f"on {_case_text(case)} the tangent is {_fmt(candidate['right'])}; yours is "
                f"{_fmt(value)}"
            )
            break
    return result.hint(
        "with h_{i-1} = t - t_prev, h_i = t_next - t and the chord slopes v_{i-1} = (p - p_prev) "
        "/ h_{i-1}, v_i = (p_next - p) / h_i, the tangent is (h_i v_{i-1} + h_{i-1} v_i) / "
        "(h_{i-1} + h_i)"
    )


register_solution(
    "catmull_rom_tangent",
    '''
def catmull_rom_tangent(t_prev, t, t_next, p_prev, p, p_next):
    """dP/dt at the middle key: the derivative at t of the quadratic through the three keys."""
    h_prev, h_next = t - t_prev, t_next - t  # h_{i-1}, h_i
    v_prev = (np.asarray(p) - p_prev) / h_prev  # chord slope before the key, v_{i-1}
    v_next = (np.asarray(p_next) - p) / h_next  # chord slope after it, v_i
    # each slope weighted by the length of the *other* step: the nearer neighbour counts more
    return (h_next * v_prev + h_prev * v_next) / (h_prev + h_next)
''',
)
