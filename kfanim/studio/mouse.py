"""Mouse editing in the Studio's figure: click a key to select it, drag it to move it.

A press on a key of the timeline selects it and drags it in time; a press on a key of the graph
editor drags one component of it in time and value; a press elsewhere sets the time. While a
key is dragged the graph's limits are frozen, so the key stays under the pointer; past the edge
it is held at the edge (the page captures the pointer), and the release refits the graph.
``Studio`` mixes this in; every handler runs in the scene's thread as one transaction.
"""

from __future__ import annotations

from .. import plot
from ..widgets._base import guarded, in_scene_thread
from .state import from_display, snap_time, to_display

__all__ = ["MouseEditing"]


class MouseEditing:
    """The Studio's press / motion / release handlers (see the module)."""

    @in_scene_thread
    @guarded
    def _on_press(self, event) -> None:
        if event.button != 1 or event.inaxes is None or event.xdata is None:
            return
        if event.inaxes is self.timeline.ax:
            hit = self.timeline.pick(self.animation, event, self.PICK_PIXELS)
            if hit is not None:
                self.select_key(*hit)
                self._drag = ("timeline", None)
                return
        elif event.inaxes is self.graph.ax:
            hit = self.graph.pick(self.track, event, self.PICK_PIXELS)
            if hit is not None:
                self.select_key(self.track_name, hit[0])
                self._drag = ("graph", hit[1])
                plot.freeze_limits(self.graph.ax)  # the key stays under the pointer
                return
        self.set_time(snap_time(event.xdata, self.animation.fps))

    @in_scene_thread
    @guarded
    def _on_motion(self, event) -> None:
        # Past the edge of the figure too (no axes, no xdata there): the page captured the
        # pointer, and the key follows its pixels, held at the edge of its own axes.
        if self._drag is None or self.selected is None or event.x is None or event.y is None:
            return
        where, component = self._drag
        axes = self.timeline.ax if where == "timeline" else self.graph.ax
        if event.inaxes is axes and event.xdata is not None:
            xdata, ydata = event.xdata, event.ydata
        else:  # past the edge the key stays at the edge (pointer captured, limits frozen)
            box = axes.bbox
            inside = (min(max(event.x, box.x0), box.x1), min(max(event.y, box.y0), box.y1))
            xdata, ydata = axes.transData.inverted().transform(inside)
        time = snap_time(xdata, self.animation.fps)
        track, index = self._selected_track()
        if where == "timeline":
            if abs(time - float(track.times[index])) > 1e-12:
                self.move_key(time=time)
            return
        shown = to_display(track, track.values[index]).copy()
        shown[component] = round(float(ydata), 4)
        self.move_key(time=time, value=from_display(track, shown))

    @in_scene_thread
    @guarded
    def _on_release(self, event) -> None:
        if self._drag is None:
            return
        self._drag = None
        plot.freeze_limits(self.graph.ax, False)
        self._refresh(full=True)
