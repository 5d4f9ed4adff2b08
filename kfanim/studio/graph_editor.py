"""The Studio's graph editor: the chosen track's components over time, its keys draggable.

Up and down changes a key's value, left and right its time (the Studio's mouse callbacks use
``GraphEditor.pick``). Orientation angles are shown in degrees (``to_display``).
"""

from __future__ import annotations

import numpy as np

from .. import plot
from .state import (
    COMPONENT_COLORS,
    GRAPH_SAMPLES,
    SELECTED_COLOR,
    component_colors,
    component_labels,
    to_display,
)


class GraphEditor:
    """The artists of the graph axes ``ax``, built once; ``update`` sets their data."""

    def __init__(self, ax) -> None:
        self.ax = ax
        self.curve_lines = [ax.plot([], [], color=c, lw=1.6)[0] for c in COMPONENT_COLORS]
        # Keys are not clipped by the axes: a key dragged past the edge is held at the edge
        # (the limits are frozen during a drag), and it is drawn whole there, not cut in half.
        self.key_marks = [
            ax.plot(
                [], [], ls="none", marker="o", ms=6, color=c, mec="white", mew=0.8,
                clip_on=False,
            )[0]
            for c in COMPONENT_COLORS
        ]  # fmt: skip
        self.selected = ax.plot(
            [], [], ls="none", marker="o", ms=12, mfc="none", mec=SELECTED_COLOR, mew=2.0,
            clip_on=False,
        )[0]  # fmt: skip
        self.cursor = ax.axvline(0.0, color=plot.COLORS["cursor"], lw=1.2)

    @property
    def artists(self) -> list:
        """The artists that move (blitted)."""
        return [*self.curve_lines, *self.key_marks, self.selected, self.cursor]

    def update(self, track, duration: float) -> tuple[np.ndarray, np.ndarray]:
        """Curves and keys of ``track``; returns them as shown (degrees for orientations)."""
        times = np.linspace(0.0, duration, GRAPH_SAMPLES)
        curves = to_display(track, track(times)).reshape(times.size, -1)
        keys = to_display(track, track.values)
        labels = component_labels(track)
        colors = component_colors(track)
        for k, (line, marks) in enumerate(zip(self.curve_lines, self.key_marks, strict=True)):
            visible = k < track.dimension
            line.set_visible(visible)
            marks.set_visible(visible)
            if visible:
                line.set_color(colors[k])
                marks.set_color(colors[k])
                marks.set_markeredgecolor("white")
                line.set_data(times, curves[:, k])
                marks.set_data(track.times, keys[:, k])
                line.set_label(labels[k])
        return curves, keys

    def fit(self, track, duration: float, shown, refit: bool) -> bool:
        """Limits, title and legend for ``shown`` = (curves, keys); True when they changed."""
        curves, keys = shown
        ax = self.ax
        changed = False
        pad = 0.03 * duration
        if tuple(np.round(ax.get_xlim(), 9)) != tuple(np.round((-pad, duration + pad), 9)):
            ax.set_xlim(-pad, duration + pad)
            changed = True
        title = f"{track.name} ({track.interpolation})"  # the legend needs the rest of the line
        if ax.get_title(loc="left") != title or refit:
            self._label(track, title)
            if not plot.limits_frozen(ax):  # a key being dragged keeps the limits it had
                ax.set_ylim(*plot.padded_limits(*_range(curves, keys), margin=0.15))
            changed = True
        elif plot.fit_limits(ax, y=np.concatenate([curves.ravel(), keys.ravel()])):
            changed = True
        return changed

    def _label(self, track, title: str) -> None:
        ax = self.ax
        fig = ax.figure
        px = plot.TEXT_PX  # readable on a projector: 11 px and more on the canvas
        ax.set_title(title, loc="left", fontsize=plot.points(px["title"], fig))
        unit = "angle (deg)" if track.kind == "orientation" else "value"
        ax.set_ylabel(unit, fontsize=plot.points(px["label"], fig))
        ax.set_xlabel("time (s)", fontsize=plot.points(px["label"], fig))
        labels = component_labels(track)
        style = dict(
            fontsize=plot.points(px["legend"], fig), ncols=len(labels), handlelength=1.5
        )  # fmt: skip
        lines = self.curve_lines[: track.dimension]
        legend = ax.legend(
            lines, labels, loc="lower right", bbox_to_anchor=(1.0, 1.0), frameon=False,
            borderaxespad=0.1, **style,
        )  # fmt: skip
        # Beside the title when there is room; a long title ("orientation (euler-lerp)" with
        # three components) would run into it: then inside the axes, at the top right.
        renderer = fig.canvas.get_renderer()
        title = getattr(ax, "_left_title", None)
        if title is not None and legend.get_window_extent(renderer).overlaps(
            title.get_window_extent(renderer)
        ):
            ax.legend(lines, labels, loc="upper right", framealpha=0.85, **style)
        plot.readable_text(fig)  # the tick labels matplotlib makes anew

    def show_selected(self, animation, selected, track_name: str) -> None:
        """Ring the selected key's components if it is a key of the track shown."""
        if selected is None or selected[0] != track_name:
            self.selected.set_data([], [])
            return
        name, index = selected
        track = animation.tracks[name]
        shown = to_display(track, track.values[index])
        self.selected.set_data(np.full(shown.size, float(track.times[index])), shown)

    def pick(self, track, event, pixels: float) -> tuple[int, int] | None:
        """``(key index, component)`` of the key within ``pixels`` of the mouse, or None."""
        shown = to_display(track, track.values)
        best = None
        for component in range(track.dimension):
            points = np.column_stack([track.times, shown[:, component]])
            distance = plot.pixel_distance(self.ax, points, event.x, event.y)
            index = int(np.argmin(distance))
            if distance[index] <= pixels and (best is None or distance[index] < best[0]):
                best = (float(distance[index]), index, component)
        return None if best is None else best[1:]


def _range(*arrays) -> tuple[float, float]:
    data = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
    return float(data.min()), float(data.max())
