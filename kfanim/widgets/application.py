"""Notebook 11 (the lesson's in-class coding): exercise checks, worked solutions, key presses.

The three tasks of the lesson, in Python:

1. a data structure that holds the originally loaded mesh: ``check_mesh_structure``;
2. a function that transforms its vertices for the render model: ``check_transform``, and
   ``keypress_explorer`` that calls it on every key press (arrows step through the key
   frames, letters nudge the rotation);
3. (bonus) a function that loads the transformation from a file: ``check_load_transform``.

Then two exercises beyond the slides (``application_keys.py``, importable from here): the key
handler ``on_key(event)`` itself, against a ``PracticeViewer`` that records what it did
(``check_key_handler``), and the in-between of two poses loaded from files, translation lerped
and rotation slerped (``check_pose_interpolation``).

Each check runs the student's own code on a few cases and says what is right and, for each
typical mistake, what is wrong and how to fix it. ``solution(name)`` shows (and runs) the
worked solution.
"""

from __future__ import annotations

import html
import inspect
import json
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

import ipywidgets as widgets
import numpy as np

from ._base import Explorer, guarded, in_scene_thread
from ._check import CheckResult, Solution, _call, _fmt, _name, register_solution, solution
from .application_keys import (
    PracticeViewer,
    _as_pair,
    check_key_handler,
    check_pose_interpolation,
    reference_pose,
    worked_key_handler,
)
from .player import FramePlayer

__all__ = [
    "CheckResult",
    "check_mesh_structure",
    "check_transform",
    "check_load_transform",
    "PracticeViewer",
    "check_key_handler",
    "check_pose_interpolation",
    "reference_pose",
    "worked_key_handler",
    "solution",
    "Solution",
    "keypress_explorer",
    "KeyPressExplorer",
    "KEY_BINDINGS",
]


# -- task 1: the data structure of the originally loaded mesh --------------------------------
def _field(obj, *names):
    for name in names:
        if isinstance(obj, Mapping) and name in obj:
            return name, obj[name]
        if not isinstance(obj, Mapping) and hasattr(obj, name):
            return name, getattr(obj, name)
    return None, None


def _check_arrays(result: CheckResult, obj, vertices, triangles, label: str) -> bool:
    """Shape, dtype and values of the stored arrays; True when all are right."""
    name_v, stored_v = _field(obj, "vertices")
    name_t, stored_t = _field(obj, "triangles", "faces")
    if name_v is None:
        result.fail(f"{label} has no 'vertices': store them as self.vertices (or a dict key)")
        return False
    if name_t is None:
        result.fail(f"{label} has no 'triangles': store them as self.triangles")
        return False
    good = True
    for field, stored, given, kind in (
        (name_v, stored_v, vertices, "float"),
        (name_t, stored_t, triangles, "int"),
    ):
        expected_shape = np.shape(given)
        if not isinstance(stored, np.ndarray):
            result.fail(
                f"{field} is a {type(stored).__name__}, not a numpy array: store "
                f"np.array({field}, dtype={kind}) so numpy can transform all rows at once"
            )
            good = False
            continue
        if stored.shape != expected_shape:
            result.fail(
                f"{field} has shape {stored.shape}; expected {expected_shape}: one row of 3 "
                f"numbers per {'vertex' if kind == 'float' else 'triangle'}"
            )
            good = False
            continue
        if kind == "float" and not np.issubdtype(stored.dtype, np.floating):
            result.fail(
                f"{field} has dtype {stored.dtype}; use dtype=float: a rotated vertex has "
                "coordinates that are not whole numbers"
            )
            good = False
        if kind == "int" and not np.issubdtype(stored.dtype, np.integer):
            result.fail(
                f"{field} has dtype {stored.dtype}; triangle corners are indices into the "
                "vertices: use dtype=int"
            )
            good = False
        if good and not np.array_equal(stored, np.asarray(given)):
            result.fail(f"{field} does not hold the values it was given")
            good = False
    return good


def _tetrahedron():
    vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]  # whole numbers, as lists
    triangles = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    return vertices, triangles


