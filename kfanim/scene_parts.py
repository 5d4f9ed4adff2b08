"""The parts 3D scenes are built of (view layer: pyvista, imports the core).

``WorldAxes`` (the fixed x, y, z axes), ``ObjectAxes`` (the three columns of a matrix drawn as
arrows from the object's origin: x red, y green, z blue) and ``GimbalRig`` (three nested
rings, the outer one turning the two inside it, the middle one the inner one), with the
colours every scene shares. Each is added to a ``kfanim.scene.Viewer`` and moved in place;
``kfanim.scene`` gives them under the same names.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pyvista as pv
from matplotlib.colors import to_rgb
from numpy.typing import ArrayLike

from . import rotations
from .surface import _perpendicular_frame

if TYPE_CHECKING:
    from .scene import Viewer

__all__ = ["COLORS", "WorldAxes", "ObjectAxes", "GimbalRig"]

#: Colours shared by every scene: axes x red, y green, z blue; the lesson's gimbal rings.
COLORS = {
    "x": "#d62728",
    "y": "#2ca02c",
    "z": "#1f77b4",
    "yaw": "#8e44ad",  # violet
    "pitch": "#27ae60",  # green
    "roll": "#2e86c1",  # blue
    "mesh": "#97abc2",
    "ghost": "#8d99a6",
    "path": "#e67e22",
}

_AXIS_NAMES = "xyz"


class WorldAxes:
    """The fixed world axes: thin lines along +x, +y, +z with labels (x red, y green, z blue)."""

    def __init__(
        self,
        viewer: Viewer,
        length: float = 1.0,
        origin: ArrayLike = (0.0, 0.0, 0.0),
        labels: bool = True,
        width: float = 2.0,
    ) -> None:
        origin = np.asarray(origin, dtype=float)
        tips = origin + length * np.eye(3)
        # One actor for the three lines (coloured per line): a software renderer pays about
        # 0.3 ms per actor and render, more than for the few cells of a line.
        # Opaque, in the colours that 70 % of each over the background gives: a translucent
        # actor makes every render add a translucent pass (lesson 06's software render of
        # 480 x 380 took 5.8 ms with the axes at opacity 0.7, 3.5 ms with them opaque).
        self.lines = pv.PolyData(np.vstack([origin, tips]), lines=[2, 0, 1, 2, 0, 2, 2, 0, 3])
        background = np.array(viewer.plotter.background_color.float_rgb)
        self.lines.cell_data["colors"] = np.array(
            [_rgb(0.7 * np.array(to_rgb(COLORS[n])) + 0.3 * background) for n in _AXIS_NAMES]
        )
        viewer.plotter.add_mesh(self.lines, scalars="colors", rgb=True, line_width=width)
        for k, name in enumerate(_AXIS_NAMES):
            tip = tips[k]
            if labels:
                viewer.plotter.add_point_labels(
                    tip[None, :], [name], font_size=13, text_color=COLORS[name],
                    shape=None, show_points=False, always_visible=True, bold=True,
                )  # fmt: skip


_ARROW = pv.Arrow(
    start=(0.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0), tip_length=0.22, tip_radius=0.05,
    shaft_radius=0.018, tip_resolution=16, shaft_resolution=16, scale=1.0,
)  # fmt: skip


class ObjectAxes:
    """Arrows for the three columns of a 3x3 matrix, drawn from the object's origin.

    ``update(matrix, origin)`` moves the arrows in place: arrow k runs from ``origin`` to
    ``origin + length * matrix[:, k]`` (a column longer or shorter than 1 shows as a longer or
    shorter arrow; the thickness stays). Colours: first column red, second green, third blue.
    """

    def __init__(
        self, viewer: Viewer, length: float = 0.7, opacity: float = 1.0, names=_AXIS_NAMES
    ) -> None:
        self.viewer = viewer
        self.length = float(length)
        # The three arrows are one mesh, coloured per arrow: one actor instead of three (a
        # software renderer pays about 0.3 ms per actor and render, more than for its cells).
        self.body = _combine([_ARROW] * 3)
        self.template = np.array(self.body.points[: len(self.body.points) // 3])
        cells = self.body.n_cells // 3
        colors = np.array([_rgb(COLORS[name]) for name in names])
        self.body.cell_data["colors"] = np.repeat(colors, cells, axis=0)
        self.body.points[:] = self._arrows(np.eye(3), np.zeros(3))  # as added: along x, y, z
        viewer.add_mesh(
            self.body, smooth=False, posable=True, color=None, scalars="colors", rgb=True,
            opacity=opacity,
        )  # fmt: skip

    def arrow_points(self, k: int) -> np.ndarray:
        """The points of arrow ``k`` (column ``k``), a view into the mesh."""
        count = len(self.template)
        return self.body.points[k * count : (k + 1) * count]

    def update(self, matrix: ArrayLike, origin: ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """Point arrow k along column k of ``matrix``, starting at ``origin``.

        A rotation (orthonormal columns) turns the arrows as added, as a pose of the actor
        (``Viewer.set_pose``); any other matrix gets new points, so that each arrow keeps its
        thickness however long its column is.
        """
        matrix = np.asarray(matrix, dtype=float)
        origin = np.asarray(origin, dtype=float)
        if np.allclose(matrix.T @ matrix, np.eye(3), rtol=0.0, atol=1e-9):
            self.viewer.set_pose(self.body, matrix, origin)
        else:
            self.viewer.set_points(self.body, self._arrows(matrix, origin))

    def _arrows(self, matrix: np.ndarray, origin: np.ndarray) -> np.ndarray:
        along, across, up = (self.template[:, i : i + 1] * self.length for i in range(3))
        points = []
        for k in range(3):
            column = matrix[:, k]
            size = float(np.linalg.norm(column))
            direction = column / size if size > 1e-12 else np.eye(3)[k]
            side, other = _perpendicular_frame(direction)
            points.append(origin + along * size * direction + across * side + up * other)
        return np.concatenate(points)

    def set_visible(self, visible: bool) -> None:
        self.viewer.set_visible(self.body, visible)


def _rgb(color) -> np.ndarray:
    """A colour (a name, or three floats in [0, 1]) as three uint8 (for per-cell colours)."""
    return np.round(np.array(to_rgb(color)) * 255).astype(np.uint8)


def _triangles(poly: pv.PolyData) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 3) and triangles (m, 3) of a surface."""
    surface = poly.triangulate()
    return np.array(surface.points), surface.faces.reshape(-1, 4)[:, 1:]


