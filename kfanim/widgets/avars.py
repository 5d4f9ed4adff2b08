"""Lesson 01, key frames and avars: a small scene whose state is a snapshot of its avars,
each key-framed on a timeline, scrubbed by a time slider.
"""

from __future__ import annotations

import html

import ipywidgets as widgets
import numpy as np

from .. import curves, plot
from .._validate import check_choice, check_parameter
from ..plot import COLORS
from ._figure import SAMPLES, FigureExplorer, callback, empty_line
from ._layout import Grid, Panel, arrange, dropdown, float_slider, num, place

__all__ = ["AvarsExplorer", "avars_explorer"]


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
