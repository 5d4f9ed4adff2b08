"""Lesson 05, timing: the path and the speed along it are two things.

An object moves along one fixed path (a Catmull-Rom curve through a few points). *When* it is
where is a second curve: the share of the path covered at each time, through keys that the
student drags. The path's own parameter, constant speed and the student's timing move three
objects along the same path; the spacing dots show where one of them is at every frame, and
the speed panel shows how fast each one goes.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import curves, plot
from ..plot import COLORS
from ..timing import ArcLength, PathTiming
from ._check import CheckResult, _call, register_solution
from ._drag import MouseDrag
from ._figure import SAMPLES, callback, empty_line, key_dots, planar, ring
from ._keys import KeyedExplorer
from ._layout import Grid, Panel, arrange, dropdown, float_slider, num, place, toggle_buttons

__all__ = [
    "TimingExplorer",
    "timing_explorer",
    "TIMING_RULES",
    "SPACING_FPS",
    "check_arc_length_table",
    "check_parameter_at_length",
]

#: The tangent rules offered for the distance-time curve: (label, CatmullRom's ``tangents``).
TIMING_RULES = (("monotone", "monotone"), ("Catmull-Rom", "quadratic"))
SPACING_FPS = 8  # frames per second of the spacing dots (every dot one frame)
MOTIONS = ("your timing", "constant speed", "path parameter")
_MOTION_COLORS = {
    "your timing": COLORS["curve"],
    "constant speed": COLORS["reference"],
    "path parameter": COLORS["segment"],
}


class TimingExplorer(KeyedExplorer):
    """One path, three timings: the path's own parameter, constant speed, and the student's
    distance-time curve (keys dragged with the mouse, or set with the sliders).

    ``self.times`` and ``self.values`` are the keys of the distance curve: times in seconds
    and the share of the path's length covered (0 at its start, 1 at its end).
    ``self.motion`` is the ``kfanim.timing.PathTiming`` they give.
    """

    figsize = (7.6, 5.6)
    _key_fields = (("time", "times"), ("value", "values"))
    _shown_attributes = (("rule", "rule"), ("t", "t"), ("spacing", "spacing"))
    _state = ("times", "values", "rule")

    def __init__(self, points, times, shares, t: float, rule: str = "monotone"):
        super().__init__()
        points = planar("points", points)
        if len(points) < 2:
            raise ValueError(f"points needs at least 2 points for a path; got {len(points)}")
        self.path = curves.CatmullRom(np.arange(len(points), dtype=float), points)
        self.path_points = points
        self.rule = _rule(rule)
        distance = curves.CatmullRom(times, shares, tangents=self.rule)
        self.times, self.values = np.array(distance.times), np.array(distance.values)
        if self.values.ndim != 1:
            raise ValueError(f"shares must hold one number per key; got {self.values.shape}")
        self._arc = ArcLength(self.path)  # the path never changes: its arc length, once
        self.curve = distance
        t0, t1 = float(self.times[0]), float(self.times[-1])
        if not (np.isfinite(t) and t0 <= t <= t1):
            raise ValueError(f"t must lie in [{num(t0, 2)}, {num(t1, 2)}]; got t = {t!r}")
        self.t = float(t)
        self.key = 1 if self.times.size > 2 else 0
        self.spacing = MOTIONS[0]
        with plot.lesson_style():
            moving = self._build()
        rows = self._build_controls()
        self._mouse = MouseDrag(self, self._handles, self._dragged, self._picked)
        self._finish(moving, rows)

    GRID = Grid(
        2, 2, heights=(1.75, 1.0), hspace=0.5, wspace=0.3, left=0.08, right=0.98, top=0.9,
        bottom=0.1,
    )  # fmt: skip
    PANELS = {
        "path": Panel((0, slice(None)), "the path (fixed)", "x", "y"),
        "curve": Panel((1, 0), "timing: share of the path", "time t (s)", "share covered"),
        "speed": Panel((1, 1), "speed along the path", "time t (s)", "speed (units/s)"),
    }

    # -- building -----------------------------------------------------------------------------
    def _build(self) -> list:
        self.axes = place(self.figure, self.GRID, self.PANELS)
        a, path_ax = self.artists, self.axes["path"]
        dense = self.path(np.linspace(0.0, len(self.path_points) - 1.0, 4 * SAMPLES))
        path_ax.plot(dense[:, 0], dense[:, 1], color="#9e9e9e", linewidth=3, zorder=1)
        path_ax.plot(*self.path_points.T, "s", color="#757575", markersize=5, zorder=2)
        pad = 0.04 * max(np.ptp(dense[:, 0]), np.ptp(dense[:, 1]), 1e-9)
        path_ax.update_datalim([dense.min(axis=0) - pad, dense.max(axis=0) + pad])
        path_ax.autoscale_view()
        # equal scales, so that equal distances along the path look equal: the y range grows
        path_ax.set_aspect("equal", adjustable="datalim")
        path_ax.apply_aspect()
        path_ax.set_autoscale_on(False)
        a["spacing"] = empty_line(path_ax, "o", color=COLORS["curve"], markersize=4, alpha=0.55)
        for name in reversed(MOTIONS):
            a[name] = empty_line(
                path_ax, "o", color=_MOTION_COLORS[name], markersize=10, zorder=6, label=name,
                markeredgecolor="white",
            )  # fmt: skip
        handles = [a[name] for name in MOTIONS]
        self.figure.legend(
            handles=handles, loc="upper right", bbox_to_anchor=(0.985, 0.995), ncols=3,
            frameon=False,
        )  # fmt: skip
        ax = self.axes["curve"]
        t0, t1 = float(self.times[0]), float(self.times[-1])
        ax.plot([t0, t1], [0.0, 1.0], color=_MOTION_COLORS["constant speed"], linestyle="--")
        a["naive_share"] = empty_line(ax, color=_MOTION_COLORS["path parameter"], linestyle=":")
        ax.axhspan(0.0, 1.0, color=COLORS["shade"], alpha=0.35, zorder=0)
        a["curve"] = empty_line(ax, color=COLORS["curve"], zorder=3)
        a["keys"] = key_dots(ax)
        a["selected"] = ring(ax)
        a["cursor"] = ax.axvline(self.t, color="#455a64", linewidth=1)
        ax.set_xlim(*plot.padded_limits(t0, t1, 0.04))
        speed_ax = self.axes["speed"]
        speed_ax.axhline(0.0, color="#9e9e9e", linewidth=0.8)
        for name in MOTIONS:
            a[f"speed {name}"] = empty_line(speed_ax, color=_MOTION_COLORS[name])
        a["speed cursor"] = speed_ax.axvline(self.t, color="#455a64", linewidth=1)
        speed_ax.set_xlim(*plot.padded_limits(t0, t1, 0.04))
        a["label"] = self._caption_text(ax)
        return [
            a["spacing"],
            *(a[name] for name in MOTIONS),
            a["naive_share"],
            a["curve"],
            a["keys"],
            a["selected"],
            a["cursor"],
            *(a[f"speed {name}"] for name in MOTIONS),
            a["speed cursor"],
        ]

    def _build_controls(self) -> list:
        t0, t1 = float(self.times[0]), float(self.times[-1])
        n = self.times.size
        time = float_slider("time t (s)", self.t, t0, t1, 0.01)
        key = dropdown("key", [(f"key {i}", i) for i in range(n)], self.key)
        key_time = float_slider("its time", self.times[self.key], t0, t1, 0.01)
        key_value = float_slider("its share", self.values[self.key], -0.25, 1.25, 0.01)
        rule = toggle_buttons(list(TIMING_RULES), self.rule, "tangents")
        spacing = toggle_buttons(list(MOTIONS), self.spacing, "dots of")
        self._control("t", time, self._on_time)
        self._control("key", key, self._on_key)
        self._control("time", key_time, self._on_key_time)
        self._control("value", key_value, self._on_key_value)
        self._control("rule", rule, self._on_rule)
        self._control("spacing", spacing, self._on_spacing)
        hint = "<i style='color:#666'>drag the keys of the timing curve with the mouse</i>"
        self.readout = widgets.HTML()
        return arrange(
            [time, (key, key_time, key_value)], [rule, spacing], widgets.HTML(hint), self.readout
        )

    # -- state ----------------------------------------------------------------------------------
    @property
    def motion(self) -> PathTiming:
        """The object moved along the path by the timing curve ``self.curve``."""
        cached = self.__dict__.get("_motion")
        if cached is None or cached.distance is not self.curve:
            cached = self.__dict__["_motion"] = PathTiming(self.path, self.curve, arc=self._arc)
        return cached

    def _curve_for(self, times, values, rule):
        distance = curves.CatmullRom(times, values, tangents=rule)
        PathTiming(self.path, distance, arc=self._arc)  # what the explorer will show
        return distance

    @callback
    def _on_time(self, change) -> None:
        self.t = float(change["new"])
        self.update()

    @callback
    def _on_key_time(self, change) -> None:
        self._move_key(self.key, float(change["new"]), float(self.values[self.key]))

    @callback
    def _on_key_value(self, change) -> None:
        self._move_key(self.key, float(self.times[self.key]), float(change["new"]))

    @callback
    def _on_rule(self, change) -> None:
        self._apply(rule=_rule(change["new"]))

    @callback
    def _on_spacing(self, change) -> None:
        if change["new"] not in MOTIONS:
            raise ValueError(f"spacing must be one of {', '.join(MOTIONS)}; got {change['new']!r}")
        self.spacing = change["new"]
        self.update()

    def _move_key(self, index: int, t: float, value: float) -> None:
        if not np.isfinite(value) or not -1.0 <= value <= 2.0:
            raise ValueError(f"key {index}'s share must lie in [-1, 2]; got {value!r}")
        if index in (0, self.times.size - 1) and t != self.times[index]:
            raise ValueError(
                f"key {index} cannot move in time: the first and the last key fix when the "
                f"motion starts and ends (t = {num(self.times[0], 2)} to "
                f"{num(self.times[-1], 2)} s); move its share, or an inner key"
            )
        super()._move_key(index, t, value)
        self.t = float(np.clip(self.t, self.times[0], self.times[-1]))

    # -- mouse ----------------------------------------------------------------------------------
    def _handles(self) -> list:
        return [("key", self.axes["curve"], np.column_stack([self.times, self.values]))]

    def _picked(self, kind: str, index: int) -> None:
        self.key = index
        self._show_key()

    def _dragged(self, kind: str, index: int, x: float, y: float) -> None:
        if index in (0, self.times.size - 1):
            x = float(self.times[index])  # the end keys move up and down only
        self._move_key(index, x, y)
        self._show_key()

    # -- the three motions ----------------------------------------------------------------------
    def naive_parameter(self, t: ArrayLike) -> np.ndarray:
        """The path parameter of the object moved by the path's own parameter: the path's
        points at equal times, whatever their distances."""
        t0, t1 = self.times[0], self.times[-1]
        return (np.asarray(t, dtype=float) - t0) / (t1 - t0) * (len(self.path_points) - 1)

    def positions(self, t: ArrayLike) -> dict[str, np.ndarray]:
        """Where each of the three objects is at ``t`` (name -> points)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        t0, t1 = self.times[0], self.times[-1]
        arc = self.motion.arc
        constant = arc.time_at(np.clip((t - t0) / (t1 - t0), 0.0, 1.0) * arc.length)
        return {
            "your timing": self.path(self.motion.parameter(t)),
            "constant speed": self.path(constant),
            "path parameter": self.path(self.naive_parameter(t)),
        }

    def speeds(self, t: ArrayLike) -> dict[str, np.ndarray]:
        """The speed along the path of each object at ``t`` (signed for your timing)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        rate = (len(self.path_points) - 1) / (self.times[-1] - self.times[0])
        naive = np.linalg.norm(self.path.derivative(self.naive_parameter(t)), axis=-1) * rate
        constant = np.full(t.shape, self.motion.length / (self.times[-1] - self.times[0]))
        return {"your timing": self.motion.speed(t), "constant speed": constant,
                "path parameter": naive}  # fmt: skip

    # -- drawing --------------------------------------------------------------------------------
    def update(self, full: bool = False) -> None:
        """Move the three objects and the spacing dots; redraw the timing curve and speeds."""
        a, t = self.artists, self.t
        t0, t1 = float(self.times[0]), float(self.times[-1])
        for name, point in self.positions(t).items():
            a[name].set_data(point[:, 0], point[:, 1])
        frames = np.linspace(t0, t1, int(round((t1 - t0) * SPACING_FPS)) + 1)
        dots = self.positions(frames)[self.spacing]
        a["spacing"].set_data(dots[:, 0], dots[:, 1])
        a["spacing"].set_color(_MOTION_COLORS[self.spacing])
        samples = np.linspace(t0, t1, SAMPLES)
        a["curve"].set_data(samples, self.curve(samples))
        a["naive_share"].set_data(samples, self._shares(samples))
        a["keys"].set_data(self.times, self.values)
        a["selected"].set_data([self.times[self.key]], [self.values[self.key]])
        a["cursor"].set_xdata([t, t])
        a["speed cursor"].set_xdata([t, t])
        speeds = self.speeds(samples)
        for name in MOTIONS:
            a[f"speed {name}"].set_data(samples, speeds[name])
        changed = plot.fit_limits(self.axes["curve"], y=np.append(self.curve(samples), [0, 1]))
        every = np.concatenate(list(speeds.values()))
        changed |= plot.fit_limits(self.axes["speed"], y=np.append(every, 0.0))
        self.readout.value = self._readout()
        self._draw(full or changed)

    def _shares(self, t: np.ndarray) -> np.ndarray:
        """The share of the path covered by the path-parameter motion at times ``t``."""
        return self.motion.arc.length_at(self.naive_parameter(t)) / self.motion.length

    def _readout(self) -> str:
        speeds = {name: float(v[0]) for name, v in self.speeds(self.t).items()}
        share = float(self.curve(self.t))
        backwards = " &mdash; <b>moving backwards</b>" if speeds["your timing"] < 0 else ""
        held = ""
        if share < 0.0 or share > 1.0:
            held = " &mdash; <b>held at the end of the path</b> (share outside 0..1)"
        return (
            "<div style='font-family:monospace;font-size:12px;line-height:1.4'>"
            f"t = {num(self.t, 2)} s: your timing has covered {num(100 * share, 1)} % of the "
            f"path, speed {num(speeds['your timing'], 2)}{backwards}{held}<br>"
            f"constant speed {num(speeds['constant speed'], 2)}; path parameter "
            f"{num(speeds['path parameter'], 2)} (units/s)</div>"
        )

    def caption(self) -> str:
        share = float(self.curve(self.t))
        return f"t = {num(self.t, 2)} s: {num(100 * share, 1)} % of the path covered"

    def captions(self) -> list:
        return [(self.artists["label"], self.caption())]


def _rule(rule) -> str:
    names = [name for _, name in TIMING_RULES]
    if rule not in names:
        raise ValueError(f"rule must be one of {', '.join(map(repr, names))}; got {rule!r}")
    return rule


def timing_explorer(
    points: ArrayLike = ((0.0, 0.0), (1.0, 2.0), (4.0, 2.4), (5.0, 0.6), (8.0, 0.2), (9.0, 2.0)),
    times: ArrayLike = (0.0, 1.0, 2.0, 3.0, 4.0),
    shares: ArrayLike = (0.0, 0.05, 0.3, 0.95, 1.0),
    t: float = 1.5,
    rule: str = "monotone",
) -> TimingExplorer:
    """The timing explorer: one path, a distance-time curve through ``(times, shares)``."""
    return TimingExplorer(points, times, shares, t, rule)


# -- the exercise: arc-length re-parametrisation ------------------------------------------------
def _exercise_points() -> tuple[np.ndarray, np.ndarray]:
    """Sample points of a 2D path (not evenly spaced) and their parameters."""
    w = np.linspace(0.0, 3.0, 13) ** 1.3
    path = curves.CatmullRom([0.0, 1.0, 2.0, 3.0], [[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.0]])
    return w, path(w)


def _right_table(points: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def check_arc_length_table(fn) -> CheckResult:
    """Check ``fn(points) -> lengths``: for points (m, d) sampled along a path, the length of
    the polyline from the first point to each point: shape (m,), starting at 0.

    Names the typical mistakes: the leading 0 missing (m - 1 lengths: the steps, not the
    distance from the start), squared distances (no square root), the norm taken over the
    wrong axis, the steps not added up (no cumulative sum), and changing the caller's array.
    """
    result = CheckResult("Exercise, the arc-length table")
    _, points = _exercise_points()
    given = points.copy()
    ran, got = _call(result, "arc_length_table(points)", fn, given)
    if not ran:
        return result
    if not np.array_equal(given, points):
        result.fail("arc_length_table changed the points it was given: work on a copy")
    want = _right_table(points)
    got = np.asarray(got, dtype=float) if got is not None else None
    if got is None or got.ndim != 1:
        shape = None if got is None else got.shape
        return result.fail(
            f"arc_length_table returned shape {shape}; expected ({len(points)},): one length "
            "per point"
        )
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    across = np.linalg.norm(np.diff(points, axis=0), axis=0)  # one "step" per coordinate
    if got.size in (across.size, across.size + 1) and np.allclose(
        got[-across.size :], np.cumsum(across)
    ):
        return result.fail("the norm runs over the wrong axis: one step is one row (axis=1)")
    if got.shape == (len(points) - 1,):
        if np.allclose(got, np.cumsum(steps)):
            return result.fail(
                "the first length is missing: the table starts at the first point, with 0 "
                "(prepend 0.0 to the cumulative sum)"
            )
        if np.allclose(got, steps):
            return result.fail(
                "these are the steps between neighbours: the table adds them up from the "
                "start (np.cumsum) and starts with 0"
            )
        return result.fail(f"expected {len(points)} lengths, one per point; got {got.size}")
    if got.shape != want.shape:
        return result.fail(f"expected shape {want.shape}; got {got.shape}")
    squared = np.concatenate([[0.0], np.cumsum(np.sum(np.diff(points, axis=0) ** 2, axis=1))])
    if np.allclose(got, squared):
        return result.fail(
            "these are sums of squared distances: take the square root of each step "
            "(np.linalg.norm(..., axis=1))"
        )
    if np.allclose(got, np.concatenate([[0.0], steps])):
        return result.fail("the steps are not added up: use np.cumsum for the distance so far")
    if not np.allclose(got, want, atol=1e-9):
        return result.fail(
            f"the lengths differ from the polyline's: the last one is {got[-1]:.4f}, expected "
            f"{want[-1]:.4f}"
        )
    result.ok(f"{len(points)} lengths from 0 to {want[-1]:.4f}, one per point")
    line = np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 0.0], [3.0, 4.0, 12.0]])
    ran, got3 = _call(result, "arc_length_table(points in 3D)", fn, line)
    if ran:
        if np.allclose(np.asarray(got3, dtype=float), [0.0, 5.0, 17.0]):
            result.ok("3D points: 0, 5, 17 (the 3-4-5 and 5-12-13 triangles)")
        else:
            result.fail(f"for 3D points (0,0,0), (3,4,0), (3,4,12) expected 0, 5, 17; got {got3}")
    return result


def check_parameter_at_length(fn) -> CheckResult:
    """Check ``fn(params, lengths, s) -> w``: the path parameter at arc length ``s``, by
    linear interpolation in the table (``params`` increasing, ``lengths`` from
    ``arc_length_table``); ``s`` a number or an array.

    Names the typical mistakes: the table read the wrong way round (the length at parameter
    ``s``: ``np.interp(s, params, lengths)``), an index instead of an interpolated parameter
    (``np.searchsorted``), and no support for arrays of ``s``.
    """
    result = CheckResult("Exercise, the parameter at a length")
    params, points = _exercise_points()
    lengths = _right_table(points)
    wanted = np.linspace(0.0, lengths[-1], 9)
    want = np.interp(wanted, lengths, params)
    ran, got = _call(result, "parameter_at_length(params, lengths, s)", fn, params, lengths, 2.0)
    if not ran:
        return result
    try:
        value = float(np.asarray(got, dtype=float))
    except (TypeError, ValueError):
        return result.fail(f"parameter_at_length returned {got!r}; expected one number")
    right = float(np.interp(2.0, lengths, params))
    if np.isclose(value, float(np.interp(2.0, params, lengths))) and not np.isclose(value, right):
        return result.fail(
            "that is the length at parameter 2, not the parameter at length 2: np.interp's "
            "second argument is where you look up (the lengths), its third what you read (the "
            "parameters)"
        )
    index = int(np.searchsorted(lengths, 2.0))
    if value in (index, index - 1) and not np.isclose(value, right):
        return result.fail(
            f"{value:g} is the index of a table row: interpolate between the parameters of "
            "the two rows around s (np.interp does)"
        )
    if not np.isclose(value, right, atol=1e-9):
        return result.fail(f"at s = 2 expected w = {right:.4f}; got {value:.4f}")
    result.ok(f"at s = 2 the parameter is w = {right:.4f}")
    ran, many = _call(result, "parameter_at_length(params, lengths, array of s)", fn, params,
                      lengths, wanted)  # fmt: skip
    if ran:
        many = np.asarray(many, dtype=float)
        if many.shape != want.shape or not np.allclose(many, want):
            result.fail(f"for an array of {wanted.size} lengths expected {wanted.size} parameters")
        else:
            result.ok("an array of lengths gives the parameters at once")
            result.hint(
                "with both, path(parameter_at_length(params, lengths, np.linspace(0, L, n))) "
                "gives n points equally far apart along the path: constant speed"
            )
    return result


register_solution(
    "arc_length_table",
    '''
def arc_length_table(points):
    """The length of the polyline from the first point to each point: shape (m,), from 0."""
    points = np.asarray(points, dtype=float)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)  # one step per row
    return np.concatenate([[0.0], np.cumsum(steps)])
''',
)
register_solution(
    "parameter_at_length",
    '''
def parameter_at_length(params, lengths, s):
    """The path parameter at arc length s: the table read from lengths to parameters."""
    return np.interp(s, lengths, params)
''',
)
