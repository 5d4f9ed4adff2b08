"""Lesson 08, fixed and Euler angles: three angles about the fixed world axes or about the
object's own moving axes, in any of the twelve orders, one rotation at a time; and fixed
angles xyz equal Euler angles zyx with the angles reversed.

Sliders show degrees, the API takes radians; every matrix shown comes from
:mod:`kfanim.rotations` (``fixed_angles``, ``euler_angles``).
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import rotations, scene
from ..mesh import Mesh
from ._layout import toggle_buttons
from ._scene_controls import (
    GREEK,
    degree_slider,
    dropdown,
    int_slider,
    matrix_html,
    num,
    tiny,
)
from ._scene_frame import SceneExplorer

__all__ = ["AnglesExplorer", "angles_explorer", "FixedEulerExplorer", "fixed_euler_explorer"]

#: The lesson's fixed-angle example: (10, 45, 90) degrees, order xyz (in radians).
LESSON_ANGLES = tuple(float(a) for a in np.radians([10.0, 45.0, 90.0]))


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
        self.controls["order"] = dropdown("order", list(rotations.AXIS_ORDERS), order)
        self.controls["convention"] = toggle_buttons(
            [("fixed (world axes)", "fixed"), ("Euler (own axes)", "euler")], convention
        )
        for k in range(3):
            self.controls[f"angle{k}"] = degree_slider(names[k], angles[k])
        self.controls["step"] = int_slider("rotations", step, 0, 3)
        self._watch("order", "convention", "angle0", "angle1", "angle2", "step")
        self._build_scene()
        self.readout = widgets.HTML()
        names = ("order", "convention", "angle0", "angle1", "angle2", "step")
        self._finish(tuple(self.controls[n] for n in names), [self.readout])
        self.update()

    def _build_scene(self) -> None:
        """World axes, the ghost of the step before, the mesh, its axes, the turning axis."""
        v = self.viewer
        scene.WorldAxes(v, length=1.1)
        self._add_mesh("before", color=scene.COLORS["ghost"], opacity=0.3)
        self._add_mesh("mesh")
        self.axes = v.add_object_axes(length=0.7)
        self.meshes["axis"] = v.add_mesh(
            scene.pv.Line((-1.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
            smooth=False,
            color="#444444",
            line_width=4,
        )
        self._axis_template = np.array([[-1.25, 0, 0], [1.25, 0, 0]])
        v.look_at(position=(2.4, 1.5, 2.8))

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
        degrees = [f"{num(np.degrees(a), 0)}&deg;" for a in self.angles()]
        names = ", ".join(f"{GREEK[k]} = {degrees[k]}" for k in range(3))
        what = "fixed world axes" if convention == "fixed" else "the object's moving axes"
        self.readout.value = (
            f"<div style='font-size:13px'>{'Fixed' if convention == 'fixed' else 'Euler'} angles "
            f"{order} ({what}), {names}:<br>after {step} of 3 rotations R = "
            f"{_formula(order, convention, step)} = {matrix_html(current)}<br>all three: R = "
            f"{_formula(order, convention)}</div>"
        )


def angles_explorer(
    angles: ArrayLike = LESSON_ANGLES,
    order: str = "xyz",
    convention: str = "fixed",
    **options,
) -> AnglesExplorer:
    """Lesson 08: fixed or Euler angles in any order, step by step (angles in radians)."""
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
        self.controls["order"] = dropdown("fixed order", list(rotations.AXIS_ORDERS), order)
        for k in range(3):
            self.controls[f"angle{k}"] = degree_slider(GREEK[k], angles[k])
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
        # the order beside the three angles in one column: they wrap as one block, never
        # leaving one angle alone on a row
        angles = tuple(self.controls[f"angle{k}"] for k in range(3))
        self._lay_out(self.viewer.widget, [self.controls["order"], angles], self.readout)
        self.update()

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(fixed_angles(a, order), euler_angles(reversed a, reversed order)) - core."""
        angles, order = self._degrees("angle0", "angle1", "angle2"), self.controls["order"].value
        return (
            rotations.fixed_angles(angles, order),
            rotations.euler_angles(angles[::-1], order[::-1]),
        )

    def _update(self) -> None:
        fixed, euler = self.matrices()
        order = self.controls["order"].value
        self._place("fixed", fixed)
        self._place("euler", euler)
        self.axes["fixed"].update(fixed)
        self.axes["euler"].update(euler)
        difference = float(np.abs(fixed - euler).max())
        values = [float(self.controls[f"angle{k}"].value) for k in range(3)]
        degrees = [f"{num(d, 0)}\u00b0" for d in values]
        forward, backward = ", ".join(degrees), ", ".join(degrees[::-1])
        v = self.viewer
        v.set_title(self.titles["fixed"], f"fixed angles {order} ({forward})")
        v.set_title(self.titles["euler"], f"Euler angles {order[::-1]} ({backward})")
        self.readout.value = (
            f"<div style='font-size:13px'>left: fixed angles {order} ({GREEK[0]}, {GREEK[1]}, "
            f"{GREEK[2]}); right: Euler angles {order[::-1]} ({GREEK[2]}, {GREEK[1]}, "
            f"{GREEK[0]}). Both are R = {_formula(order, 'fixed')}."
            f"<br>largest difference of the two matrices: {tiny(difference)}"
            + (" (rounding)" if difference else "")
            + "</div>"
        )


def fixed_euler_explorer(
    angles: ArrayLike = LESSON_ANGLES, order: str = "xyz", **options
) -> FixedEulerExplorer:
    """Lesson 08: fixed angles xyz equal Euler angles zyx with the angles reversed."""
    return FixedEulerExplorer(angles, order, **options)
