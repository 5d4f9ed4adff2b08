"""Mouse dragging on an explorer's figure: a press picks the nearest handle, motion moves it.

An explorer holds one ``MouseDrag``; it says which handles there are and what a drag does::

    self._mouse = MouseDrag(self, handles=self._handles, dragged=self._dragged)

Every mouse event runs as one transaction of the explorer (``guarded``): a drag the core
refuses (a key past its neighbour) leaves the last good state and a message saying why.

During a drag the limits of the dragged axes are frozen (``kfanim.plot.fit_limits`` leaves
them alone), so the mapping from pixels to data does not change under the pointer: the handle
stays under the pointer, and a pointer past the edge of the axes holds it at the edge (it
never runs away with limits that grow on every move). On release the limits are fitted again;
a side the handle is held at grows by ``EDGE_GROWTH`` of the view, so the next drag reaches
further.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import plot
from ._base import guarded

DRAG_RADIUS = 10.0  # pixels: how close a press must be to a handle to pick it
EDGE_GROWTH = 0.3  # share of the view a side grows by on release when the handle is held at it


def _transaction_of_explorer(method):
    """A handler of the helper, run as one ``guarded`` transaction of its explorer."""

    @functools.wraps(method)
    def handler(self, event):
        return guarded(lambda explorer: method(self, event))(self.explorer)

    return handler


def _pixel(event) -> np.ndarray | None:
    """The event's pointer position in display pixels, or None (outside the figure, NaN)."""
    if event.x is None or event.y is None:
        return None
    xy = np.array([event.x, event.y], dtype=float)
    return xy if np.all(np.isfinite(xy)) else None


class MouseDrag:
    """Dragging handles with the mouse on ``explorer.figure``.

    ``handles()`` -> list of ``(kind, axes, points (k, 2))`` in data coordinates;
    ``dragged(kind, index, x, y)`` moves one; ``picked(kind, index)`` (optional) is told which
    handle a press took. The handle keeps its offset to the pointer: it does not jump. While
    a drag lasts the axes' limits do not change; the handle goes where the pointer is, held
    inside the axes (``target``).
    """

    def __init__(self, explorer, handles, dragged, picked=None) -> None:
        self.explorer = explorer
        self.handles, self.dragged = handles, dragged
        self.picked = picked if picked is not None else lambda kind, index: None
        self.drag: tuple | None = None
        self.grab = np.zeros(2)  # pixels from the pointer to the handle, kept during a drag
        self.past: set[str] = set()  # the sides of the axes the pointer is past (last move)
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

    def target(self, pointer: np.ndarray) -> np.ndarray:
        """Where the handle goes for a pointer at ``pointer`` (pixels): with its grab offset,
        held inside the dragged axes; notes the sides it is held at (``past``)."""
        ax = self.drag[2]
        box = ax.bbox
        wanted = pointer + self.grab
        held = np.array([np.clip(wanted[0], box.x0, box.x1), np.clip(wanted[1], box.y0, box.y1)])
        self.past = set()
        for side, outside in (
            ("left", wanted[0] < box.x0),
            ("right", wanted[0] > box.x1),
            ("bottom", wanted[1] < box.y0),
            ("top", wanted[1] > box.y1),
        ):
            if outside:
                self.past.add(side)
        return held

    def _end(self) -> bool:
        """End the drag (if any): unfreeze the limits and grow the sides the handle is held
        at; True when a drag ended."""
        if self.drag is None:
            return False
        ax = self.drag[2]
        self.drag = None
        plot.freeze_limits(ax, False)
        _grow(ax, self.past)
        self.past = set()
        return True

    @_transaction_of_explorer
    def on_press(self, event) -> None:
        if event.button != 1:
            return
        pointer = _pixel(event)
        picked = None if pointer is None else self.pick(*pointer)  # on the picture shown
        if self._end():  # a press without the release of the last drag (it went missing)
            self.explorer.update(full=True)
        self.drag = picked
        if self.drag is not None:
            kind, index, ax = self.drag
            points = dict((k, p) for k, a, p in self.handles() if a is ax)[kind]
            point = np.asarray(points, dtype=float).reshape(-1, 2)[index]
            self.grab = ax.transData.transform(point) - pointer
            self.past = set()
            plot.freeze_limits(ax, True)
            self.picked(kind, index)

    @_transaction_of_explorer
    def on_motion(self, event) -> None:
        if self.drag is None:
            return
        pointer = _pixel(event)
        if pointer is None:  # the pointer left the figure: the handle stays where it is
            return
        kind, index, ax = self.drag
        x, y = ax.transData.inverted().transform(self.target(pointer))
        self.dragged(kind, index, float(x), float(y))

    @_transaction_of_explorer
    def on_release(self, event) -> None:
        if self._end():
            self.explorer.update(full=True)  # the limits fit the new state again


def _grow(ax, sides: set[str]) -> None:
    """Grow the limits of ``ax`` by ``EDGE_GROWTH`` of their span on each of ``sides``."""
    for axis, low_side, high_side in (("x", "left", "right"), ("y", "bottom", "top")):
        get, set_ = (ax.get_xlim, ax.set_xlim) if axis == "x" else (ax.get_ylim, ax.set_ylim)
        low, high = get()
        span = high - low
        if not (np.isfinite(span) and span > 0):
            continue
        if low_side in sides or high_side in sides:
            set_(
                low - EDGE_GROWTH * span if low_side in sides else low,
                high + EDGE_GROWTH * span if high_side in sides else high,
            )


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
