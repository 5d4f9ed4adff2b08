"""3D scenes for the orientation lessons and the studio (view layer: pyvista, imports the core).

One ``Viewer`` wraps one off-screen ``pyvista.Plotter``. Meshes are added once; a pose change
writes new points into the same ``PolyData`` (``Viewer.set_points``) or, for a mesh moved as a
whole by a matrix, gives the pose to its actor (``Viewer.set_pose``), and ``Viewer.render()``
shows it - never a new plotter per slider move.

How the picture reaches the notebook is decided in ONE place, ``backend()``:

- ``"image"`` (the default everywhere): the scene is rendered off-screen and the picture (JPEG)
  is shown by a ``kfanim.canvas.FrameCanvas`` (frames paced by the browser, pointer events
  captured); dragging on it turns the camera, the wheel zooms, a double click resets. Works
  wherever a kernel runs (JupyterLab, Voila, nbval, a remote or proxied server), with nothing
  but the widget comm between kernel and browser.
- ``"trame"`` (``KFANIM_3D_BACKEND=trame``): pyvista's trame viewer in an iframe, served by a
  trame server inside the kernel (through jupyter-server-proxy on Binder/JupyterHub). The
  browser must reach that server, which a remote kernel without the proxy does not allow, so it
  is opt-in (``LIVE_DEFAULT`` picks it for live front-ends when set to "trame").

The environment variable ``KFANIM_3D_BACKEND`` ("image" or "trame") overrides the choice.

The parts a scene is built of (``WorldAxes``, ``ObjectAxes``, ``GimbalRig`` and the shared
``COLORS``) live in ``kfanim.scene_parts`` and are given here under the same names;
``pose_strip`` renders a row of still poses for the notebooks.
"""

from __future__ import annotations

import asyncio
import io
import os
import threading
from collections.abc import Callable, Sequence

import ipywidgets as widgets
import numpy as np
import pyvista as pv
from numpy.typing import ArrayLike

from ._validate import check_choice, check_finite
from .mesh import Mesh, default_mesh
from .scene_parts import COLORS, GimbalRig, ObjectAxes, WorldAxes
from .surface import SmoothSurface, _smooth_normals, polydata

__all__ = [
    "BACKENDS",
    "COLORS",
    "backend",
    "live_frontend",
    "Viewer",
    "WorldAxes",
    "ObjectAxes",
    "GimbalRig",
    "polydata",
    "pose_strip",
]

BACKENDS = ("image", "trame")


pv.vtk_verbosity("off")  # no X11 warning: every plotter here renders off-screen
pv.global_theme.allow_empty_mesh = True  # scenes add meshes that get their points later


# -- which backend ----------------------------------------------------------------------------
def live_frontend() -> bool:
    """True when a Jupyter server started this kernel for a front-end (JupyterLab, Notebook).

    jupyter_server sets ``JPY_SESSION_NAME`` in the kernel's environment; kernels started by
    nbclient (nbval, nbconvert) or plain Python do not have it.
    """
    return bool(os.environ.get("JPY_SESSION_NAME"))


def _trame_usable() -> bool:
    """The trame viewer can be served: its packages import, and behind JupyterHub the proxy."""
    try:
        import trame_pyvista.jupyter  # noqa: F401
    except ImportError:
        return False
    if os.environ.get("JUPYTERHUB_SERVICE_PREFIX"):
        try:
            import jupyter_server_proxy  # noqa: F401
        except ImportError:
            return False
    return True


#: The backend used in a live front-end when ``KFANIM_3D_BACKEND`` is not set.
LIVE_DEFAULT = "image"


def backend() -> str:
    """The 3D backend: ``"trame"`` or ``"image"`` (see the module docstring).

    ``KFANIM_3D_BACKEND`` overrides; without a live front-end (nbval, tests, scripts) it is
    always ``"image"``; in a live front-end it is ``LIVE_DEFAULT`` when trame can be served.
    """
    choice = os.environ.get("KFANIM_3D_BACKEND", "").strip().lower()
    if choice:
        check_choice("KFANIM_3D_BACKEND", choice, BACKENDS)
        return choice
    if not live_frontend():
        return "image"
    if LIVE_DEFAULT == "trame" and _trame_usable():
        return "trame"
    return "image"


