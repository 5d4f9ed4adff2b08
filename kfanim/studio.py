"""The Keyframe Studio: a widget app to key-frame a mesh (served by Voila: ``make app``).

``Studio(animation=None, mesh=None)`` opens on the bundled default animation and airplane:

- a timeline with the keys of every track as markers (click a key to select it, drag it to
  move it in time; click elsewhere to set the time), a time slider and a Play button at the
  animation's frame rate;
- a graph editor: the chosen track's components over time, the keys draggable (up and down
  changes the value, left and right the time), the interpolation chosen per track;
- a 3D view of the mesh playing the animation, its motion path and onion-skin ghosts;
- fields to edit the selected key (angles in degrees on screen, radians in the data), buttons
  to add and delete keys, load and save the animation (JSON), load a mesh (OBJ, PLY, STL) and
  render the animation to a GIF or MP4.

Every edit is a transaction (DESIGN.md). The whole state is one ``StudioState`` (animation,
mesh, time, selection, chosen track, display options); an edit builds the new state with the
immutable ``Track`` / ``Animation`` methods, validates it (``check_animation``: key times up
to ``MAX_KEY_TIME`` = 86400 s (the model's limit), at most ``MAX_FRAMES`` frames, savable as
UTF-8 JSON, finite values up to ``MAX_VALUE`` and finite poses at every frame and drawn
sample), then swaps it in
(``Studio._swap``, the only place the state changes). If anything fails, before or after the
swap, the previous state comes back, controls included, and the message line says which step
was refused and why. A script's call (``studio.add_key()``) raises that refusal as an
``EditRefused`` (a ``KeyframeError``); a widget callback runs through ``@guarded`` and never
raises into the page. "Bundled default" builds a fresh state, so it works from any state.
"""

from __future__ import annotations

import base64
import html
import io
import math
import re
import tempfile
from pathlib import Path
from typing import NamedTuple

import ipywidgets as widgets
import numpy as np
import pyvista as pv

from . import plot, scene
from .keyframes import (
    KEY_TIME_TOLERANCE,
    Animation,
    KeyframeError,
    default_animation,
    dumps_animation,
    loads_animation,
)
from .keyframes import MAX_KEY_TIME as _MODEL_MAX_KEY_TIME
from .mesh import Mesh, default_mesh, load_mesh
from .render import follow_camera, frame_motion, render_animation
from .widgets._base import Explorer, _printable, describe, guarded, in_scene_thread, transaction
from .widgets.application import FramePlayer

__all__ = [
    "Studio",
    "StudioState",
    "check_animation",
    "check_mesh",
    "MAX_KEY_TIME",
    "MAX_FRAMES",
    "MAX_VALUE",
    "key_times",
    "component_labels",
    "component_colors",
    "to_display",
    "from_display",
    "ghost_times",
    "snap_time",
]

COMPONENT_COLORS = (scene.COLORS["x"], scene.COLORS["y"], scene.COLORS["z"], "#8e44ad")
SELECTED_COLOR = "#ff8f00"
MESH_SUFFIXES = (".obj", ".ply", ".stl")
#: The latest key time the studio takes (s): the model's limit (a day), kfanim.keyframes.
MAX_KEY_TIME = _MODEL_MAX_KEY_TIME
#: The most frames an animation may have in the studio (duration * fps + 1).
MAX_FRAMES = 200_000
#: The largest magnitude of a value (a key, or the curve between keys) the studio shows.
MAX_VALUE = 1e6


# -- the computations the studio shows (no widgets: unit tests call them) ------------------
def key_times(animation: Animation) -> np.ndarray:
    """Every track's key times merged: sorted, each time once."""
    times = [track.times for track in animation.tracks.values()]
    return np.unique(np.concatenate(times)) if times else np.zeros(0)


def component_labels(track) -> list[str]:
    """Names for the components of a track's values, as the graph editor's legend shows them."""
    d = track.dimension
    if track.kind == "orientation":
        order = track.options.get("order", "xyz")
        return [f"about {axis}" for axis in order]
    if track.name == "position" and d == 3:
        return ["x", "y", "z"]
    if track.name == "scale":
        return ["s"] if d == 1 else [f"s{axis}" for axis in "xyz"[:d]]
    return [track.name] if d == 1 else [f"{track.name}[{k}]" for k in range(d)]


def component_colors(track) -> list[str]:
    """A colour per component: orientation angles by their axis (x red, y green, z blue)."""
    if track.kind == "orientation":
        return [scene.COLORS[axis] for axis in track.options.get("order", "xyz")]
    return [COMPONENT_COLORS[k % len(COMPONENT_COLORS)] for k in range(track.dimension)]


def to_display(track, values) -> np.ndarray:
    """Values as shown on screen: orientation angles in degrees, everything else unchanged."""
    values = np.asarray(values, dtype=float)
    return np.degrees(values) if track.kind == "orientation" else values


def from_display(track, values) -> np.ndarray:
    """The inverse of ``to_display``: degrees on screen back to radians for orientations."""
    values = np.asarray(values, dtype=float)
    return np.radians(values) if track.kind == "orientation" else values


def ghost_times(duration: float, every: float, limit: int = 16) -> np.ndarray:
    """Onion-skin times ``0, every, 2 every, ...`` up to ``duration`` (none for ``every <= 0``).

    At most ``limit`` ghosts: a smaller ``every`` is widened to ``duration / (limit - 1)``.
    """
    if every <= 0 or duration <= 0:
        return np.zeros(0)
    every = max(float(every), duration / max(limit - 1, 1))
    count = int(np.floor(duration / every + 1e-9)) + 1
    return np.arange(count) * every


def snap_time(time: float, fps: float) -> float:
    """``time`` rounded to the nearest frame ``k / fps`` and kept at or after 0."""
    return max(0.0, round(float(time) * fps) / fps)


