"""Render an animation to a GIF or MP4 file, off-screen (view layer: pyvista, imageio).

``render_animation(animation, mesh, path)`` plays the animation on the mesh in one off-screen
pyvista plotter and writes ``duration * fps`` frames (``animation.frame_times(fps)``: the times
``0, 1/fps, 2/fps, ...``): a GIF (imageio + Pillow) or an MP4 (imageio-ffmpeg, H.264), chosen by
the file's suffix. The camera frames the whole motion, so the object never leaves the picture.
The file is written to a temporary name in the same folder and renamed at the end: a failed or
interrupted render leaves neither a half-written file under the requested name nor the
temporary one.

Frame timing: a GIF stores each frame's delay as a whole number of centiseconds, so 30 fps
(3.33 cs a frame) alternates delays of 3 and 4 cs (``gif_delays``) and the whole GIF lasts
``frames / fps`` to within half a centisecond. ``FPS_RANGE`` is what each writer encodes.

Used by the studio's "Render" button and by the command line ``kfanim render OUT.gif``. The
camera helpers ``frame_motion`` (the whole motion, centred) and ``follow_camera`` (a close-up)
also place the live cameras of the studio and of notebook 11's key-press explorer.
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ._validate import check_choice

__all__ = [
    "FORMATS",
    "FPS_RANGE",
    "gif_delays",
    "motion_points",
    "motion_bounds",
    "camera_for",
    "frame_motion",
    "follow_camera",
    "render_animation",
]

#: File suffixes the renderer writes, and what each holds.
FORMATS = {".gif": "animated GIF", ".mp4": "MP4 video (H.264)"}

#: The frame rates (lowest, highest; frames per second) each format is written at. A GIF frame's
#: delay is a whole number of centiseconds (16 bits: at most 655.35 s), and browsers play delays
#: under 2 cs as 10 cs, so a GIF plays at most 50 fps; ffmpeg takes any rational rate for an MP4.
#: Both start at 0.01 fps (one frame every 100 s).
FPS_RANGE = {".gif": (0.01, 50.0), ".mp4": (0.01, 240.0)}

#: The longest delay one GIF frame can hold, in centiseconds (a 16-bit count).
GIF_MAX_DELAY = 65535

#: The direction from the scene's centre to the camera (y is up, as in ``kfanim.scene``):
#: about 35 degrees above the ground, 30 degrees from +z towards +x.
VIEW_DIRECTION = (0.6, 0.8, 1.0)


def motion_points(animation, mesh, times: np.ndarray) -> np.ndarray:
    """The 8 corners of the mesh's bounding box posed at every time: shape (F * 8, 3).

    Each pose is ``x -> A x + t`` (A the upper-left 3x3 of ``animation.pose(times)``); every
    posed vertex lies in the convex hull of its frame's 8 posed corners.
    """
    corners = _box_corners(np.asarray(mesh.bounds, dtype=float).reshape(2, 3).T.ravel())
    poses = np.asarray(animation.pose(np.atleast_1d(np.asarray(times, dtype=float))))
    points = np.einsum("fij,cj->fci", poses[:, :3, :3], corners) + poses[:, None, :3, 3]
    return points.reshape(-1, 3)


def motion_bounds(animation, mesh, times: np.ndarray) -> np.ndarray:
    """Bounds ``(xmin, xmax, ymin, ymax, zmin, zmax)`` of the posed mesh over all ``times``."""
    points = motion_points(animation, mesh, times)
    return np.column_stack([points.min(axis=0), points.max(axis=0)]).ravel()


def _box_corners(bounds) -> np.ndarray:
    low, high = np.asarray(bounds, dtype=float).reshape(3, 2).T
    return np.array(
        [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
    )


def camera_for(
    points,
    direction=VIEW_DIRECTION,
    view_angle: float = 30.0,
    aspect: float = 4.0 / 3.0,
    margin: float = 1.1,
    up=(0.0, 1.0, 0.0),
):
    """Camera ``(position, focus)`` looking along ``-direction`` that sees all ``points``.

    ``points`` (k, 3), or bounds ``(xmin, xmax, ..., zmax)`` for the 8 corners of a box. Each
    point p, in camera axes (right r, up u, towards the camera d) relative to the focus c, must
    fit the view cone: ``|(p - c).u| <= tan(angle / 2) (D - (p - c).d)`` and the same for r with
    the picture's ``aspect``; D is the smallest such distance, times ``margin``. The focus starts
    at the centre of the points' box and is moved sideways (along r and u) to the middle of
    what the camera sees, so the picture is centred; D is then computed for that focus.
    """
    points = np.asarray(points, dtype=float)
    points = _box_corners(points) if points.shape == (6,) else points.reshape(-1, 3)
    towards = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    right = np.cross(np.asarray(up, dtype=float), towards)
    right /= np.linalg.norm(right)
    upward = np.cross(towards, right)
    tan_v = np.tan(np.radians(view_angle) / 2.0)
    tan_h = tan_v * aspect

    def distance_from(focus: np.ndarray) -> float:
        corners = points - focus
        needed = corners @ towards + np.maximum(
            np.abs(corners @ upward) / tan_v, np.abs(corners @ right) / tan_h
        )
        return margin * max(float(needed.max()), 1e-6)

    focus = (points.min(axis=0) + points.max(axis=0)) / 2.0
    for _ in range(3):  # centre: the middle of the seen tangents -> shift at the focus depth
        distance = distance_from(focus)
        corners = points - focus
        depth = distance - corners @ towards
        across, along = corners @ right / depth, corners @ upward / depth
        shift = (across.max() + across.min()) / 2.0 * right
        shift = shift + (along.max() + along.min()) / 2.0 * upward
        focus = focus + distance * shift
    return focus + distance_from(focus) * towards, focus


def frame_motion(viewer, animation, mesh, times, aspect: float | None = None, **look) -> None:
    """Point ``viewer``'s camera at the whole motion: the posed mesh at every one of ``times``.

    ``camera_for(motion_points(...))`` along ``VIEW_DIRECTION``, y up; ``aspect`` defaults to
    the viewer's width / height; ``look`` goes to ``viewer.look_at`` (e.g. ``all_views``).
    """
    width, height = viewer.size
    extent = motion_points(animation, mesh, times)
    position, focus = camera_for(extent, aspect=width / height if aspect is None else aspect)
    viewer.look_at(position=position, focus=focus, up=(0.0, 1.0, 0.0), **look)


def follow_camera(camera, position, radius: float, distance: float = 4.6) -> None:
    """A close-up: ``camera`` at ``position + distance * radius * d`` (d: unit VIEW_DIRECTION),
    looking at ``position``, y up."""
    position = np.asarray(position, dtype=float)
    offset = np.asarray(VIEW_DIRECTION) / np.linalg.norm(VIEW_DIRECTION)
    camera.focal_point = tuple(position)
    camera.position = tuple(position + distance * float(radius) * offset)
    camera.up = (0.0, 1.0, 0.0)


def _check_fps(fps, suffix: str) -> float:
    low, high = FPS_RANGE[suffix]
    try:
        value = float(fps)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"fps must be a positive number; got {fps!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"fps must be a positive number; got {value!r}")
    if not low <= value <= high:
        raise ValueError(
            f"fps = {value:g} cannot be written to {suffix}: it takes {low:g} to {high:g} frames "
            "per second"
        )
    return value


def gif_delays(count: int, fps: float) -> np.ndarray:
    """Whole-centisecond delays for ``count`` GIF frames at ``fps``: frame k ends at
    ``round(100 (k + 1) / fps)`` cs, so each delay is ``100 / fps`` rounded down or up
    (30 fps: 3, 3, 4, 3, 3, 4, ...) and the sum is ``100 count / fps`` to within 0.5 cs."""
    ends = np.round(100.0 * np.arange(1, int(count) + 1) / float(fps)).astype(np.int64)
    return np.diff(ends, prepend=0)


def _check_size(size) -> tuple[int, int]:
    try:
        width, height = (int(s) for s in size)
    except (TypeError, ValueError):
        raise ValueError(f"size must be two integers (width, height); got {size!r}") from None
    if width < 16 or height < 16 or width > 4096 or height > 4096:
        raise ValueError(f"size must lie between 16 and 4096 pixels per side; got {size!r}")
    return width, height


def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    check_choice("path suffix", suffix, tuple(FORMATS))
    return suffix


class _GifWriter:
    """Frames for a GIF with their delays (centiseconds); Pillow writes the file at ``close``.

    Pillow folds a frame identical to the one before into it and adds the delays, which could
    pass the 16-bit limit; so identical frames are folded here, holding at most
    ``GIF_MAX_DELAY``. Frames are kept as palette images (a third of the RGB size).
    """

    def __init__(self, path: Path, delays: np.ndarray) -> None:
        self.path = path
        self.delays = [int(d) for d in delays]
        self.frames: list = []
        self.held: list[int] = []
        self.count = 0
        self._previous: bytes | None = None

    def append_data(self, pixels: np.ndarray) -> None:
        from PIL import Image

        delay = self.delays[self.count]
        self.count += 1
        frame = Image.fromarray(np.ascontiguousarray(pixels)).convert(
            "P", palette=Image.Palette.ADAPTIVE
        )
        looks = frame.convert("RGB").tobytes()
        if self.frames and looks == self._previous:
            self.held[-1] = min(self.held[-1] + delay, GIF_MAX_DELAY)
            return
        self.frames.append(frame)
        self.held.append(delay)
        self._previous = looks

    def close(self) -> None:
        if not self.frames:
            return
        first, *rest = self.frames
        first.save(
            self.path,
            format="GIF",
            save_all=True,
            append_images=rest,
            duration=[10 * d for d in self.held],  # Pillow takes ms and stores ms // 10
            loop=0,
        )
        self.frames.clear()


def _open_writer(path: Path, suffix: str, fps: float, count: int):
    if suffix == ".gif":
        return _GifWriter(path, gif_delays(count, fps))
    import imageio.v2 as imageio

    return imageio.get_writer(
        path,
        format="FFMPEG",
        mode="I",
        fps=fps,
        codec="libx264",
        quality=7,
        pixelformat="yuv420p",
        macro_block_size=2,
    )


#: What a writer (Pillow, imageio, ffmpeg) raises when it cannot write the file.
_WRITER_ERRORS = (OSError, ValueError, RuntimeError, OverflowError)


def _cannot_write(path: Path, exc: BaseException) -> OSError:
    """One-line ``OSError("cannot write PATH: reason")`` for a failure on ``path``'s temp file."""
    if isinstance(exc, OSError) and exc.strerror:
        reason = exc.strerror
    else:
        lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
        reason = lines[0] if lines else type(exc).__name__
    return OSError(f"cannot write {path}: {reason}")