def _configure_trame_proxy() -> None:
    """On Binder/JupyterHub the browser reaches the kernel's trame server through the proxy."""
    prefix = os.environ.get("JUPYTERHUB_SERVICE_PREFIX")
    if prefix:
        pv.global_theme.trame.server_proxy_enabled = True
        pv.global_theme.trame.server_proxy_prefix = prefix.rstrip("/") + "/proxy/"


# -- the viewer -------------------------------------------------------------------------------
DEGREES_PER_PIXEL = 0.5  # dragging turns the camera by this much per pixel of pointer motion


def _carries_normals(matrix: np.ndarray) -> bool:
    """True if the renderer can turn normals with ``matrix`` (its smallest singular value at
    least 1e-6 of its largest: the inverse transpose is then well defined)."""
    singular = np.linalg.svd(matrix, compute_uv=False)
    return bool(singular[0] > 0.0 and singular[-1] >= 1e-6 * singular[0])


class Viewer:
    """One off-screen pyvista plotter and the widget that shows it.

    Parameters
    ----------
    size : (width, height)
        Render size in pixels (the image widget shows it at this size).
    background : colour
        Background colour.
    shape : (rows, columns)
        Sub-views of one plotter (``subplot(index)`` selects one).
    backend_name : "image" or "trame", optional
        Defaults to ``backend()``.
    quality : int
        JPEG quality of the image backend's live picture.
    multi_samples : int
        Anti-aliasing samples per pixel. 0 (off) by default: with software rendering (Mesa)
        4 samples cost about four times the render time of the whole scene.

    Threads: OpenGL belongs to the thread that made the viewer. ``render()`` called from another
    thread (ipykernel 7 runs some widget callbacks in a subshell thread) is handed to this
    thread's event loop; ``defer(job)`` does the same for any job that touches the scene.
    """

    def __init__(
        self,
        size: tuple[int, int] = (640, 480),
        background: str = "white",
        shape: tuple[int, int] = (1, 1),
        backend_name: str | None = None,
        quality: int = 90,
        multi_samples: int = 0,
    ) -> None:
        self.backend = backend() if backend_name is None else backend_name
        check_choice("backend_name", self.backend, BACKENDS)
        width, height = (int(s) for s in size)
        self.size = (width, height)
        self.shape = tuple(shape)
        self.quality = int(quality)
        self.plotter = pv.Plotter(
            off_screen=True, window_size=[width, height], shape=self.shape, border=False
        )
        self.plotter.set_background(background)
        self.plotter.render_window.SetMultiSamples(int(multi_samples))  # before the first render
        # Translucent actors (the lessons' ghosts, all of one colour) are blended as they are
        # drawn, not by VTK's order-independent pass: layers of one colour and opacity give
        # the same picture in any order, and the pass took lesson 08's software render from
        # 6.1 to 9.3 ms (measured here, the ghost shown).
        for renderer in self.plotter.renderers:
            renderer.SetUseOIT(False)
        self.renders = 0
        self._actors: dict[int, object] = {}
        self._surfaces: dict[int, SmoothSurface] = {}  # smooth meshes, by id of their PolyData
        self._rest: dict[int, np.ndarray] = {}  # each mesh's points as added (what set_pose moves)
        self._copies: dict[int, pv.PolyData] = {}  # what the actor draws, if not the mesh itself
        self._posed: set[int] = set()  # meshes whose actor carries their pose (a user matrix)
        self._image = None  # the FrameCanvas of the image backend
        self._trame_widget = None
        self._pixels = None
        self._stale = False
        self._default_cameras: dict[int, object] = {}
        self._drag: tuple[float, float] | None = None
        # OpenGL lives in the thread that made the plotter. ipykernel 7 may run widget callbacks
        # in a subshell thread (JupyterLab sends some comm messages there); rendering from it
        # gives black or garbled pictures, so such calls are handed to this thread's event loop.
        self._owner = threading.current_thread()
        try:
            self._loop: asyncio.AbstractEventLoop | None = asyncio.get_running_loop()
        except RuntimeError:  # no running loop (a script, pytest): every call is direct
            self._loop = None
        self._pending: set[Callable] = set()
        if self.backend == "image":
            from .canvas import FrameCanvas

            self._image = FrameCanvas(
                width, height, mime="image/jpeg", quality=self.quality, capture_wheel=True,
                cursor="grab", layout=widgets.Layout(width=f"{width}px", height=f"{height}px"),
            )  # fmt: skip
            self._image.add_class("kfanim-scene")
            self._image.on_event(self._on_mouse)

    # -- building the scene ------------------------------------------------------------
    def subplot(self, index: int | tuple[int, int]) -> None:
        """Select the sub-view that the next ``add_*`` calls draw into (row-major index)."""
        if isinstance(index, tuple):
            self.plotter.subplot(*index)
        else:
            self.plotter.subplot(*divmod(int(index), self.shape[1]))

    def add_mesh(
        self, mesh: Mesh | pv.PolyData, smooth: bool = True, posable: bool | None = None, **style
    ) -> pv.PolyData:
        """Add a mesh (a ``Mesh`` is copied into a new ``PolyData``); returns the PolyData.

        Move it with ``set_points(poly, points)``: the points change in place and, with
        ``smooth=True``, so do the drawn points and normals (``SmoothSurface``; a mesh with no
        faces yet gets VTK's normals filter, run on the next render). A mesh moved as a whole
        (rotated, scaled, translated) is moved faster with ``set_pose``: a smooth surface always
        can be; a flat one (``smooth=False``) when ``posable`` (the default for a ``Mesh``): its
        actor then draws a copy, and the returned PolyData is only the moved points.
        """
        made_here = isinstance(mesh, Mesh)
        poly = polydata(mesh) if made_here else mesh
        style.setdefault("color", COLORS["mesh"])
        key = id(poly)
        if smooth and SmoothSurface.usable(poly):
            surface = SmoothSurface(poly)
            self._surfaces[key] = surface
            actor = self.plotter.add_mesh(surface.shown, **style)
            actor.prop.interpolation = "phong"
        elif smooth:  # no faces yet, or lines: VTK's filter, run on every render after a change
            actor = self.plotter.add_mesh(_smooth_normals(poly), **style)
            actor.prop.interpolation = "phong"
        elif made_here if posable is None else posable:
            drawn = poly.copy(deep=True)
            self._copies[key] = drawn
            actor = self.plotter.add_mesh(drawn, smooth_shading=False, **style)
        else:
            actor = self.plotter.add_mesh(poly, smooth_shading=False, **style)
        self._actors[key] = actor
        self._rest[key] = np.array(poly.points)
        return poly

    def set_visible(self, poly: pv.PolyData, visible: bool) -> None:
        """Show or hide a mesh added with ``add_mesh``."""
        self._actors[id(poly)].visibility = bool(visible)

    def set_points(self, poly: pv.PolyData, points: ArrayLike) -> None:
        """Write new point coordinates into ``poly`` in place (same object, same buffer); a
        smooth mesh's drawn points and normals follow."""
        poly.points[:] = points
        self._draw_points(id(poly), poly.points)

    def _draw_points(self, key: int, points: np.ndarray) -> None:
        """The actor of mesh ``key`` draws ``points`` as they are (no pose of its own)."""
        if key in self._posed:
            self._posed.discard(key)
            self._actors[key].user_matrix = np.eye(4)
        surface = self._surfaces.get(key)
        if surface is not None:
            surface.update(points)
        elif key in self._copies:
            self._copies[key].points[:] = points

    def set_pose(
        self,
        poly: pv.PolyData,
        matrix: ArrayLike | None = None,
        translation: ArrayLike | None = None,
    ) -> None:
        """Move ``poly`` to ``matrix @ x + translation`` of the points it was added with.

        ``poly.points`` become the moved points, as with ``set_points``; the renderer gets the
        pose as the actor's user matrix, and the drawn points and normals stay as they were
        added. New points make VTK build the mesh's vertex buffers again (about 0.5-1 ms a
        mesh and render in software, plus the normals); a new matrix costs nothing of the
        kind. A matrix that (nearly) squashes space flat cannot carry the normals (they are
        turned by its inverse transpose): the drawn points move instead, with normals
        recomputed, as ``set_points`` does; so is a mesh whose actor draws it itself (a flat
        mesh the caller added without ``posable``). A matrix or translation of the wrong shape,
        or not finite, or a mesh whose number of points changed since it was added, is refused
        (ValueError) and nothing moves.
        """
        key = id(poly)
        m = np.eye(3) if matrix is None else np.asarray(matrix, dtype=float)
        t = np.zeros(3) if translation is None else np.asarray(translation, dtype=float)
        if m.shape != (3, 3) or t.shape != (3,):
            raise ValueError(
                f"set_pose needs a 3x3 matrix and a 3-vector; got shapes {m.shape} and {t.shape}"
            )
        check_finite("matrix", m)
        check_finite("translation", t)
        rest = self._rest[key]
        if rest.shape[0] != poly.n_points:
            raise ValueError(
                f"set_pose moves the {rest.shape[0]} points the mesh was added with; it has "
                f"{poly.n_points} now (move it with set_points)"
            )
        poly.points[:] = rest @ m.T + t
        if not (key in self._surfaces or key in self._copies) or not _carries_normals(m):
            self._draw_points(key, poly.points)
            return
        if key not in self._posed:  # back from drawn points: draw the mesh as added again
            self._draw_points(key, rest)
            self._posed.add(key)
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = m, t
        self._actors[key].user_matrix = pose

    def add_axes_actor(self, length: float = 1.0, **options) -> WorldAxes:
        """Draw the fixed world axes in the current sub-view (see ``WorldAxes``)."""
        return WorldAxes(self, length=length, **options)

    def add_object_axes(self, length: float = 0.7, **options) -> ObjectAxes:
        """Arrows for the three columns of a matrix (see ``ObjectAxes``)."""
        return ObjectAxes(self, length=length, **options)

    def add_gimbal_rig(self, order: str = "yxz", **options) -> GimbalRig:
        """Three nested gimbal rings for Euler angles of ``order`` (see ``GimbalRig``)."""
        return GimbalRig(self, order=order, **options)

    def add_title(self, text: str, font_size: int = 9):
        """A caption at the top left of the current sub-view; change it with ``set_title``.

        A plain text actor at a pixel position (a corner annotation re-fits its font on every
        render, which costs as much as drawing the mesh).
        """
        rows = self.shape[0]
        top = self.size[1] // rows - int(2.8 * font_size)
        return self.plotter.add_text(text, position=(8, top), font_size=font_size,
                                     color="#333333")  # fmt: skip

    @staticmethod
    def set_title(title, text: str) -> None:
        """New text for a caption made by ``add_title``."""
        title.SetInput(text)

    def add_path(self, points: ArrayLike, color: str = COLORS["path"], width: float = 3.0):
        """A polyline (for example the path of the nose tip); returns its PolyData."""
        line = pv.lines_from_points(np.asarray(points, dtype=float))
        return self.add_mesh(line, smooth=False, color=color, line_width=width)

    def add_marker(self, point: ArrayLike, radius: float = 0.03, color: str = COLORS["path"]):
        """A small sphere; move it with ``set_pose(marker, None, new_centre - point)``."""
        sphere = pv.Sphere(radius=radius, center=tuple(np.asarray(point, dtype=float)),
                           theta_resolution=12, phi_resolution=12)  # fmt: skip
        return self.add_mesh(sphere, smooth=False, posable=True, color=color)

    def look_at(
        self,
        position: ArrayLike = (1.7, 1.0, 1.9),
        focus: ArrayLike = (0.0, 0.1, 0.0),
        up: ArrayLike = (0.0, 1.0, 0.0),
        zoom: float = 1.0,
        all_views: bool = True,
    ) -> None:
        """Place the camera (y is up: the lesson's yaw axis); every sub-view by default."""
        views = range(self.shape[0] * self.shape[1]) if all_views else [None]
        for index in views:
            if index is not None:
                self.subplot(index)
            camera = self.plotter.camera
            camera.position = tuple(float(v) for v in position)
            camera.focal_point = tuple(float(v) for v in focus)
            camera.up = tuple(float(v) for v in up)
            camera.zoom(zoom)
            self.plotter.renderer.reset_camera_clipping_range()
            self._default_cameras[id(self.plotter.renderer)] = camera.copy()
        if all_views and len(views) > 1:
            self.subplot(0)

    def save_view(self, index: int = 0, camera=None) -> None:
        """Make ``camera`` (default: sub-view ``index``'s camera as it is now) the one that
        ``reset_view`` (a double click on that sub-view) puts back; a copy is kept."""
        view = self.plotter.renderers[int(index)]
        self._default_cameras[id(view)] = (view.camera if camera is None else camera).copy()

    def link_views(self) -> None:
        """One camera for every sub-view: turning one turns them all (call after ``look_at``)."""
        self.plotter.link_views()

    # -- showing -----------------------------------------------------------------------
    @property
    def widget(self) -> widgets.Widget:
        """The live view: a ``kfanim.canvas.FrameCanvas`` (image backend) or the trame iframe."""
        if self.backend == "image":
            if self.renders == 0:
                self.render()
            return self._image
        if self._trame_widget is None:
            self._trame_widget = self._make_trame_widget()
        return self._trame_widget

    def _make_trame_widget(self):
        import sys

        from trame_pyvista.jupyter import show_trame

        _configure_trame_proxy()
        self._render_window()
        # Server rendering needs no vtk-wasm; without this, launching the trame server starts a
        # download of it (and prints a traceback into the cell when the machine is offline).
        blocked = "trame.widgets.vtklocal" not in sys.modules
        if blocked:
            sys.modules["trame.widgets.vtklocal"] = None  # import -> ImportError, skipped
        try:
            return show_trame(self.plotter, mode="server", collapse_menu=True, add_menu=False)
        finally:
            if blocked:
                del sys.modules["trame.widgets.vtklocal"]

    def _render_window(self) -> None:
        self.plotter.render_window.Render()
        self.renders += 1
        self._pixels = None
        self._stale = False

    def defer(self, job: Callable[[], object], coalesce: bool = True) -> bool:
        """Run ``job`` in the viewer's own thread if this is another one; True if handed over.

        With ``coalesce`` a job already waiting is not queued twice (it reads the latest state
        when it runs, so a burst of slider events costs one render).
        """
        if self._loop is None or threading.current_thread() is self._owner:
            return False
        if coalesce:
            if job in self._pending:
                return True
            self._pending.add(job)

        def run():
            self._pending.discard(job)
            job()

        self._loop.call_soon_threadsafe(run)
        return True

    def render(self) -> None:
        """Render the scene and push the new picture to the widget."""
        if self.defer(self.render):
            return
        if self._trame_widget is not None:  # the trame server renders and sends the picture
            self._stale = True
            self.renders += 1
            self._trame_widget.viewer.update()
            return
        self._render_window()
        if self._image is not None:
            self._image.push(self.pixels())

    def pixels(self) -> np.ndarray:
        """The last rendered picture as an (height, width, 3) uint8 array (top row first)."""
        if self.renders == 0 or self._stale:
            self._render_window()
        if self._pixels is None:
            from vtkmodules.util.numpy_support import vtk_to_numpy
            from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

            width, height = self.plotter.render_window.GetSize()
            data = vtkUnsignedCharArray()
            self.plotter.render_window.GetPixelData(0, 0, width - 1, height - 1, 0, data, 0)
            self._pixels = vtk_to_numpy(data).reshape(height, width, 3)[::-1].copy()
        return self._pixels

    def _encode(self, pixels: np.ndarray, fmt: str) -> bytes:
        from PIL import Image

        buffer = io.BytesIO()
        if fmt == "jpeg":
            Image.fromarray(pixels).save(buffer, format="jpeg", quality=self.quality)
        else:
            Image.fromarray(pixels).save(buffer, format="png", compress_level=6)
        return buffer.getvalue()

    def screenshot(self) -> bytes:
        """PNG bytes of the current scene (renders first when nothing was rendered yet)."""
        return self._encode(self.pixels(), "png")

    def close(self) -> None:
        """Release the render window (the viewer cannot render afterwards)."""
        if self._image is not None:
            self._image.close()
        self.plotter.close()

    # -- turning the camera with the mouse (image backend) -----------------------------
    def _on_mouse(self, event: dict) -> None:
        if self.defer(lambda: self._on_mouse(event), coalesce=False):
            return
        try:
            self.handle_mouse(event)
        except Exception:  # noqa: BLE001 - a mouse event must never raise into the notebook
            self._drag = None

    def handle_mouse(self, event: dict) -> None:
        """Orbit on drag (0.5 degrees per pixel), zoom on the wheel, reset on double click.

        ``event`` is a ``kfanim.canvas.FrameCanvas`` input event: ``{"type": "down" | "move" |
        "up" | "leave" | "dblclick" | "wheel", "x", "y", "dy", "buttons"}``.
        """
        kind = event.get("type")
        x, y = float(event.get("x", 0.0)), float(event.get("y", 0.0))
        if not (np.isfinite(x) and np.isfinite(y)):
            return
        view = self._view_at(x, y)
        if kind == "down":
            self._drag = (x, y, view)
            self._set_cursor("grabbing")
        elif kind in ("up", "leave"):
            self._drag = None
            self._set_cursor("grab")
        elif kind == "dblclick":
            self.reset_view(view)
        elif kind == "wheel":
            dy = float(event.get("dy", 0.0))
            if np.isfinite(dy) and dy != 0.0:
                view.camera.zoom(1.1 if dy < 0 else 1 / 1.1)
                view.reset_camera_clipping_range()
                self.render()
        elif kind == "move" and self._drag is not None and event.get("buttons", 1):
            x0, y0, view = self._drag  # the view pressed on turns, wherever the pointer goes
            dx, dy = x - x0, y - y0
            self._drag = (x, y, view)
            if dx == 0.0 and dy == 0.0:
                return
            # About the view-up as drawn (orthogonal to the view direction), from the first
            # step on: a turn does not depend on how the moves were split into events.
            view.camera.OrthogonalizeViewUp()
            view.camera.azimuth = view.camera.azimuth - DEGREES_PER_PIXEL * dx
            view.camera.Elevation(float(np.clip(DEGREES_PER_PIXEL * dy, -30.0, 30.0)))
            view.camera.OrthogonalizeViewUp()
            view.reset_camera_clipping_range()
            self.render()

    def _set_cursor(self, cursor: str) -> None:
        if self._image is not None:
            self._image.cursor = cursor

    def reset_view(self, view=None) -> None:
        """Put the camera of ``view`` (default: the first) back where ``look_at`` set it."""
        view = self.plotter.renderers[0] if view is None else view
        saved = self._default_cameras.get(id(view))
        if saved is None:
            return
        camera = view.camera  # copy the numbers: a camera shared by linked views stays shared
        camera.position, camera.focal_point = saved.position, saved.focal_point
        camera.up, camera.view_angle = saved.up, saved.view_angle
        view.reset_camera_clipping_range()
        self.render()

    def _view_at(self, x: float, y: float):
        rows, columns = self.shape
        column = min(columns - 1, max(0, int(x / self.size[0] * columns)))
        row = min(rows - 1, max(0, int(y / self.size[1] * rows)))
        return self.plotter.renderers[row * columns + column]


