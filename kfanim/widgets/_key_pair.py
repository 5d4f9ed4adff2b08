"""Explorers between two key orientations (lessons 07, 09, 10): pick the keys, move u.

``KeyPairExplorer`` holds the part they share: a "keys" dropdown of presets (the caller's own
keys first) and a u slider; choosing keys recomputes what depends on the keys alone
(``_set_keys()``: paths, plots), then ``update()``. ``KeyPathsExplorer`` adds, for keys given
as Euler angles, one sub-view per interpolation method with the two keys and the path of the
nose tip, computed by an orientation ``Track`` (:mod:`kfanim.keyframes`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from .. import rotations, scene
from ..keyframes import Track
from ..mesh import Mesh
from ._base import guarded, in_scene_thread
from ._scene_controls import dropdown, float_slider
from ._scene_frame import SAMPLES, SceneExplorer

__all__ = [
    "KeyPairExplorer",
    "KeyPathsExplorer",
    "euler_presets",
    "orientation_path",
    "orientation_track",
    "your_keys",
]

Keys = tuple[np.ndarray, np.ndarray]


def orientation_path(
    start: ArrayLike, end: ArrayLike, u: ArrayLike, method: str, order: str = "yxz"
) -> np.ndarray:
    """Matrices (..., 3, 3) between two key orientations (Euler angles of ``order``, radians).

    ``method`` is a ``Track`` orientation interpolation ("matrix-lerp", "matrix-lerp-reortho",
    "euler-lerp", "slerp"): the keys sit at times 0 and 1 of an orientation track.
    """
    return orientation_track(start, end, method, order).matrices(u)


def orientation_track(start: ArrayLike, end: ArrayLike, method: str, order: str = "yxz") -> Track:
    """The orientation ``Track`` with keys ``start`` at t = 0 and ``end`` at t = 1."""
    return Track(
        "orientation",
        [0.0, 1.0],
        np.stack([np.asarray(start, dtype=float), np.asarray(end, dtype=float)]),
        interpolation=method,
        kind="orientation",
        options={"order": order, "convention": "euler"},
    )


def _nose(mesh: Mesh) -> np.ndarray:
    """The front-most point on the mesh's +z axis (the bundled airplane's nose)."""
    return np.array([0.0, 0.0, float(mesh.bounds[1, 2])])


def euler_presets() -> dict[str, Keys]:
    """Key pairs (Euler angles yxz) that show what goes wrong when angles are lerped."""
    pairs = {
        "flip: keys 10\u00b0 apart, angles far apart": ([0.0, 10.0, 0.0], [180.0, 160.0, 180.0]),
        "near lock: pitch 75\u00b0, yaw and roll opposite": (
            [-80.0, 75.0, 80.0],
            [80.0, 75.0, -80.0],
        ),
        "through lock: pitch 45\u00b0 \u2192 135\u00b0": ([0.0, 45.0, 0.0], [90.0, 135.0, 90.0]),
        "plain: a small turn": ([0.0, 10.0, 0.0], [60.0, 40.0, 30.0]),
    }
    return {name: (np.radians(a), np.radians(b)) for name, (a, b) in pairs.items()}


def your_keys(start, end, missing: np.ndarray, as_key: Callable) -> Keys | None:
    """The caller's own keys (``missing`` stands for the one not given), or None if neither."""
    if start is None and end is None:
        return None
    return (
        missing if start is None else as_key(start),
        missing if end is None else as_key(end),
    )


