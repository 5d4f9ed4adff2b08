"""The common frame of every explorer: one view, a message line, a static picture.

An explorer holds its state in one small class. It builds its figure (or 3D scene) once; its
``update()`` changes artist data in place. Every callback runs through ``guard`` so a bad state
shows a message in the widget instead of raising into the notebook (DESIGN.md).
"""

from __future__ import annotations

import base64
import functools
import html
import io
from collections.abc import Callable
from types import MethodType

import ipywidgets as widgets

__all__ = ["Explorer", "guarded", "in_scene_thread"]


def guarded(method):
    """Decorator for widget callbacks: errors become a message in the widget, never a raise."""

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        try:
            result = method(self, *args, **kwargs)
        except Exception as exc:  # noqa: BLE001 - a widget must never raise into the notebook
            self.show_error(exc)
            return None
        return result

    return wrapper


def in_scene_thread(method: Callable) -> Callable:
    """Decorator for widget callbacks that edit ``self.viewer``'s scene (points, camera, render).

    ipykernel 7 may run a widget callback in a subshell thread, while OpenGL belongs to the
    thread that made the viewer: there the whole callback is handed to that thread's event loop
    (``Viewer.defer``). A method without arguments reads the latest state when it runs, so a
    burst of calls waiting for the loop costs one run; a method with arguments (an event) runs
    once per call. Put it above ``@guarded``, so the deferred run is guarded too.
    """

    @functools.wraps(method)
    def callback(self, *args):
        if args:
            job = functools.partial(callback, self, *args)
        else:
            job = MethodType(callback, self)  # equal on every call: coalesced
        if self.viewer.defer(job, coalesce=not args):
            return None
        return method(self, *args)

    return callback


class Explorer:
    """Base class of the explorers.

    Subclasses set ``self.view`` (an ipywidgets container that includes ``self.status``) and,
    for matplotlib explorers, ``self.figure``; 3D explorers override ``snapshot_png``.

    Displaying an explorer gives one output bundle with the live widget view, a plain-text line
    and a static ``image/png`` of its current state, so GitHub, nbviewer and the README (no
    kernel) show a picture while JupyterLab and Voila show the widget.
    """

    figure = None
    view: widgets.Widget

    def __init__(self) -> None:
        self.status = widgets.HTML(value="", layout=widgets.Layout(min_height="1.6em"))
        self.last_error: str | None = None

    # -- messages -----------------------------------------------------------------------
    def show_error(self, error: Exception | str) -> None:
        """Show a problem in the widget's message line (and keep it in ``last_error``)."""
        text = str(error) if not isinstance(error, str) else error
        self.last_error = text
        self.status.value = (
            f'<span style="color:#b00020" class="kfanim-error">&#9888; {html.escape(text)}</span>'
        )

    def show_info(self, text: str) -> None:
        """Show a neutral message (replacing any error)."""
        self.last_error = None
        self.status.value = f'<span class="kfanim-info">{html.escape(text)}</span>'

    def clear_message(self) -> None:
        self.last_error = None
        self.status.value = ""

    # -- static picture -----------------------------------------------------------------
    def snapshot_png(self) -> bytes:
        """PNG bytes of the current state (the figure, by default)."""
        if self.figure is None:
            raise NotImplementedError("an explorer without a figure must override snapshot_png")
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=80)
        return buffer.getvalue()

    def __repr__(self) -> str:
        return f"<{type(self).__name__}: an interactive explorer; run the notebook to use it>"

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = dict(self.view._repr_mimebundle_(include=include, exclude=exclude) or {})
        bundle["text/plain"] = repr(self)
        bundle["image/png"] = base64.b64encode(self.snapshot_png()).decode("ascii")
        return bundle
