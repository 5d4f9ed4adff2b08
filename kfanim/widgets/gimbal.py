"""Lesson 09, gimbal lock: the mesh in a gimbal rig of three nested rings, and what lerping
Euler angles does between two keys (flips, a path through lock) beside slerp.

Sliders show degrees, the API takes radians; every number shown comes from
:mod:`kfanim.rotations` (``euler_angles``, ``gimbal_lock_measure``, ``rotation_angle``) or an
orientation ``Track`` of :mod:`kfanim.keyframes`.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import rotations, scene
from ..mesh import Mesh
from ._base import guarded
from ._key_pair import KeyPathsExplorer, euler_presets
from ._scene_controls import LABEL_WIDTH, degree_slider, num
from ._scene_frame import SAMPLES, SceneExplorer

__all__ = [
    "GimbalExplorer",
    "gimbal_explorer",
    "EulerInterpolationExplorer",
    "euler_interpolation_explorer",
]

GIMBAL_ANGLES = tuple(float(a) for a in np.radians([30.0, 20.0, 0.0]))
_ROLE_NAMES = ("yaw", "pitch", "roll")
NUDGE = np.radians(10.0)


#: What the gauge's 0 and 1 mean: the same words under the gauge and in both lesson-08 readouts.
LOCK_MEANING = "0&nbsp;=&nbsp;free, 1&nbsp;=&nbsp;locked"
LOCK_SCALE = f"<div style='font-size:13px;margin-left:98px'>{LOCK_MEANING}</div>"


def lock_closeness(angles: ArrayLike, order: str) -> float:
    """Closeness to gimbal lock, 1 - sigma_min(J): 0 far from lock, 1 locked (core measure)."""
    return 1.0 - float(rotations.gimbal_lock_measure(angles, order, kind="euler"))


def lock_gauge() -> widgets.FloatProgress:
    """The gauge of closeness to gimbal lock: empty = free, full = locked."""
    return widgets.FloatProgress(
        value=0.0,
        min=0.0,
        max=1.0,
        description="gimbal lock",
        bar_style="success",
        layout=widgets.Layout(width="300px"),
        style={"description_width": LABEL_WIDTH},
    )


def _ring_names(order: str) -> tuple[str, str, str]:
    """What the outer, middle and inner ring are called: yaw, pitch, roll for "yxz"."""
    return _ROLE_NAMES if order == "yxz" else ("outer", "middle", "inner")


class GimbalExplorer(SceneExplorer):
    """The mesh inside a gimbal rig of three nested rings (Euler angles, default yaw-pitch-roll
    ``"yxz"``: R = R_y(yaw) R_x(pitch) R_z(roll)).

    A gauge shows how close the angles are to gimbal lock, ``1 - sigma_min(J)`` (0 = free,
    1 = locked; ``sigma_min`` is ``rotations.gimbal_lock_measure``, the smallest singular value
    of the map J from angle rates to angular velocity), the same scale as the readout of
    ``EulerInterpolationExplorer``,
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
        labels = _ring_names(order)
        for k in range(3):
            self.controls[f"angle{k}"] = degree_slider(f"{labels[k]} ({order[k]})", angles[k])
        self._watch("angle0", "angle1", "angle2")
        self.gauge = lock_gauge()
        self.controls["lock"] = widgets.Button(
            description="pitch to 90\u00b0 (lock)", layout=widgets.Layout(width="220px")
        )
        self.controls["lock"].on_click(self._on_lock)
        v = self.viewer
        scene.WorldAxes(v, length=1.0, labels=True)
        self.rig = v.add_gimbal_rig(order)
        self._add_mesh("mesh")
        v.look_at(position=(2.3, 1.55, 2.75))
        self.readout = widgets.HTML()
        angles = tuple(self.controls[f"angle{k}"] for k in range(3))
        gauge = (self.gauge, widgets.HTML(LOCK_SCALE))
        self._finish((*angles, *gauge, self.controls["lock"], self.readout))
        self.update()

    def angles(self) -> np.ndarray:
        return self._degrees("angle0", "angle1", "angle2")

    def measures(self) -> dict[str, float]:
        """Closeness to lock and the two measured signs of it (all from core functions)."""
        angles = self.angles()
        closeness = lock_closeness(angles, self.order)
        axes = rotations.rotation_axes(angles, self.order, kind="euler")
        between = rotations.angle_between(axes[0], axes[2], undirected=True)
        outer = rotations.euler_angles(angles + [NUDGE, 0.0, 0.0], self.order)
        gaps = [
            float(
                rotations.rotation_angle(
                    outer, rotations.euler_angles(angles + [0.0, 0.0, sign * NUDGE], self.order)
                )
            )
            for sign in (1.0, -1.0)
        ]
        return {
            "measure": 1.0 - closeness,
            "closeness": closeness,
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
        self.gauge.bar_style = (
            "success" if m["closeness"] < 0.5 else "warning" if m["closeness"] < 0.9 else "danger"
        )
        names = _ring_names(self.order)
        locked = m["measure"] < 1e-6
        self.readout.value = (
            f"<div style='font-size:13px;max-width:300px'>closeness to gimbal lock "
            f"1 &minus; &sigma;<sub>min</sub>(J) = {num(m['closeness'], 2)} "
            f"({LOCK_MEANING})"
            f"<br>angle between the {names[0]} axis and the {names[2]} axis: "
            f"{num(m['axes_angle'], 1)}&deg;"
            f"<br>{names[0]} +10&deg; versus {names[2]} &plusmn;10&deg;: the orientations differ "
            f"by {num(m['nudge_gap'], 1)}&deg;"
            + (
                f"<br><b>locked:</b> {names[0]} and {names[2]} turn about the same axis; a turn "
                "about the third direction is impossible."
                if locked
                else ""
            )
            + "</div>"
        )


def gimbal_explorer(
    angles: ArrayLike = GIMBAL_ANGLES, order: str = "yxz", **options
) -> GimbalExplorer:
    """Lesson 09: the mesh in a gimbal rig; at pitch 90 degrees yaw and roll make one motion."""
    return GimbalExplorer(angles, order, **options)


class EulerInterpolationExplorer(KeyPathsExplorer):
    """Interpolating Euler angles between two keys versus slerp on the same keys: flipping the
    long way round, a path through lock; the orange line is the path of the nose tip."""

    METHODS = (("Euler-angle lerp", "euler-lerp"), ("slerp", "slerp"))

    def __init__(
        self, start=None, end=None, order="yxz", u=0.5, mesh=None, size=(640, 300)
    ) -> None:
        super().__init__(start, end, order, u, mesh, size, euler_presets())
        self.readout = widgets.HTML()
        self._lay_out(self.viewer.widget, (self.controls["keys"], self.controls["u"], self.readout))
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
        self.between = float(
            np.degrees(
                rotations.rotation_angle(
                    *rotations.euler_angles(np.stack([start, end]), self.order)
                )
            )
        )

    def _update(self) -> None:
        u = self._update_poses()
        start, end = self.keys
        turned, between = self.turned, self.between
        lerped = np.degrees(self.tracks["euler-lerp"](u))
        self.readout.value = (
            f"<div style='font-size:13px'>keys {self.order}: "
            f"({', '.join(num(a, 0) for a in np.degrees(start))})&deg; &rarr; "
            f"({', '.join(num(a, 0) for a in np.degrees(end))})&deg;; the two orientations are "
            f"{num(between, 1)}&deg; apart.<br>u = {num(u, 2)}: lerped angles "
            f"({', '.join(num(a, 1) for a in lerped)})&deg;, closeness to gimbal lock "
            f"{num(lock_closeness(np.radians(lerped), self.order), 2)} ({LOCK_MEANING})"
            f"<br>turned in all: Euler-angle lerp {num(turned['euler-lerp'], 1)}&deg;, "
            f"slerp {num(turned['slerp'], 1)}&deg;</div>"
        )


def euler_interpolation_explorer(
    start: ArrayLike | None = None, end: ArrayLike | None = None, order: str = "yxz", **options
) -> EulerInterpolationExplorer:
    """Lesson 09: lerping Euler angles (flips, lock) against slerp between the same two keys."""
    return EulerInterpolationExplorer(start, end, order, **options)
