"""Drawn surfaces of the 3D scenes (view layer): a mesh as VTK data, and its smooth normals.

``polydata(mesh)`` copies a ``kfanim.Mesh`` into a ``pyvista.PolyData``; ``SmoothSurface`` draws
it smooth (points split along sharp edges, vertex normals) and follows its points in numpy.
``kfanim.scene.Viewer`` draws every smooth mesh through one.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from .mesh import Mesh

__all__ = ["SmoothSurface", "polydata"]


def polydata(mesh: Mesh) -> pv.PolyData:
    """A new ``PolyData`` with a copy of the mesh's vertices (the render model) and its faces."""
    return pv.PolyData.from_regular_faces(np.array(mesh.vertices), np.asarray(mesh.faces))


def _smooth_normals(poly: pv.PolyData, feature_angle: float = 50.0):
    """A normals filter on ``poly``: recomputed on every render after the points change."""
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals

    normals = vtkPolyDataNormals()
    normals.SetInputData(poly)
    normals.SetFeatureAngle(feature_angle)
    normals.SplittingOn()
    normals.ConsistencyOn()
    return normals


_SOURCE_IDS = "kfanim source point"


class SmoothSurface:
    """A triangle mesh drawn smooth: its points split along sharp edges, with vertex normals.

    VTK's normals filter (splitting at ``feature_angle``, consistent orientation) runs once, on
    the mesh as added; it also says which source point each drawn point copies. A pose change
    (``update(points)``) then copies the new points and recomputes the normals with numpy, as
    the filter does (the sum of the unit normals of the triangles around each point,
    normalized), in a fifth of its time: 0.5 ms against 2.5 ms for the airplane, once per mesh
    per render. The split stays where the first pose put it, so a shear or a squash does not
    change which edges look sharp from one frame to the next.
    """

    def __init__(self, poly: pv.PolyData, feature_angle: float = 50.0) -> None:
        self.poly = poly
        self.feature_angle = float(feature_angle)
        self.shown = pv.PolyData()
        self._build()

    def _build(self) -> None:
        """Split and orient the mesh as it is now (again after its faces were replaced)."""
        poly = self.poly
        self._topology = (poly.n_points, poly.GetPolys().GetMTime(), poly.GetStrips().GetMTime())
        source = poly if poly.is_all_triangles else poly.triangulate()  # same points, same ids
        source.point_data[_SOURCE_IDS] = np.arange(poly.n_points)
        try:
            normals = _smooth_normals(source, self.feature_angle)
            normals.Update()
            self.shown.copy_from(normals.GetOutput())  # in place: the actor draws self.shown
        finally:
            source.point_data.pop(_SOURCE_IDS, None)
        self.ids = np.array(self.shown.point_data[_SOURCE_IDS], dtype=np.intp)
        del self.shown.point_data[_SOURCE_IDS]
        cells = np.asarray(self.shown.faces).reshape(-1, 4)
        self.triangles = cells[:, 1:].astype(np.intp)
        self._corners = self.triangles.T.ravel()  # first corners, then second, then third
        self.normals = self.shown.point_data["Normals"]

    @staticmethod
    def usable(poly: pv.PolyData) -> bool:
        """True for a surface (faces only, no lines or vertices): what ``update`` handles."""
        return (
            poly.n_points > 0
            and poly.n_cells > 0
            and poly.n_cells == poly.GetNumberOfPolys() + poly.GetNumberOfStrips()
        )

    def update(self, points: np.ndarray) -> None:
        """Show the mesh with these source points (n, 3)."""
        poly = self.poly
        if self._topology != (
            poly.n_points, poly.GetPolys().GetMTime(), poly.GetStrips().GetMTime()
        ):  # fmt: skip
            self._build()
        drawn = np.asarray(points, dtype=float)[self.ids]
        a, b, c = (drawn[self.triangles[:, k]] for k in range(3))
        faces = _cross_rows(b - a, c - a)
        length = np.sqrt(np.einsum("ij,ij->i", faces, faces))
        faces /= np.where(length > 0.0, length, 1.0)[:, None]  # a collapsed triangle adds 0
        corners = np.tile(faces, (3, 1))  # the normal of each triangle at its three corners
        sums = np.stack(
            [np.bincount(self._corners, corners[:, i], len(drawn)) for i in range(3)], axis=1
        )
        length = np.sqrt(np.einsum("ij,ij->i", sums, sums))
        sums /= np.where(length > 0.0, length, 1.0)[:, None]
        self.shown.points[:] = drawn
        self.normals[:] = sums


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (n, 3) arrays."""
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (np.cross costs ~15 us of overhead per call)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _perpendicular_frame(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to the unit ``direction`` and to each other."""
    helper = np.eye(3)[int(np.argmin(np.abs(direction)))]
    side = _cross(direction, helper)
    side /= np.sqrt(side @ side)
    return side, _cross(direction, side)
