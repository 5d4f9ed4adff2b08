"""Rotations, kfanim against scipy.spatial.transform, side by side; rigid transform vs a copy.

10^6 inputs (``quick=True``: 10^4). Both sides produce the same thing: scipy's time includes
``as_matrix()`` / ``as_quat()``, because kfanim returns matrices and quaternions. Targets: ratio
kfanim / scipy at or below 1.0; a rigid transform of 10^6 mesh vertices (written into a
preallocated array) within 3x of a plain copy of the same bytes (``np.copyto``), the memory limit.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from kfanim import rotations

from ._harness import Comparison, compare


def run(quick: bool = False) -> list[Comparison]:
    """Rows: angles -> matrices (fixed and Euler), slerp, matrix -> quaternion, rigid transform."""
    count = 10**4 if quick else 10**6
    repeat = 3 if quick else 7
    label = f"{count:.0e}"
    rng = np.random.default_rng(2024)
    angles = rng.uniform(-np.pi, np.pi, (count, 3))
    rows = []
    for order, kind, scipy_order in (("xyz", "fixed", "xyz"), ("zxz", "euler", "ZXZ")):
        ours = rotations.fixed_angles if kind == "fixed" else rotations.euler_angles
        rows.append(
            compare(
                f"{kind} angles {order} -> matrices, {label}",
                lambda ours=ours, order=order: ours(angles, order),
                "scipy from_euler().as_matrix()",
                lambda scipy_order=scipy_order: Rotation.from_euler(
                    scipy_order, angles
                ).as_matrix(),
                repeat,
            )
        )
    keys = Rotation.from_euler("xyz", [[0.1, 0.2, 0.3], [2.0, -1.0, 0.5]])
    q1, q2 = keys.as_quat(scalar_first=True)
    u = np.linspace(0.0, 1.0, count)
    interpolator = Slerp([0.0, 1.0], keys)
    rows.append(
        compare(
            f"slerp two keys, {label} u",
            lambda: rotations.slerp(q1, q2, u),
            "scipy Slerp()(u).as_quat()",
            lambda: interpolator(u).as_quat(),
            repeat,
        )
    )
    matrices = Rotation.from_euler("xyz", angles).as_matrix()
    rows.append(
        compare(
            f"matrix -> quaternion, {label}",
            lambda: rotations.quat_from_matrix(matrices),
            "scipy from_matrix().as_quat()",
            lambda: Rotation.from_matrix(matrices).as_quat(),
            repeat,
        )
    )
    vertices = rng.normal(size=(count, 3))
    out = np.empty_like(vertices)
    rotation, translation = matrices[0], np.array([0.5, -1.0, 2.0])
    rows.append(
        compare(
            f"rigid transform of {label} vertices (out=)",
            lambda: rotations.apply_rigid(rotation, translation, vertices, out=out),
            "np.copyto of the same bytes",
            lambda: np.copyto(out, vertices),
            repeat if quick else 15,
            target=3.0,
        )
    )
    return rows
