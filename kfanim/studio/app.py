"""The Studio class: the parts (timeline, graph editor, 3D view, files, render) composed.

The Studio holds the state (``StudioState``, see ``state.py``) and the small helper objects
that draw it; every edit is a ``@transaction`` that ends in ``_commit`` -> ``_swap``.
"""

from __future__ import annotations

import html
import tempfile
from pathlib import Path

import ipywidgets as widgets
import numpy as np

from .. import plot
from ..keyframes import KEY_TIME_TOLERANCE, Animation, KeyframeError, default_animation
from ..mesh import Mesh, default_mesh
from ..widgets._base import Explorer, _printable, guarded, in_scene_thread, transaction
from ..widgets.player import FramePlayer
from .files import (
    MAX_ANIMATION_BYTES,
    MAX_GLTF_BYTES,
    MAX_MESH_BYTES,
    FileControls,
    read_animation,
    read_gltf,
    read_mesh,
)
from .graph_editor import GraphEditor
from .mouse import MouseEditing
from .render import RenderControls, render_outcome
from .state import (
    COMPONENT_COLORS,
    GRAPH_SAMPLES,
    MAX_KEY_TIME,
    PATH_SAMPLES,
    StudioState,
    check_animation,
    check_mesh,
    checked_state,
    component_labels,
    default_track,
    finite_number,
    from_display,
    last_frame,
    row_value,
    to_display,
)
from .tasks import TASKS, TaskPanel
from .timeline import Timeline
from .viewer import SceneView