def _file_name(name: str) -> str:
    """A safe file name made from an animation's name."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "animation"


def _data_link(data: bytes, mime: str, filename: str, label: str) -> str:
    """An HTML anchor that downloads ``data`` (a data: URL: works in Voila and offline)."""
    encoded = base64.b64encode(data).decode("ascii")
    return (
        f'<a class="kfanim-download" download="{html.escape(filename)}" '
        f'href="data:{mime};base64,{encoded}" style="padding:2px 8px;border:1px solid #999;'
        f'border-radius:3px;text-decoration:none">&#11015; {html.escape(label)}</a>'
    )


def last_frame(animation: Animation) -> int:
    """The index of the frame at the end of ``animation`` (at least 1)."""
    return max(1, int(round(animation.duration * animation.fps)))


def _finite_number(value, what: str) -> float:
    """``value`` as a float, or a KeyframeError naming ``what`` unless it is a finite number."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise KeyframeError(f"{what} must be a number; got {value!r}")
    if not math.isfinite(float(value)):
        raise KeyframeError(f"{what} must be a finite number; got {value!r}")
    return float(value)


def _default_track(animation: Animation) -> str:
    names = list(animation.tracks)
    if not names:
        raise KeyframeError("the studio needs an animation with at least one track")
    return "position" if "position" in names else names[0]


def _sample_times(animation: Animation, *counts: int) -> np.ndarray:
    """Every time the studio evaluates: each frame, the keys and the drawn samples."""
    duration = animation.duration
    frames = np.arange(last_frame(animation) + 1) / animation.fps
    drawn = [np.linspace(0.0, max(duration, 1e-9), count) for count in counts]
    keys = [track.times for track in animation.tracks.values()]
    return np.unique(np.concatenate([frames, *drawn, *keys]))


def check_animation(animation: Animation) -> None:
    """Raise ``KeyframeError`` unless the studio can show, scrub, play and save ``animation``.

    It needs a track; key times up to ``MAX_KEY_TIME``; at most ``MAX_FRAMES`` frames; a
    name and track names that can be saved as UTF-8 JSON; and, at every frame, key and drawn
    sample, finite values of magnitude up to ``MAX_VALUE`` and a finite pose.
    """
    if not isinstance(animation, Animation):
        raise TypeError(f"expected an Animation; got {type(animation).__name__}")
    _default_track(animation)
    for track in animation.tracks.values():
        if track.end > MAX_KEY_TIME:
            raise KeyframeError(
                f"track {_printable(track.name)!r}: key {len(track)} at t = {track.end:g} s is "
                f"later than the studio's latest key time, {MAX_KEY_TIME:g} s"
            )
    frames = last_frame(animation) + 1
    if frames > MAX_FRAMES:
        raise KeyframeError(
            f"{animation.duration:g} s at {animation.fps:g} fps is {frames:,} frames; the studio "
            f"plays at most {MAX_FRAMES:,}"
        )
    try:
        dumps_animation(animation).encode("utf-8")
    except UnicodeError as exc:
        raise KeyframeError(
            f"the animation cannot be saved as UTF-8 JSON ({exc.reason}): its name or a track "
            f"name holds {exc.object[exc.start : exc.end]!r}"
        ) from None
    times = _sample_times(animation, Studio.GRAPH_SAMPLES, Studio.PATH_SAMPLES)
    with np.errstate(all="ignore"):
        for track in animation.tracks.values():
            _check_finite(f"track {track.name!r}", times, lambda t, track=track: track(t))
        _check_finite("the pose", times, animation.pose)


def _check_finite(what: str, times: np.ndarray, evaluate) -> None:
    """``evaluate(times)`` must give finite numbers up to ``MAX_VALUE`` in magnitude."""
    try:
        values = np.asarray(evaluate(times), dtype=float).reshape(times.size, -1)
    except (ArithmeticError, ValueError) as exc:
        raise KeyframeError(f"{what} cannot be evaluated: {describe(exc)}") from None
    bad = ~np.isfinite(values) | (np.abs(values) > MAX_VALUE)
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise KeyframeError(
            f"{what} reaches {values[row, column]:g} at t = {times[row]:.4g} s; the studio shows "
            f"values up to {MAX_VALUE:g} in magnitude"
        )


def check_mesh(mesh: Mesh) -> None:
    """Raise ``ValueError`` unless the studio can pose and draw ``mesh``."""
    if not isinstance(mesh, Mesh):
        raise TypeError(f"expected a Mesh; got {type(mesh).__name__}")
    vertices = np.asarray(mesh.vertices, dtype=float)
    if vertices.size == 0 or not np.isfinite(vertices).all() or np.abs(vertices).max() > MAX_VALUE:
        raise ValueError(
            f"the mesh's vertices must be finite numbers up to {MAX_VALUE:g} in magnitude"
        )


class StudioState(NamedTuple):
    """Everything a Studio edit may change; a refused edit leaves all of it as it was."""

    animation: Animation
    mesh: Mesh
    time: float
    selected: tuple[str, int] | None
    track_name: str
    ghost_every: float
    show_path: bool
    follow: bool


def _row_value(track, values: np.ndarray):
    """A key value in the shape the track takes (d values)."""
    return np.asarray(values, dtype=float).reshape(track.dimension)


