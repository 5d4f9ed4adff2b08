"""The explorers of lessons 05-09: rotation matrices, matrix interpolation, fixed and Euler
angles, gimbal lock, quaternions and slerp - on the 3D airplane.

Each explorer is one class (state + ``update()``) and a factory function that a notebook calls
as the last expression of a cell, e.g. ``kf.widgets.gimbal_explorer()``. The 3D scene
(``kfanim.scene.Viewer``) is built once; ``update()`` writes new points into the same meshes
and renders. Sliders show degrees, the API takes radians. Every number shown comes from
:mod:`kfanim.rotations` (or an orientation ``Track`` of :mod:`kfanim.keyframes`); every
callback is ``@guarded``, so a bad state shows a message in ``explorer.status``.

Controls are in ``explorer.controls`` (name -> ipywidget); the moved meshes in
``explorer.meshes`` (name -> ``pyvista.PolyData``), which is what the tests and benchmarks use.
"""

from __future__ import annotations

import io
from contextlib import contextmanager

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import plot, rotations, scene
from ..keyframes import Track
from ..mesh import Mesh, default_mesh
from ._base import Explorer, guarded, in_scene_thread

__all__ = [
    "SceneExplorer",
    "RigidTransformExplorer",
    "rigid_transform_explorer",
    "MatrixLerpExplorer",
    "matrix_lerp_explorer",
    "AnglesExplorer",
    "angles_explorer",
    "FixedEulerExplorer",
    "fixed_euler_explorer",
    "GimbalExplorer",
    "gimbal_explorer",
    "EulerInterpolationExplorer",
    "euler_interpolation_explorer",
    "InterpolationComparisonExplorer",
    "interpolation_comparison_explorer",
    "ORIENTATION_METHODS",
    "orientation_path",
    "orientation_track",
]

SAMPLES = 121  # samples over u for the plots and the drawn paths
AXIS_COLORS = (scene.COLORS["x"], scene.COLORS["y"], scene.COLORS["z"])
GREEK = ("\u03b1", "\u03b2", "\u03b3")  # alpha, beta, gamma
#: The lesson's fixed-angle example: (10, 45, 90) degrees, order xyz (in radians).
LESSON_ANGLES = tuple(float(a) for a in np.radians([10.0, 45.0, 90.0]))
GIMBAL_ANGLES = tuple(float(a) for a in np.radians([30.0, 20.0, 0.0]))

#: The four ways of lesson 09 to interpolate two key orientations: label -> Track interpolation.
ORIENTATION_METHODS = {
    "matrix lerp": "matrix-lerp",
    "lerp + re-orthonormalize": "matrix-lerp-reortho",
    "Euler-angle lerp": "euler-lerp",
    "slerp": "slerp",
}


def orientation_path(
    start: ArrayLike, end: ArrayLike, u: ArrayLike, method: str, order: str = "yxz"
) -> np.ndarray:
    """Matrices (..., 3, 3) between two key orientations (Euler angles of ``order``, radians).

    ``method`` is a ``Track`` orientation interpolation ("matrix-lerp", "matrix-lerp-reortho",
    "euler-lerp", "slerp"): the keys sit at times 0 and 1 of an orientation track.
    """
    return orientation_track(start, end, method, order).matrices(u)


def orientation_track(start: ArrayLike, end: ArrayLike, method: str, order: str = "yxz") -> Track:
    """The orientation ``Track`` with keys ``start`` at t = 0 and ``end`` at t = 1."""
    return Track(
        "orientation",
        [0.0, 1.0],
        np.stack([np.asarray(start, dtype=float), np.asarray(end, dtype=float)]),
        interpolation=method,
        kind="orientation",
        options={"order": order, "convention": "euler"},
    )


# -- small helpers ----------------------------------------------------------------------------
def _num(x: float, digits: int = 3) -> str:
    """A number for display: rounded, never '-0.000'."""
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


def _degree_slider(description: str, radians: float, low=-180.0, high=180.0, width="300px"):
    return widgets.FloatSlider(
        value=float(np.clip(np.degrees(radians), low, high)),
        min=low,
        max=high,
        step=1.0,
        description=description,
        readout_format=".0f",
        continuous_update=True,
        layout=widgets.Layout(width=width),
        style={"description_width": "90px"},
    )


def _float_slider(description: str, value: float, low: float, high: float, step=0.01,
                  width="300px"):  # fmt: skip
    return widgets.FloatSlider(
        value=float(value), min=low, max=high, step=step, description=description,
        readout_format=".2f", continuous_update=True, layout=widgets.Layout(width=width),
        style={"description_width": "90px"},
    )  # fmt: skip


def _dropdown(description: str, options, value, width="300px"):
    return widgets.Dropdown(
        options=options, value=value, description=description,
        layout=widgets.Layout(width=width), style={"description_width": "90px"},
    )  # fmt: skip


def _matrix_html(matrix: ArrayLike, colored: bool = True, digits: int = 3) -> str:
    """A 3x3 matrix as a small HTML table; columns coloured x red, y green, z blue."""
    matrix = np.asarray(matrix, dtype=float)
    rows = []
    for i in range(matrix.shape[0]):
        cells = []
        for j in range(matrix.shape[1]):
            color = AXIS_COLORS[j] if colored and matrix.shape[1] == 3 else "#222"
            cells.append(
                f'<td style="padding:0 6px;text-align:right;color:{color}">'
                f"{_num(matrix[i, j], digits)}</td>"
            )
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<table style="display:inline-table;border-left:1px solid #444;'
        'border-right:1px solid #444;font-family:monospace;font-size:12px;margin:2px 6px">'
        + "".join(rows)
        + "</table>"
    )