def check_mesh_structure(candidate) -> CheckResult:
    """Check task 1: a class (or function) ``OriginalMesh(vertices, triangles)``, or an object.

    For a class: builds it from a small tetrahedron given as Python lists of whole numbers and
    checks that it holds numpy arrays ``vertices`` (N, 3) float and ``triangles`` (M, 3) int,
    with the values given, as copies (changing the caller's array later must not change the
    original mesh). For an instance or a dict: checks its arrays (shape, dtype, indices).
    """
    result = CheckResult("Task 1, the originally loaded mesh")
    if inspect.isclass(candidate) or (callable(candidate) and not isinstance(candidate, Mapping)):
        return _check_mesh_class(result, candidate)
    name_v, vertices = _field(candidate, "vertices")
    name_t, triangles = _field(candidate, "triangles", "faces")
    if name_v is None or name_t is None:
        missing = "vertices" if name_v is None else "triangles"
        return result.fail(f"{type(candidate).__name__} has no {missing!r}")
    if _check_arrays(result, candidate, np.asarray(vertices), np.asarray(triangles), "it"):
        n = len(vertices)
        corners = np.asarray(triangles)
        if corners.size and (corners.min() < 0 or corners.max() >= n):
            result.fail(
                f"a triangle uses vertex {int(corners.max())}, but there are only {n} vertices "
                f"(indices 0 to {n - 1})"
            )
        else:
            result.ok(
                f"vertices {np.shape(vertices)} float and triangles {np.shape(triangles)} int, "
                "every index in range"
            )
    return result


def _check_mesh_class(result: CheckResult, make) -> CheckResult:
    vertices, triangles = _tetrahedron()
    label = f"{_name(make)}(vertices, triangles)"
    ran, built = _call(result, label, make, vertices, triangles)
    if not ran:
        return result
    if not _check_arrays(result, built, vertices, triangles, label):
        return result
    result.ok("vertices (4, 3) float and triangles (4, 3) int, from Python lists of whole numbers")
    given_v = np.array(vertices, dtype=float)
    given_t = np.array(triangles)
    ran, built = _call(
        result, f"{_name(make)}(vertex array, triangle array)", make, given_v, given_t
    )
    if not ran:
        return result
    stored = _field(built, "vertices")[1]
    given_v[0] = (9.0, 9.0, 9.0)
    if np.array_equal(np.asarray(stored)[0], given_v[0]):
        result.fail(
            "it keeps the caller's array itself, not a copy: changing that array later changes "
            "your original mesh too. np.array(vertices, dtype=float) copies (np.asarray does not)"
        )
        return result
    result.ok("it keeps its own copy: the caller's array can change, the original mesh does not")
    if getattr(stored, "flags", None) is not None and stored.flags.writeable:
        result.hint(
            "vertices.setflags(write=False) makes numpy refuse any change to the original "
            "vertices (they are read, never written)"
        )
    ran_bad = True
    try:
        make(vertices, [[0, 1, 7]])
    except Exception:  # noqa: BLE001 - any error is the right answer here
        ran_bad = False
    if ran_bad:
        result.hint(
            "a triangle with index 7 (only 4 vertices) was accepted: raising ValueError here "
            "makes a broken file fail when it is loaded, not later when it is drawn"
        )
    return result


# -- task 2: transform the original vertices --------------------------------------------------
def _rotation(angles, order="xyz") -> np.ndarray:
    from .. import rotations

    return rotations.fixed_angles(np.asarray(angles, dtype=float), order)


def _diagnose_transform(result: CheckResult, got, x, R, t) -> None:
    right = x @ R.T + t
    mistakes = (
        (
            x @ R + t,
            "you computed vertices @ R + t: with one vertex per row that is R^T x + t, "
            "the opposite rotation. R x for rows is vertices @ R.T",
        ),
        (x @ R.T, "the rotation is right, but the translation t is missing: add + t"),
        (
            x @ R,
            "two things: vertices @ R is the opposite rotation (use vertices @ R.T), "
            "and the translation t is missing",
        ),
        (
            (x + t) @ R.T,
            "you translated first and then rotated, R (x + t); the lesson's "
            "x -> R x + t rotates about the origin first, then moves by t",
        ),
        (x + t, "the translation is right, but the rotation is missing"),
        (x @ R.T - t, "you subtracted t; the transformation adds it: R x + t"),
        ((x - t) @ R.T, "you computed R (x - t); the lesson's transformation is R x + t"),
    )
    for candidate, message in mistakes:
        if np.allclose(got, candidate, atol=1e-9):
            result.fail(message)
            return
    worst = int(np.argmax(np.abs(got - right).max(axis=1)))
    result.fail(
        f"the result differs from R x + t: vertex {worst} {_fmt(x[worst])} should go to "
        f"{_fmt(right[worst])}; yours went to {_fmt(got[worst])}"
    )


