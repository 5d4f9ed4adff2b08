"""Mouse dragging on an explorer's figure: a press picks the nearest handle, motion moves it.

An explorer holds one ``MouseDrag``; it says which handles there are and what a drag does::

    self._mouse = MouseDrag(self, handles=self._handles, dragged=self._dragged)

Every mouse event runs as one transaction of the explorer (``guarded``): a drag the core
refuses (a key past its neighbour) leaves the last good state and a message saying why.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import plot
from ._base import guarded

DRAG_RADIUS = 10.0  # pixels: how close a press must be to a handle to pick it


def _transaction_of_explorer(method):
    """A handler of the helper, run as one ``guarded`` transaction of its explorer."""

    @functools.wraps(method)
    def handler(self, event):
        return guarded(lambda explorer: method(self, event))(self.explorer)

    return handler


class MouseDrag:
    """Dragging handles with the mouse on ``explorer.figure``.

    ``handles()`` -> list of ``(kind, axes, points (k, 2))`` in data coordinates;
    ``dragged(kind, index, x, y)`` moves one; ``picked(kind, index)`` (optional) is told which
    handle a press took. The handle keeps its offset to the pointer: it does not jump.
    """

    def __init__(self, explorer, handles, dragged, picked=None) -> None:
        self.explorer = explorer
        self.handles, self.dragged = handles, dragged
        self.picked = picked if picked is not None else lambda kind, index: None
        self.drag: tuple | None = None
        self.grab = np.zeros(2)
        canvas = explorer.figure.canvas
        canvas.mpl_connect("button_press_event", self.on_press)
        canvas.mpl_connect("motion_notify_event", self.on_motion)
        canvas.mpl_connect("button_release_event", self.on_release)
        explorer._on_press = self.on_press  # the name tests probe for "takes mouse drags"

    def pick(self, x_pixel: float, y_pixel: float):
        """``(kind, index, axes)`` of the handle nearest to a pixel, within DRAG_RADIUS."""
        best = None
        for kind, ax, points in self.handles():
            if not ax.bbox.contains(x_pixel, y_pixel):
                continue
            distance = plot.pixel_distance(ax, points, x_pixel, y_pixel)
            if distance.size == 0:
                continue
            index = int(np.argmin(distance))
            if distance[index] <= DRAG_RADIUS and (best is None or distance[index] < best[0]):
                best = (float(distance[index]), kind, index, ax)
        return None if best is None else best[1:]

    @_transaction_of_explorer
    def on_press(self, event) -> None:
        if event.button != 1:
            return
        self.drag = self.pick(event.x, event.y)
        if self.drag is not None:
            kind, index, ax = self.drag
            points = dict((k, p) for k, a, p in self.handles() if a is ax)[kind]
            self.grab = np.asarray(points, dtype=float).reshape(-1, 2)[index] - (
                ax.transData.inverted().transform((event.x, event.y))
            )
            self.picked(kind, index)

    @_transaction_of_explorer
    def on_motion(self, event) -> None:
        if self.drag is None or event.x is None or event.y is None:
            return
        kind, index, ax = self.drag
        x, y = ax.transData.inverted().transform((event.x, event.y)) + self.grab
        self.dragged(kind, index, float(x), float(y))

    @_transaction_of_explorer
    def on_release(self, event) -> None:
        self.drag = None


def drag_control_points(explorer, curve_on) -> MouseDrag:
    """Drag the control points ``explorer.points`` (n, 2) in ``explorer.axes["curve"]``;
    ``curve_on(points)`` builds (and so validates) the curve before the points are kept."""

    def handles() -> list:
        return [("point", explorer.axes["curve"], explorer.points)]

    def dragged(kind: str, index: int, x: float, y: float) -> None:
        points = explorer.points.copy()
        points[index] = (x, y)
        explorer.curve = curve_on(points)
        explorer.points = points
        explorer._good_state()
        explorer.update()

    return MouseDrag(explorer, handles, dragged)