class KeyPairExplorer(SceneExplorer):
    """A scene explorer between two keys chosen from presets, at a parameter u in [0, 1]."""

    def _key_controls(self, presets, yours: Keys | None, label: str, u: float, width: str):
        """The "keys" dropdown (``yours`` first, as "your keys") and the u slider."""
        self.presets = dict(presets)
        if yours is not None:
            self.presets = {"your keys": yours, **self.presets}
        names = list(self.presets)
        self.controls["keys"] = dropdown(label, names, names[0], width=width)
        self.controls["u"] = float_slider("u", u, 0.0, 1.0, width=width)
        self._watch("u")
        self.controls["keys"].observe(self._on_keys, names="value")

    @property
    def keys(self) -> Keys:
        return self.presets[self.controls["keys"].value]

    @guarded
    def _on_keys(self, change) -> None:
        self._keys_changed()

    @in_scene_thread
    @guarded
    def _keys_changed(self) -> None:
        self._set_keys()
        self.update()

    def _set_keys(self) -> None:  # pragma: no cover - every explorer overrides it
        raise NotImplementedError


def _as_angles(key: ArrayLike) -> np.ndarray:
    return np.asarray(key, dtype=float)


class KeyPathsExplorer(KeyPairExplorer):
    """Shared by the two interpolation explorers: two keys (Euler angles), a u slider, one
    sub-view per method with the two keys as ghosts and the path of the nose tip."""

    METHODS: tuple[tuple[str, str], ...] = ()
    GHOSTS = True

    def __init__(self, start, end, order, u, mesh, size, presets) -> None:
        super().__init__(mesh, size, shape=(1, len(self.METHODS)), multi_samples=0)
        rotations.check_order(order)
        self.order = order
        yours = your_keys(start, end, np.zeros(3), _as_angles)
        self._key_controls(presets, yours, "keys", u, "380px")
        self.nose = _nose(self.mesh)
        self.paths, self.markers = {}, {}
        for index, (label, method) in enumerate(self.METHODS):
            self._add_panel(index, label, method)
        self.viewer.look_at(position=(1.5, 1.0, 1.8))
        self.viewer.link_views()

    def _add_panel(self, index: int, label: str, method: str) -> None:
        """Sub-view ``index``: axes, the key ghosts, the mesh, the nose path and its markers."""
        v = self.viewer
        v.subplot(index)
        v.add_title(label.replace("re-orthonormalize", "re-ortho"))
        scene.WorldAxes(v, length=0.8, labels=False)
        if self.GHOSTS:
            for key in ("start", "end"):
                self._add_mesh(
                    f"{method}:{key}", smooth=False, color=scene.COLORS["ghost"], opacity=0.18
                )
        self._add_mesh(method)
        self.paths[method] = v.add_path(np.zeros((SAMPLES, 3)))
        self.markers[method] = v.add_marker(self.nose, radius=0.035)
        for key, color in (("start", "#2e7d32"), ("end", "#c62828")):
            self.markers[f"{method}:{key}"] = v.add_marker(self.nose, 0.022, color)

    def path(self, method: str, u: ArrayLike) -> np.ndarray:
        """The interpolated matrices of ``method`` at ``u`` (core: an orientation Track)."""
        return self.tracks[method].matrices(u)

    def _set_keys(self) -> None:
        u = np.linspace(0.0, 1.0, SAMPLES)
        start, end = self.keys
        self.tracks = {m: orientation_track(start, end, m, self.order) for _, m in self.METHODS}
        key_matrices = rotations.euler_angles(np.stack([start, end]), self.order)
        for _, method in self.METHODS:
            if self.GHOSTS:
                self._place(f"{method}:start", key_matrices[0])
                self._place(f"{method}:end", key_matrices[1])
            path = self.path(method, u) @ self.nose
            self.viewer.set_points(self.paths[method], path)
            for key, point in (("start", path[0]), ("end", path[-1])):
                marker = self.markers[f"{method}:{key}"]
                self.viewer.set_pose(marker, None, point - self.nose)

    def _update_poses(self) -> float:
        u = float(self.controls["u"].value)
        for _, method in self.METHODS:
            matrix = self.path(method, u)
            self._place(method, matrix)
            self.viewer.set_pose(self.markers[method], None, matrix @ self.nose - self.nose)
        return u
