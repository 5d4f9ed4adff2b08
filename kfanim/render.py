"""Render an animation to a GIF or MP4 file, off-screen (view layer: pyvista, imageio).

``render_animation(animation, mesh, path)`` plays the animation on the mesh in one off-screen
pyvista plotter and writes ``duration * fps`` frames (``animation.frame_times(fps)``: ``0, 1/fps, 2/fps, ...``):
a GIF (imageio + Pillow) or an MP4 (imageio-ffmpeg, H.264) chosen by the file's suffix. The
camera frames the whole motion, so the object never leaves the picture. The file is written
to a temporary name in the same folder and renamed at the end: an interrupted render never
leaves a half-written file under the requested name.

Used by the studio's "Render" button and by the command line ``kfanim render OUT.gif``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ._validate import check_choice

__all__ = ["FORMATS", "motion_bounds", "camera_for", "render_animation"]

#: File suffixes the renderer writes, and what each holds.
FORMATS = {".gif": "animated GIF", ".mp4": "MP4 video (H.264)"}

#: The direction from the scene's centre to the camera (y is up, as in ``kfanim.scene``).
VIEW_DIRECTION = (1.0, 0.75, 1.5)


def motion_bounds(animation, mesh, times: np.ndarray) -> np.ndarray:
    """Bounds ``(xmin, xmax, ymin, ymax, zmin, zmax)`` of the posed mesh over all ``times``.

    The 8 corners of the mesh's bounding box are moved by every pose ``x -> A x + t`` (A the
    upper-left 3x3 of ``animation.pose(times)``); their extent contains every posed vertex.
    """
    low, high = np.asarray(mesh.bounds, dtype=float).reshape(2, 3)
    corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1])
                        for z in (low[2], high[2])])  # fmt: skip
    poses = np.asarray(animation.pose(np.atleast_1d(np.asarray(times, dtype=float))))
    points = np.einsum("fij,cj->fci", poses[:, :3, :3], corners) + poses[:, None, :3, 3]
    points = points.reshape(-1, 3)
    return np.column_stack([points.min(axis=0), points.max(axis=0)]).ravel()


def camera_for(bounds, direction=VIEW_DIRECTION, view_angle: float = 30.0, margin: float = 1.08):
    """Camera ``(position, focus)`` that sees the whole box ``bounds`` along ``direction``.

    The box's bounding sphere (centre c, radius r) fits a view cone of ``view_angle`` degrees
    when the camera stands ``r / sin(angle / 2)`` from c.
    """
    low, high = np.asarray(bounds, dtype=float).reshape(3, 2).T
    focus = (low + high) / 2.0
    radius = max(float(np.linalg.norm(high - low)) / 2.0, 1e-6)
    unit = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    distance = margin * radius / np.sin(np.radians(view_angle) / 2.0)
    return focus + distance * unit, focus


def _check_fps(fps) -> float:
    try:
        value = float(fps)
    except (TypeError, ValueError):
        raise ValueError(f"fps must be a positive number; got {fps!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"fps must be a positive number; got {value!r}")
    return value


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


def _open_writer(path: Path, suffix: str, fps: float):
    import imageio.v2 as imageio

    if suffix == ".gif":
        # GIF frame delays are whole centiseconds; Pillow takes milliseconds.
        return imageio.get_writer(path, mode="I", duration=1000.0 / fps, loop=0)
    return imageio.get_writer(
        path, format="FFMPEG", mode="I", fps=fps, codec="libx264", quality=7,
        pixelformat="yuv420p", macro_block_size=2,
    )  # fmt: skip


def _scene(animation, mesh, size, times):
    """One off-screen plotter with the mesh, its motion path and a caption; camera framed."""
    import pyvista as pv

    from .scene import COLORS, polydata

    plotter = pv.Plotter(off_screen=True, window_size=size)
    plotter.set_background("white")
    plotter.enable_anti_aliasing("fxaa")
    body = polydata(mesh)
    plotter.add_mesh(body, color=COLORS["mesh"], smooth_shading=False, specular=0.3)
    dense = np.linspace(0.0, max(float(animation.duration), 1e-9), 200)
    path_points = np.asarray(animation.pose(dense))[:, :3, 3]
    if np.ptp(path_points, axis=0).max() > 1e-9:
        plotter.add_mesh(pv.lines_from_points(path_points), color=COLORS["path"], line_width=2)
    caption = plotter.add_text("", position=(6, 4), font_size=max(6, size[1] // 40),
                               color="#333333")  # fmt: skip
    bounds = motion_bounds(animation, mesh, np.concatenate([times, dense]))
    position, focus = camera_for(bounds)
    plotter.camera.position = tuple(position)
    plotter.camera.focal_point = tuple(focus)
    plotter.camera.up = (0.0, 1.0, 0.0)
    plotter.renderer.reset_camera_clipping_range()
    return plotter, body, caption


def render_animation(
    animation,
    mesh,
    path: str | os.PathLike,
    fps: float | None = None,
    size: tuple[int, int] = (640, 480),
    progress: Callable[[int, int], object] | None = None,
) -> Path:
    """Write ``duration * fps`` frames (``animation.frame_times(fps)``) of ``animation`` on ``mesh`` to ``path``.

    Parameters
    ----------
    animation : kfanim.Animation
        Frame ``k`` shows the mesh at ``animation.pose(k / fps)``.
    mesh : kfanim.Mesh
        Its original vertices are posed (``x -> A x + t``) into the render model per frame.
    path : path-like
        ``.gif`` or ``.mp4`` (the suffix picks the format).
    fps : float, optional
        Frames per second (default: the animation's ``fps``).
    size : (int, int)
        Width and height in pixels (an MP4 gets the next even numbers, as H.264 requires).
    progress : callable, optional
        Called as ``progress(done, total)`` after each frame.

    Returns the path written.
    """
    path = Path(path)
    suffix = _suffix(path)
    fps = _check_fps(animation.fps if fps is None else fps)
    width, height = _check_size(size)
    if suffix == ".mp4":
        width, height = width + width % 2, height + height % 2
    if not path.parent.is_dir():
        raise ValueError(f"cannot write {path}: the folder {path.parent} does not exist")
    times = animation.frame_times(fps)
    poses = np.asarray(animation.pose(times))
    plotter, body, caption = _scene(animation, mesh, (width, height), times)
    partial = path.with_name(f".{path.stem}.partial-{os.getpid()}{suffix}")
    points = np.empty((mesh.vertices.shape[0], 3))
    try:
        writer = _open_writer(partial, suffix, fps)
        try:
            for k, pose in enumerate(poses):
                mesh.transformed(pose[:3, :3], pose[:3, 3], out=points)
                body.points[:] = points
                caption.SetInput(f"t = {times[k]:5.2f} s   frame {k + 1}/{len(times)}")
                plotter.render()
                writer.append_data(plotter.screenshot(return_img=True))
                if progress is not None:
                    progress(k + 1, len(times))
        finally:
            writer.close()
        os.replace(partial, path)
    finally:
        plotter.close()
        partial.unlink(missing_ok=True)
    return path
