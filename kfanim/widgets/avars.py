"""Lesson 01, key frames and avars: a small scene whose state is a snapshot of its avars,
each key-framed on a timeline, scrubbed by a time slider.
"""

from __future__ import annotations

import html
import math
import operator
from collections.abc import Callable

import ipywidgets as widgets
import numpy as np

from .. import curves, plot
from .._validate import check_choice, check_parameter
from ..plot import COLORS
from ._check import CheckResult, _call, _name, register_solution
from ._figure import SAMPLES, FigureExplorer, callback, empty_line
from ._layout import Grid, Panel, arrange, dropdown, float_slider, num, place

__all__ = ["AvarsExplorer", "avars_explorer", "check_segment_and_u"]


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


class AvarsExplorer(FigureExplorer):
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
    GRID = Grid(
        4,
        2,
        heights=(2.3, 1.0, 1.0, 1.0),
        hspace=0.55,
        wspace=0.18,
        left=0.07,
        right=0.98,
        top=0.95,
        bottom=0.07,
    )

    def _panels(self) -> dict[str, Panel]:
        """The scene across the top, then the avars' timelines two by two."""
        panels = {
            "scene": Panel((0, slice(None)), "scene: the object state is a snapshot of its avars")
        }
        for k, name in enumerate(DEFAULT_AVARS):
            panels[name] = Panel((1 + k // 2, k % 2))
        return panels

    def _build(self) -> list:
        from matplotlib.patches import Rectangle

        fig = self.figure
        axes = place(fig, self.GRID, self._panels())
        scene = axes["scene"]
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
            row = 1 + k // 2
            ax = axes[name]
            ax.set_ylabel(AVAR_LABELS[name], fontsize=7)
            times, values, _ = self.keys[name]
            ax.plot(times, values, "o", color=COLORS["key"], markersize=4, zorder=5)
            line = empty_line(ax, color=COLORS["curve"], linewidth=1.3)
            cursor = ax.axvline(self.t, color=COLORS["cursor"], linewidth=1.0)
            dot = empty_line(ax, "o", color=COLORS["segment"], markersize=5, zorder=6)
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
        time = float_slider("time t (s)", self.t, self.start, self.end, step, width="420px")
        frames = int(round((self.end - self.start) * self.fps))
        play = widgets.Play(
            value=self.frame_of(self.t),
            min=0,
            max=frames,
            step=1,
            interval=int(1000 / self.fps),
            description="play",
        )
        method = dropdown(
            "interpolate",
            [("as keyed", "keyed"), ("all linear", "linear"), ("all Catmull-Rom", "catmull-rom")],
            self.interpolation,
            width="260px",
        )
        method.style = {"description_width": "75px"}
        self._control("t", time, self._on_time)
        self._control("play", play, self._on_play)
        self._control("interpolation", method, self._on_interpolation)
        return arrange([play, time, method], self.readout)

    # -- callbacks --------------------------------------------------------------------------
    def frame_of(self, t: float) -> int:
        """The Play button's frame for time ``t`` (frame k shows ``start + k / fps``)."""
        return int(round((float(t) - self.start) * self.fps))

    def _sync_controls(self) -> None:
        """The time slider, the Play button and the chooser from the state."""
        self._show_on("t", self.t)
        self._show_on("play", self.frame_of(self.t))
        self._show_on("interpolation", self.interpolation)

    @callback
    def _on_time(self, change) -> None:
        self.t = float(change["new"])
        # Play counts on from its own value: keep it at the slider's time, so Play continues
        # from where the student scrubbed (not from where it was paused)
        self._show_on("play", self.frame_of(self.t))
        self.update()

    @callback
    def _on_play(self, change) -> None:
        t = self.start + int(change["new"]) / self.fps
        if self.frame_of(self.t) != int(change["new"]):  # else: the slider's own time
            self.controls["t"].value = min(t, self.end)

    @callback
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
            f"<td style='padding:0 8px'><b>{html.escape(name)}</b> = {num(value, 2)}"
            f"{units[name]}</td>"
            for name, value in state.items()
        )
        return (
            "<div style='font-family:monospace;font-size:12px'>state at t = "
            f"{num(t, 2)} s: <table style='display:inline-table'><tr>{cells}</tr></table>"
            "</div>"
        )


def avars_explorer(
    t: float = 1.5, interpolation: str = "keyed", avars: dict | None = None
) -> AvarsExplorer:
    """A small scene whose avars (position, orientation, shape, light, camera) are key-framed
    and shown on a timeline; a time slider scrubs and the scene moves."""
    return AvarsExplorer(avars, t, interpolation)


# -- the exercise: find the segment and u ------------------------------------------------------
#: Non-uniform key times of the exercise: h_i = 0.5, 1.5, 0.5, 1.5, so neither u = t - t_i nor
#: i = floor(t) happens to be right.
SEGMENT_TIMES = (0.0, 0.5, 2.0, 2.5, 4.0)
_SEGMENT_CASES = (
    ("inside a segment", (0.8, 2.2, 3.1)),
    ("at the first key and at an inner key", (0.0, 2.0)),
    ("at the last key", (4.0,)),
    ("before the first key and after the last", (-1.0, 5.0)),
)


def check_segment_and_u(fn: Callable) -> CheckResult:
    """Check the exercise of lesson 01: ``fn(times, t)`` returns ``(i, u)`` with
    ``times[i] <= t <= times[i + 1]`` and ``u = (t - t_i) / h_i``, ``h_i = t_{i+1} - t_i``.

    Runs it on the non-uniform ``SEGMENT_TIMES`` inside segments, at keys, at the last key and
    outside the keys, where kf clamps (``segment(t)`` is ``(0, 0.0)`` before the first key and
    ``(n - 1, 1.0)`` after the last). Names the typical mistakes: u not divided by h_i, i from
    ``floor(t)``, an index out of range at the last key, no clamping outside the keys.
    """
    name = _name(fn)
    result = CheckResult(f"Exercise, {name}(times, t)")
    times = np.array(SEGMENT_TIMES)
    ran, _ = _call(result, f"{name}(times, t = 0.8)", fn, times.copy(), 0.8)
    if not ran:
        return result
    reference = curves.Linear(times, np.zeros(times.size))
    for label, cases in _SEGMENT_CASES:
        problems = [_segment_problem(fn, name, times, reference, t) for t in cases]
        problems = [problem for problem in problems if problem]
        if problems:
            result.fail(problems[0])
            continue
        answers = ", ".join(f"t = {t:g} -> {_pair(*reference.segment(t))}" for t in cases)
        result.ok(f"{label}: {answers}")
    if result.passed:
        result.hint("np.searchsorted(times, t, side='right') - 1 finds i for many t at once")
    return result


def _pair(i: int, u: float) -> str:
    return f"({i}, {round(u, 3) + 0.0!r})"  # + 0.0: -0.0 reads as 0.0


def _segment_problem(fn, name, times, reference, t) -> str | None:
    """What is wrong with fn(times, t), or None when it is right."""
    call = f"{name}(times, t = {t:g}) with times = {list(SEGMENT_TIMES)}"
    last = times.size - 2
    before, after = t < times[0], t > times[-1]
    try:
        got = fn(times.copy(), t)
    except IndexError as exc:
        if t >= times[-1]:
            return (
                f"{call} raised IndexError ({exc}): at or after the last key the answer is the "
                f"last segment, i = {last} with u = 1 (there is no segment {last + 1}: "
                f"times[i + 1] is out of range); "
                + (_CLAMP if after else "take i = min(i, len(times) - 2)")
            )
        return f"{call} raised IndexError ({exc}); " + (_CLAMP if before else _WHICH_I)
    except Exception as exc:  # noqa: BLE001 - a check reports the student's error, never raises
        return f"{call} raised {type(exc).__name__}: {exc}"
    if not isinstance(got, tuple | list) or len(got) != 2:
        return f"{call} returned {_short(got)}; return a pair (i, u)"
    i, problem = _as_index(got[0])
    if problem:
        return f"{call}: {problem}"
    want_i, want_u = reference.segment(t)
    if t >= times[-1] and i > last:
        return (
            f"{call} gave i = {i}: at or after the last key t_n the answer is the last segment "
            f"i = {last} with u = 1, not i = {i} (there is no segment {i}: times[i + 1] is out "
            f"of range)" + (f". {_CLAMP}" if after else "")
        )
    u, problem = _as_number(got[1])
    if problem:
        return f"{call}: {problem}"
    if _same(i, u, want_i, want_u):
        return None
    inner_key = times[0] < t < times[-1] and t in times
    if inner_key and _same(i, u, want_i - 1, 1.0):  # the end of the segment before: also right
        return None
    gave = f"{call} gave (i, u) = {_pair(i, u)}; expected {_pair(want_i, want_u)}"
    held = min(max(t, times[0]), times[-1])
    if i == want_i and math.isclose(u, held - times[i], abs_tol=1e-9):
        h = times[i + 1] - times[i]
        return (
            f"{gave}: u = t - t_i is not divided by h_i = t_(i+1) - t_i = {h:g}; u must run "
            f"from 0 to 1 across the segment: u = (t - t_i) / h_i"
        )
    if before or after:
        return f"{gave}: t is {'before the first' if before else 'after the last'} key. {_CLAMP}"
    if t == times[-1] and i != want_i:
        return (
            f"{gave}: at the last key t = t_n the answer is the last segment i = {last} with "
            f"u = 1, not i = {i} (there is no segment {last + 1})"
        )
    if i == math.floor(t) and i != want_i:
        return (
            f"{gave}: i = floor(t) is right only for keys at t = 0, 1, 2, ...; search the key "
            f"times for the last t_i <= t instead"
        )
    if i == want_i:
        return f"{gave}: i is right, u is not: u = (t - t_i) / (t_(i+1) - t_i)"
    return f"{gave}: {_WHICH_I}"


_CLAMP = (
    "Outside the keys kf clamps: for t < t_0 segment(t) is (0, 0.0) and the curve holds P_0; for "
    "t > t_n it is (n - 1, 1.0), the last segment, and the curve holds P_n. Clamp t into "
    "[t_0, t_n] first"
)
_WHICH_I = "i must be the segment with times[i] <= t <= times[i + 1]"


def _as_index(i) -> tuple[int, str | None]:
    """The segment index the student returned as an int, or the problem with it."""
    try:
        if isinstance(i, bool | np.bool_):
            raise TypeError
        return operator.index(i), None
    except TypeError:
        return 0, f"i = {_short(i)} is not a whole number; return the segment index as an int"


def _as_number(u) -> tuple[float, str | None]:
    """The local parameter the student returned as a float, or the problem with it."""
    try:
        u = float(u)
    except (TypeError, ValueError, OverflowError):
        return 0.0, f"u = {_short(u)} is not a number"
    if not math.isfinite(u):
        return 0.0, f"u = {u} is not a finite number"
    return u, None


def _same(i: int, u: float, want_i: int, want_u: float) -> bool:
    return i == want_i and math.isclose(u, want_u, rel_tol=1e-9, abs_tol=1e-9)


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


register_solution(
    "segment_and_u",
    '''
def segment_and_u(times, t):
    """The segment i with times[i] <= t <= times[i + 1] and u = (t - t_i) / h_i, clamped."""
    times = np.asarray(times, dtype=float)
    t = min(max(t, times[0]), times[-1])  # outside the keys: clamp, like kf
    i = int(np.searchsorted(times, t, side="right")) - 1  # the last key with t_i <= t
    i = min(i, len(times) - 2)  # t = t_n: the last segment, with u = 1
    h = times[i + 1] - times[i]
    return i, (t - times[i]) / h
''',
)
