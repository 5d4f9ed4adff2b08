"""Render the Studio's animation to a GIF or MP4 (the core renderer is ``kfanim.render``).

The Render button renders in the background (``RenderJob``): a thread runs
``kfanim.render.render_animation``, which makes its own off-screen plotter there (OpenGL belongs
to the thread that made the plotter, so the live 3D view and the render never share one), while
the kernel goes on handling widget messages: the page stays live, the progress bar follows and
Cancel stops the render after the frame being drawn. Progress and the end are handed to the
event loop of the thread that started the render (the kernel's, where the widgets live). A
cancelled or failed render offers no file: ``render_animation`` removes its temporary file, and
a file finished just as Cancel was pressed is deleted. The GIF's frame delays are the core's
``gif_delays`` (whole centiseconds alternated so that they average 1/fps), the same as the CLI's.
"""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Callable
from pathlib import Path

import ipywidgets as widgets

from ..keyframes import KeyframeError
from ..render import render_animation
from ..widgets._base import describe
from .files import data_link, file_name


class RenderCancelled(Exception):
    """Raised in the render thread at the next frame after Cancel was pressed."""


class RenderJob:
    """``run(progress)`` in a background thread; ``on_progress(done, total)`` and
    ``on_done(path, error)`` are called in the starting thread's event loop (directly from the
    render thread when there is none: a script, a test). ``cancel()`` stops it at the next frame;
    ``wait(timeout)`` is True once ``on_done`` has run."""

    def __init__(
        self,
        run: Callable[[Callable[[int, int], None]], Path],
        on_progress: Callable[[int, int], object],
        on_done: Callable[[Path | None, BaseException | None], object],
    ) -> None:
        self._run, self._on_progress, self._on_done = run, on_progress, on_done
        self._cancelled = threading.Event()
        self.finished = threading.Event()
        self.frames_done = 0  # frames rendered so far
        self.path: Path | None = None
        self.error: BaseException | None = None
        try:
            self._loop: asyncio.AbstractEventLoop | None = asyncio.get_running_loop()
        except RuntimeError:
            self._loop = None
        self.thread = threading.Thread(target=self._work, name="kfanim-render", daemon=True)

    @property
    def cancelled(self) -> bool:
        return self._cancelled.is_set()

    def start(self) -> RenderJob:
        self.thread.start()
        return self

    def cancel(self) -> None:
        self._cancelled.set()

    def wait(self, timeout: float | None = None) -> bool:
        return self.finished.wait(timeout)

    def _post(self, call: Callable, *args) -> None:
        if self._loop is not None and not self._loop.is_closed():
            self._loop.call_soon_threadsafe(call, *args)
        else:
            call(*args)

    def _progress(self, done: int, total: int) -> None:
        self.frames_done = done
        if self._cancelled.is_set():
            raise RenderCancelled
        self._post(self._on_progress, done, total)

    def _work(self) -> None:
        path, error = None, None
        try:
            path = self._run(self._progress)
        except BaseException as exc:  # noqa: BLE001 - reported in the page by on_done
            error = exc
        if path is not None and self._cancelled.is_set():  # finished as Cancel was pressed
            path.unlink(missing_ok=True)
            path, error = None, RenderCancelled()
        self._post(self._finish, path, error)

    def _finish(self, path: Path | None, error: BaseException | None) -> None:
        self.path, self.error = path, error
        try:
            self._on_done(path, error)
        finally:
            self.finished.set()


def render_outcome(path: Path | None, error: BaseException | None) -> tuple[str, bool]:
    """The message line after a render, and whether it is an error."""
    if isinstance(error, RenderCancelled):
        return "render cancelled: no file was written", False
    if error is not None or path is None:
        return f"render: {describe(error) if error else 'no file was written'}", True
    return f"rendered {path.name}: {path.stat().st_size / 1024:.0f} kB", False


class RenderControls:
    """The format chooser, Render and Cancel, a progress bar and the link to the file."""

    def __init__(self, on_render, on_cancel=None) -> None:
        self.render_format = widgets.Dropdown(
            options=[("GIF", ".gif"), ("MP4", ".mp4")],
            value=".gif",
            layout=widgets.Layout(width="80px"),
        )
        self.render_button = widgets.Button(
            description="Render", icon="film", tooltip="render the animation to a file"
        )
        self.render_button.on_click(on_render)
        self.cancel_button = widgets.Button(
            description="Cancel",
            icon="stop",
            tooltip="stop the render (no file is written)",
            layout=widgets.Layout(display="none", width="auto"),
        )
        self.cancel_button.add_class("kfanim-render-cancel")
        self.cancel_button.on_click(on_cancel or (lambda _button: self.cancel()))
        self.render_progress = widgets.IntProgress(
            min=0, max=1, value=0, layout=widgets.Layout(width="120px")
        )
        self.render_progress.add_class("kfanim-render-progress")
        self.render_link = widgets.HTML()
        self.job: RenderJob | None = None

    @property
    def widgets(self) -> list:
        return [
            self.render_format,
            self.render_button,
            self.cancel_button,
            self.render_progress,
            self.render_link,
        ]

    @property
    def rendering(self) -> bool:
        return self.job is not None and not self.job.finished.is_set()

    def _show_progress(self, done: int, total: int) -> None:
        self.render_progress.max = max(1, total)
        self.render_progress.value = done

    def _render_to(self, animation, mesh, folder: str, suffix: str, size, progress) -> Path:
        path = Path(folder) / (file_name(animation.name) + suffix)
        return render_animation(animation, mesh, path, size=size, progress=progress)

    def _offer(self, path: Path) -> None:
        mime = "image/gif" if path.suffix == ".gif" else "video/mp4"
        self.render_link.value = data_link(
            path.read_bytes(), mime, path.name, f"Download {path.name}"
        )

    def render(self, animation, mesh, folder: str, suffix: str, size) -> Path:
        """Render to ``folder`` now (the progress bar follows), then offer the file as a link."""
        self.render_progress.value = 0
        path = self._render_to(animation, mesh, folder, suffix, size, self._show_progress)
        self._offer(path)
        return path

    def start(self, animation, mesh, folder: str, suffix: str, size, on_done) -> RenderJob:
        """Render in the background; ``on_done(path, error)`` (path None: cancelled or failed,
        ``error`` says which) runs after the link is offered (or not)."""
        if self.rendering:
            raise KeyframeError("a render is running already: wait for it, or press Cancel")
        self.render_link.value = ""
        self.render_progress.value = 0
        self.render_button.disabled = True
        self.cancel_button.layout.display = None

        def done(path: Path | None, error: BaseException | None) -> None:
            self.render_button.disabled = False
            self.cancel_button.layout.display = "none"
            if path is not None:
                self._offer(path)
            else:
                self.render_progress.value = 0
            on_done(path, error)

        def run(progress) -> Path:
            return self._render_to(animation, mesh, folder, suffix, size, progress)

        self.job = RenderJob(run, self._show_progress, done).start()
        return self.job

    def cancel(self) -> None:
        """Stop the background render at its next frame (nothing is offered)."""
        if self.job is not None:
            self.job.cancel()
