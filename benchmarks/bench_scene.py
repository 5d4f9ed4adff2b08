"""The 3D explorers of lessons 06-10: time from a slider change to a finished render.

A step sets one control the way a student drags it; the explorer moves its meshes in place,
renders off-screen and (image backend) encodes the JPEG the ``ipywidgets.Image`` shows. That is
the whole path to a new picture in the notebook, minus the websocket. Target: median at or below
50 ms. ``quick=True`` uses small renders and a few steps (to check that it runs).
"""

from __future__ import annotations

import os

import numpy as np

from ._harness import Latency, latency

TARGET_MS = 50.0


def _explorers(quick: bool):
    """(row name, factory, control, values the control sweeps through)."""
    from kfanim import widgets as ow

    def size(full, small):
        return {"size": small} if quick else ({"size": full} if full else {})

    degrees = np.linspace(-180.0, 180.0, 37)
    u = np.linspace(0.0, 1.0, 21)
    return [
        ("06 rigid transform explorer (angle)", lambda: ow.rigid_transform_explorer(
            **size(None, (160, 120))), "angle1_1", degrees),
        ("07 matrix-lerp explorer (u; 3 views + plot)", lambda: ow.matrix_lerp_explorer(
            **size(None, (240, 80))), "u", u),
        ("08 fixed/Euler angles explorer (angle)", lambda: ow.angles_explorer(
            **size(None, (160, 120))), "angle1", degrees),
        ("08 fixed xyz = Euler zyx explorer (angle)", lambda: ow.fixed_euler_explorer(
            **size(None, (240, 90))), "angle0", degrees),
        ("09 gimbal explorer (pitch)", lambda: ow.gimbal_explorer(
            **size(None, (160, 120))), "angle1", np.linspace(-90.0, 90.0, 37)),
        ("08 Euler lerp vs slerp explorer (u)", lambda: ow.euler_interpolation_explorer(
            **size(None, (240, 90))), "u", u),
        ("10 four interpolations (u; 4 views)", lambda: ow.interpolation_comparison_explorer(
            **size(None, (320, 80))), "u", u),
    ]  # fmt: skip


def run(quick: bool = False) -> list[Latency]:
    """One latency row per 3D explorer (image backend, default render sizes)."""
    os.environ.setdefault("KFANIM_3D_BACKEND", "image")
    steps = 5 if quick else 60
    rows = []
    for name, make, control, values in _explorers(quick):
        explorer = make()
        slider = explorer.controls[control]

        def step(i, slider=slider, values=values):
            slider.value = float(values[i % len(values)])

        row = latency(name, step, n=steps, target_ms=TARGET_MS, warmup=2)
        if explorer.last_error is not None:
            raise RuntimeError(f"{name}: the explorer reported {explorer.last_error!r}")
        explorer.viewer.close()
        rows.append(row)
    return rows
