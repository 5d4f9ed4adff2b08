"""Controls and readouts shared by the 3D explorers of lessons 05-09.

Sliders show degrees (the API takes radians); every control has the same label width so the
explorers' control columns line up. Readouts are small HTML tables: a matrix's columns are
coloured like the axes they become (x red, y green, z blue).
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import scene

AXIS_COLORS = (scene.COLORS["x"], scene.COLORS["y"], scene.COLORS["z"])
GREEK = ("\u03b1", "\u03b2", "\u03b3")  # alpha, beta, gamma


def num(x: float, digits: int = 3) -> str:
    """A number for display: rounded, never '-0.000'."""
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


def degree_slider(description: str, radians: float, low=-180.0, high=180.0, width="300px"):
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


def float_slider(description: str, value: float, low: float, high: float, step=0.01, width="300px"):
    return widgets.FloatSlider(
        value=float(value),
        min=low,
        max=high,
        step=step,
        description=description,
        readout_format=".2f",
        continuous_update=True,
        layout=widgets.Layout(width=width),
        style={"description_width": "90px"},
    )


def dropdown(description: str, options, value, width="300px"):
    return widgets.Dropdown(
        options=options,
        value=value,
        description=description,
        layout=widgets.Layout(width=width),
        style={"description_width": "90px"},
    )


def matrix_html(matrix: ArrayLike, colored: bool = True, digits: int = 3) -> str:
    """A 3x3 matrix as a small HTML table; columns coloured x red, y green, z blue."""
    matrix = np.asarray(matrix, dtype=float)
    rows = []
    for i in range(matrix.shape[0]):
        cells = []
        for j in range(matrix.shape[1]):
            color = AXIS_COLORS[j] if colored and matrix.shape[1] == 3 else "#222"
            cells.append(
                f'<td style="padding:0 6px;text-align:right;color:{color}">'
                f"{num(matrix[i, j], digits)}</td>"
            )
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<table style="display:inline-table;border-left:1px solid #444;'
        'border-right:1px solid #444;font-family:monospace;font-size:12px;margin:2px 6px">'
        + "".join(rows)
        + "</table>"
    )


def vector_html(vector: ArrayLike, digits: int = 3) -> str:
    return matrix_html(np.asarray(vector, dtype=float).reshape(3, 1), colored=False, digits=digits)