class Studio(MouseEditing, FramePlayer, Explorer):
    """The Keyframe Studio (see ``kfanim.studio``). Display it as a cell's last expression.

    Attributes a script or a test may use: ``animation`` (the current, immutable Animation),
    ``mesh``, ``time`` (s), ``track_name`` (the track in the graph editor), ``selected``
    (``(track name, key index)`` or None), ``viewer`` (the 3D ``kfanim.scene.Viewer``) and
    the widgets (``play``, ``frame``, ``add_button``, ...). The parts: ``timeline``,
    ``graph`` (the graph editor), ``scene_view`` (3D), ``files``, ``renderer`` and ``tasks`` (the
    Tasks panel; ``start_task(i)`` and ``check_task(i)`` do what its buttons do).
    """

    PATH_SAMPLES = PATH_SAMPLES
    GRAPH_SAMPLES = GRAPH_SAMPLES
    MAX_GHOSTS = 16
    MAX_ANIMATION_BYTES = MAX_ANIMATION_BYTES
    MAX_MESH_BYTES = MAX_MESH_BYTES
    MAX_GLTF_BYTES = MAX_GLTF_BYTES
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
        self.track_name = default_track(animation)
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
        self._build_view_controls()
        self._build_key_controls()
        self.files = FileControls(
            self._on_animation_upload, self._on_mesh_upload, self._on_default,
            self.MAX_ANIMATION_BYTES, self.MAX_MESH_BYTES,
            on_gltf_upload=self._on_gltf_upload, max_gltf_bytes=self.MAX_GLTF_BYTES,
        )  # fmt: skip
        self.renderer = RenderControls(self._on_render, self._on_cancel_render)
        self.tasks = TaskPanel(self._on_task_start, self._on_task_check)
        for name in (
            "animation_upload", "mesh_upload", "default_button", "download", "gltf_upload",
            "gltf_download",
        ):  # fmt: skip
            setattr(self, name, getattr(self.files, name))
        for name in ("render_format", "render_button", "render_progress", "render_link"):
            setattr(self, name, getattr(self.renderer, name))
        self.cancel_button = self.renderer.cancel_button

    def _build_time_controls(self) -> None:
        """Play, the frame slider and the clock."""
        self._build_player(1, "380px", tooltip="play the animation")
        self.clock = widgets.HTML(layout=widgets.Layout(width="220px"))

    def _build_view_controls(self) -> None:
        """The onion skin, the path switch and the follow camera."""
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

    def _build_figure(self) -> None:
        """One figure: the timeline above the graph editor (time axes shared), blitted."""
        with plot.lesson_style():
            fig = plot.new_figure((6.2, 4.9), dpi=80)
            margins = {"left": 0.17, "right": 0.96, "top": 0.94, "bottom": 0.11}
            grid = fig.add_gridspec(2, 1, height_ratios=[1.0, 1.8], hspace=0.45, **margins)
            self.timeline = Timeline(fig.add_subplot(grid[0]))
            self.graph = GraphEditor(fig.add_subplot(grid[1], sharex=self.timeline.ax))
        plot.readable_text(fig)  # no text under 11 px: the Studio is projected in class
        self.figure = fig
        self.timeline_ax, self.graph_ax = self.timeline.ax, self.graph.ax
        self.timeline_keys = self.timeline.keys
        self.timeline_selected = self.timeline.selected
        self.timeline_cursor = self.timeline.cursor
        self.curve_lines, self.key_marks = self.graph.curve_lines, self.graph.key_marks
        self.graph_selected, self.graph_cursor = self.graph.selected, self.graph.cursor
        self.blitter = plot.Blitter(fig, [*self.timeline.artists, *self.graph.artists])
        fig.canvas.mpl_connect("button_press_event", self._on_press)
        fig.canvas.mpl_connect("motion_notify_event", self._on_motion)
        fig.canvas.mpl_connect("button_release_event", self._on_release)

    def _build_scene(self, size) -> None:
        self.scene_view = SceneView(self.mesh, size)
        self.viewer = self.scene_view.viewer
        self.body, self.ghosts = self.scene_view.body, self.scene_view.ghosts
        self.path, self.path_keys = self.scene_view.path, self.scene_view.path_keys
        self._frame_camera()

    @property
    def _body_points(self) -> np.ndarray:
        """The posed mesh's vertices (written in place every frame)."""
        return self.scene_view.body_points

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
                    self.gltf_upload,
                    self.gltf_download,
                    self.mesh_upload,
                    self.default_button,
                    *self.renderer.widgets,
                ),
                self.status,
                self.tasks.panel,
            ]
        )
        box.add_class("kfanim-studio")
        return box

    def _frame_camera(self) -> None:
        """Point the camera at the whole motion (all frames and the dense path)."""
        self.scene_view.frame_camera(self.animation, self.mesh)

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
            self.track_name = default_track(self.animation)
        self._sync_controls()
        self._update_timeline()
        limits_changed = self._update_graph(refit=full)
        self._update_path()
        if full:
            self._update_ghosts()
            self.files.update_download(self.animation, self.mesh)
        self._show_time(redraw=limits_changed or full)

    def _update_timeline(self) -> None:
        self.timeline.update(self.animation)
        self._update_selected_markers()

    def _update_selected_markers(self) -> None:
        self.timeline.show_selected(self.animation, self.selected)
        self.graph.show_selected(self.animation, self.selected, self.track_name)

    def _update_graph(self, refit: bool) -> bool:
        """Curves and keys of the chosen track; returns True when the limits changed."""
        duration = max(self.animation.duration, 1e-6)
        shown = self.graph.update(self.track, duration)
        self._update_selected_markers()
        return self.graph.fit(self.track, duration, shown, refit)

    def _update_path(self) -> None:
        self.scene_view.update_path(self.animation, self.show_path.value)

    def _update_ghosts(self) -> None:
        self.scene_view.update_ghosts(
            self.animation, self.mesh, self.ghost_every.value, self.MAX_GHOSTS
        )

    def _show_time(self, redraw: bool = False) -> None:
        """The one per-frame update: pose the mesh, move both time cursors, blit."""
        pose = self.animation.pose(self.time)
        self.scene_view.show_pose(pose, self.mesh, self.follow.value)
        for cursor in (self.timeline.cursor, self.graph.cursor):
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
            self.scene_view.show_mesh(self.mesh)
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

    def _commit(self, message: str | None = None, frame=False, view="full", **changes) -> None:
        """Validate the state with ``changes``, swap it in, show it; then say what was done."""
        self._swap(checked_state(self.state_snapshot(), **changes), frame=frame, view=view)
        if "animation" in changes:
            self.edits += 1
        if message:
            self.show_info(message)

    # -- editing (each is one transaction; the model's methods build the new animation) --
    @transaction("set the time")
    def set_time(self, time: float) -> None:
        """Show the animation at ``time`` (s), clamped to [0, duration]."""
        time = finite_number(time, "time")
        self._commit(time=float(np.clip(time, 0.0, self.animation.duration)), view="time")

    def _existing_track(self, track_name: str):
        if not isinstance(track_name, str) or track_name not in self.animation.tracks:
            raise KeyframeError(
                f"there is no track {track_name!r}; tracks: {', '.join(self.animation.tracks)}"
            )
        return self.animation.tracks[track_name]

    @transaction(lambda self, track_name, index: f"select key {index!r} of {track_name!r}")
    def select_key(self, track_name: str, index: int) -> None:
        """Select key ``index`` of a track (its values go into the key fields)."""
        track = self._existing_track(track_name)
        integer = isinstance(index, int | np.integer) and not isinstance(index, bool)
        if not integer or not 0 <= index < len(track):
            raise KeyframeError(
                f"track {track_name!r} has keys 0 to {len(track) - 1}; got index = {index!r}"
            )
        self._commit(selected=(track_name, int(index)), track_name=track_name, view="selection")

    @transaction("choose a track")
    def choose_track(self, track_name: str) -> None:
        """Show ``track_name`` in the graph editor (the selection is kept on that track only)."""
        self._existing_track(track_name)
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
        time = float(track.times[index]) if time is None else finite_number(time, "time")
        if time > MAX_KEY_TIME:
            raise KeyframeError(
                f"track {track.name!r}: time = {time:g} s is later than the studio's latest key "
                f"time, {MAX_KEY_TIME:g} s"
            )
        value = None if value is None else row_value(track, value)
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
        every = finite_number(every, "ghosts every")
        if not self.ghost_every.min <= every <= self.ghost_every.max:
            raise KeyframeError(
                f"ghosts every = {every:g} s must lie in {self.ghost_every.min:g} to "
                f"{self.ghost_every.max:g} s"
            )
        self._commit(f"a ghost every {every:g} s" if every > 0 else "no ghosts", ghost_every=every)

    @transaction("load an animation file")
    def load_animation_bytes(self, data, name: str = "<upload>") -> None:
        """Replace the animation by the one in ``data`` (bytes, or an ``Upload`` of the upload
        button: one refused in the browser gets the kernel's message); unchanged if invalid."""
        name = _printable(str(name))
        self._open(read_animation(data, name, self.MAX_ANIMATION_BYTES), f"loaded {name}")

    @transaction("import a glTF file")
    def load_gltf_bytes(self, data, name: str = "<upload>.glb") -> None:
        """Replace the animation by the one of the first animated node of the .glb / .gltf in
        ``data`` (bytes, or an ``Upload``); the mesh stays. Unchanged if invalid."""
        name = _printable(str(name))
        animation, notes = read_gltf(data, name, self.MAX_GLTF_BYTES)
        message = f"imported {name} (glTF): the animation of its first animated node"
        if notes:
            message += "; " + "; ".join(_printable(note) for note in notes)
        self._open(animation, message)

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
    def load_mesh_bytes(self, data, name: str) -> None:
        """Replace the mesh by the OBJ, PLY or STL file in ``data`` (bytes, or an ``Upload``);
        unchanged if invalid."""
        name = _printable(str(name))
        mesh = read_mesh(data, name, self._scratch.name, self.MAX_MESH_BYTES)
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
            track_name=default_track(animation),
            ghost_every=0.0,
            show_path=True,
            follow=False,
        )

    def render_file(self, suffix: str = ".gif", size: tuple[int, int] | None = None) -> Path:
        """Render the animation to a GIF or MP4 in the studio's scratch folder now; offer it."""
        path = self.renderer.render(
            self.animation, self.mesh, self._scratch.name, suffix, size or self.RENDER_SIZE
        )
        self._rendered(path, None)
        return path

    def start_render(self, suffix: str = ".gif", size: tuple[int, int] | None = None):
        """Render in the background (the Render button): the page stays live, the progress bar
        follows, Cancel stops it; returns the ``RenderJob`` (``wait()``, ``cancel()``)."""
        job = self.renderer.start(
            self.animation, self.mesh, self._scratch.name, suffix, size or self.RENDER_SIZE,
            self._rendered,
        )  # fmt: skip
        self.show_info(f"rendering the {suffix[1:].upper()} in the background: Cancel stops it")
        return job

    def _rendered(self, path: Path | None, error: BaseException | None) -> None:
        self.last_render = path or self.last_render
        text, failed = render_outcome(path, error)
        (self.show_error if failed else self.show_info)(text)

    @transaction(lambda self, index: f"start task {index + 1}")
    def start_task(self, index: int) -> None:
        """Open the starting animation of task ``index`` (0-based, ``tasks.TASKS``) at 0 s."""
        task = TASKS[index]
        message = f"task {index + 1}: {task.title}"
        self._commit(message, frame=True, animation=task.start(), selected=None, time=0.0)

    def check_task(self, index: int) -> bool:
        """Check task ``index`` on the current animation and time; the verdict shows in its page."""
        passed, text = TASKS[index].verdict(self.animation, self.time)
        self.tasks.show(index, passed, text)
        return passed

    # -- callbacks (guarded: one transaction each; an error becomes the message line) -----
    @in_scene_thread
    @guarded
    def _on_task_start(self, index: int) -> None:
        self.start_task(index)

    @guarded
    def _on_task_check(self, index: int) -> None:
        self.check_task(index)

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

    @in_scene_thread
    @guarded
    def _on_animation_upload(self, upload) -> None:  # a FileButton's Upload (files.py)
        self.load_animation_bytes(upload, upload.name)

    @in_scene_thread
    @guarded
    def _on_gltf_upload(self, upload) -> None:
        self.load_gltf_bytes(upload, upload.name)

    @in_scene_thread
    @guarded
    def _on_mesh_upload(self, upload) -> None:
        self.load_mesh_bytes(upload, upload.name)

    @in_scene_thread
    @guarded
    def _on_default(self, _button) -> None:
        self.start_over()

    @in_scene_thread
    @guarded
    def _on_render(self, _button) -> None:
        self.start_render(self.render_format.value)

    @guarded
    def _on_cancel_render(self, _button) -> None:
        self.renderer.cancel()

    # -- the static picture ---------------------------------------------------------------
    def snapshot_png(self) -> bytes:
        """The 3D view and the timeline side by side (the static picture of the app)."""
        return self.scene_view.snapshot_beside(self.figure)

    def __repr__(self) -> str:
        return (
            f"<Keyframe Studio: {self.animation.name or 'animation'}, "
            f"{len(self.animation.tracks)} tracks, {self.animation.duration:g} s; "
            "run the notebook (or `make app`) to use it>"
        )