def check_transform(fn: Callable) -> CheckResult:
    """Check task 2: ``fn(vertices, R, t)`` returns the new (N, 3) vertices ``R x + t``.

    Runs it on 6 random vertices (seeded), a rotation about all three axes and a translation,
    and reports: not done yet, an error, None returned, a transposed or wrongly shaped result,
    integer dtype, the original vertices changed in place, ``x R`` instead of ``R x``, the
    translation missing or applied before the rotation, or the first vertex that is off.
    """
    result = CheckResult(f"Task 2, {_name(fn)}(vertices, R, t)")
    rng = np.random.default_rng(2)
    x = rng.uniform(-1.0, 1.0, size=(6, 3))
    R = _rotation([0.4, -0.7, 1.1])
    t = np.array([0.5, -1.0, 2.0])
    given = x.copy()
    ran, got = _call(result, f"{_name(fn)}(vertices, R, t)", fn, given, R.copy(), t.copy())
    if not ran:
        return result
    if got is None:
        return result.fail("it returns None: return the new vertices, an (N, 3) array")
    changed = not np.array_equal(given, x)
    try:
        got = np.asarray(got)
    except Exception:  # noqa: BLE001
        return result.fail(f"it returns a {type(got).__name__}, not an array of vertices")
    if got.shape == (3, x.shape[0]):
        return result.fail(
            f"the result has shape {got.shape}, the transpose: return one row per vertex, "
            f"shape {x.shape} (compute vertices @ R.T + t, not R @ vertices.T)"
        )
    if got.shape != x.shape:
        return result.fail(f"the result has shape {got.shape}; expected {x.shape} (N, 3)")
    if not np.issubdtype(got.dtype, np.floating):
        return result.fail(f"the result has dtype {got.dtype}; expected float")
    if changed:
        result.fail(
            "it changed the original vertices in place: the original mesh must stay as loaded "
            "(every key press transforms it anew); compute a new array instead"
        )
        return result
    if not np.allclose(got, x @ R.T + t, atol=1e-9):
        _diagnose_transform(result, got, x, R, t)
        return result
    result.ok("R x + t for 6 random vertices (a rotation about x, y and z, then a translation)")
    result.ok("the original vertices are unchanged, and the result is a new (N, 3) array")
    ran, one = _call(result, f"{_name(fn)} on one vertex", fn, x[:1].copy(), np.eye(3), np.zeros(3))
    if ran and not np.allclose(np.asarray(one, dtype=float), x[:1]):
        result.fail("with R = I and t = 0 a vertex should stay where it is")
    elif ran:
        result.ok("R = I, t = 0 leaves a single vertex where it is")
    return result


# -- task 3 (bonus): load the transformation from a file --------------------------------------
TRANSFORM_FILE_EXAMPLE = {
    "rotation_deg": [10.0, 20.0, 30.0],
    "order": "xyz",
    "translation": [0.5, 0.0, -1.0],
}


def _write_json(folder: Path, name: str, data) -> str:
    path = folder / name
    path.write_text(json.dumps(data), encoding="utf-8")
    return str(path)


