"""The Studio's 3D view: the mesh playing the animation, its motion path, onion-skin ghosts,
and the camera (framing the whole motion, or following the object)."""

from __future__ import annotations

import io

import numpy as np
import pyvista as pv

from .. import plot, scene
from ..render import follow_camera, frame_motion
from .state import PATH_SAMPLES, ghost_times, key_times


class SceneView:
    """The 3D scene of the Studio (a ``kfanim.scene.Viewer`` and its actors), built once.

    ``body`` is the posed mesh, ``ghosts`` the onion skin, ``path`` and ``path_keys`` the
    motion path and its keyed positions; each method changes their data in place.
    """

    def __init__(self, mesh, size: tuple[int, int]) -> None:
        self.viewer = scene.Viewer(size=size)
        self.body = self.viewer.add_mesh(mesh)
        self.body_points = np.empty((mesh.vertices.shape[0], 3))
        self.ghosts = self.viewer.add_mesh(
            pv.PolyData(), smooth=False, color=scene.COLORS["ghost"], opacity=0.22
        )
        self.path = self.viewer.add_path(np.zeros((PATH_SAMPLES, 3)), width=2.5)
        self.path_keys = self.viewer.add_mesh(
            pv.PolyData(np.zeros((1, 3))),
            smooth=False,
            color=plot.COLORS["key"],
            render_points_as_spheres=True,
            point_size=7,
        )

    def frame_camera(self, animation, mesh) -> None:
        """Point the camera at the whole motion (all frames and the dense path)."""
        times = np.linspace(0.0, max(animation.duration, 1e-9), PATH_SAMPLES)
        frame_motion(self.viewer, animation, mesh, times)

    def show_mesh(self, mesh) -> None:
        """Rebuild the render model from another mesh."""
        self.body.copy_from(scene.polydata(mesh))
        self.body_points = np.empty((mesh.vertices.shape[0], 3))

    def update_path(self, animation, show: bool) -> None:
        """The motion path and the positions at its keys (hidden if off or not moving)."""
        duration = max(animation.duration, 1e-9)
        times = np.linspace(0.0, duration, PATH_SAMPLES)
        points = np.asarray(animation.pose(times))[:, :3, 3]
        moves = np.ptp(points, axis=0).max() > 1e-9
        self.viewer.set_points(self.path, points)
        visible = bool(show and moves)
        self.viewer.set_visible(self.path, visible)
        if "position" in animation.tracks:
            keyed = animation.tracks["position"].times
        else:
            keyed = key_times(animation)
        marks = np.asarray(animation.pose(keyed))[:, :3, 3].reshape(-1, 3)
        self.path_keys.copy_from(pv.PolyData(marks))
        self.viewer.set_visible(self.path_keys, visible)

    def update_ghosts(self, animation, mesh, every: float, limit: int) -> None:
        """A ghost of the mesh every ``every`` seconds (at most ``limit``; none for 0)."""
        times = ghost_times(animation.duration, every, limit)
        if times.size == 0:
            self.ghosts.copy_from(pv.PolyData())
            self.viewer.set_visible(self.ghosts, False)
            return
        poses = np.asarray(animation.pose(times))
        count = mesh.vertices.shape[0]
        points = np.concatenate([mesh.transformed(p[:3, :3], p[:3, 3]) for p in poses])
        faces = np.concatenate([mesh.faces + k * count for k in range(times.size)])
        self.ghosts.copy_from(pv.PolyData.from_regular_faces(points, faces))
        self.viewer.set_visible(self.ghosts, True)

    def show_pose(self, pose: np.ndarray, mesh, follow: bool) -> None:
        """Pose the mesh (in place), move a following camera, render."""
        mesh.transformed(pose[:3, :3], pose[:3, 3], out=self.body_points)
        self.viewer.set_points(self.body, self.body_points)
        if follow:
            follow_camera(self.viewer.plotter.camera, pose[:3, 3], mesh.radius)
        self.viewer.plotter.renderer.reset_camera_clipping_range()
        self.viewer.render()

    def snapshot_beside(self, figure) -> bytes:
        """PNG bytes: the 3D view with ``figure`` to its right (the Studio's static picture)."""
        from PIL import Image

        scene_image = Image.fromarray(self.viewer.pixels())
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=figure.dpi)
        figure_image = Image.open(io.BytesIO(buffer.getvalue())).convert("RGB")
        height = max(scene_image.height, figure_image.height)
        both = Image.new("RGB", (scene_image.width + figure_image.width, height), "white")
        both.paste(scene_image, (0, 0))
        both.paste(figure_image, (scene_image.width, 0))
        out = io.BytesIO()
        both.save(out, format="png")
        return out.getvalue()
