"""The Studio's timeline: every track's keys as markers in a row, the selected key, the time.

Click a key to select it, drag it to move it in time; click elsewhere to set the time (the
Studio's mouse callbacks use ``Timeline.pick``).
"""

from __future__ import annotations

import numpy as np

from .. import plot
from .state import SELECTED_COLOR


class Timeline:
    """The artists of the timeline axes ``ax``, built once; ``update`` sets their data."""

    TITLE = "Timeline: click a key to select it, drag it to move it"

    def __init__(self, ax) -> None:
        self.ax = ax
        plot.style_axes(ax, title=self.TITLE)
        ax.tick_params(labelbottom=True)
        self.keys = ax.plot(
            [], [], ls="none", marker="D", ms=6, color=plot.COLORS["key"], mec="white", mew=0.8
        )[0]
        self.selected = ax.plot(
            [], [], ls="none", marker="o", ms=13, mfc="none", mec=SELECTED_COLOR, mew=2.0
        )[0]
        self.cursor = ax.axvline(0.0, color=plot.COLORS["cursor"], lw=1.2)

    @property
    def artists(self) -> list:
        """The artists that move (blitted)."""
        return [self.keys, self.selected, self.cursor]

    def update(self, animation) -> None:
        """A row of key markers per track, the track names as the row labels."""
        tracks = list(animation.tracks.values())
        ax = self.ax
        xs = [track.times for track in tracks]
        ys = [np.full(len(track), row, dtype=float) for row, track in enumerate(tracks)]
        self.keys.set_data(np.concatenate(xs), np.concatenate(ys))
        ticks = list(range(len(tracks)))
        if list(ax.get_yticks()) != ticks or [t.get_text() for t in ax.get_yticklabels()] != [
            track.name for track in tracks
        ]:
            ax.set_yticks(ticks, [track.name for track in tracks])
            ax.set_ylim(len(tracks) - 0.5, -0.5)

    def show_selected(self, animation, selected: tuple[str, int] | None) -> None:
        """Ring the selected key (none for ``selected = None``)."""
        if selected is None:
            self.selected.set_data([], [])
            return
        name, index = selected
        row = list(animation.tracks).index(name)
        self.selected.set_data([float(animation.tracks[name].times[index])], [row])

    def pick(self, animation, event, pixels: float) -> tuple[str, int] | None:
        """``(track name, key index)`` of the key within ``pixels`` of the mouse, or None."""
        tracks = list(animation.tracks.values())
        points = np.concatenate(
            [np.column_stack([t.times, np.full(len(t), row)]) for row, t in enumerate(tracks)]
        )
        owners = [(t.name, i) for t in tracks for i in range(len(t))]
        distance = plot.pixel_distance(self.ax, points, event.x, event.y)
        best = int(np.argmin(distance))
        return owners[best] if distance[best] <= pixels else None
