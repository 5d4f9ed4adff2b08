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

Every edit goes through the immutable ``Track`` / ``Animation`` methods: an invalid edit raises
``KeyframeError``, the studio shows its message and keeps its current animation. Every callback
runs through ``@guarded``, so nothing raises into the page.
"""

from __future__ import annotations

import base64
import html
import io
import re
import tempfile
from pathlib import Path

import ipywidgets as widgets
import numpy as np
import pyvista as pv

from . import plot, scene
from .keyframes import (
    Animation,
    KeyframeError,
    default_animation,
    dumps_animation,
    loads_animation,
)
from .mesh import Mesh, default_mesh, load_mesh
from .render import follow_camera, frame_motion, render_animation
from .widgets._base import Explorer, guarded, in_scene_thread
from .widgets.application import FramePlayer

__all__ = [
    "Studio",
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
        self.animation = animation
        self.mesh = mesh
        self.time = 0.0
        self.selected: tuple[str, int] | None = None
        self.track_name = self._default_track()
        self.edits = 0
        self.last_render: Path | None = None
        self._syncing = False
        self._drag: tuple | None = None
        self._scratch = tempfile.TemporaryDirectory(prefix="kfanim-studio-")
        self._build_controls()
        self._build_figure()
        self._build_scene(size)
        self.view = self._layout()
        self._sync_controls()
        self._refresh(full=True)
        self.show_info(
            "Scrub or play the time; click a key to select it, drag it to move it; "
            "'Add key' keys the chosen track at the current time."
        )

    # -- building ------------------------------------------------------------------------
    def _default_track(self) -> str:
        names = list(self.animation.tracks)
        if not names:
            raise KeyframeError("the studio needs an animation with at least one track")
        return "position" if "position" in names else names[0]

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
        return max(1, int(round(self.animation.duration * self.animation.fps)))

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
            self.track_name = self._default_track()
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

    # -- editing (each goes through one immutable method) ---------------------------------
    def _commit(self, animation: Animation, message: str | None = None, full: bool = True):
        """Make ``animation`` the current one (the only place it changes) and redraw."""
        if not isinstance(animation, Animation):
            raise TypeError(f"expected an Animation; got {type(animation).__name__}")
        self.animation = animation
        self.edits += 1
        self._refresh(full=full)
        if message:
            self.show_info(message)

    def set_time(self, time: float) -> None:
        """Show the animation at ``time`` (s), clamped to [0, duration]."""
        self._move_sliders(time)
        self._show_time()

    def select_key(self, track_name: str, index: int) -> None:
        """Select key ``index`` of a track (its values go into the key fields)."""
        if track_name not in self.animation.tracks:
            raise KeyframeError(
                f"there is no track {track_name!r}; tracks: {', '.join(self.animation.tracks)}"
            )
        track = self.animation.tracks[track_name]
        if not isinstance(index, int | np.integer) or not 0 <= index < len(track):
            raise KeyframeError(
                f"track {track_name!r} has keys 0 to {len(track) - 1}; got index = {index!r}"
            )
        index = int(index)
        self.selected = (track_name, index)
        if track_name != self.track_name:
            self.track_name = track_name
            self._sync_controls()
            self._update_graph(refit=True)
            self._update_timeline()
            self._show_time(redraw=True)
        else:
            self._sync_key_fields()
            self._update_selected_markers()
            self.blitter.update()

    def _selected_track(self):
        if self.selected is None:
            raise KeyframeError("select a key first: click one in the timeline or graph editor")
        name, index = self.selected
        return self.animation.tracks[name], index

    def add_key(self) -> None:
        """Key the chosen track at the current time with its current (interpolated) value."""
        track = self.track
        time = round(self.time, 9)
        new = track.with_key(time, track(time))
        index = int(np.argmin(np.abs(new.times - time)))
        self.selected = (track.name, index)
        self._commit(self.animation.with_track(new), f"added a key to {track.name} at {time:.2f} s")

    def delete_key(self) -> None:
        """Delete the selected key."""
        track, index = self._selected_track()
        new = track.without_key(index)
        self.selected = None
        self._commit(self.animation.with_track(new), f"deleted key {index + 1} of {track.name}")

    def move_key(self, time: float | None = None, value=None) -> None:
        """Move the selected key to ``time`` and/or give it ``value`` (data units: radians)."""
        track, index = self._selected_track()
        time = float(track.times[index]) if time is None else float(time)
        value = None if value is None else _row_value(track, value)
        new = track.with_key_moved(index, time, value)
        new_index = int(np.argmin(np.abs(new.times - time)))
        candidate = self.animation.with_track(new)
        self.selected = (track.name, new_index)
        self._commit(candidate, full=self._drag is None)

    def set_interpolation(self, name: str) -> None:
        """Interpolate the chosen track with ``name`` (one of ``Track.INTERPOLATIONS``)."""
        track = self.track
        new = track.with_interpolation(name)
        self._commit(self.animation.with_track(new), f"{track.name}: {name} interpolation")

    def load_animation_bytes(self, data: bytes, name: str = "<upload>") -> None:
        """Replace the animation by the one in ``data`` (validated); unchanged if invalid."""
        if len(data) > self.MAX_ANIMATION_BYTES:
            raise KeyframeError(
                f"{name}: the file is too large: {len(data):,} bytes; the studio takes at most "
                f"{self.MAX_ANIMATION_BYTES:,}"
            )
        animation = loads_animation(bytes(data), source=name, max_bytes=self.MAX_ANIMATION_BYTES)
        self.set_animation(animation, f"loaded {name}")

    def set_animation(self, animation: Animation, message: str | None = None) -> None:
        """Start over with another animation (selection cleared, camera framed anew)."""
        if not isinstance(animation, Animation):
            raise TypeError(f"expected an Animation; got {type(animation).__name__}")
        if not animation.tracks:
            raise KeyframeError("the studio needs an animation with at least one track")
        self.selected = None
        previous, self.animation = self.animation, animation
        self.track_name = (
            self._default_track() if self.track_name not in animation.tracks else self.track_name
        )
        self.time = min(self.time, animation.duration)
        try:
            self._frame_camera()
        except Exception:
            self.animation = previous
            raise
        self._commit(animation, message or f"animation {animation.name!r}")

    def load_mesh_bytes(self, data: bytes, name: str) -> None:
        """Replace the mesh by the OBJ, PLY or STL file in ``data``; unchanged if invalid."""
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
        self.set_mesh(mesh, f"loaded mesh {name}: {mesh.vertices.shape[0]} vertices")

    def set_mesh(self, mesh: Mesh, message: str | None = None) -> None:
        """Show another mesh (the render model is rebuilt; the animation stays)."""
        if not isinstance(mesh, Mesh):
            raise TypeError(f"expected a Mesh; got {type(mesh).__name__}")
        self.body.copy_from(scene.polydata(mesh))
        self.mesh = mesh
        self._body_points = np.empty((mesh.vertices.shape[0], 3))
        self._frame_camera()
        self._update_ghosts()
        self._show_time()
        if message:
            self.show_info(message)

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

    # -- callbacks (guarded: an error becomes the message line) ---------------------------
    @in_scene_thread
    @guarded
    def show_frame(self) -> None:
        """Show the current time (the frame slider's callback, in the scene's thread)."""
        self._show_time()

    @in_scene_thread
    @guarded
    def _on_track(self, change) -> None:
        if self._syncing or change["new"] is None:
            return
        self.track_name = change["new"]
        if self.selected is not None and self.selected[0] != self.track_name:
            self.selected = None
        self._refresh(full=False)
        self._update_graph(refit=True)
        self._show_time(redraw=True)

    @in_scene_thread
    @guarded
    def _on_interpolation(self, change) -> None:
        if self._syncing or change["new"] is None or change["new"] == self.track.interpolation:
            return
        try:
            self.set_interpolation(change["new"])
        finally:
            self._sync_controls()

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
        if self._syncing or self.selected is None:
            return
        try:
            self.move_key(time=change["new"])
        finally:
            self._sync_key_fields()

    @in_scene_thread
    @guarded
    def _on_key_value(self, change) -> None:
        if self._syncing or self.selected is None:
            return
        try:
            track, index = self._selected_track()
            component = self.key_fields.index(change["owner"])
            shown = to_display(track, track.values[index]).copy()
            shown[component] = change["new"]
            self.move_key(value=from_display(track, shown))
        finally:
            self._sync_key_fields()

    @in_scene_thread
    @guarded
    def _on_ghosts(self, change) -> None:
        self._update_ghosts()
        self._show_time()

    @in_scene_thread
    @guarded
    def _on_follow(self, change) -> None:
        if not change["new"]:
            self._frame_camera()
        self._show_time()

    @in_scene_thread
    @guarded
    def _on_show_path(self, change) -> None:
        self._update_path()
        self._show_time()

    def _take_upload(self, change, upload: widgets.FileUpload, load) -> None:
        """Pass the uploaded file's bytes and name to ``load``, then empty the upload button."""
        if not change["new"]:
            return
        entry = change["new"][0]
        try:
            load(bytes(entry["content"]), str(entry.get("name", "<upload>")))
        finally:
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
        self.set_mesh(default_mesh())
        self.set_animation(default_animation(), "the bundled default animation and airplane")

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
