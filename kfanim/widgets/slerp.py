"""Lesson 10, quaternions and slerp: the same two key orientations interpolated four ways
(matrix lerp, lerp + re-orthonormalization, Euler-angle lerp, slerp), with the angular speed
of each over u: only slerp turns at a constant rate.

Every path shown is an orientation ``Track`` of :mod:`kfanim.keyframes`
(``orientation_track``); the speeds come from :mod:`kfanim.rotations`.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import plot, rotations
from ._key_pair import KeyPathsExplorer, euler_presets, orientation_path, orientation_track
from ._layout import Grid, Panel, place
from ._scene_controls import num
from ._scene_frame import SAMPLES, beside

__all__ = [
    "InterpolationComparisonExplorer",
    "interpolation_comparison_explorer",
    "ORIENTATION_METHODS",
    "orientation_path",
    "orientation_track",
]

#: The four ways of lesson 10 to interpolate two key orientations: label -> Track interpolation.
ORIENTATION_METHODS = {
    "matrix lerp": "matrix-lerp",
    "lerp + re-orthonormalize": "matrix-lerp-reortho",
    "Euler-angle lerp": "euler-lerp",
    "slerp": "slerp",
}


def _comparison_presets() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    return {
        "a wide turn: 0\u00b0 \u2192 (150\u00b0, 50\u00b0, 60\u00b0)": (
            np.zeros(3),
            np.radians([150.0, 50.0, 60.0]),
        ),
        **euler_presets(),
    }


class InterpolationComparisonExplorer(KeyPathsExplorer):
    """The same two key orientations interpolated four ways side by side: matrix lerp, lerp +
    re-orthonormalization, Euler-angle lerp and slerp; below, the angular speed over u of each
    (only slerp is constant)."""

    METHODS = tuple(ORIENTATION_METHODS.items())
    GHOSTS = False
    COLORS = ("#7f7f7f", "#d62728", "#2ca02c", "#1f77b4")
    PLOT_GRID = Grid(left=0.09, right=0.6, bottom=0.2, top=0.88)  # the legend right of the axes
    PLOTS = {"speed": Panel((0, 0), "angular speed (\u00b0 per unit u)", xlabel="u")}

    def __init__(
        self, start=None, end=None, order="yxz", u=0.5, mesh=None, size=(840, 240)
    ) -> None:
        super().__init__(start, end, order, u, mesh, size, _comparison_presets())
        with plot.lesson_style():
            self.figure = plot.new_figure(figsize=(6.3, 2.3), dpi=80)
            ax = place(self.figure, self.PLOT_GRID, self.PLOTS)["speed"]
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
        # 840 px wide in all: the scene, the two controls in a row, the plot beside its numbers
        controls = [self.controls["keys"], self.controls["u"]]
        self._lay_out(self.viewer.widget, controls, beside(self.figure.canvas, self.readout))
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
        top = 1.15 * top + 1.0
        self.ax.set_ylim(-0.07 * top, top)  # the 0 of the y axis clear of the u axis's 0
        self.speed_table = speeds
        self.blitter.full_redraw()

    def _update(self) -> None:
        u = self._update_poses()
        self.cursor.set_xdata([u, u])
        self.blitter.update()
        samples, speeds = np.linspace(0.0, 1.0, SAMPLES), self.speed_table
        rows = "".join(
            f"<tr><td>{label}</td><td style='text-align:right'>"
            f"{num(np.degrees(np.interp(u, samples, speeds[m])), 1)}</td></tr>"
            for label, m in self.METHODS
        )
        self.readout.value = (
            f"<div style='font-size:13px'>u = {num(u, 2)}: angular speed (&deg; per unit u)"
            f"<table>{rows}</table></div>"
        )


def interpolation_comparison_explorer(
    start: ArrayLike | None = None, end: ArrayLike | None = None, order: str = "yxz", **options
) -> InterpolationComparisonExplorer:
    """Lesson 10: four interpolations of the same two keys, with their angular speed over u."""
    return InterpolationComparisonExplorer(start, end, order, **options)
