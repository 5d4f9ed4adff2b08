"""Matplotlib drawing for the explorers (view layer: imports the core, never widgets).

``new_figure`` makes a figure once, on an interactive ipympl canvas where ipympl is installed
(a live widget in JupyterLab, a plain Agg canvas in effect everywhere else). ``Blitter`` redraws
only the artists that move: the static background is cached after each full draw, and an update
restores it, draws the moving artists and blits (about 1 ms instead of a full ~25 ms redraw).
"""

from __future__ import annotations

from collections.abc import Iterable

from matplotlib.artist import Artist
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["new_figure", "Blitter", "is_widget_canvas"]


def new_figure(figsize: tuple[float, float] = (7.0, 4.5), **kwargs) -> Figure:
    """A figure that is not registered with pyplot, so it is never shown twice or leaked.

    With ipympl installed its canvas is an ipywidgets DOM widget (mouse events, live redraws);
    the canvas still renders with Agg, so tests and ``savefig`` behave as with plain Agg.
    """
    fig = Figure(figsize=figsize, **kwargs)
    try:
        from ipympl.backend_nbagg import Canvas, FigureManager
    except ImportError:  # pragma: no cover - ipympl is a lessons dependency
        FigureCanvasAgg(fig)
        return fig
    canvas = Canvas(fig)
    FigureManager(canvas, 0)
    canvas.toolbar_visible = False
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.resizable = False
    canvas.capture_scroll = False
    return fig


def is_widget_canvas(fig: Figure) -> bool:
    """True when the figure's canvas is an ipywidgets widget (ipympl)."""
    try:
        import ipywidgets
    except ImportError:  # pragma: no cover
        return False
    return isinstance(fig.canvas, ipywidgets.DOMWidget)


class Blitter:
    """Redraw a fixed set of moving artists over a cached background.

    Parameters
    ----------
    fig : Figure
        The figure whose canvas is blitted.
    artists : iterable of Artist
        The artists an update changes; they are marked animated so a full draw leaves them out
        of the cached background (``savefig`` still draws them).

    Call ``update()`` after changing artist data; call ``full_redraw()`` after anything that
    changes the background (axis limits, ticks, legends, static artists).
    """

    def __init__(self, fig: Figure, artists: Iterable[Artist]):
        self.figure = fig
        self.artists: list[Artist] = []
        self._background = None
        self.full_draws = 0
        self.blits = 0
        fig.canvas.mpl_connect("draw_event", self._on_draw)
        self.add(artists)

    def add(self, artists: Iterable[Artist]) -> None:
        """Mark more artists as moving (they are drawn on every update)."""
        for artist in artists:
            artist.set_animated(True)
            self.artists.append(artist)
        self._background = None

    def _on_draw(self, event) -> None:
        canvas = self.figure.canvas
        if canvas.is_saving():
            return
        self._background = canvas.copy_from_bbox(self.figure.bbox)
        self._draw_artists()
        self.full_draws += 1

    def _draw_artists(self) -> None:
        for artist in self.artists:
            if artist.get_visible() and artist.axes is not None:
                artist.axes.draw_artist(artist)
            elif artist.get_visible():
                self.figure.draw_artist(artist)

    def full_redraw(self) -> None:
        """Redraw everything (and cache a new background)."""
        self._background = None
        self.figure.canvas.draw()

    def update(self) -> None:
        """Show the current state of the moving artists with as little drawing as possible."""
        canvas = self.figure.canvas
        if self._background is None:
            canvas.draw()  # the draw_event caches the background and draws the artists
            return
        canvas.restore_region(self._background)
        self._draw_artists()
        canvas.blit(self.figure.bbox)
        self.blits += 1
