"""Lesson 07, matrix interpolation: lerping two rotation matrices entry by entry gives a
matrix that is no rotation (the mesh shrinks and shears); re-orthonormalizing repairs it.

Every number shown comes from :mod:`kfanim.rotations` (``matrix_lerp``, ``orthonormality``,
``reorthonormalize``).
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import plot, rotations, scene
from ..mesh import Mesh
from ._key_pair import KeyPairExplorer, your_keys
from ._layout import Grid, Panel, place
from ._scene_controls import AXIS_COLORS, matrix_html, num
from ._scene_frame import SAMPLES, beside

__all__ = ["MatrixLerpExplorer", "matrix_lerp_explorer"]


def _lerp_presets() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    identity = np.eye(3)
    permutation = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    tilted = rotations.quat_to_matrix(
        rotations.quat_from_axis_angle([1.0, 1.0, 0.0], np.radians(150.0))
    )
    return {
        "I \u2192 P (the lesson's example)": (identity, permutation),
        "I \u2192 90\u00b0 about y": (identity, rotations.rot_y(np.pi / 2)),
        "I \u2192 150\u00b0 about (1, 1, 0)": (identity, tilted),
        "I \u2192 180\u00b0 about y (singular at u = 1/2)": (identity, rotations.rot_y(np.pi)),
    }


#: Columns shorter than this have no direction to measure an angle from. A column of length L
#: computed with rounding errors of about 1e-16 has its direction off by about 1e-16 / L
#: radians, far below the 0.1 degree the readout shows for any L above this.
ZERO_COLUMN = 1e-9
PAIRS = ((0, 1), (1, 2), (2, 0))  # (a, b), (b, c), (c, a)


def column_angles(report: rotations.Orthonormality, tol: float = ZERO_COLUMN) -> np.ndarray:
    """The angles (degrees) between the columns (a, b), (b, c), (c, a); NaN where a column of
    the pair has length below ``tol`` (the angle is undefined)."""
    lengths = np.asarray(report.column_lengths, dtype=float)
    angles = np.degrees(np.asarray(report.column_angles, dtype=float))
    zero = lengths < tol
    undefined = np.array([zero[..., i] | zero[..., j] for i, j in PAIRS])
    return np.where(np.moveaxis(undefined, 0, -1), np.nan, angles)


def angle_text(degrees: float) -> str:
    """One angle of the readout: '62.4&deg;', or 'undefined' (a column of length 0)."""
    return "undefined" if not np.isfinite(degrees) else f"{num(degrees, 1)}&deg;"


def _as_rotation(key: ArrayLike) -> np.ndarray:
    return rotations.rigid(key).rotation


class MatrixLerpExplorer(KeyPairExplorer):
    """``(1 - u) R1 + u R2`` on the mesh, unrepaired and re-orthonormalized two ways.

    Three views side by side: the lerped matrix itself (the mesh shrinks and shears), the
    lesson's column-by-column repair ("cross") and the nearest rotation ("svd"). Below, over u:
    the determinant, the column lengths and the angles between the columns, with a cursor at u.
    """

    PANELS = ("lerp", "cross", "svd")
    TITLES = ("lerp: not a rotation", "repaired: cross (lesson)", "repaired: SVD")
    # the legends sit right of their axes, never over the curves
    PLOT_GRID = Grid(1, 2, wspace=0.62, left=0.075, right=0.835, top=0.87, bottom=0.2)
    PLOTS = {  # the 2D figure below the views
        "left": Panel((0, 0), "det and column lengths", xlabel="u"),
        "right": Panel((0, 1), "angles between columns (\u00b0)", xlabel="u"),
    }

    def __init__(
        self,
        start: ArrayLike | None = None,
        end: ArrayLike | None = None,
        u: float = 0.5,
        mesh: Mesh | None = None,
        size: tuple[int, int] = (780, 280),
    ) -> None:
        super().__init__(mesh, size, shape=(1, 3), multi_samples=0)
        yours = your_keys(start, end, np.eye(3), _as_rotation)
        self._key_controls(_lerp_presets(), yours, "keys R1 \u2192 R2", u, "420px")
        v = self.viewer
        self.axes = {}
        for index, (panel, title) in enumerate(zip(self.PANELS, self.TITLES, strict=True)):
            v.subplot(index)
            v.add_title(title)
            scene.WorldAxes(v, length=0.8, labels=False)
            self._add_mesh(panel)
            self.axes[panel] = v.add_object_axes(length=0.7)
        v.look_at(position=(1.6, 1.1, 2.0))
        v.link_views()
        self.readout = widgets.HTML()
        self._build_figure()
        controls = (self.controls["keys"], self.controls["u"])
        self._lay_out(self.viewer.widget, controls, beside(self.figure.canvas, self.readout))
        self._set_keys()
        self.update()

    def _build_figure(self) -> None:
        with plot.lesson_style():
            self.figure = plot.new_figure(figsize=(7.4, 2.6), dpi=80)
            left, right = place(self.figure, self.PLOT_GRID, self.PLOTS).values()
        self.lines = {"det": left.plot([], [], color="#222222", label="det")[0]}
        for k, name in enumerate("abc"):
            self.lines[name] = left.plot([], [], color=AXIS_COLORS[k], label=f"|{name}|")[0]
        for k, pair in enumerate(("ab", "bc", "ca")):
            self.lines[pair] = right.plot(
                [], [], color=AXIS_COLORS[k], label=f"({pair[0]}, {pair[1]})"
            )[0]
        left.set(xlim=(0, 1), ylim=(-0.08, 1.12), yticks=(0.0, 0.5, 1.0))
        right.set(xlim=(0, 1), ylim=(-12, 192), yticks=(0, 45, 90, 135, 180))
        outside = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "handlelength": 1.2}
        left.legend(**outside)
        right.legend(**outside)
        self.cursors = [ax.axvline(0.5, color=plot.COLORS["cursor"], lw=1) for ax in (left, right)]
        self.dots = {
            "left": left.plot([], [], "o", color="#444444", ms=4)[0],
            "right": right.plot([], [], "o", color="#444444", ms=4)[0],
        }
        self.blitter = plot.Blitter(self.figure, [*self.cursors, *self.dots.values()])

    def curves(self) -> tuple[np.ndarray, rotations.Orthonormality]:
        """u samples and the orthonormality report of the lerped matrices at them (core)."""
        u = np.linspace(0.0, 1.0, SAMPLES)
        start, end = self.keys
        return u, rotations.orthonormality(rotations.matrix_lerp(start, end, u))

    def _set_keys(self) -> None:
        u, report = self.curves()
        self.lines["det"].set_data(u, report.determinant)
        for k, name in enumerate("abc"):
            self.lines[name].set_data(u, report.column_lengths[:, k])
        for k, pair in enumerate(("ab", "bc", "ca")):
            self.lines[pair].set_data(u, column_angles(report)[:, k])
        self.blitter.full_redraw()

    def matrices(self) -> dict[str, np.ndarray | None]:
        """The lerped matrix at u and its two repairs (None where the repair is impossible)."""
        start, end = self.keys
        lerped = rotations.matrix_lerp(start, end, float(self.controls["u"].value))
        out: dict[str, np.ndarray | None] = {"lerp": lerped}
        self.repair_errors = {}
        for method in ("cross", "svd"):
            try:
                out[method] = rotations.reorthonormalize(lerped, method)
            except ValueError as exc:
                out[method] = None
                self.repair_errors[method] = str(exc)
        return out

    def _update(self) -> None:
        u = float(self.controls["u"].value)
        found = self.matrices()
        for panel, matrix in found.items():
            visible = matrix is not None
            self.viewer.set_visible(self.meshes[panel], visible)
            self.axes[panel].set_visible(visible)
            if visible:
                self._place(panel, matrix)
                self.axes[panel].update(matrix)
        report = rotations.orthonormality(found["lerp"])
        for cursor in self.cursors:
            cursor.set_xdata([u, u])
        self.dots["left"].set_data([u] * 4, [report.determinant, *report.column_lengths])
        angles = column_angles(report)  # NaN (not drawn) where undefined
        self.dots["right"].set_data([u] * 3, angles)
        self.blitter.update()
        lengths = ", ".join(num(x) for x in report.column_lengths)
        angles = ", ".join(angle_text(x) for x in angles)
        self.readout.value = (
            f"<div style='font-size:13px'>u = {num(u, 2)}: (1 &minus; u) R1 + u R2 = "
            f"{matrix_html(found['lerp'])}<br>det = {num(report.determinant)}, "
            f"|a|, |b|, |c| = {lengths}<br>angles (a, b), (b, c), (c, a) = {angles}"
            + (
                "<br>an angle next to a column of length 0 is undefined: that column has no "
                "direction."
                if "undefined" in angles
                else ""
            )
            + "</div>"
        )
        if self.repair_errors:
            self.show_error(next(iter(self.repair_errors.values())))
        else:
            self.clear_message()


def matrix_lerp_explorer(
    start: ArrayLike | None = None, end: ArrayLike | None = None, u: float = 0.5, **options
) -> MatrixLerpExplorer:
    """Lesson 07: interpolating two rotation matrices entry by entry, and repairing it."""
    return MatrixLerpExplorer(start, end, u, **options)
