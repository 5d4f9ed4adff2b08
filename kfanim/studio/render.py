"""Render the Studio's animation to a GIF or MP4 (the core renderer is ``kfanim.render``)."""

from __future__ import annotations

from pathlib import Path

import ipywidgets as widgets

from ..render import render_animation
from .files import data_link, file_name


class RenderControls:
    """The format chooser, the Render button, a progress bar and the link to the file."""

    def __init__(self, on_render) -> None:
        self.render_format = widgets.Dropdown(
            options=[("GIF", ".gif"), ("MP4", ".mp4")],
            value=".gif",
            layout=widgets.Layout(width="80px"),
        )
        self.render_button = widgets.Button(
            description="Render", icon="film", tooltip="render the animation to a file"
        )
        self.render_button.on_click(on_render)
        self.render_progress = widgets.IntProgress(
            min=0, max=1, value=0, layout=widgets.Layout(width="120px")
        )
        self.render_link = widgets.HTML()

    @property
    def widgets(self) -> list:
        return [self.render_format, self.render_button, self.render_progress, self.render_link]

    def render(self, animation, mesh, folder: str, suffix: str, size) -> Path:
        """Render to ``folder`` (the progress bar follows), then offer the file as a link."""
        name = file_name(animation.name) + suffix
        path = Path(folder) / name
        self.render_progress.value = 0

        def progress(done: int, total: int) -> None:
            self.render_progress.max = total
            self.render_progress.value = done

        render_animation(animation, mesh, path, size=size, progress=progress)
        mime = "image/gif" if suffix == ".gif" else "video/mp4"
        self.render_link.value = data_link(path.read_bytes(), mime, name, f"Download {name}")
        return path