def _diagnose_rotation(result: CheckResult, R, data: dict, label: str) -> None:
    from .. import rotations

    degrees = np.asarray(data["rotation_deg"], dtype=float)
    order = data["order"]
    expected = _rotation(np.radians(degrees), order)
    mistakes = (
        (
            _rotation(degrees, order),
            "the angles went in as degrees: the file holds degrees, "
            "kfanim takes radians (np.radians(...) first)",
        ),
        (expected.T, "R is transposed (the inverse rotation)"),
        (
            _rotation(np.radians(degrees), order[::-1]),
            "the rotations are applied in the reverse order",
        ),
        (
            rotations.euler_angles(np.radians(degrees), order),
            "you used Euler angles (moving "
            "axes); the file means fixed angles: "
            "kf.fixed_angles(angles, order)",
        ),
        (
            _rotation(np.radians(degrees), "xyz"),
            f"the file's order {order!r} was ignored (read data['order'])",
        ),
        (np.eye(3), "R is the identity: the rotation from the file is missing"),
    )
    for candidate, message in mistakes:
        if np.allclose(R, candidate, atol=1e-9):
            result.fail(f"{label}: {message}")
            return
    result.fail(
        f"{label}: R differs from kf.fixed_angles(np.radians({degrees.tolist()}), {order!r})"
    )


def check_load_transform(fn: Callable) -> CheckResult:
    """Check the bonus task: ``fn(path)`` reads a JSON transformation and returns ``(R, t)``.

    The file: ``{"rotation_deg": [ax, ay, az], "order": "xyz", "translation": [x, y, z]}``,
    fixed angles in degrees (first about ``order[0]``). Two files with different orders are
    tried, and a file without "translation", which should raise an error.
    """
    result = CheckResult(f"Bonus, {_name(fn)}(path)")
    cases = (
        ("turn.json", TRANSFORM_FILE_EXAMPLE),
        (
            "other_order.json",
            {"rotation_deg": [-35.0, 50.0, 15.0], "order": "yzx", "translation": [0.0, 2.0, 0.25]},
        ),
    )
    with tempfile.TemporaryDirectory(prefix="kfanim-check-") as folder:
        folder = Path(folder)
        for name, data in cases:
            label = f"{_name(fn)}('{name}')"
            ran, got = _call(result, label, fn, _write_json(folder, name, data))
            if not ran:
                return result
            pair = _as_pair(result, got, label)
            if pair is None:
                return result
            R, t = pair
            expected = _rotation(np.radians(data["rotation_deg"]), data["order"])
            if not np.allclose(t, data["translation"], atol=1e-9):
                result.fail(f"{label}: t should be {_fmt(data['translation'])}; got {_fmt(t)}")
                return result
            if not np.allclose(R, expected, atol=1e-9):
                _diagnose_rotation(result, R, data, label)
                return result
            result.ok(
                f"{name}: R (fixed angles {data['rotation_deg']} deg, order "
                f"{data['order']!r}) and t are right"
            )
        broken = {k: v for k, v in TRANSFORM_FILE_EXAMPLE.items() if k != "translation"}
        path = _write_json(folder, "broken.json", broken)
        try:
            got = fn(path)
        except Exception as exc:  # noqa: BLE001
            result.ok(f"a file without 'translation' raises {type(exc).__name__}")
        else:
            result.fail(
                "a file without 'translation' should raise an error that names the missing "
                f"field; yours returned {type(got).__name__}"
            )
    return result


# -- worked solutions ------------------------------------------------------------------------
SOLUTIONS = {
    "mesh_structure": '''
class OriginalMesh:
    """The originally loaded mesh: vertices (N, 3) float, triangles (M, 3) int, both copies."""

    def __init__(self, vertices, triangles):
        self.vertices = np.array(vertices, dtype=float)  # std::vector<vec3>; np.array copies
        self.triangles = np.array(triangles, dtype=int)  # std::vector<ivec3>
        if self.vertices.ndim != 2 or self.vertices.shape[1] != 3:
            raise ValueError(f"vertices must have shape (N, 3); got {self.vertices.shape}")
        if self.triangles.ndim != 2 or self.triangles.shape[1] != 3:
            raise ValueError(f"triangles must have shape (M, 3); got {self.triangles.shape}")
        n = len(self.vertices)
        if self.triangles.size and not (0 <= self.triangles.min() and self.triangles.max() < n):
            raise ValueError(f"triangle indices must lie in 0 .. {n - 1}")
        self.vertices.setflags(write=False)  # the original is read, never written
        self.triangles.setflags(write=False)
''',
    "transform": '''
def transform_vertices(vertices, R, t):
    """x -> R x + t for every vertex (one per row); a new (N, 3) array, vertices unchanged."""
    vertices = np.asarray(vertices, dtype=float)
    return vertices @ np.asarray(R, dtype=float).T + np.asarray(t, dtype=float)
''',
    "load_transform": '''
def load_transform(path):
    """(R, t) from {"rotation_deg": [ax, ay, az], "order": "xyz", "translation": [x, y, z]}."""
    with open(path, encoding="utf-8") as file:
        data = json.load(file)
    for field in ("rotation_deg", "translation"):
        if field not in data:
            raise ValueError(f"{path}: the field {field!r} is missing")
    angles = np.radians(np.asarray(data["rotation_deg"], dtype=float))  # degrees -> radians
    t = np.asarray(data["translation"], dtype=float)
    if angles.shape != (3,) or t.shape != (3,):
        raise ValueError(f"{path}: rotation_deg and translation need 3 numbers each")
    R = kf.fixed_angles(angles, order=data.get("order", "xyz"))  # about fixed axes
    return R, t
''',
}