def _vector_html(vector: ArrayLike, digits: int = 3) -> str:
    return _matrix_html(np.asarray(vector, dtype=float).reshape(3, 1), colored=False,
                        digits=digits)  # fmt: skip


def _nose(mesh: Mesh) -> np.ndarray:
    """The front-most point on the mesh's +z axis (the bundled airplane's nose)."""
    return np.array([0.0, 0.0, float(mesh.bounds[1, 2])])


def _stack_pngs(pngs: list[bytes]) -> bytes:
    """Pictures one above the other on white (for a static snapshot of scene + plot)."""
    from PIL import Image

    images = [Image.open(io.BytesIO(p)).convert("RGB") for p in pngs]
    width = max(i.width for i in images)
    sheet = Image.new("RGB", (width, sum(i.height for i in images)), "white")
    top = 0
    for image in images:
        sheet.paste(image, ((width - image.width) // 2, top))
        top += image.height
    buffer = io.BytesIO()
    sheet.save(buffer, format="png", optimize=True)
    return buffer.getvalue()


# -- the common frame -------------------------------------------------------------------------
class SceneExplorer(Explorer):
    """An explorer with a 3D scene: ``self.viewer`` (one plotter), ``self.meshes``, controls.

    ``update()`` recomputes and renders; a control change calls it (unless inside ``hold()``).
    The static picture is the scene's screenshot (and the 2D figure below it, if any).
    """

    def __init__(self, mesh: Mesh | None, size, shape=(1, 1), multi_samples: int = 0) -> None:
        super().__init__()
        self.mesh = default_mesh() if mesh is None else mesh
        self.viewer = scene.Viewer(size=size, shape=shape, multi_samples=multi_samples)
        self.controls: dict[str, widgets.Widget] = {}
        self.meshes: dict[str, object] = {}
        self.updates = 0
        self._holding = False
        self._buffer = np.empty_like(self.mesh.vertices)

    # -- controls ------------------------------------------------------------------------
    def _watch(self, *names: str) -> None:
        for name in names:
            self.controls[name].observe(self._on_control, names="value")

    @guarded
    def _on_control(self, change) -> None:
        if not self._holding:
            self.update()

    @contextmanager
    def hold(self):
        """Change several controls, then update once."""
        self._holding = True
        try:
            yield self
        finally:
            self._holding = False
        self.update()

    def _degrees(self, *names: str) -> np.ndarray:
        """The named slider values in radians."""
        return np.radians([float(self.controls[n].value) for n in names])

    # -- scene ---------------------------------------------------------------------------
    def _add_mesh(self, name: str, **style):
        poly = self.viewer.add_mesh(self.mesh, **style)
        self.meshes[name] = poly
        return poly

    def _place(self, name: str, matrix: ArrayLike, translation: ArrayLike | None = None) -> None:
        """Move mesh ``name`` to ``matrix @ x + translation`` (in place)."""
        self.mesh.transformed(matrix, translation, out=self._buffer)
        self.viewer.set_points(self.meshes[name], self._buffer)

    @in_scene_thread
    @guarded
    def update(self) -> None:
        """Recompute what the controls say and render (in the thread that owns the scene)."""
        self._update()
        self.viewer.render()
        self.updates += 1

    def _update(self) -> None:  # pragma: no cover - every explorer overrides it
        raise NotImplementedError

    def snapshot_png(self) -> bytes:
        pictures = [self.viewer.screenshot()]
        if self.figure is not None:
            buffer = io.BytesIO()
            self.figure.savefig(buffer, format="png", dpi=self.figure.dpi)
            pictures.append(buffer.getvalue())
        return pictures[0] if len(pictures) == 1 else _stack_pngs(pictures)

    def _finish(self, controls: widgets.Widget, below: list | None = None) -> None:
        """Lay out: the scene beside the controls, then ``below``, then the message line."""
        top = widgets.HBox([self.viewer.widget, controls],
                           layout=widgets.Layout(align_items="flex-start"))  # fmt: skip
        self.view = widgets.VBox([top, *(below or []), self.status])
        self.view.add_class("kfanim-explorer")


# -- 05: rigid transformations ----------------------------------------------------------------
class RigidTransformExplorer(SceneExplorer):
    """``x -> R x + t`` on the mesh: fixed-angle sliders for R, sliders for t.

    The columns of R are drawn from the object's origin as its new axes (a red, b green,
    c blue). A second transformation (R2, t2) is applied after the first; the readout shows
    that ``R2 R1`` is orthonormal with det +1 and the translation is ``R2 t1 + t2``.
    """

    def __init__(
        self,
        angles: ArrayLike = (0.5, 0.3, 0.0),
        translation: ArrayLike = (0.0, 0.0, 0.0),
        second_angles: ArrayLike = (0.0, 0.0, 0.0),
        second_translation: ArrayLike = (0.0, 0.0, 0.0),
        order: str = "xyz",
        mesh: Mesh | None = None,
        size: tuple[int, int] = (480, 380),
    ) -> None:
        super().__init__(mesh, size)
        rotations.check_order(order)
        self.order = order
        groups = []
        for key, ang, shift in (("1", angles, translation), ("2", second_angles,
                                                            second_translation)):  # fmt: skip
            ang, shift = np.asarray(ang, dtype=float), np.asarray(shift, dtype=float)
            names = []
            for k, axis in enumerate(order):
                name = f"angle{key}_{k}"
                self.controls[name] = _degree_slider(f"{GREEK[k]}{key} about {axis}", ang[k])
                names.append(name)
            for k, axis in enumerate("xyz"):
                name = f"t{key}_{axis}"
                self.controls[name] = _float_slider(f"t{key} {axis}", shift[k], -1.0, 1.0)
                names.append(name)
            self._watch(*names)
            title = "first: (R1, t1)" if key == "1" else "then: (R2, t2)"
            groups.append(widgets.VBox([widgets.HTML(f"<b>{title}</b>"),
                                        *(self.controls[n] for n in names)]))  # fmt: skip
        self.readout = widgets.HTML()
        v = self.viewer
        scene.WorldAxes(v, length=1.0)
        self._add_mesh("first", color=scene.COLORS["ghost"], opacity=0.3)
        self._add_mesh("mesh")
        self.axes = v.add_object_axes(length=0.6)
        v.look_at(position=(2.2, 1.5, 2.65), focus=(0.0, 0.15, 0.0))
        self._finish(widgets.VBox(groups), [self.readout])
        self.update()

    def transforms(self) -> dict[str, np.ndarray]:
        """R1, t1, R2, t2 and the composition R, t (core functions)."""
        out = {}
        for key in "12":
            out[f"R{key}"] = rotations.fixed_angles(
                self._degrees(*(f"angle{key}_{k}" for k in range(3))), self.order
            )
            out[f"t{key}"] = np.array([self.controls[f"t{key}_{a}"].value for a in "xyz"], float)
        out["R"], out["t"] = rotations.compose_rigid(out["R2"], out["t2"], out["R1"], out["t1"])
        return out

    def _update(self) -> None:
        tr = self.transforms()
        self._place("mesh", tr["R"], tr["t"])
        self._place("first", tr["R1"], tr["t1"])
        second_is_identity = np.allclose(tr["R2"], np.eye(3)) and not tr["t2"].any()
        self.viewer.set_visible(self.meshes["first"], not second_is_identity)
        self.axes.update(tr["R"], tr["t"])
        report = rotations.orthonormality(tr["R"])
        self.readout.value = (
            "<div style='font-size:13px'>x &rarr; R x + t with R = R2 R1, t = R2 t1 + t2:"
            f"<br>R = {_matrix_html(tr['R'])} t = {_vector_html(tr['t'])}"
            f"<br>columns a, b, c = the object's new x, y, z axes (red, green, blue); "
            f"||R<sup>T</sup>R &minus; I|| = {_num(report.orthogonality_error, 6)}, "
            f"det R = {_num(report.determinant, 6)}: R2 R1 is a rotation, so the "
            "combination is rigid.</div>"
        )


def rigid_transform_explorer(
    angles: ArrayLike = (0.5, 0.3, 0.0), translation: ArrayLike = (0.0, 0.0, 0.0), **options
) -> RigidTransformExplorer:
    """Lesson 05: a rigid transformation and the composition of two (angles in radians)."""
    return RigidTransformExplorer(angles, translation, **options)


# -- 06: interpolating rotation matrices ------------------------------------------------------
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


class MatrixLerpExplorer(SceneExplorer):
    """``(1 - u) R1 + u R2`` on the mesh, unrepaired and re-orthonormalized two ways.

    Three views side by side: the lerped matrix itself (the mesh shrinks and shears), the
    lesson's column-by-column repair ("cross") and the nearest rotation ("svd"). Below, over u:
    the determinant, the column lengths and the angles between the columns, with a cursor at u.
    """

    PANELS = ("lerp", "cross", "svd")
    TITLES = ("lerp: not a rotation", "repaired: cross (lesson)", "repaired: SVD")

    def __init__(
        self,
        start: ArrayLike | None = None,
        end: ArrayLike | None = None,
        u: float = 0.5,
        mesh: Mesh | None = None,
        size: tuple[int, int] = (780, 280),
    ) -> None:
        super().__init__(mesh, size, shape=(1, 3), multi_samples=0)
        self.presets = _lerp_presets()
        if start is not None or end is not None:
            start = np.eye(3) if start is None else rotations.rigid(start).rotation
            end = np.eye(3) if end is None else rotations.rigid(end).rotation
            self.presets = {"your keys": (start, end), **self.presets}
        names = list(self.presets)
        self.controls["keys"] = _dropdown("keys R1 \u2192 R2", names, names[0], width="420px")
        self.controls["u"] = _float_slider("u", u, 0.0, 1.0, width="420px")
        self._watch("u")
        self.controls["keys"].observe(self._on_keys, names="value")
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
        controls = widgets.VBox([self.controls["keys"], self.controls["u"]])
        self.view = widgets.VBox([self.viewer.widget, controls, widgets.HBox(
            [self.figure.canvas, self.readout]), self.status])  # fmt: skip
        self.view.add_class("kfanim-explorer")
        self._set_keys()
        self.update()

    @property
    def keys(self) -> tuple[np.ndarray, np.ndarray]:
        return self.presets[self.controls["keys"].value]

    def _build_figure(self) -> None:
        with plot.lesson_style():
            self.figure = plot.new_figure(figsize=(5.6, 2.4), dpi=80)
            left, right = self.figure.subplots(1, 2)
            self.figure.subplots_adjust(left=0.08, right=0.98, bottom=0.18, top=0.86, wspace=0.3)
        plot.style_axes(left, "det and column lengths", "u")
        plot.style_axes(right, "angles between columns (\u00b0)", "u")
        self.lines = {"det": left.plot([], [], color="#222222", label="det")[0]}
        for k, name in enumerate("abc"):
            self.lines[name] = left.plot([], [], color=AXIS_COLORS[k], label=f"|{name}|")[0]
        for k, pair in enumerate(("ab", "bc", "ca")):
            self.lines[pair] = right.plot([], [], color=AXIS_COLORS[k], label=f"({pair[0]}, "
                                          f"{pair[1]})")[0]  # fmt: skip
        left.set(xlim=(0, 1), ylim=(-0.05, 1.35))
        right.set(xlim=(0, 1), ylim=(0, 215), yticks=(0, 45, 90, 135, 180))
        left.legend(loc="upper center", ncols=4, handlelength=1.2, columnspacing=0.8)
        right.legend(loc="upper center", ncols=3, handlelength=1.2, columnspacing=0.8)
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

    @guarded
    def _on_keys(self, change) -> None:
        self._keys_changed()

    @in_scene_thread
    @guarded
    def _keys_changed(self) -> None:
        self._set_keys()
        self.update()

    def _set_keys(self) -> None:
        u, report = self.curves()
        self.lines["det"].set_data(u, report.determinant)
        for k, name in enumerate("abc"):
            self.lines[name].set_data(u, report.column_lengths[:, k])
        for k, pair in enumerate(("ab", "bc", "ca")):
            self.lines[pair].set_data(u, np.degrees(report.column_angles[:, k]))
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
        self.dots["right"].set_data([u] * 3, np.degrees(report.column_angles))
        self.blitter.update()
        lengths = ", ".join(_num(x) for x in report.column_lengths)
        angles = ", ".join(_num(x, 1) for x in np.degrees(report.column_angles))
        self.readout.value = (
            f"<div style='font-size:13px'>u = {_num(u, 2)}: (1 &minus; u) R1 + u R2 = "
            f"{_matrix_html(found['lerp'])}<br>det = {_num(report.determinant)}, "
            f"|a|, |b|, |c| = {lengths}<br>angles (a, b), (b, c), (c, a) = {angles}&deg;</div>"
        )
        if self.repair_errors:
            self.show_error(next(iter(self.repair_errors.values())))
        else:
            self.clear_message()


def matrix_lerp_explorer(
    start: ArrayLike | None = None, end: ArrayLike | None = None, u: float = 0.5, **options
) -> MatrixLerpExplorer:
    """Lesson 06: interpolating two rotation matrices entry by entry, and repairing it."""
    return MatrixLerpExplorer(start, end, u, **options)


# -- 07: fixed and Euler angles ---------------------------------------------------------------
def _angle_names(order: str, convention: str) -> list[str]:
    where = "world" if convention == "fixed" else "own"
    return [f"{GREEK[k]}: {where} {axis}" for k, axis in enumerate(order)]


def _formula(order: str, convention: str, count: int = 3) -> str:
    """'R_z(γ) R_y(β) R_x(α)' (fixed, right to left) or 'R_y(α) R_x(β) R_z(γ)' (Euler)."""
    terms = [f"R<sub>{axis}</sub>({GREEK[k]})" for k, axis in enumerate(order[:count])]
    if convention == "fixed":
        terms = terms[::-1]
    return " ".join(terms) if terms else "I"


class AnglesExplorer(SceneExplorer):
    """Three angles about the fixed world axes (fixed angles) or the moving axes (Euler angles),
    in any of the twelve orders, applied one step at a time.

    The step slider shows the mesh after the first 0, 1, 2 or 3 rotations, with the pose of the
    step before as a ghost and the axis of the last rotation drawn as a line: a world axis for
    fixed angles, the object's own (moved) axis for Euler angles.
    """

    def __init__(
        self,
        angles: ArrayLike = LESSON_ANGLES,
        order: str = "xyz",
        convention: str = "fixed",
        step: int = 3,
        mesh: Mesh | None = None,
        size: tuple[int, int] = (480, 380),
    ) -> None:
        super().__init__(mesh, size)
        rotations.check_order(order)
        angles = np.asarray(angles, dtype=float)
        names = _angle_names(order, convention)
        self.controls["order"] = _dropdown("order", list(rotations.AXIS_ORDERS), order)
        self.controls["convention"] = widgets.ToggleButtons(
            options=[("fixed (world axes)", "fixed"), ("Euler (own axes)", "euler")],
            value=convention, style={"button_width": "140px"},
        )  # fmt: skip
        for k in range(3):
            self.controls[f"angle{k}"] = _degree_slider(names[k], angles[k])
        self.controls["step"] = widgets.IntSlider(
            value=int(step), min=0, max=3, description="rotations", continuous_update=True,
            layout=widgets.Layout(width="300px"), style={"description_width": "90px"},
        )  # fmt: skip
        self._watch("order", "convention", "angle0", "angle1", "angle2", "step")
        v = self.viewer
        scene.WorldAxes(v, length=1.1)
        self._add_mesh("before", color=scene.COLORS["ghost"], opacity=0.3)
        self._add_mesh("mesh")
        self.axes = v.add_object_axes(length=0.7)
        self.meshes["axis"] = v.add_mesh(
            scene.pv.Line((-1.0, 0.0, 0.0), (1.0, 0.0, 0.0)), smooth=False, color="#444444",
            line_width=4,
        )  # fmt: skip
        self._axis_template = np.array([[-1.25, 0, 0], [1.25, 0, 0]])
        v.look_at(position=(2.4, 1.5, 2.8))
        self.readout = widgets.HTML()
        controls = widgets.VBox(
            [
                self.controls[n]
                for n in ("order", "convention", "angle0", "angle1", "angle2", "step")
            ]
        )
        self._finish(controls, [self.readout])  # fmt: skip
        self.update()

    @property
    def order(self) -> str:
        return self.controls["order"].value

    @property
    def convention(self) -> str:
        return self.controls["convention"].value

    def angles(self) -> np.ndarray:
        return self._degrees("angle0", "angle1", "angle2")

    def matrix(self, steps: int | None = None) -> np.ndarray:
        """The rotation after the first ``steps`` rotations (all three by default; core)."""
        steps = 3 if steps is None else steps
        angles = self.angles() * (np.arange(3) < steps)
        build = rotations.fixed_angles if self.convention == "fixed" else rotations.euler_angles
        return build(angles, self.order)

    def step_axis(self, step: int) -> np.ndarray:
        """The axis the rotation of ``step`` (1-3) turns about, in world coordinates."""
        axis = "xyz".index(self.order[step - 1])
        if self.convention == "fixed":
            return np.eye(3)[axis]
        return self.matrix(step - 1)[:, axis]

    def _update(self) -> None:
        order, convention = self.order, self.convention
        for k, name in enumerate(_angle_names(order, convention)):
            self.controls[f"angle{k}"].description = name
        step = int(self.controls["step"].value)
        current = self.matrix(step)
        self._place("mesh", current)
        self._place("before", self.matrix(max(step - 1, 0)))
        self.viewer.set_visible(self.meshes["before"], step > 0)
        self.axes.update(current)
        line = self.meshes["axis"]
        self.viewer.set_visible(line, step > 0)
        if step > 0:
            direction = self.step_axis(step)
            line.points[:] = self._axis_template[:, :1] * direction
        degrees = [f"{_num(np.degrees(a), 0)}&deg;" for a in self.angles()]
        names = ", ".join(f"{GREEK[k]} = {degrees[k]}" for k in range(3))
        what = "fixed world axes" if convention == "fixed" else "the object's moving axes"
        self.readout.value = (
            f"<div style='font-size:13px'>{'Fixed' if convention == 'fixed' else 'Euler'} angles "
            f"{order} ({what}), {names}:<br>after {step} of 3 rotations R = "
            f"{_formula(order, convention, step)} = {_matrix_html(current)}<br>all three: R = "
            f"{_formula(order, convention)}</div>"
        )


def angles_explorer(
    angles: ArrayLike = LESSON_ANGLES,
    order: str = "xyz",
    convention: str = "fixed",
    **options,
) -> AnglesExplorer:
    """Lesson 07: fixed or Euler angles in any order, step by step (angles in radians)."""
    return AnglesExplorer(angles, order, convention, **options)


class FixedEulerExplorer(SceneExplorer):
    """Fixed angles in ``order`` beside Euler angles in the reversed order with the angles
    reversed: the two meshes always match, ``fixed_angles(a, "xyz") == euler_angles(a[::-1],
    "zyx")``."""

    def __init__(
        self,
        angles: ArrayLike = LESSON_ANGLES,
        order: str = "xyz",
        mesh: Mesh | None = None,
        size: tuple[int, int] = (640, 310),
    ) -> None:
        super().__init__(mesh, size, shape=(1, 2))
        rotations.check_order(order)
        angles = np.asarray(angles, dtype=float)
        self.controls["order"] = _dropdown("fixed order", list(rotations.AXIS_ORDERS), order)
        for k in range(3):
            self.controls[f"angle{k}"] = _degree_slider(GREEK[k], angles[k])
        self._watch("order", "angle0", "angle1", "angle2")
        v = self.viewer
        self.axes = {}
        self.titles = {}
        for index, name in enumerate(("fixed", "euler")):
            v.subplot(index)
            self.titles[name] = v.add_title(name)
            scene.WorldAxes(v, length=0.85)
            self._add_mesh(name)
            self.axes[name] = v.add_object_axes(length=0.7)
        v.look_at(position=(2.2, 1.4, 2.6))
        v.link_views()
        self.readout = widgets.HTML()
        controls = widgets.HBox([self.controls["order"]] + [self.controls[f"angle{k}"]
                                                            for k in range(3)])  # fmt: skip
        controls.layout.flex_flow = "row wrap"
        self.view = widgets.VBox([self.viewer.widget, controls, self.readout, self.status])
        self.view.add_class("kfanim-explorer")
        self.update()

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(fixed_angles(a, order), euler_angles(reversed a, reversed order)) - core."""
        angles, order = self._degrees("angle0", "angle1", "angle2"), self.controls["order"].value
        return (rotations.fixed_angles(angles, order),
                rotations.euler_angles(angles[::-1], order[::-1]))  # fmt: skip

    def _update(self) -> None:
        fixed, euler = self.matrices()
        order = self.controls["order"].value
        self._place("fixed", fixed)
        self._place("euler", euler)
        self.axes["fixed"].update(fixed)
        self.axes["euler"].update(euler)
        difference = float(np.abs(fixed - euler).max())
        values = [float(self.controls[f"angle{k}"].value) for k in range(3)]
        degrees = [f"{_num(d, 0)}\u00b0" for d in values]
        forward, backward = ", ".join(degrees), ", ".join(degrees[::-1])
        v = self.viewer
        v.set_title(self.titles["fixed"], f"fixed angles {order} ({forward})")
        v.set_title(self.titles["euler"], f"Euler angles {order[::-1]} ({backward})")
        self.readout.value = (
            f"<div style='font-size:13px'>left: fixed angles {order} ({GREEK[0]}, {GREEK[1]}, "
            f"{GREEK[2]}); right: Euler angles {order[::-1]} ({GREEK[2]}, {GREEK[1]}, "
            f"{GREEK[0]}). Both are R = {_formula(order, 'fixed')}."
            f"<br>largest difference of the two matrices: {difference:.1e}</div>"
        )


def fixed_euler_explorer(
    angles: ArrayLike = LESSON_ANGLES, order: str = "xyz", **options
) -> FixedEulerExplorer:
    """Lesson 07: fixed angles xyz equal Euler angles zyx with the angles reversed."""
    return FixedEulerExplorer(angles, order, **options)


# -- 08: gimbal lock --------------------------------------------------------------------------
_ROLE_NAMES = ("yaw", "pitch", "roll")
NUDGE = np.radians(10.0)


class GimbalExplorer(SceneExplorer):
    """The mesh inside a gimbal rig of three nested rings (Euler angles, default yaw-pitch-roll
    ``"yxz"``: R = R_y(yaw) R_x(pitch) R_z(roll)).

    A gauge shows how close the angles are to gimbal lock (``rotations.gimbal_lock_measure``:
    the smallest singular value of the map from angle rates to angular velocity, 0 = locked),
    the angle between the outer (yaw) and inner (roll) rotation axes, and how far apart the
    orientations are after turning yaw or roll by 10 degrees (0 at lock: the same motion).
    """

    def __init__(
        self,
        angles: ArrayLike = GIMBAL_ANGLES,
        order: str = "yxz",
        mesh: Mesh | None = None,
        size: tuple[int, int] = (480, 420),
    ) -> None:
        super().__init__(mesh, size)
        rotations.check_order(order)
        self.order = order
        angles = np.asarray(angles, dtype=float)
        labels = _ROLE_NAMES if order == "yxz" else ("outer", "middle", "inner")
        for k in range(3):
            self.controls[f"angle{k}"] = _degree_slider(f"{labels[k]} ({order[k]})", angles[k])
        self._watch("angle0", "angle1", "angle2")
        self.gauge = widgets.FloatProgress(
            value=0.0, min=0.0, max=1.0, description="lock", bar_style="success",
            layout=widgets.Layout(width="300px"), style={"description_width": "90px"},
        )  # fmt: skip
        self.controls["lock"] = widgets.Button(description="pitch to 90\u00b0 (lock)",
                                               layout=widgets.Layout(width="200px"))  # fmt: skip
        self.controls["lock"].on_click(self._on_lock)
        v = self.viewer
        scene.WorldAxes(v, length=1.0, labels=True)
        self.rig = v.add_gimbal_rig(order)
        self._add_mesh("mesh")
        v.look_at(position=(2.3, 1.55, 2.75))
        self.readout = widgets.HTML()
        controls = widgets.VBox([*(self.controls[f"angle{k}"] for k in range(3)), self.gauge,
                                 self.controls["lock"], self.readout])  # fmt: skip
        self._finish(controls)
        self.update()

    def angles(self) -> np.ndarray:
        return self._degrees("angle0", "angle1", "angle2")

    def measures(self) -> dict[str, float]:
        """Closeness to lock and the two measured signs of it (all from core functions)."""
        angles = self.angles()
        free = float(rotations.gimbal_lock_measure(angles, self.order, kind="euler"))
        axes = rotations.rotation_axes(angles, self.order, kind="euler")
        between = rotations.angle_between(axes[0], axes[2], undirected=True)
        outer = rotations.euler_angles(angles + [NUDGE, 0.0, 0.0], self.order)
        gaps = [
            float(rotations.rotation_angle(outer, rotations.euler_angles(
                angles + [0.0, 0.0, sign * NUDGE], self.order)))
            for sign in (1.0, -1.0)
        ]  # fmt: skip
        return {
            "measure": free,
            "closeness": 1.0 - free,
            "axes_angle": float(np.degrees(between)),
            "nudge_gap": float(np.degrees(min(gaps))),
        }

    @guarded
    def _on_lock(self, button) -> None:
        self.controls["angle1"].value = 90.0

    def _update(self) -> None:
        angles = self.angles()
        self.rig.update(angles)
        self._place("mesh", rotations.euler_angles(angles, self.order))
        m = self.measures()
        self.gauge.value = m["closeness"]
        self.gauge.bar_style = ("success" if m["closeness"] < 0.5 else
                                "warning" if m["closeness"] < 0.9 else "danger")  # fmt: skip
        names = _ROLE_NAMES if self.order == "yxz" else ("outer", "middle", "inner")
        locked = m["measure"] < 1e-6
        self.readout.value = (
            f"<div style='font-size:13px;max-width:300px'>closeness to gimbal lock "
            f"1 &minus; &sigma;<sub>min</sub>(J) = {_num(m['closeness'])}"
            f"<br>angle between the {names[0]} axis and the {names[2]} axis: "
            f"{_num(m['axes_angle'], 1)}&deg;"
            f"<br>{names[0]} +10&deg; versus {names[2]} &plusmn;10&deg;: the orientations differ "
            f"by {_num(m['nudge_gap'], 1)}&deg;"
            + (f"<br><b>locked:</b> {names[0]} and {names[2]} turn about the same axis; a turn "
               "about the third direction is impossible." if locked else "")
            + "</div>"
        )  # fmt: skip


def gimbal_explorer(
    angles: ArrayLike = GIMBAL_ANGLES, order: str = "yxz", **options
) -> GimbalExplorer:
    """Lesson 08: the mesh in a gimbal rig; at pitch 90 degrees yaw and roll make one motion."""
    return GimbalExplorer(angles, order, **options)


def _euler_presets() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Key pairs (Euler angles yxz) that show what goes wrong when angles are lerped."""
    pairs = {
        "flip: keys 10\u00b0 apart, angles far apart": ([0.0, 10.0, 0.0], [180.0, 160.0, 180.0]),
        "near lock: pitch 75\u00b0, yaw and roll opposite": ([-80.0, 75.0, 80.0],
                                                            [80.0, 75.0, -80.0]),
        "through lock: pitch 45\u00b0 \u2192 135\u00b0": ([0.0, 45.0, 0.0], [90.0, 135.0, 90.0]),
        "plain: a small turn": ([0.0, 10.0, 0.0], [60.0, 40.0, 30.0]),
    }  # fmt: skip
    return {name: (np.radians(a), np.radians(b)) for name, (a, b) in pairs.items()}


class _KeysExplorer(SceneExplorer):
    """Shared by the two interpolation explorers: two keys (Euler angles), a u slider, one
    sub-view per method with the two keys as ghosts and the path of the nose tip."""

    METHODS: tuple[tuple[str, str], ...] = ()
    GHOSTS = True

    def __init__(self, start, end, order, u, mesh, size, presets) -> None:
        super().__init__(mesh, size, shape=(1, len(self.METHODS)), multi_samples=0)
        rotations.check_order(order)
        self.order = order
        self.presets = dict(presets)
        if start is not None or end is not None:
            zero = np.zeros(3)
            start = zero if start is None else np.asarray(start, dtype=float)
            end = zero if end is None else np.asarray(end, dtype=float)
            self.presets = {"your keys": (start, end), **self.presets}
        names = list(self.presets)
        self.controls["keys"] = _dropdown("keys", names, names[0], width="380px")
        self.controls["u"] = _float_slider("u", u, 0.0, 1.0, width="380px")
        self._watch("u")
        self.controls["keys"].observe(self._on_keys, names="value")
        self.nose = _nose(self.mesh)
        v = self.viewer
        self.paths, self.markers = {}, {}
        for index, (label, method) in enumerate(self.METHODS):
            v.subplot(index)
            v.add_title(label.replace("re-orthonormalize", "re-ortho"))
            scene.WorldAxes(v, length=0.8, labels=False)
            if self.GHOSTS:
                for key in ("start", "end"):
                    self._add_mesh(f"{method}:{key}", smooth=False, color=scene.COLORS["ghost"],
                                   opacity=0.18)  # fmt: skip
            self._add_mesh(method)
            self.paths[method] = v.add_path(np.zeros((SAMPLES, 3)))
            self.markers[method] = v.add_marker(self.nose, radius=0.035)
            for key, color in (("start", "#2e7d32"), ("end", "#c62828")):
                self.markers[f"{method}:{key}"] = v.add_marker(self.nose, 0.022, color)
        first = self.METHODS[0][1]
        self._marker_template = np.array(self.markers[first].points) - self.nose
        self._small_template = np.array(self.markers[f"{first}:start"].points) - self.nose
        v.look_at(position=(1.5, 1.0, 1.8))
        v.link_views()

    @property
    def keys(self) -> tuple[np.ndarray, np.ndarray]:
        return self.presets[self.controls["keys"].value]

    def path(self, method: str, u: ArrayLike) -> np.ndarray:
        """The interpolated matrices of ``method`` at ``u`` (core: an orientation Track)."""
        return self.tracks[method].matrices(u)

    @guarded
    def _on_keys(self, change) -> None:
        self._keys_changed()

    @in_scene_thread
    @guarded
    def _keys_changed(self) -> None:
        self._set_keys()
        self.update()

    def _set_keys(self) -> None:
        u = np.linspace(0.0, 1.0, SAMPLES)
        start, end = self.keys
        self.tracks = {m: orientation_track(start, end, m, self.order) for _, m in self.METHODS}
        key_matrices = rotations.euler_angles(np.stack([start, end]), self.order)
        for _, method in self.METHODS:
            if self.GHOSTS:
                self._place(f"{method}:start", key_matrices[0])
                self._place(f"{method}:end", key_matrices[1])
            path = self.path(method, u) @ self.nose
            self.viewer.set_points(self.paths[method], path)
            for key, point in (("start", path[0]), ("end", path[-1])):
                marker = self.markers[f"{method}:{key}"]
                self.viewer.set_points(marker, self._small_template + point)

    def _update_poses(self) -> float:
        u = float(self.controls["u"].value)
        for _, method in self.METHODS:
            matrix = self.path(method, u)
            self._place(method, matrix)
            self.viewer.set_points(self.markers[method], self._marker_template + matrix @ self.nose)
        return u


class EulerInterpolationExplorer(_KeysExplorer):
    """Interpolating Euler angles between two keys versus slerp on the same keys: flipping the
    long way round, a path through lock; the orange line is the path of the nose tip."""

    METHODS = (("Euler-angle lerp", "euler-lerp"), ("slerp", "slerp"))

    def __init__(self, start=None, end=None, order="yxz", u=0.5, mesh=None,
                 size=(640, 300)) -> None:  # fmt: skip
        super().__init__(start, end, order, u, mesh, size, _euler_presets())
        self.readout = widgets.HTML()
        controls = widgets.VBox([self.controls["keys"], self.controls["u"], self.readout])
        self.view = widgets.VBox([self.viewer.widget, controls, self.status])
        self.view.add_class("kfanim-explorer")
        self._set_keys()
        self.update()

    def _set_keys(self) -> None:
        super()._set_keys()
        samples = np.linspace(0.0, 1.0, SAMPLES)
        start, end = self.keys
        self.turned = {  # degrees turned in all (core): the angular speed integrated over u
            method: float(np.degrees(rotations.total_angle(self.path(method, samples))))
            for _, method in self.METHODS
        }
        self.between = float(np.degrees(rotations.rotation_angle(
            *rotations.euler_angles(np.stack([start, end]), self.order))))  # fmt: skip

    def _update(self) -> None:
        u = self._update_poses()
        start, end = self.keys
        turned, between = self.turned, self.between
        lerped = np.degrees(self.tracks["euler-lerp"](u))
        self.readout.value = (
            f"<div style='font-size:13px'>keys {self.order}: "
            f"({', '.join(_num(a, 0) for a in np.degrees(start))})&deg; &rarr; "
            f"({', '.join(_num(a, 0) for a in np.degrees(end))})&deg;; the two orientations are "
            f"{_num(between, 1)}&deg; apart.<br>u = {_num(u, 2)}: lerped angles "
            f"({', '.join(_num(a, 1) for a in lerped)})&deg;, gimbal-lock measure "
            f"{_num(rotations.gimbal_lock_measure(np.radians(lerped), self.order, 'euler'))}"
            f"<br>turned in all: Euler-angle lerp {_num(turned['euler-lerp'], 1)}&deg;, "
            f"slerp {_num(turned['slerp'], 1)}&deg;</div>"
        )


def euler_interpolation_explorer(
    start: ArrayLike | None = None, end: ArrayLike | None = None, order: str = "yxz", **options
) -> EulerInterpolationExplorer:
    """Lesson 08: lerping Euler angles (flips, lock) against slerp between the same two keys."""
    return EulerInterpolationExplorer(start, end, order, **options)


def _comparison_presets() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    return {
        "a wide turn: 0\u00b0 \u2192 (150\u00b0, 50\u00b0, 60\u00b0)": (
            np.zeros(3),
            np.radians([150.0, 50.0, 60.0]),
        ),
        **_euler_presets(),
    }


class InterpolationComparisonExplorer(_KeysExplorer):
    """The same two key orientations interpolated four ways side by side: matrix lerp, lerp +
    re-orthonormalization, Euler-angle lerp and slerp; below, the angular speed over u of each
    (only slerp is constant)."""

    METHODS = tuple(ORIENTATION_METHODS.items())
    GHOSTS = False
    COLORS = ("#7f7f7f", "#d62728", "#2ca02c", "#1f77b4")

    def __init__(self, start=None, end=None, order="yxz", u=0.5, mesh=None,
                 size=(880, 250)) -> None:  # fmt: skip
        super().__init__(start, end, order, u, mesh, size, _comparison_presets())
        with plot.lesson_style():
            self.figure = plot.new_figure(figsize=(7.0, 2.3), dpi=80)
            ax = self.figure.subplots()
            self.figure.subplots_adjust(left=0.08, right=0.64, bottom=0.2, top=0.88)
        plot.style_axes(ax, "angular speed (\u00b0 per unit u)", "u")
        self.ax = ax
        self.lines = {
            method: ax.plot([], [], color=color, label=label)[0]
            for (label, method), color in zip(self.METHODS, self.COLORS, strict=True)
        }
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), handlelength=1.2)
        ax.set_xlim(0, 1)
        self.cursor = ax.axvline(0.5, color=plot.COLORS["cursor"], lw=1)
        self.blitter = plot.Blitter(self.figure, [self.cursor])
        self.readout = widgets.HTML()
        controls = widgets.VBox([self.controls["keys"], self.controls["u"], self.readout])
        below = widgets.HBox([self.figure.canvas, controls])
        self.view = widgets.VBox([self.viewer.widget, below, self.status])
        self.view.add_class("kfanim-explorer")
        self._set_keys()
        self.update()

    def speeds(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """u samples and the angular speed (radians per unit u) of each method (core)."""
        u = np.linspace(0.0, 1.0, SAMPLES)
        return u, {m: rotations.angular_speed(self.path(m, u), u) for _, m in self.METHODS}

    def _set_keys(self) -> None:
        super()._set_keys()
        u, speeds = self.speeds()
        top = 0.0
        for method, speed in speeds.items():
            self.lines[method].set_data(u, np.degrees(speed))
            top = max(top, float(np.degrees(speed).max()))
        self.ax.set_ylim(0.0, 1.15 * top + 1.0)
        self.speed_table = speeds
        self.blitter.full_redraw()

    def _update(self) -> None:
        u = self._update_poses()
        self.cursor.set_xdata([u, u])
        self.blitter.update()
        samples, speeds = np.linspace(0.0, 1.0, SAMPLES), self.speed_table
        rows = "".join(
            f"<tr><td>{label}</td><td style='text-align:right'>"
            f"{_num(np.degrees(np.interp(u, samples, speeds[m])), 1)}</td></tr>"
            for label, m in self.METHODS
        )
        self.readout.value = (
            f"<div style='font-size:13px'>u = {_num(u, 2)}: angular speed (&deg; per unit u)"
            f"<table>{rows}</table></div>"
        )


def interpolation_comparison_explorer(
    start: ArrayLike | None = None, end: ArrayLike | None = None, order: str = "yxz", **options
) -> InterpolationComparisonExplorer:
    """Lesson 09: four interpolations of the same two keys, with their angular speed over u."""
    return InterpolationComparisonExplorer(start, end, order, **options)