def _combine(parts: Sequence[pv.PolyData]) -> pv.PolyData:
    """One triangle surface made of several (their points and faces side by side)."""
    points, faces, offset = [], [], 0
    for part in parts:
        p, f = _triangles(part)
        points.append(p)
        faces.append(f + offset)
        offset += len(p)
    return pv.PolyData.from_regular_faces(np.concatenate(points), np.concatenate(faces))


def _ring_template(
    radius: float, axis: int, plane_axis: int, tube: float, show_axis: bool
) -> pv.PolyData:
    """A ring of ``radius`` in the plane of the unit axes ``axis`` and ``plane_axis``: a torus,
    the two pivot shafts on ``axis`` (from the ring outwards) and, with ``show_axis``, a thin
    rod along the whole axis."""
    torus = pv.ParametricTorus(ringradius=radius, crosssectionradius=tube, u_res=72, v_res=10)
    normal = 3 - axis - plane_axis  # the third axis
    frame = np.zeros((3, 3))
    frame[:, axis], frame[:, plane_axis], frame[:, normal] = np.eye(3)
    torus.points = np.array(torus.points) @ frame.T  # torus x -> axis, y -> plane, z -> normal
    direction = np.eye(3)[axis]
    parts = [torus]
    for sign in (1.0, -1.0):
        parts.append(pv.Cylinder(center=direction * sign * (radius + 0.04), direction=direction,
                                 radius=tube * 1.7, height=0.08, resolution=12))  # fmt: skip
    if show_axis:
        parts.append(pv.Cylinder(center=(0.0, 0.0, 0.0), direction=direction, radius=tube * 0.3,
                                 height=2.0 * radius, resolution=6))  # fmt: skip
    return _combine(parts)


class GimbalRig:
    """Three nested rings for Euler angles of ``order`` (rotations about the moving axes).

    The outer ring turns about ``order[0]`` and carries the middle ring, which turns about
    ``order[1]`` and carries the inner ring (``order[2]``), which carries the object: the
    object's orientation is ``euler_angles(angles, order)``. Each ring lies in the plane of
    its own axis and the axis of the ring it carries, so at identity the rings are mutually
    perpendicular; with the middle angle at 90 degrees two rings lie in one plane and the
    outer and inner axes coincide: gimbal lock. Ring colours: yaw violet, pitch green,
    roll blue (the lesson's picture).
    """

    def __init__(
        self,
        viewer: Viewer,
        order: str = "yxz",
        radii: Sequence[float] = (0.84, 0.73, 0.62),
        tube: float = 0.014,
        colors: Sequence[str] = (COLORS["yaw"], COLORS["pitch"], COLORS["roll"]),
        show_axes: bool = True,
    ) -> None:
        rotations.euler_angles(np.zeros(3), order)  # validates the order (ValueError if bad)
        self.viewer = viewer
        self.order = order
        axes = [_AXIS_NAMES.index(c) for c in order]
        self.rings, self.templates = [], []
        for i, (radius, color) in enumerate(zip(radii, colors, strict=True)):
            if i < 2:
                plane_axis = axes[i + 1]
            else:
                plane_axis = next(a for a in range(3) if a not in (axes[1], axes[2]))
            template = _ring_template(radius, axes[i], plane_axis, tube, show_axes)
            ring = template.copy()
            viewer.add_mesh(ring, smooth=False, posable=True, color=color, specular=0.3)
            self.rings.append(ring)
            self.templates.append(np.array(template.points))
        self.matrices = np.repeat(np.eye(3)[None], 3, axis=0)
        self.update(np.zeros(3))

    def ring_matrices(self, angles: ArrayLike) -> np.ndarray:
        """(3, 3, 3): the orientation of the outer, middle and inner ring (core euler_angles)."""
        angles = np.asarray(angles, dtype=float)
        partial = np.array([[angles[0], 0, 0], [angles[0], angles[1], 0], angles])
        return rotations.euler_angles(partial, self.order)

    def update(self, angles: ArrayLike, center: ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """Turn the rings to the Euler ``angles`` (radians), in place."""
        self.matrices = self.ring_matrices(angles)
        center = np.asarray(center, dtype=float)
        for ring, matrix in zip(self.rings, self.matrices, strict=True):
            self.viewer.set_pose(ring, matrix, center)