for _name_, _code_ in SOLUTIONS.items():
    register_solution(_name_, _code_)


# -- the key-press explorer -------------------------------------------------------------------
#: key -> (what it does, axis of the object to turn about or None, sign)
KEY_BINDINGS = {
    "ArrowRight": ("next key frame", None, +1),
    "ArrowLeft": ("previous key frame", None, -1),
    "d": ("yaw right", "y", -1),
    "a": ("yaw left", "y", +1),
    "w": ("pitch down", "x", +1),
    "s": ("pitch up", "x", -1),
    "e": ("roll right", "z", +1),
    "q": ("roll left", "z", -1),
    "r": ("reset the nudges", None, 0),
}


class KeyPressExplorer(FramePlayer, Explorer):
    """The lesson's task 2 live: on each key press, transform the original vertices and update
    the render model (``viewer.set_points``), then render.

    ``transform(vertices, R, t)`` is the student's function (or the worked solution): ``R`` is
    the animation's 3x3 at the current time times the accumulated nudges (turns about the
    object's own axes), ``t`` its position. ArrowRight / ArrowLeft step to the next / previous
    key frame; a/d yaw, w/s pitch, q/e roll by ``step_degrees``; r resets. ``on_key(event)``
    takes the ipyevents event dict, e.g. ``{"type": "keydown", "key": "ArrowRight"}``.

    Two views: the whole flight (the render model drawn ``OVERVIEW_SCALE`` times its size about
    its position, so it can be read at that distance) and a close-up that follows the object.
    Dragging turns either view, the wheel zooms, a double click puts the view back.
    """

    OVERVIEW_SCALE = 3.0

    def __init__(
        self, transform: Callable, mesh=None, animation=None, step_degrees=10.0, size=(640, 320)
    ) -> None:
        super().__init__()
        from .. import keyframes, scene
        from .. import mesh as meshes

        self.transform = transform
        self.original = _as_mesh(meshes.default_mesh() if mesh is None else mesh)
        self.animation = keyframes.default_animation() if animation is None else animation
        self.key_times = np.unique(
            np.concatenate([tr.times for tr in self.animation.tracks.values()])
        )
        self.step = np.radians(float(step_degrees))
        self.nudge = np.eye(3)
        self.time = 0.0
        self.last_action = ""
        self._syncing = False
        # The image backend: the picture is a DOM element that takes focus and key presses.
        # Two views: the whole flight shows the render model drawn OVERVIEW_SCALE times its size
        # about its own position (at true size a 1-unit airplane on a 6-unit path is a 20-pixel
        # speck); the close-up, which follows the object, shows the render model itself.
        self.viewer = scene.Viewer(size=size, shape=(1, 2), backend_name="image")
        self.viewer.subplot(0)
        self.render_model = scene.polydata(self.original)
        self.overview_model = self.viewer.add_mesh(self.original)
        times = np.linspace(0.0, max(self.animation.duration, 1e-9), 200)
        self.viewer.add_path(np.asarray(self.animation.pose(times))[:, :3, 3], width=2.0)
        self.viewer.add_title(f"the whole flight (airplane {self.OVERVIEW_SCALE:g}x)", font_size=9)
        self._frame_overview(times)
        self.viewer.subplot(1)
        self.viewer.add_mesh(self.render_model)
        self.axes = self.viewer.add_object_axes(length=0.6 * self.original.radius)
        self.viewer.add_title("close-up: the columns of R", font_size=9)
        # Where a double click puts the close-up camera back: the follow camera at the
        # object's current position, unzoomed (kept up to date by _follow).
        self._closeup_home = self.viewer.plotter.renderers[1].camera.copy()
        self._followed: np.ndarray | None = None
        self.viewer.subplot(0)
        self._build_widgets()
        self.update()
        self.show_info("Point at the picture, then press keys (see the table).")

    def _frame_overview(self, times: np.ndarray) -> None:
        """Fit the whole-flight camera tightly to what it shows: the airplane as drawn there
        (``OVERVIEW_SCALE`` times its size) at every one of ``times``, vertex by vertex (the
        posed bounding boxes of ``frame_motion`` leave a wide empty border around a path)."""
        from ..render import camera_for

        poses = np.asarray(self.animation.pose(times))
        drawn = self.original.vertices * self.OVERVIEW_SCALE
        points = np.einsum("fij,vj->fvi", poses[:, :3, :3], drawn) + poses[:, None, :3, 3]
        width, height = self.viewer.size
        position, focus = camera_for(points.reshape(-1, 3), aspect=width / 2 / height,
                                     margin=1.04)  # fmt: skip
        self.viewer.look_at(position=position, focus=focus, up=(0.0, 1.0, 0.0), all_views=False)

    def _follow(self, t: np.ndarray) -> None:
        """Keep the close-up camera on the object at ``t``: it moves along with the object, so
        a turn or a zoom of the close-up stays; its saved camera (double click) is the follow
        camera at ``t``, unzoomed."""
        from ..render import follow_camera

        view = self.viewer.plotter.renderers[1]
        camera = view.camera
        t = np.asarray(t, dtype=float)
        if self._followed is None:
            follow_camera(camera, t, self.original.radius)
        else:
            shift = t - self._followed
            camera.focal_point = tuple(np.asarray(camera.focal_point) + shift)
            camera.position = tuple(np.asarray(camera.position) + shift)
        self._followed = t.copy()
        follow_camera(self._closeup_home, t, self.original.radius)
        self.viewer.save_view(1, self._closeup_home)
        view.reset_camera_clipping_range()

    def _build_widgets(self) -> None:
        from ipyevents import Event

        fps = self.animation.fps
        last = max(1, int(round(self.animation.duration * fps)))
        self._build_player(last, "340px", interval=max(1, int(round(1000 / fps))))
        self.log = widgets.HTML(layout=widgets.Layout(min_height="1.5em"))
        rows = "".join(
            f"<tr><td><kbd>{html.escape(key)}</kbd></td><td>{html.escape(what)}</td></tr>"
            for key, (what, _, _) in KEY_BINDINGS.items()
        )
        legend = widgets.HTML(f"<table style='font-size:90%'>{rows}</table>")
        self.image = self.viewer.widget
        self.events = Event(
            source=self.image, watched_events=["keydown"], prevent_default_action=True
        )
        self.events.on_dom_event(self.on_key)
        picture = widgets.VBox([self.image, widgets.HBox([self.play, self.frame])])
        self.view = widgets.VBox([widgets.HBox([picture, legend]), self.log, self.status])
        self.view.add_class("kfanim-keypress")

    def _state_controls(self) -> dict:
        """The frame slider and the Play button show the state's time."""
        return {"frame": self.frame, "play": self.play}

    # -- the lesson's task 2: transform the original, update the render model --------------
    def matrix(self) -> tuple[np.ndarray, np.ndarray]:
        """``(R, t)`` now: the animation's 3x3 times the nudges, and the position."""
        pose = np.asarray(self.animation.pose(self.time))
        return pose[:3, :3] @ self.nudge, pose[:3, 3].copy()

    def update(self) -> None:
        R, t = self.matrix()
        points = self.transform(self.original.vertices, R, t)
        points = np.asarray(points, dtype=float)
        if points.shape != self.original.vertices.shape:
            raise ValueError(
                f"{_name(self.transform)} returned shape {points.shape}; the render model needs "
                f"{self.original.vertices.shape}"
            )
        self.viewer.set_points(self.render_model, points)
        self.viewer.set_points(self.overview_model, t + self.OVERVIEW_SCALE * (points - t))
        self.axes.update(R, t)
        self._follow(t)
        self.viewer.plotter.renderers[0].reset_camera_clipping_range()
        self.viewer.render()

    @in_scene_thread
    @guarded
    def show_frame(self) -> None:
        """Show the current time (the frame slider's callback, in the scene's thread)."""
        self.update()

    def press(self, key: str) -> str:
        """Do what ``key`` does (see ``KEY_BINDINGS``); returns the line shown in the log."""
        from .. import rotations

        if key not in KEY_BINDINGS:
            keys = ", ".join(KEY_BINDINGS)
            return f"{key!r} does nothing here (keys: {keys})"
        what, axis, sign = KEY_BINDINGS[key]
        if key in ("ArrowRight", "ArrowLeft"):
            if sign > 0:
                later = self.key_times[self.key_times > self.time + 1e-9]
                target = later[0] if later.size else self.key_times[-1]
            else:
                earlier = self.key_times[self.key_times < self.time - 1e-9]
                target = earlier[-1] if earlier.size else self.key_times[0]
            self._move_sliders(target)
            index = int(np.argmin(np.abs(self.key_times - self.time)))
            line = (
                f"{key}: {what}: key frame {index + 1} of {self.key_times.size} "
                f"at t = {self.time:.2f} s"
            )
        elif axis is None:
            self.nudge = np.eye(3)
            line = f"{key}: {what}"
        else:
            turn = {"x": rotations.rot_x, "y": rotations.rot_y, "z": rotations.rot_z}[axis]
            self.nudge = self.nudge @ turn(sign * self.step)
            degrees = np.degrees(self.step)
            line = f"{key}: {what}: {sign * degrees:+.0f} deg about the object's {axis} axis"
        self.update()
        return line

    @in_scene_thread
    @guarded
    def on_key(self, event: dict) -> None:
        """The ipyevents handler: ``event["key"]`` is the key pressed."""
        if event.get("type", "keydown") != "keydown":
            return
        self.last_action = self.press(str(event.get("key", "")))
        self.log.value = f"<code>{html.escape(self.last_action)}</code>"
        self.clear_message()

    def snapshot_png(self) -> bytes:
        return self.viewer.screenshot()

    def __repr__(self) -> str:
        return (
            f"<key-press explorer: {_name(self.transform)} on {self.original.vertices.shape[0]}"
            " vertices; run the notebook and press keys on the picture>"
        )


