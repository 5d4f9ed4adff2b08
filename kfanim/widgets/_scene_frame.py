"""The frame every 3D explorer of lessons 06-10 is built in: one scene, its meshes, controls.

Each explorer is one class (state + ``update()``) and a factory function that a notebook calls
as the last expression of a cell, e.g. ``kf.widgets.gimbal_explorer()``. The 3D scene
(``kfanim.scene.Viewer``) is built once; ``update()`` writes new points into the same meshes
and renders. Every callback is ``@guarded``, so a bad state shows a message in
``explorer.status``.

Controls are in ``explorer.controls`` (name -> ipywidget); the moved meshes in
``explorer.meshes`` (name -> ``pyvista.PolyData``), which is what the tests and benchmarks use.
"""

from __future__ import annotations

import functools
import io
from contextlib import contextmanager

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from .. import scene
from ..canvas import FrameCanvas
from ..mesh import Mesh, default_mesh
from ._base import Explorer, from_page, guarded, in_scene_thread
from ._layout import arrange

__all__ = ["SAMPLES", "SceneExplorer", "beside", "stack_pngs"]

SAMPLES = 121  # samples over u for the plots and the drawn paths


def beside(*items, align: str | None = None) -> widgets.HBox:
    """Items (as ``_layout.arrange`` reads them) side by side, never wrapping: a scene or a
    canvas keeps what it explains next to it."""
    layout = widgets.Layout() if align is None else widgets.Layout(align_items=align)
    return widgets.HBox(arrange(*items), layout=layout)


def stack_pngs(pngs: list[bytes]) -> bytes:
    """Pictures one above the other on white (for a static snapshot of scene + plot)."""
    from PIL import Image

    images = [Image.open(io.BytesIO(p)).convert("RGB") for p in pngs]
    width = max(i.width for i in images)
    sheet = Image.new("RGB", (width, sum(i.height for i in images)), "white")
    top = 0
    for image in images:
        sheet.paste(image, ((width - image.width) // 2, top))
        top += image.height
    buffer = io.BytesIO()
    sheet.save(buffer, format="png", optimize=True)
    return buffer.getvalue()


class SceneExplorer(Explorer):
    """An explorer with a 3D scene: ``self.viewer`` (one plotter), ``self.meshes``, controls.

    ``update()`` recomputes and renders; a control change calls it (unless inside ``hold()``).
    The static picture is the scene's screenshot (and the 2D figure below it, if any).
    """

    def __init__(self, mesh: Mesh | None, size, shape=(1, 1), multi_samples: int = 0) -> None:
        super().__init__()
        self.mesh = default_mesh() if mesh is None else mesh
        self.viewer = scene.Viewer(size=size, shape=shape, multi_samples=multi_samples)
        self.controls: dict[str, widgets.Widget] = {}
        self.meshes: dict[str, object] = {}
        self.updates = 0
        self._holding = False

    # -- controls ------------------------------------------------------------------------
    def _watch(self, *names: str) -> None:
        for name in names:
            self.controls[name].observe(self._on_control, names="value")

    def _on_control(self, change) -> None:
        if self._holding:
            return
        job = functools.partial(self._apply_control, change)
        if from_page(change) and self.later("update", job):
            return  # rendered after this message, once for a burst (see Explorer.later)
        job()

    @guarded
    def _apply_control(self, change) -> None:
        self.update()

    @contextmanager
    def hold(self):
        """Change several controls, then update once."""
        self._holding = True
        try:
            yield self
        finally:
            self._holding = False
        self.update()

    def _degrees(self, *names: str) -> np.ndarray:
        """The named slider values in radians."""
        return np.radians([float(self.controls[n].value) for n in names])

    # -- scene ---------------------------------------------------------------------------
    def _add_mesh(self, name: str, **style):
        poly = self.viewer.add_mesh(self.mesh, **style)
        self.meshes[name] = poly
        return poly

    def _place(self, name: str, matrix: ArrayLike, translation: ArrayLike | None = None) -> None:
        """Move mesh ``name`` to ``matrix @ x + translation`` (its points change in place; the
        renderer gets the pose, see ``kfanim.scene.Viewer.set_pose``)."""
        self.viewer.set_pose(self.meshes[name], matrix, translation)

    @in_scene_thread
    @guarded
    def update(self) -> None:
        """Recompute what the controls say and render (in the thread that owns the scene)."""
        self._update()
        # The plot's new picture leaves now: it would otherwise wait for the render, since the
        # canvas sends at the event loop's next turn (up to 30 ms in the browser).
        canvas = getattr(getattr(self, "figure", None), "canvas", None)
        if isinstance(canvas, FrameCanvas):
            canvas.flush()
        self.viewer.render()
        self.updates += 1

    def _update(self) -> None:  # pragma: no cover - every explorer overrides it
        raise NotImplementedError

    def snapshot_png(self) -> bytes:
        pictures = [self.viewer.screenshot()]
        if self.figure is not None:
            buffer = io.BytesIO()
            self.figure.savefig(buffer, format="png", dpi=self.figure.dpi)
            pictures.append(buffer.getvalue())
        return pictures[0] if len(pictures) == 1 else stack_pngs(pictures)

    def _lay_out(self, *rows) -> None:
        """The view: ``rows`` one above the other (a list is a row, a tuple a column, as
        ``_layout.arrange`` reads them), then the message line."""
        self.view = widgets.VBox([*arrange(*rows), self.status])
        self.view.add_class("kfanim-explorer")

    def _finish(self, controls, below: list | None = None) -> None:
        """Lay out: the scene beside the ``controls``, then ``below``, then the message line."""
        self._lay_out(beside(self.viewer.widget, controls, align="flex-start"), *(below or []))