# -- a row of still pictures ------------------------------------------------------------------
def pose_strip(
    matrices: ArrayLike,
    titles: Sequence[str] | None = None,
    mesh: Mesh | None = None,
    size: tuple[int, int] = (240, 220),
    axes: bool = True,
    ghost_first: bool = True,
):
    """A row of still renders of ``mesh`` under each matrix (an ``IPython.display.Image``).

    For the notebooks' step-by-step pictures: one plotter with one sub-view per matrix, each
    with the world axes, the object's axes and (``ghost_first``) the first pose as a ghost.
    """
    from IPython.display import Image

    stack = np.asarray(matrices, dtype=float).reshape(-1, 3, 3)
    mesh = default_mesh() if mesh is None else mesh
    viewer = Viewer(
        size=(size[0] * len(stack), size[1]),
        shape=(1, len(stack)),
        backend_name="image",
        multi_samples=8,
    )  # one still picture: smooth edges
    for index, matrix in enumerate(stack):
        viewer.subplot(index)
        if ghost_first and index > 0:
            viewer.add_mesh(mesh, color=COLORS["ghost"], opacity=0.25)
        poly = viewer.add_mesh(mesh)
        viewer.set_points(poly, mesh.transformed(matrix))
        if axes:
            WorldAxes(viewer, length=0.75, labels=True)
            ObjectAxes(viewer, length=0.6).update(matrix)
        if titles is not None:
            viewer.add_title(titles[index])
    viewer.look_at()
    png = viewer.screenshot()
    viewer.close()
    return Image(data=png, format="png")