def _reserve(path: Path) -> Path:
    """Create an empty, uniquely named temporary file beside ``path`` (fails early when the
    folder is not writable); its name ends in ``path``'s suffix, which ffmpeg needs."""
    if not path.parent.is_dir():
        raise OSError(f"cannot write {path}: the folder {path.parent} does not exist")
    if path.is_dir():
        raise OSError(f"cannot write {path}: it is a folder")
    partial = path.with_name(f".{path.name}.{secrets.token_hex(4)}.partial{path.suffix}")
    try:
        os.close(os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except (OSError, ValueError) as exc:  # ValueError: a NUL character in the name
        raise _cannot_write(path, exc) from exc
    return partial


def _abandon(writer) -> None:
    """Close a writer after a failure, so its own error cannot hide the first one."""
    try:
        writer.close()
    except Exception:  # noqa: BLE001 - the file is discarded; the first error is reported
        pass


def _scene(animation, mesh, size, times):
    """One off-screen viewer with the mesh, its motion path and a caption; camera framed."""
    from .scene import Viewer

    viewer = Viewer(size=size, backend_name="image")
    viewer.plotter.disable_anti_aliasing()
    viewer.plotter.enable_anti_aliasing("ssaa")  # a file is rendered once: take the best
    body = viewer.add_mesh(mesh)
    dense = np.linspace(0.0, max(float(animation.duration), 1e-9), 200)
    path_points = np.asarray(animation.pose(dense))[:, :3, 3]
    if np.ptp(path_points, axis=0).max() > 1e-9:
        viewer.add_path(path_points, width=2.0)
    caption = viewer.plotter.add_text(
        "", position=(6, 4), font_size=max(6, size[1] // 40), color="#333333"
    )
    frame_motion(viewer, animation, mesh, np.concatenate([times, dense]))
    return viewer, body, caption


def render_animation(
    animation,
    mesh,
    path: str | os.PathLike,
    fps: float | None = None,
    size: tuple[int, int] = (640, 480),
    progress: Callable[[int, int], object] | None = None,
) -> Path:
    """Write ``duration * fps`` frames of ``animation`` on ``mesh`` to ``path``.

    The frames are at ``animation.frame_times(fps)``: ``0, 1/fps, 2/fps, ...``.

    Parameters
    ----------
    animation : kfanim.Animation
        Frame ``k`` shows the mesh at ``animation.pose(k / fps)``.
    mesh : kfanim.Mesh
        Its original vertices are posed (``x -> A x + t``) into the render model per frame.
    path : path-like
        ``.gif`` or ``.mp4`` (the suffix picks the format).
    fps : float, optional
        Frames per second (default: the animation's ``fps``), within ``FPS_RANGE[suffix]``.
    size : (int, int)
        Width and height in pixels (an MP4 gets the next even numbers, as H.264 requires).
    progress : callable, optional
        Called as ``progress(done, total)`` after each frame.

    Returns the path written.

    Raises
    ------
    ValueError
        A bad suffix, fps or size (before anything is rendered).
    OSError
        ``cannot write PATH: reason`` when the file cannot be written. On this or any other
        failure, Ctrl-C included, neither ``path`` nor the temporary file is left behind.
    """
    path = Path(path)
    suffix = _suffix(path)
    fps = _check_fps(animation.fps if fps is None else fps, suffix)
    width, height = _check_size(size)
    if suffix == ".mp4":
        width, height = width + width % 2, height + height % 2
    times = animation.frame_times(fps)
    poses = np.asarray(animation.pose(times))
    partial = _reserve(path)
    try:
        viewer, body, caption = _scene(animation, mesh, (width, height), times)
        try:
            writer = _writing(path, _open_writer, partial, suffix, fps, len(times))
            points = np.empty((mesh.vertices.shape[0], 3))
            try:
                for k, pose in enumerate(poses):
                    mesh.transformed(pose[:3, :3], pose[:3, 3], out=points)
                    viewer.set_points(body, points)
                    caption.SetInput(f"t = {times[k]:5.2f} s   frame {k + 1}/{len(times)}")
                    viewer.plotter.renderer.reset_camera_clipping_range()
                    viewer.render()
                    _writing(path, writer.append_data, viewer.pixels())
                    if progress is not None:
                        progress(k + 1, len(times))
            except BaseException:
                _abandon(writer)
                raise
            _writing(path, writer.close)
        finally:
            viewer.close()
        _writing(path, os.replace, partial, path)
    finally:
        partial.unlink(missing_ok=True)
    return path


def _writing(path: Path, step: Callable, *args):
    """``step(*args)``, a writer's step: its failure becomes ``OSError("cannot write PATH: ...")``
    (the temporary file it names is gone by the time anyone reads the message)."""
    try:
        return step(*args)
    except _WRITER_ERRORS as exc:
        raise _cannot_write(path, exc) from exc
