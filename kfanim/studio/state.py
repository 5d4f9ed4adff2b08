"""The Studio's state and what it shows, without widgets (unit tests call these).

The whole state is one ``StudioState``. An edit builds the new state with the immutable
``Track`` / ``Animation`` methods, validates it (``check_animation``, ``check_mesh``,
``checked_state``), then the Studio swaps it in (``Studio._swap``, the only place the state
changes); a failure brings the previous state back.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .. import scene
from ..keyframes import MAX_KEY_TIME as _MODEL_MAX_KEY_TIME
from ..keyframes import Animation, KeyframeError
from ..mesh import Mesh
from ..widgets._base import _printable, describe

COMPONENT_COLORS = (scene.COLORS["x"], scene.COLORS["y"], scene.COLORS["z"], "#8e44ad")
SELECTED_COLOR = "#ff8f00"
#: The latest key time the studio takes (s): the model's limit (a day), kfanim.keyframes.
MAX_KEY_TIME = _MODEL_MAX_KEY_TIME
#: The most frames an animation may have in the studio (duration * fps + 1).
MAX_FRAMES = 200_000
#: The largest magnitude of a value (a key, or the curve between keys) the studio shows.
MAX_VALUE = 1e6
#: How many samples draw the motion path, and each curve of the graph editor.
PATH_SAMPLES = 241
GRAPH_SAMPLES = 301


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


def last_frame(animation: Animation) -> int:
    """The index of the frame at the end of ``animation`` (at least 1)."""
    return max(1, int(round(animation.duration * animation.fps)))


def finite_number(value, what: str) -> float:
    """``value`` as a float, or a KeyframeError naming ``what`` unless it is a finite number."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise KeyframeError(f"{what} must be a number; got {value!r}")
    if not math.isfinite(float(value)):
        raise KeyframeError(f"{what} must be a finite number; got {value!r}")
    return float(value)


def default_track(animation: Animation) -> str:
    """The track the graph editor opens on: "position" if there is one, else the first."""
    names = list(animation.tracks)
    if not names:
        raise KeyframeError("the studio needs an animation with at least one track")
    return "position" if "position" in names else names[0]


def row_value(track, values: np.ndarray):
    """A key value in the shape the track takes (d values)."""
    return np.asarray(values, dtype=float).reshape(track.dimension)


def _sample_times(animation: Animation, *counts: int) -> np.ndarray:
    """Every time the studio evaluates: each frame, the keys and the drawn samples."""
    duration = animation.duration
    frames = np.arange(last_frame(animation) + 1) / animation.fps
    drawn = [np.linspace(0.0, max(duration, 1e-9), count) for count in counts]
    keys = [track.times for track in animation.tracks.values()]
    return np.unique(np.concatenate([frames, *drawn, *keys]))


def check_animation(animation: Animation) -> None:
    """Raise ``KeyframeError`` unless the studio can show, scrub, play and save ``animation``.

    It needs a track; key times up to ``MAX_KEY_TIME``; at most ``MAX_FRAMES`` frames; and, at
    every frame, key and drawn sample, finite values of magnitude up to ``MAX_VALUE`` and a
    finite pose. That it can be saved as UTF-8 JSON the model already guarantees: ``Track`` and
    ``Animation`` refuse names that UTF-8 cannot hold.
    """
    if not isinstance(animation, Animation):
        raise TypeError(f"expected an Animation; got {type(animation).__name__}")
    default_track(animation)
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
    times = _sample_times(animation, GRAPH_SAMPLES, PATH_SAMPLES)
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


def checked_state(current: StudioState, **changes) -> StudioState:
    """``current`` with ``changes``, validated (animation, mesh, selection, time, track)."""
    state = current._replace(**changes)
    if state.animation is not current.animation:
        check_animation(state.animation)
    if state.mesh is not current.mesh:
        check_mesh(state.mesh)
    tracks = state.animation.tracks
    if state.track_name not in tracks:
        state = state._replace(track_name=default_track(state.animation))
    if state.selected is not None:
        name, index = state.selected
        if name not in tracks or not 0 <= index < len(tracks[name]):
            state = state._replace(selected=None)
    time = finite_number(state.time, "time")
    return state._replace(time=float(np.clip(time, 0.0, state.animation.duration)))