def _as_mesh(mesh):
    """A kfanim Mesh from a Mesh, or from the student's structure (vertices + triangles)."""
    from ..mesh import Mesh

    if isinstance(mesh, Mesh):
        return mesh
    name_v, vertices = _field(mesh, "vertices")
    _, triangles = _field(mesh, "triangles", "faces")
    if name_v is None or triangles is None:
        raise ValueError("mesh must be a kfanim Mesh or have 'vertices' and 'triangles'")
    return Mesh(vertices, triangles)


def keypress_explorer(
    transform: Callable | None = None, mesh=None, animation=None, step_degrees: float = 10.0
) -> KeyPressExplorer:
    """Bind ``transform(vertices, R, t)`` to key presses on a 3D view of ``mesh``.

    Until ``check_transform(transform)`` passes, the worked solution stands in (and the
    message line says so), so the explorer always works.
    """
    fallback = None
    if transform is None:
        transform = solution("transform").function
    elif not check_transform(transform).passed:
        fallback = _name(transform)
        transform = solution("transform").function
    explorer = KeyPressExplorer(
        transform, mesh=mesh, animation=animation, step_degrees=step_degrees
    )
    if fallback:
        explorer.show_info(
            f"{fallback} does not pass check_transform yet, so the worked solution moves the "
            "mesh meanwhile. Point at the picture and press keys."
        )
    return explorer
