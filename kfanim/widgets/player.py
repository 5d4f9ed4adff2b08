"""The Play button and frame slider shared by notebook 11's key-press explorer and the Studio."""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from ._base import from_page, guarded
from ._slider import LiveIntSlider

__all__ = ["FramePlayer"]


class FramePlayer:
    """Mixin: a Play button jslinked to a frame slider (``self.play``, ``self.frame``).

    The link works in the page; a Play value set in Python (no page, or a script) moves the
    slider here.

    Frame k shows ``time = k / fps`` of ``self.animation``; the subclass defines ``viewer``,
    ``_syncing`` and ``show_frame()`` (decorated ``@in_scene_thread``: a burst of slider events
    costs one render).
    """

    def _build_player(self, last: int, width: str, interval: int = 100, **play) -> None:
        """``self.play`` and ``self.frame`` over frames 0..``last``, linked in the page and
        observed here. The slider is a lesson slider: its values keep up with a drag (an
        ipywidgets slider sends the next value only once the kernel is idle)."""
        self.play = widgets.Play(value=0, min=0, max=last, step=1, repeat=True,
                                 interval=interval, description="play", **play)  # fmt: skip
        self.frame = LiveIntSlider(
            value=0, min=0, max=last, description="frame", layout=widgets.Layout(width=width)
        )
        widgets.jslink((self.play, "value"), (self.frame, "value"))
        self.play.observe(self._on_play, names="value")
        self.frame.observe(self._on_frame, names="value")

    @guarded
    def _on_play(self, change) -> None:
        # Play's value from the page: the page's link has moved the slider there already, and
        # the slider's own message follows. Copying the value into the slider here would be a
        # change of the kernel's, sent to the page after it, where a later key press may
        # already have moved the slider on: the old frame would set it back.
        if self._syncing or from_page(change):
            return
        if self.frame.value != change["new"]:
            self.frame.value = change["new"]

    @guarded
    def _on_frame(self, change) -> None:
        if self._syncing:
            return
        self.time = min(change["new"] / self.animation.fps, self.animation.duration)
        self.show_frame()

    def _move_sliders(self, time: float) -> None:
        """Set ``self.time`` (clamped to the animation) and the two sliders, no callbacks."""
        self.time = float(np.clip(time, 0.0, self.animation.duration))
        self._syncing = True
        try:
            frame = int(round(self.time * self.animation.fps))
            self.frame.value = frame
            self.play.value = frame
        finally:
            self._syncing = False