# -- the app -------------------------------------------------------------------------------
class Studio(FramePlayer, Explorer):
    """The Keyframe Studio (see the module docstring). Display it as a cell's last expression.

    Attributes a script or a test may use: ``animation`` (the current, immutable Animation),
    ``mesh``, ``time`` (s), ``track_name`` (the track in the graph editor), ``selected``
    (``(track name, key index)`` or None), ``viewer`` (the 3D ``kfanim.scene.Viewer``) and
    the widgets (``play``, ``frame``, ``add_button``, ...).
    """

    PATH_SAMPLES = 241
    GRAPH_SAMPLES = 301
    MAX_GHOSTS = 16
    MAX_ANIMATION_BYTES = 1_000_000
    MAX_MESH_BYTES = 20_000_000
    PICK_PIXELS = 9.0
    RENDER_SIZE = (480, 360)

    def __init__(
        self,
        animation: Animation | None = None,
        mesh: Mesh | None = None,
        size: tuple[int, int] = (560, 420),
    ) -> None:
        super().__init__()
        animation = default_animation() if animation is None else animation
        mesh = default_mesh() if mesh is None else mesh
        if not isinstance(animation, Animation):
            raise TypeError(f"animation must be a kfanim Animation; got {type(animation).__name__}")
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh must be a kfanim Mesh; got {type(mesh).__name__}")
        check_animation(animation)
        check_mesh(mesh)
        self.animation = animation
        self.mesh = mesh
        self.time = 0.0
        self.selected: tuple[str, int] | None = None
        self.track_name = _default_track(animation)
        self.edits = 0
        self.last_render: Path | None = None
        self._syncing = False
        self._drag: tuple | None = None
        self._scratch = tempfile.TemporaryDirectory(prefix="kfanim-studio-")
        self._build_controls()
        self._build_figure()
        self._build_scene(size)
        self._shown_mesh = mesh
        self.view = self._layout()
        self._sync_controls()
        self._refresh(full=True)
        self.show_info(
            "Scrub or play the time; click a key to select it, drag it to move it; "
            "'Add key' keys the chosen track at the current time."
        )

    # -- building ------------------------------------------------------------------------
    def _build_controls(self) -> None:
        self._build_time_controls()
        self._build_key_controls()
        self._build_file_controls()

    def _build_time_controls(self) -> None:
        """Play, the frame slider and the clock; the onion skin and the path switch."""
        self.play = widgets.Play(
            value=0,
            min=0,
            max=1,
            step=1,
            repeat=True,
            description="play",
            tooltip="play the animation",
        )
        self.frame = widgets.IntSlider(
            value=0,
            min=0,
            max=1,
            description="frame",
            continuous_update=True,
            layout=widgets.Layout(width="380px"),
        )
        widgets.jslink((self.play, "value"), (self.frame, "value"))
        self.play.observe(self._on_play, names="value")
        self.frame.observe(self._on_frame, names="value")
        self.clock = widgets.HTML(layout=widgets.Layout(width="220px"))
        self.ghost_every = widgets.FloatSlider(
            value=0.0,
            min=0.0,
            max=2.0,
            step=0.25,
            description="ghosts every (s)",
            style={"description_width": "initial"},
            readout_format=".2f",
        )
        self.ghost_every.observe(self._on_ghosts, names="value")
        self.show_path = widgets.Checkbox(
            value=True, description="motion path", indent=False, layout=widgets.Layout(width="auto")
        )
        self.show_path.observe(self._on_show_path, names="value")
        self.follow = widgets.Checkbox(
            value=False,
            description="follow",
            indent=False,
            layout=widgets.Layout(width="auto"),
            tooltip="the camera follows the object (a close-up); off: the whole motion",
        )
        self.follow.observe(self._on_follow, names="value")

    def _build_key_controls(self) -> None:
        """Track and interpolation choosers, add and delete, the selected key's fields."""
        small = widgets.Layout(width="auto")
        self.track_chooser = widgets.Dropdown(description="track", layout=small)
        self.track_chooser.observe(self._on_track, names="value")
        self.interpolation_chooser = widgets.Dropdown(
            description="interpolation", layout=small, style={"description_width": "initial"}
        )
        self.interpolation_chooser.observe(self._on_interpolation, names="value")
        self.add_button = widgets.Button(
            description="Add key", icon="plus", tooltip="key the chosen track at the current time"
        )
        self.delete_button = widgets.Button(
            description="Delete key", icon="trash", tooltip="delete the selected key"
        )
        self.add_button.on_click(self._on_add)
        self.delete_button.on_click(self._on_delete)
        field = widgets.Layout(width="150px")
        style = {"description_width": "70px"}
        self.key_label = widgets.HTML(layout=widgets.Layout(width="170px"))
        self.key_time = widgets.FloatText(
            description="time (s)", step=0.1, layout=field, style=style
        )
        self.key_time.observe(self._on_key_time, names="value")
        self.key_fields = [
            widgets.FloatText(
                step=0.1, layout=widgets.Layout(width="170px"), style={"description_width": "85px"}
            )
            for _ in COMPONENT_COLORS
        ]
        for key_field in self.key_fields:
            key_field.observe(self._on_key_value, names="value")

    def _build_file_controls(self) -> None:
        """Load and save the animation, load a mesh, the bundled default, render a file."""
        self.animation_upload = widgets.FileUpload(
            accept=".json", multiple=False, description="Load animation"
        )
        self.animation_upload.observe(self._on_animation_upload, names="value")
        self.mesh_upload = widgets.FileUpload(
            accept=",".join(MESH_SUFFIXES), multiple=False, description="Load mesh"
        )
        self.mesh_upload.observe(self._on_mesh_upload, names="value")
        self.default_button = widgets.Button(
            description="Bundled default", icon="undo", tooltip="the bundled animation and airplane"
        )
        self.default_button.on_click(self._on_default)
        self.download = widgets.HTML()
        self.render_format = widgets.Dropdown(
            options=[("GIF", ".gif"), ("MP4", ".mp4")],
            value=".gif",
            layout=widgets.Layout(width="80px"),
        )
        self.render_button = widgets.Button(
            description="Render", icon="film", tooltip="render the animation to a file"
        )
        self.render_button.on_click(self._on_render)
        self.render_progress = widgets.IntProgress(
            min=0, max=1, value=0, layout=widgets.Layout(width="120px")
        )
        self.render_link = widgets.HTML()

    def _build_figure(self) -> None:
        with plot.lesson_style():
            fig = plot.new_figure((6.2, 4.9), dpi=80)
            margins = {"left": 0.17, "right": 0.96, "top": 0.94, "bottom": 0.11}
            grid = fig.add_gridspec(2, 1, height_ratios=[1.0, 1.8], hspace=0.45, **margins)
            self.timeline_ax = fig.add_subplot(grid[0])
            self.graph_ax = fig.add_subplot(grid[1], sharex=self.timeline_ax)
            plot.style_axes(
                self.timeline_ax, title="Timeline: click a key to select it, drag it to move it"
            )
            self.timeline_ax.tick_params(labelbottom=True)
            ax = self.timeline_ax
            self.timeline_keys = ax.plot(
                [], [], ls="none", marker="D", ms=6, color=plot.COLORS["key"], mec="white", mew=0.8
            )[0]
            self.timeline_selected = ax.plot(
                [], [], ls="none", marker="o", ms=13, mfc="none", mec=SELECTED_COLOR, mew=2.0
            )[0]
            self.timeline_cursor = ax.axvline(0.0, color=plot.COLORS["cursor"], lw=1.2)
            ax = self.graph_ax
            self.curve_lines = [ax.plot([], [], color=c, lw=1.6)[0] for c in COMPONENT_COLORS]
            self.key_marks = [
                ax.plot([], [], ls="none", marker="o", ms=6, color=c, mec="white", mew=0.8)[0]
                for c in COMPONENT_COLORS
            ]
            self.graph_selected = ax.plot(
                [], [], ls="none", marker="o", ms=12, mfc="none", mec=SELECTED_COLOR, mew=2.0
            )[0]
            self.graph_cursor = ax.axvline(0.0, color=plot.COLORS["cursor"], lw=1.2)
        self.figure = fig
        moving = [
            self.timeline_keys,
            self.timeline_selected,
            self.timeline_cursor,
            *self.curve_lines,
            *self.key_marks,
            self.graph_selected,
            self.graph_cursor,
        ]
        self.blitter = plot.Blitter(fig, moving)
        fig.canvas.mpl_connect("button_press_event", self._on_press)
        fig.canvas.mpl_connect("motion_notify_event", self._on_motion)
        fig.canvas.mpl_connect("button_release_event", self._on_release)

    def _build_scene(self, size) -> None:
        self.viewer = scene.Viewer(size=size)
        self.body = self.viewer.add_mesh(self.mesh)
        self._body_points = np.empty((self.mesh.vertices.shape[0], 3))
        self.ghosts = self.viewer.add_mesh(
            pv.PolyData(), smooth=False, color=scene.COLORS["ghost"], opacity=0.22
        )
        self.path = self.viewer.add_path(np.zeros((self.PATH_SAMPLES, 3)), width=2.5)
        self.path_keys = self.viewer.add_mesh(
            pv.PolyData(np.zeros((1, 3))),
            smooth=False,
            color=plot.COLORS["key"],
            render_points_as_spheres=True,
            point_size=7,
        )
        self._frame_camera()

    def _layout(self) -> widgets.Widget:
        def row(*children) -> widgets.HBox:
            return widgets.HBox(
                list(children), layout=widgets.Layout(flex_flow="row wrap", align_items="center")
            )

        self.figure.canvas.layout = widgets.Layout(width="auto")
        box = widgets.VBox(
            [
                row(self.viewer.widget, self.figure.canvas),
                row(
                    self.play, self.frame, self.clock, self.ghost_every, self.show_path, self.follow
                ),
                row(
                    self.track_chooser,
                    self.interpolation_chooser,
                    self.add_button,
                    self.delete_button,
                ),
                row(self.key_label, self.key_time, *self.key_fields),
                row(
                    self.animation_upload,
                    self.download,
                    self.mesh_upload,
                    self.default_button,
                    self.render_format,
                    self.render_button,
                    self.render_progress,
                    self.render_link,
                ),
                self.status,
            ]
        )
        box.add_class("kfanim-studio")
        return box

    def _frame_camera(self) -> None:
        """Point the camera at the whole motion (all frames and the dense path)."""
        times = np.linspace(0.0, max(self.animation.duration, 1e-9), self.PATH_SAMPLES)
        frame_motion(self.viewer, self.animation, self.mesh, times)

    # -- state -> widgets and pictures ----------------------------------------------------
    @property
    def track(self):
        """The track in the graph editor."""
        return self.animation.tracks[self.track_name]

    @property
    def last_frame(self) -> int:
        """The frame slider's last frame: the end of the animation."""
        return last_frame(self.animation)

    def _sync_controls(self) -> None:
        """Slider ranges, choosers and key fields from the current state (no callbacks)."""
        self._syncing = True
        try:
            fps = self.animation.fps
            self.play.interval = max(1, int(round(1000.0 / fps)))
            for control in (self.play, self.frame):
                control.max = self.last_frame
            frame = min(self.last_frame, int(round(self.time * fps)))
            self.frame.value = frame
            self.play.value = frame
            self.ghost_every.max = max(0.25, round(self.animation.duration / 2.0, 2))
            names = tuple(self.animation.tracks)
            if tuple(self.track_chooser.options) != names:
                self.track_chooser.options = names
            self.track_chooser.value = self.track_name
            track = self.track
            choices = tuple(track.INTERPOLATIONS[track.kind])
            if tuple(self.interpolation_chooser.options) != choices:
                self.interpolation_chooser.options = choices
            self.interpolation_chooser.value = track.interpolation
            self._sync_key_fields()
        finally:
            self._syncing = False

    def _sync_key_fields(self) -> None:
        was, self._syncing = self._syncing, True
        try:
            selected = self.selected
            self.delete_button.disabled = selected is None
            self.key_time.disabled = selected is None
            if selected is None:
                self.key_label.value = "<i>no key selected</i>"
                for key_field in self.key_fields:
                    key_field.layout.display = "none"
                return
            track = self.animation.tracks[selected[0]]
            index = selected[1]
            self.key_label.value = (
                f"<b>{html.escape(track.name)}</b> key {index + 1} of {len(track)}"
            )
            self.key_time.value = round(float(track.times[index]), 6)
            shown = to_display(track, track.values[index])
            labels = component_labels(track)
            for k, key_field in enumerate(self.key_fields):
                if k < track.dimension:
                    key_field.description = labels[k]
                    key_field.value = round(float(shown[k]), 6)
                    key_field.layout.display = None
                else:
                    key_field.layout.display = "none"
        finally:
            self._syncing = was

    def _refresh(self, full: bool = True) -> None:
        """Redraw everything that depends on the animation (after an edit or a load)."""
        if self.selected is not None:
            name, index = self.selected
            if name not in self.animation.tracks or index >= len(self.animation.tracks[name]):
                self.selected = None
        if self.track_name not in self.animation.tracks:
            self.track_name = _default_track(self.animation)
        self._sync_controls()
        self._update_timeline()
        limits_changed = self._update_graph(refit=full)
        self._update_path()
        if full:
            self._update_ghosts()
            self._update_download()
        self._show_time(redraw=limits_changed or full)

    def _update_timeline(self) -> None:
        tracks = list(self.animation.tracks.values())
        ax = self.timeline_ax
        xs = [track.times for track in tracks]
        ys = [np.full(len(track), row, dtype=float) for row, track in enumerate(tracks)]
        self.timeline_keys.set_data(np.concatenate(xs), np.concatenate(ys))
        ticks = list(range(len(tracks)))
        if list(ax.get_yticks()) != ticks or [t.get_text() for t in ax.get_yticklabels()] != [
            track.name for track in tracks
        ]:
            ax.set_yticks(ticks, [track.name for track in tracks])
            ax.set_ylim(len(tracks) - 0.5, -0.5)
        self._update_selected_markers()

    def _update_selected_markers(self) -> None:
        if self.selected is None:
            self.timeline_selected.set_data([], [])
            self.graph_selected.set_data([], [])
            return
        name, index = self.selected
        track = self.animation.tracks[name]
        row = list(self.animation.tracks).index(name)
        time = float(track.times[index])
        self.timeline_selected.set_data([time], [row])
        if name == self.track_name:
            shown = to_display(track, track.values[index])
            self.graph_selected.set_data(np.full(shown.size, time), shown)
        else:
            self.graph_selected.set_data([], [])

    def _update_graph(self, refit: bool) -> bool:
        """Curves and keys of the chosen track; returns True when the limits changed."""
        track = self.track
        duration = max(self.animation.duration, 1e-6)
        times = np.linspace(0.0, duration, self.GRAPH_SAMPLES)
        curves = to_display(track, track(times)).reshape(times.size, -1)
        keys = to_display(track, track.values)
        labels = component_labels(track)
        colors = component_colors(track)
        for k, (line, marks) in enumerate(zip(self.curve_lines, self.key_marks, strict=True)):
            visible = k < track.dimension
            line.set_visible(visible)
            marks.set_visible(visible)
            if visible:
                line.set_color(colors[k])
                marks.set_color(colors[k])
                marks.set_markeredgecolor("white")
                line.set_data(times, curves[:, k])
                marks.set_data(track.times, keys[:, k])
                line.set_label(labels[k])
        self._update_selected_markers()
        ax = self.graph_ax
        changed = False
        pad = 0.03 * duration
        if tuple(np.round(ax.get_xlim(), 9)) != tuple(np.round((-pad, duration + pad), 9)):
            ax.set_xlim(-pad, duration + pad)
            changed = True
        title = f"Graph editor: {track.name}, {track.interpolation}"
        if ax.get_title(loc="left") != title or refit:
            ax.set_title(title, loc="left", fontsize=9)
            unit = "angle (deg)" if track.kind == "orientation" else "value"
            ax.set_ylabel(unit, fontsize=8)
            ax.set_xlabel("time (s)", fontsize=8)
            handles = self.curve_lines[: track.dimension]
            ax.legend(
                handles,
                labels,
                loc="lower right",
                bbox_to_anchor=(1.0, 1.0),
                fontsize=7,
                ncols=len(labels),
                frameon=False,
                borderaxespad=0.1,
                handlelength=1.5,
            )
            ax.set_ylim(*plot.padded_limits(*self._range(curves, keys), margin=0.15))
            changed = True
        elif plot.fit_limits(ax, y=np.concatenate([curves.ravel(), keys.ravel()])):
            changed = True
        return changed

    @staticmethod
    def _range(*arrays) -> tuple[float, float]:
        data = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
        return float(data.min()), float(data.max())

    def _update_path(self) -> None:
        duration = max(self.animation.duration, 1e-9)
        times = np.linspace(0.0, duration, self.PATH_SAMPLES)
        points = np.asarray(self.animation.pose(times))[:, :3, 3]
        moves = np.ptp(points, axis=0).max() > 1e-9
        self.viewer.set_points(self.path, points)
        visible = bool(self.show_path.value and moves)
        self.viewer.set_visible(self.path, visible)
        if "position" in self.animation.tracks:
            keyed = self.animation.tracks["position"].times
        else:
            keyed = key_times(self.animation)
        marks = np.asarray(self.animation.pose(keyed))[:, :3, 3].reshape(-1, 3)
        self.path_keys.copy_from(pv.PolyData(marks))
        self.viewer.set_visible(self.path_keys, visible)

    def _update_ghosts(self) -> None:
        times = ghost_times(self.animation.duration, self.ghost_every.value, self.MAX_GHOSTS)
        if times.size == 0:
            self.ghosts.copy_from(pv.PolyData())
            self.viewer.set_visible(self.ghosts, False)
            return
        poses = np.asarray(self.animation.pose(times))
        count = self.mesh.vertices.shape[0]
        points = np.concatenate([self.mesh.transformed(p[:3, :3], p[:3, 3]) for p in poses])
        faces = np.concatenate([self.mesh.faces + k * count for k in range(times.size)])
        self.ghosts.copy_from(pv.PolyData.from_regular_faces(points, faces))
        self.viewer.set_visible(self.ghosts, True)

    def _update_download(self) -> None:
        text = dumps_animation(self.animation)
        name = _file_name(self.animation.name) + ".json"
        self.download.value = _data_link(
            text.encode("utf-8"), "application/json", name, "Save animation (JSON)"
        )

    def _show_time(self, redraw: bool = False) -> None:
        """The one per-frame update: pose the mesh, move both time cursors, blit."""
        pose = self.animation.pose(self.time)
        self.mesh.transformed(pose[:3, :3], pose[:3, 3], out=self._body_points)
        self.viewer.set_points(self.body, self._body_points)
        if self.follow.value:
            follow_camera(self.viewer.plotter.camera, pose[:3, 3], self.mesh.radius)
        self.viewer.plotter.renderer.reset_camera_clipping_range()
        self.viewer.render()
        for cursor in (self.timeline_cursor, self.graph_cursor):
            cursor.set_xdata([self.time, self.time])
        if redraw:
            self.blitter.full_redraw()
        else:
            self.blitter.update()
        self.clock.value = (
            f"t = {self.time:5.2f} s of {self.animation.duration:.2f} s "
            f"({self.animation.fps:g} fps)"
        )

    # -- the state and its one transaction ------------------------------------------------
    def state_snapshot(self) -> StudioState:
        """The whole state: what a refused edit leaves exactly as it was."""
        return StudioState(
            self.animation,
            self.mesh,
            self.time,
            self.selected,
            self.track_name,
            float(self.ghost_every.value),
            bool(self.show_path.value),
            bool(self.follow.value),
        )

    def restore(self, state: StudioState) -> None:
        """Go back to ``state`` (after a refused edit): data, controls and pictures."""
        moved = state.animation is not self.animation or state.mesh is not self.mesh
        self._shown_mesh = None  # rebuild the render model too: the failure may have been there
        self._swap(state, frame=moved)

    def _swap(self, state: StudioState, frame: bool = False, view: str = "full") -> None:
        """Make ``state`` the current one and show it: the only place the state changes.

        ``view`` says what to redraw: "full", "edit" (an edit while dragging), "selection" or
        "time". Run inside a transaction (``@transaction`` or ``@guarded``): if showing it
        fails, the transaction swaps the previous state back.
        """
        refit = state.track_name != self.track_name
        with self.restoring():
            self.animation, self.mesh = state.animation, state.mesh
            self.time, self.selected, self.track_name = state.time, state.selected, state.track_name
            self.ghost_every.value = state.ghost_every
            self.show_path.value = state.show_path
            self.follow.value = state.follow
        if self.mesh is not self._shown_mesh:
            self.body.copy_from(scene.polydata(self.mesh))
            self._body_points = np.empty((self.mesh.vertices.shape[0], 3))
            self._shown_mesh = self.mesh
        if frame and not self.follow.value:
            self._frame_camera()
        if view == "time":
            self._sync_controls()
            self._show_time()
        elif view == "selection":
            self._sync_controls()
            self._update_graph(refit=refit)
            self._update_timeline()
            self._show_time(redraw=refit)
        else:
            self._refresh(full=view == "full")

    def _checked_state(self, **changes) -> StudioState:
        """The current state with ``changes``, validated (animation, selection, time, ...)."""
        state = self.state_snapshot()._replace(**changes)
        if state.animation is not self.animation:
            check_animation(state.animation)
        if state.mesh is not self.mesh:
            check_mesh(state.mesh)
        tracks = state.animation.tracks
        if state.track_name not in tracks:
            state = state._replace(track_name=_default_track(state.animation))
        if state.selected is not None:
            name, index = state.selected
            if name not in tracks or not 0 <= index < len(tracks[name]):
                state = state._replace(selected=None)
        time = _finite_number(state.time, "time")
        return state._replace(time=float(np.clip(time, 0.0, state.animation.duration)))

    def _commit(self, message: str | None = None, frame=False, view="full", **changes) -> None:
        """Validate the state with ``changes``, swap it in, show it; then say what was done."""
        self._swap(self._checked_state(**changes), frame=frame, view=view)
        if "animation" in changes:
            self.edits += 1
        if message:
            self.show_info(message)

    # -- editing (each is one transaction; the model's methods build the new animation) --
    @transaction("set the time")
    def set_time(self, time: float) -> None:
        """Show the animation at ``time`` (s), clamped to [0, duration]."""
        time = _finite_number(time, "time")
        self._commit(time=float(np.clip(time, 0.0, self.animation.duration)), view="time")

    @transaction(lambda self, track_name, index: f"select key {index!r} of {track_name!r}")
    def select_key(self, track_name: str, index: int) -> None:
        """Select key ``index`` of a track (its values go into the key fields)."""
        if not isinstance(track_name, str) or track_name not in self.animation.tracks:
            raise KeyframeError(
                f"there is no track {track_name!r}; tracks: {', '.join(self.animation.tracks)}"
            )
        track = self.animation.tracks[track_name]
        integer = isinstance(index, int | np.integer) and not isinstance(index, bool)
        if not integer or not 0 <= index < len(track):
            raise KeyframeError(
                f"track {track_name!r} has keys 0 to {len(track) - 1}; got index = {index!r}"
            )
        self._commit(selected=(track_name, int(index)), track_name=track_name, view="selection")

    @transaction("choose a track")
    def choose_track(self, track_name: str) -> None:
        """Show ``track_name`` in the graph editor (the selection is kept on that track only)."""
        if not isinstance(track_name, str) or track_name not in self.animation.tracks:
            raise KeyframeError(
                f"there is no track {track_name!r}; tracks: {', '.join(self.animation.tracks)}"
            )
        selected = self.selected if self.selected and self.selected[0] == track_name else None
        self._commit(track_name=track_name, selected=selected)

    def _selected_track(self):
        if self.selected is None:
            raise KeyframeError("select a key first: click one in the timeline or graph editor")
        name, index = self.selected
        return self.animation.tracks[name], index

    @transaction(lambda self: f"add a key to {self.track_name}")
    def add_key(self) -> None:
        """Key the chosen track at the current time with its current (interpolated) value."""
        track = self.track
        time = round(self.time, 9)
        same = np.flatnonzero(np.abs(track.times - time) <= KEY_TIME_TOLERANCE)
        if same.size:  # nothing to add: the key is there already
            index = int(same[0])
            self._commit(
                f"{track.name} has a key at {time:.2f} s already (key {index + 1}): selected it",
                selected=(track.name, index),
                view="selection",
            )
            return
        new = track.with_key(time, track(time))
        index = int(np.argmin(np.abs(new.times - time)))
        self._commit(
            f"added a key to {track.name} at {time:.2f} s (key {index + 1} of {len(new)})",
            animation=self.animation.with_track(new),
            selected=(track.name, index),
        )

    @transaction("delete the selected key")
    def delete_key(self) -> None:
        """Delete the selected key."""
        track, index = self._selected_track()
        new = track.without_key(index)
        self._commit(
            f"deleted key {index + 1} of {track.name}",
            animation=self.animation.with_track(new),
            selected=None,
        )

    @transaction(
        lambda self, *args, **kwargs: (
            "move the selected key"
            if self.selected is None
            else f"move key {self.selected[1] + 1} of {self.selected[0]}"
        )
    )
    def move_key(self, time: float | None = None, value=None) -> None:
        """Move the selected key to ``time`` and/or give it ``value`` (data units: radians)."""
        track, index = self._selected_track()
        time = float(track.times[index]) if time is None else _finite_number(time, "time")
        if time > MAX_KEY_TIME:
            raise KeyframeError(
                f"track {track.name!r}: time = {time:g} s is later than the studio's latest key "
                f"time, {MAX_KEY_TIME:g} s"
            )
        value = None if value is None else _row_value(track, value)
        new = track.with_key_moved(index, time, value)
        new_index = int(np.argmin(np.abs(new.times - time)))
        self._commit(
            animation=self.animation.with_track(new),
            selected=(track.name, new_index),
            view="full" if self._drag is None else "edit",
        )

    @transaction(lambda self, name: f"{self.track_name}: {name!r} interpolation")
    def set_interpolation(self, name: str) -> None:
        """Interpolate the chosen track with ``name`` (one of ``Track.INTERPOLATIONS``)."""
        track = self.track
        choices = track.INTERPOLATIONS[track.kind]
        if not isinstance(name, str) or name not in choices:
            raise KeyframeError(
                f"interpolation = {name!r} is not one for a {track.kind} track; use one of "
                f"{', '.join(choices)}"
            )
        new = track.with_interpolation(name)
        self._commit(
            f"{track.name}: {name} interpolation", animation=self.animation.with_track(new)
        )

    @transaction("set the onion skin")
    def set_ghosts(self, every: float) -> None:
        """Show a ghost of the mesh every ``every`` seconds (0: none)."""
        every = _finite_number(every, "ghosts every")
        if not self.ghost_every.min <= every <= self.ghost_every.max:
            raise KeyframeError(
                f"ghosts every = {every:g} s must lie in {self.ghost_every.min:g} to "
                f"{self.ghost_every.max:g} s"
            )
        self._commit(f"a ghost every {every:g} s" if every > 0 else "no ghosts", ghost_every=every)

    @transaction("load an animation file")
    def load_animation_bytes(self, data: bytes, name: str = "<upload>") -> None:
        """Replace the animation by the one in ``data`` (validated); unchanged if invalid."""
        name = _printable(str(name))
        if len(data) > self.MAX_ANIMATION_BYTES:
            raise KeyframeError(
                f"{name}: the file is too large: {len(data):,} bytes; the studio takes at most "
                f"{self.MAX_ANIMATION_BYTES:,}"
            )
        animation = loads_animation(bytes(data), source=name, max_bytes=self.MAX_ANIMATION_BYTES)
        try:
            check_animation(animation)
        except KeyframeError as exc:
            raise KeyframeError(f"{name}: {exc}") from exc
        self._open(animation, f"loaded {name}")

    @transaction("open the animation")
    def set_animation(self, animation: Animation, message: str | None = None) -> None:
        """Start over with another animation (selection cleared, camera framed anew)."""
        self._open(animation, message or f"animation {_printable(animation.name)!r}")

    def _open(self, animation: Animation, message: str) -> None:
        if not isinstance(animation, Animation):
            raise TypeError(f"expected an Animation; got {type(animation).__name__}")
        self._commit(
            message,
            frame=True,
            animation=animation,
            selected=None,
            time=min(self.time, animation.duration),
        )

    @transaction("load a mesh file")
    def load_mesh_bytes(self, data: bytes, name: str) -> None:
        """Replace the mesh by the OBJ, PLY or STL file in ``data``; unchanged if invalid."""
        name = _printable(str(name))
        suffix = Path(name).suffix.lower()
        if suffix not in MESH_SUFFIXES:
            raise ValueError(
                f"{name}: a mesh file must end in {', '.join(MESH_SUFFIXES)}; got {suffix!r}"
            )
        if len(data) > self.MAX_MESH_BYTES:
            raise ValueError(
                f"{name}: the file is too large: {len(data):,} bytes; the studio takes at most "
                f"{self.MAX_MESH_BYTES:,}"
            )
        path = Path(self._scratch.name) / f"upload{suffix}"
        path.write_bytes(bytes(data))
        try:
            mesh = load_mesh(path)
        except ValueError as exc:
            raise ValueError(str(exc).replace(str(path), name)) from None
        finally:
            path.unlink(missing_ok=True)
        self._show_mesh(mesh, f"loaded mesh {name}: {mesh.vertices.shape[0]} vertices")

    @transaction("show the mesh")
    def set_mesh(self, mesh: Mesh, message: str | None = None) -> None:
        """Show another mesh (the render model is rebuilt; the animation stays)."""
        self._show_mesh(mesh, message)

    def _show_mesh(self, mesh: Mesh, message: str | None) -> None:
        if not isinstance(mesh, Mesh):
            raise TypeError(f"expected a Mesh; got {type(mesh).__name__}")
        self._commit(message, frame=True, mesh=mesh)

    @transaction("start over with the bundled default")
    def start_over(self) -> None:
        """The bundled animation and airplane, time 0, no ghosts: from any state."""
        animation = default_animation()
        self._commit(
            "the bundled default animation and airplane",
            frame=True,
            animation=animation,
            mesh=default_mesh(),
            time=0.0,
            selected=None,
            track_name=_default_track(animation),
            ghost_every=0.0,
            show_path=True,
            follow=False,
        )

    def render_file(self, suffix: str = ".gif", size: tuple[int, int] | None = None) -> Path:
        """Render the animation to a GIF or MP4 in the studio's scratch folder; offer it."""
        name = _file_name(self.animation.name) + suffix
        path = Path(self._scratch.name) / name
        self.render_progress.value = 0

        def progress(done: int, total: int) -> None:
            self.render_progress.max = total
            self.render_progress.value = done

        render_animation(
            self.animation, self.mesh, path, size=size or self.RENDER_SIZE, progress=progress
        )
        mime = "image/gif" if suffix == ".gif" else "video/mp4"
        self.render_link.value = _data_link(path.read_bytes(), mime, name, f"Download {name}")
        self.last_render = path
        self.show_info(f"rendered {name}: {path.stat().st_size / 1024:.0f} kB")
        return path

    # -- callbacks (guarded: one transaction each; an error becomes the message line) -----
    @in_scene_thread
    @guarded
    def show_frame(self) -> None:
        """Show the current time (the frame slider's callback, in the scene's thread)."""
        self._show_time()

    @in_scene_thread
    @guarded
    def _on_track(self, change) -> None:
        if not self._syncing:
            self.choose_track(change["new"])

    @in_scene_thread
    @guarded
    def _on_interpolation(self, change) -> None:
        if not self._syncing and change["new"] != self.track.interpolation:
            self.set_interpolation(change["new"])

    @in_scene_thread
    @guarded
    def _on_add(self, _button) -> None:
        self.add_key()

    @in_scene_thread
    @guarded
    def _on_delete(self, _button) -> None:
        self.delete_key()

    @in_scene_thread
    @guarded
    def _on_key_time(self, change) -> None:
        if not self._syncing and self.selected is not None:
            self.move_key(time=change["new"])

    @in_scene_thread
    @guarded
    def _on_key_value(self, change) -> None:
        if self._syncing or self.selected is None:
            return
        track, index = self._selected_track()
        component = self.key_fields.index(change["owner"])
        shown = to_display(track, track.values[index]).copy()
        shown[component] = change["new"]
        self.move_key(value=from_display(track, shown))

    @in_scene_thread
    @guarded
    def _on_ghosts(self, change) -> None:
        if not self._syncing:
            self.set_ghosts(change["new"])

    @in_scene_thread
    @guarded
    def _on_follow(self, change) -> None:
        if self._syncing:
            return
        if not change["new"]:
            self._frame_camera()
        self._show_time()

    @in_scene_thread
    @guarded
    def _on_show_path(self, change) -> None:
        if self._syncing:
            return
        self._update_path()
        self._show_time()

    def _take_upload(self, change, upload: widgets.FileUpload, load) -> None:
        """Pass the uploaded file's bytes and name to ``load``, then empty the upload button."""
        if not change["new"]:
            return
        try:
            entry = change["new"][0]
            name = entry.get("name", "<upload>") if isinstance(entry, dict) else "<upload>"
            content = entry["content"] if isinstance(entry, dict) else entry
            try:
                data = bytes(content)
            except (TypeError, ValueError) as exc:
                raise KeyframeError(f"{_printable(str(name))}: the upload holds no bytes") from exc
            load(data, str(name))
        finally:
            with self.restoring():
                upload.value = ()

    @in_scene_thread
    @guarded
    def _on_animation_upload(self, change) -> None:
        self._take_upload(change, self.animation_upload, self.load_animation_bytes)

    @in_scene_thread
    @guarded
    def _on_mesh_upload(self, change) -> None:
        self._take_upload(change, self.mesh_upload, self.load_mesh_bytes)

    @in_scene_thread
    @guarded
    def _on_default(self, _button) -> None:
        self.start_over()

    @guarded
    def _on_render(self, _button) -> None:
        self.render_button.disabled = True
        try:
            self.render_file(self.render_format.value)
        finally:
            self.render_button.disabled = False

    # -- mouse on the timeline and the graph editor ---------------------------------------
    def _pick_timeline(self, event) -> tuple[str, int] | None:
        tracks = list(self.animation.tracks.values())
        points = np.concatenate(
            [np.column_stack([t.times, np.full(len(t), row)]) for row, t in enumerate(tracks)]
        )
        owners = [(t.name, i) for t in tracks for i in range(len(t))]
        distance = plot.pixel_distance(self.timeline_ax, points, event.x, event.y)
        best = int(np.argmin(distance))
        return owners[best] if distance[best] <= self.PICK_PIXELS else None

    def _pick_graph(self, event) -> tuple[int, int] | None:
        track = self.track
        shown = to_display(track, track.values)
        best = None
        for component in range(track.dimension):
            points = np.column_stack([track.times, shown[:, component]])
            distance = plot.pixel_distance(self.graph_ax, points, event.x, event.y)
            index = int(np.argmin(distance))
            if distance[index] <= self.PICK_PIXELS and (best is None or distance[index] < best[0]):
                best = (float(distance[index]), index, component)
        return None if best is None else best[1:]

    @in_scene_thread
    @guarded
    def _on_press(self, event) -> None:
        if event.button != 1 or event.inaxes is None or event.xdata is None:
            return
        if event.inaxes is self.timeline_ax:
            hit = self._pick_timeline(event)
            if hit is not None:
                self.select_key(*hit)
                self._drag = ("timeline", None)
                return
        elif event.inaxes is self.graph_ax:
            hit = self._pick_graph(event)
            if hit is not None:
                self.select_key(self.track_name, hit[0])
                self._drag = ("graph", hit[1])
                return
        self.set_time(snap_time(event.xdata, self.animation.fps))

    @in_scene_thread
    @guarded
    def _on_motion(self, event) -> None:
        if self._drag is None or event.xdata is None or self.selected is None:
            return
        where, component = self._drag
        axes = self.timeline_ax if where == "timeline" else self.graph_ax
        if event.inaxes is not axes:
            return
        time = snap_time(event.xdata, self.animation.fps)
        track, index = self._selected_track()
        if where == "timeline":
            if abs(time - float(track.times[index])) > 1e-12:
                self.move_key(time=time)
            return
        shown = to_display(track, track.values[index]).copy()
        shown[component] = round(float(event.ydata), 4)
        self.move_key(time=time, value=from_display(track, shown))

    @in_scene_thread
    @guarded
    def _on_release(self, event) -> None:
        if self._drag is None:
            return
        self._drag = None
        self._refresh(full=True)

    # -- the static picture ---------------------------------------------------------------
    def snapshot_png(self) -> bytes:
        """The 3D view and the timeline side by side (the static picture of the app)."""
        from PIL import Image

        scene_image = Image.fromarray(self.viewer.pixels())
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.figure.dpi)
        figure_image = Image.open(io.BytesIO(buffer.getvalue())).convert("RGB")
        height = max(scene_image.height, figure_image.height)
        both = Image.new("RGB", (scene_image.width + figure_image.width, height), "white")
        both.paste(scene_image, (0, 0))
        both.paste(figure_image, (scene_image.width, 0))
        out = io.BytesIO()
        both.save(out, format="png")
        return out.getvalue()

    def __repr__(self) -> str:
        return (
            f"<Keyframe Studio: {self.animation.name or 'animation'}, "
            f"{len(self.animation.tracks)} tracks, {self.animation.duration:g} s; "
            "run the notebook (or `make app`) to use it>"
        )
