"""Key-framed animation: tracks of avars, an ``Animation`` of named tracks, and its JSON file.

A ``Track`` holds one avar over time: key times (seconds from the start, >= 0, strictly
increasing), one key value per time, and the interpolation between the keys.

- ``kind="vector"``: values of shape (n,) or (n, d); interpolated by a curve of
  ``kfanim.curves`` ("linear", "hermite", "catmull-rom", "kochanek-bartels", "polynomial",
  "bezier", "bspline"). Bezier and B-spline tracks map the track's time range linearly to
  ``u = (t - t_0) / (t_n - t_0)`` in [0, 1] and use the keys as *control points*: they start at
  the first and end at the last key but only approximate the keys in between (and the inner key
  times do not matter to them).
- ``kind="orientation"``: values of shape (n, 3), angles in radians, turned into rotation
  matrices by ``kfanim.rotations`` (``options["convention"]`` "fixed" or "euler",
  ``options["order"]`` e.g. "xyz"); interpolated piecewise between successive keys by
  "matrix-lerp" ``(1 - u) R_i + u R_{i+1}``, "matrix-lerp-reortho" (the same, then
  re-orthonormalized), "euler-lerp" (lerp the angles, then build the matrix) or "slerp" (on
  unit quaternions, along the shorter arc), with the local parameter
  ``u = (t - t_i) / (t_{i+1} - t_i)``.

Outside its keys a track holds its first and last value (clamp): before ``t_0`` it is the first
key, after ``t_n`` the last; a track with one key is constant.

An ``Animation``'s pose at time t is the 4x4 matrix ``[[R(t) @ diag(s(t)), p(t)], [0, 0, 0, 1]]``
from its tracks "position" p (3 values), "orientation" R and "scale" s (1 value: uniform, or 3:
per object axis, applied in the object frame before the rotation). A missing track means p = 0,
R = I, s = 1. Every other track is an extra avar, read with ``avars(t)``.

The JSON file (``save_animation``, ``load_animation``) is described in the README's "Animation
file format". Tracks, animations and files are validated whole when they are made, including the
curves and poses they imply: limits a lesson never reaches (``MAX_KEY_TIME``, ``MAX_KEYS``, ...,
listed there) are checked before the work they would cost, and a track whose curve could leave
the float range is refused; so evaluating a valid track gives finite numbers.
"""

from __future__ import annotations

import copy
import functools
import itertools
import json
import math
import os
import stat
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from . import curves, rotations
from ._validate import as_float_array, check_finite, readonly

__all__ = [
    "KeyframeError",
    "Track",
    "Animation",
    "Samples",
    "save_animation",
    "dumps_animation",
    "load_animation",
    "loads_animation",
    "default_animation",
]

FORMAT = "kfanim-animation"
VERSION = 1
UNITS = {"time": "s", "angle": "rad", "length": "m"}
DEFAULT_MAX_BYTES = 5 * 1024 * 1024

# Limits that a lesson never reaches; beyond them a track, an animation or a file is refused
# (KeyframeError), checked before the work they would cost. The README's format section lists them.
#: Key times are seconds in [0, MAX_KEY_TIME] (one day).
MAX_KEY_TIME = 86_400.0
#: Frames per second are in [MIN_FPS, MAX_FPS].
MIN_FPS = 0.001
MAX_FPS = 10_000.0
#: ``frame_times`` and ``sample`` give at most MAX_FRAMES frames ...
MAX_FRAMES = 1_000_000
#: ... and ``sample`` at most this many numbers: frames x (16 pose entries + all track values).
MAX_SAMPLE_NUMBERS = 10_000_000
MAX_TRACKS = 100
MAX_KEYS = 10_000
#: Numbers per key value (d).
MAX_VALUES_PER_KEY = 64
#: The interpolations whose cost grows faster than the number of keys have tighter limits.
MAX_POLYNOMIAL_TRACK_KEYS = 64
MAX_BEZIER_TRACK_KEYS = 64
MAX_BSPLINE_TRACK_DEGREE = 15
#: Characters of a track's or the animation's name.
MAX_NAME_LENGTH = 256
#: Key values, and every value a track's curve can take, stay within +-MAX_MAGNITUDE, so that
#: sums and differences of them (tangents, poses) cannot overflow.
MAX_MAGNITUDE = 1e300
#: A key closer than this (seconds) to an existing key replaces it in ``Track.with_key``.
KEY_TIME_TOLERANCE = 1e-9

VECTOR_INTERPOLATIONS = (
    "linear",
    "hermite",
    "catmull-rom",
    "kochanek-bartels",
    "polynomial",
    "bezier",
    "bspline",
)
ORIENTATION_INTERPOLATIONS = ("matrix-lerp", "matrix-lerp-reortho", "euler-lerp", "slerp")
KINDS = ("vector", "orientation")
POSE_TRACKS = ("position", "orientation", "scale")
ROTATION_ORDERS = rotations.AXIS_ORDERS  # the 6 Tait-Bryan orders, then the 6 proper Euler
CONVENTIONS = ("fixed", "euler")
REORTHONORMALIZE_METHODS = ("cross", "svd")

_DEFAULT_INTERPOLATION = {"vector": "catmull-rom", "orientation": "slerp"}
_ORIENTATION_OPTIONS = ("order", "convention")
_OPTION_KEYS = {
    "linear": (),
    "hermite": ("tangents",),
    "catmull-rom": (),
    "kochanek-bartels": ("tension", "continuity", "bias"),
    "polynomial": (),
    "bezier": (),
    "bspline": ("degree",),
    "matrix-lerp": _ORIENTATION_OPTIONS,
    "matrix-lerp-reortho": (*_ORIENTATION_OPTIONS, "method"),
    "euler-lerp": _ORIENTATION_OPTIONS,
    "slerp": _ORIENTATION_OPTIONS,
}
_TOP_FIELDS = ("format", "version", "name", "fps", "units", "tracks")
_TOP_REQUIRED = ("format", "version", "tracks")
_TRACK_FIELDS = ("name", "kind", "interpolation", "options", "times", "values")
_TRACK_REQUIRED = ("name", "times", "values")
_DATA = Path(__file__).parent / "data"


class KeyframeError(ValueError):
    """A bad track, animation or animation file.

    The message names where (the file or the track), the field (``tracks[1].times[3]``) and
    what is wrong; ``source`` and ``field`` hold the first two for programs.
    """

    def __init__(self, message: str, source: str | None = None, field: str | None = None):
        super().__init__(message)
        self.source = source
        self.field = field


# --------------------------------------------------------------------------------------------
# where a value comes from (for messages)
# --------------------------------------------------------------------------------------------
class _Where:
    """The place of a value in messages: a source (file or track) and a field-path prefix."""

    def __init__(self, source: str, prefix: str = ""):
        self.source = source
        self.prefix = prefix

    def field(self, name: str) -> str:
        return self.prefix + name

    def error(self, field: str | None, problem: str) -> KeyframeError:
        full = self.prefix + field if field is not None else self.prefix.rstrip(".")
        text = f"{self.source}: {full} {problem}" if full else f"{self.source}: {problem}"
        return KeyframeError(text, source=self.source, field=full or None)


def _num(x) -> str:
    return repr(float(x))


def _show(x, limit: int = 60) -> str:
    """``repr(x)`` cut to ``limit`` characters; a huge integer by its number of digits."""
    if isinstance(x, int) and not isinstance(x, bool) and x.bit_length() > 200:
        if x.bit_length() < 14_000:  # within str()'s limit of 4300 digits
            return f"an integer of {len(str(abs(x)))} digits"
        return f"an integer of about {int(x.bit_length() * math.log10(2)) + 1} digits"
    try:
        text = repr(x)
    except ValueError:  # an object whose repr refuses (e.g. an integer beyond str's limit)
        text = f"a {type(x).__name__}"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _describe(x) -> str:
    """A JSON-ish name of a value's type, for messages."""
    if x is None:
        return "null"
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, str):
        return f"the text {_show(x[:40])}"
    if isinstance(x, Mapping):
        return "an object"
    if isinstance(x, list | tuple):
        return f"a list of {len(x)}"
    if isinstance(x, _NonFinite):
        return x.text
    return f"{type(x).__name__} {_show(x, 40)}"


_REAL_TYPES = (int, float, np.integer, np.floating)


def _real(value, where: _Where, field: str) -> float:
    """One number of the file or an option: a real number (never true/false), finite and within
    the float range (a JSON integer literal of 400 digits is not)."""
    if isinstance(value, _NonFinite):
        raise where.error(field, f"= {value.text}; numbers must be finite (no NaN or Infinity)")
    if isinstance(value, bool | np.bool_) or not isinstance(value, _REAL_TYPES):
        raise where.error(field, f"must be a number; got {_describe(value)}")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        shown = _show(value) if isinstance(value, int) else _num(number)
        raise where.error(field, f"= {shown} is not a finite number")
    return number


def _holds_bool(items, depth: int = 0) -> bool:
    """Whether a (nested) list holds True/False, which numpy would quietly turn into 1/0."""
    for x in items:
        if isinstance(x, bool | np.bool_):
            return True
        if isinstance(x, list | tuple) and depth < 3 and _holds_bool(x, depth + 1):
            return True
    return False


def _as_array(value, where: _Where, field: str) -> np.ndarray:
    if isinstance(value, list | tuple) and _holds_bool(value):
        raise where.error(field, f"must be real numbers, not True/False; got {_show(value)}")
    try:
        with np.errstate(all="ignore"):
            return as_float_array(field, value)
    except ValueError as exc:  # "<field> must be ...; got ...": say it for this track
        raise where.error(field, str(exc).removeprefix(f"{field} ")) from None
    except (OverflowError, TypeError):
        raise where.error(
            field, f"must be numbers within the float range; got {_show(value)}"
        ) from None


def _check_text(value, where: _Where, field: str, nonempty: bool) -> str:
    """A name: text (non-empty if asked), at most MAX_NAME_LENGTH characters, and text that
    UTF-8 can hold (no lone surrogates such as the JSON escape "\\ud800"), so it can be saved."""
    what = "a non-empty text" if nonempty else "a text"
    if not isinstance(value, str) or (nonempty and not value.strip()):
        raise where.error(field, f"must be {what}; got {_describe(value)}")
    if len(value) > MAX_NAME_LENGTH:
        raise where.error(
            field, f"has {len(value):,} characters; at most MAX_NAME_LENGTH = {MAX_NAME_LENGTH}"
        )
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise where.error(
            field,
            f"= {_show(value)} holds a lone surrogate {value[exc.start]!r} at position "
            f"{exc.start}; names must be text that UTF-8 can hold",
        ) from None
    return value


def _first_nonfinite(array: np.ndarray) -> tuple[int, ...] | None:
    bad = ~np.isfinite(array)
    if not bad.any():
        return None
    return tuple(int(i) for i in np.argwhere(bad)[0])


def _index_text(index: tuple[int, ...]) -> str:
    return "".join(f"[{i}]" for i in index)


# --------------------------------------------------------------------------------------------
# checks of a track's parts
# --------------------------------------------------------------------------------------------
def _check_name(name, where: _Where) -> str:
    return _check_text(name, where, "name", nonempty=True)


def _check_kind(kind, name: str, where: _Where) -> str:
    if kind is None:
        return "orientation" if name == "orientation" else "vector"
    if not isinstance(kind, str) or kind not in KINDS:
        raise where.error(
            "kind", f"= {_show(kind)} is not a track kind; use 'vector' or 'orientation'"
        )
    return kind


def _check_interpolation(interpolation, kind: str, where: _Where) -> str:
    if interpolation is None:
        return _DEFAULT_INTERPOLATION[kind]
    allowed = Track.INTERPOLATIONS[kind]
    if not isinstance(interpolation, str) or interpolation not in allowed:
        names = ", ".join(repr(a) for a in allowed)
        raise where.error(
            "interpolation",
            f"= {_show(interpolation)} is not known for {'an' if kind == 'orientation' else 'a'} "
            f"{kind} track; use one of {names}",
        )
    return interpolation


def _max_keys(interpolation: str | None) -> tuple[int, str]:
    if interpolation == "polynomial":
        return MAX_POLYNOMIAL_TRACK_KEYS, "MAX_POLYNOMIAL_TRACK_KEYS"
    if interpolation == "bezier":
        return MAX_BEZIER_TRACK_KEYS, "MAX_BEZIER_TRACK_KEYS"
    return MAX_KEYS, "MAX_KEYS"


def _check_key_count(count: int, interpolation: str | None, where: _Where) -> None:
    """At most MAX_KEYS keys, fewer for the interpolations whose cost grows faster than n."""
    limit, name = _max_keys(interpolation)
    if count > limit:
        kind = f"a {interpolation!r} track" if interpolation is not None else "a track"
        raise where.error("times", f"has {count:,} keys; {kind} has at most {name} = {limit:,}")


def _check_width(width: int, where: _Where) -> None:
    if width > MAX_VALUES_PER_KEY:
        raise where.error(
            "values[0]",
            f"has {width:,} numbers; a key value has at most MAX_VALUES_PER_KEY = "
            f"{MAX_VALUES_PER_KEY}",
        )


def _check_key_times(times, where: _Where) -> np.ndarray:
    t = _as_array(times, where, "times")
    if t.ndim != 1:
        raise where.error("times", f"must be a flat list of key times; got shape {t.shape}")
    if t.size == 0:
        raise where.error("times", "is empty; a track needs at least one key")
    bad = _first_nonfinite(t)
    if bad is not None:
        raise where.error(f"times[{bad[0]}]", f"= {_num(t[bad])} is not a finite number")
    if (t < 0).any():
        i = int(np.argmax(t < 0))
        raise where.error(
            f"times[{i}]",
            f"= {_num(t[i])} is negative; key times are seconds from the start (>= 0)",
        )
    if (t > MAX_KEY_TIME).any():
        i = int(np.argmax(t > MAX_KEY_TIME))
        raise where.error(
            f"times[{i}]",
            f"= {_num(t[i])} is too late; key times are at most MAX_KEY_TIME = "
            f"{MAX_KEY_TIME:g} s (one day)",
        )
    steps = np.diff(t)
    if (steps < KEY_TIME_TOLERANCE).any():
        i = int(np.argmax(steps < KEY_TIME_TOLERANCE)) + 1
        before = f"{where.field(f'times[{i - 1}]')} = {_num(t[i - 1])}"
        if steps[i - 1] <= 0:
            problem = f"is not > {before}; key times must be strictly increasing"
        else:
            problem = f"is less than {KEY_TIME_TOLERANCE:g} s after {before}; keys that close "
            problem += "are one key"
        raise where.error(f"times[{i}]", f"= {_num(t[i])} {problem}")
    return t


def _check_key_values(values, count: int, kind: str, where: _Where) -> np.ndarray:
    v = _as_array(values, where, "values")
    flat = v.ndim == 1
    if v.ndim not in (1, 2):
        raise where.error(
            "values", f"must hold one number or one list of numbers per key; got shape {v.shape}"
        )
    if v.shape[0] != count:
        raise where.error(
            "values",
            f"has {v.shape[0]} keys; it needs one per key time ({count}, as in "
            f"{where.field('times')})",
        )
    v = v[:, None] if flat else v
    if v.shape[1] == 0:
        raise where.error("values[0]", "is empty; a key value needs at least one number")
    _check_width(v.shape[1], where)
    if kind == "orientation" and v.shape[1] != 3:
        raise where.error(
            "values[0]",
            f"has {v.shape[1]} numbers; an orientation key needs 3 angles (radians)",
        )
    bad = _first_nonfinite(v)
    if bad is not None:
        index = bad[:1] if flat else bad
        raise where.error(f"values{_index_text(index)}", f"= {_num(v[bad])} is not finite")
    return v


def _option_number(options: Mapping, key: str, where: _Where, default: float) -> float:
    return _real(options.get(key, default), where, f"options.{key}")


def _option_choice(options: Mapping, key: str, where: _Where, default: str, choices) -> str:
    value = options.get(key, default)
    if not isinstance(value, str) or value not in choices:
        names = ", ".join(repr(c) for c in choices)
        raise where.error(f"options.{key}", f"= {_show(value)} is not allowed; use one of {names}")
    return value


def _check_tangents(value, values: np.ndarray, where: _Where) -> list:
    tangents = _as_array(value, where, "options.tangents")
    if tangents.ndim == 1 and values.shape[1] == 1:
        tangents = tangents[:, None]
    if tangents.shape != values.shape:
        raise where.error(
            "options.tangents",
            f"has shape {tangents.shape}; it needs one tangent (dP/dt) per key, shaped like the "
            f"values {values.shape}",
        )
    bad = _first_nonfinite(tangents)
    if bad is not None:
        raise where.error(
            f"options.tangents{_index_text(bad)}", f"= {_num(tangents[bad])} is not finite"
        )
    big = np.abs(tangents) > MAX_MAGNITUDE
    if big.any():
        index = tuple(int(i) for i in np.argwhere(big)[0])
        raise where.error(
            f"options.tangents{_index_text(index)}",
            f"= {_num(tangents[index])} is too large; tangents are at most "
            f"MAX_MAGNITUDE = {MAX_MAGNITUDE:g} in size",
        )
    return tangents.tolist()


def _check_degree(value, count: int, where: _Where) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise where.error("options.degree", f"must be an integer >= 1; got {_describe(value)}")
    if value > MAX_BSPLINE_TRACK_DEGREE:
        raise where.error(
            "options.degree",
            f"= {_show(value)} is too high; "
            f"at most MAX_BSPLINE_TRACK_DEGREE = {MAX_BSPLINE_TRACK_DEGREE}",
        )
    if count > 1 and value >= count:
        raise where.error(
            "options.degree",
            f"= {int(value)} needs at least {int(value) + 1} keys; the track has {count}",
        )
    return int(value)


def _check_options(options, interpolation: str, kind: str, values: np.ndarray, where: _Where):
    """Options as plain JSON values, with the defaults filled in (tangents and degree aside)."""
    if options is None:
        options = {}
    if not isinstance(options, Mapping):
        raise where.error("options", f"must be an object (a dict); got {_describe(options)}")
    allowed = _OPTION_KEYS[interpolation]
    for key in options:
        if key not in allowed:
            takes = ", ".join(allowed) if allowed else "no options"
            raise where.error(
                "options", f"has an unknown key {_show(key)}; {interpolation!r} takes {takes}"
            )
        if options[key] is None:  # one rule for every optional field: null is never a value
            raise where.error(f"options.{key}", "is null; leave the option out to get its default")
    result: dict[str, Any] = {}
    if kind == "orientation":
        result["order"] = _option_choice(options, "order", where, "xyz", ROTATION_ORDERS)
        result["convention"] = _option_choice(options, "convention", where, "fixed", CONVENTIONS)
        if interpolation == "matrix-lerp-reortho":
            result["method"] = _option_choice(
                options, "method", where, "cross", REORTHONORMALIZE_METHODS
            )
    elif interpolation == "kochanek-bartels":
        for key in ("tension", "continuity", "bias"):
            result[key] = _option_number(options, key, where, 0.0)
    elif interpolation == "hermite" and "tangents" in options:
        result["tangents"] = _check_tangents(options["tangents"], values, where)
    elif interpolation == "bspline" and "degree" in options:
        result["degree"] = _check_degree(options["degree"], values.shape[0], where)
    return result


# --------------------------------------------------------------------------------------------
# evaluation of the two kinds of track
# --------------------------------------------------------------------------------------------
def _vector_curve(interpolation: str, times: np.ndarray, values: np.ndarray, options: dict):
    """The kfanim.curves curve of a vector track (None for a track with one key)."""
    n = times.size
    if n == 1:
        return None
    if interpolation == "linear":
        return curves.Linear(times, values)
    if interpolation == "hermite":
        tangents = options.get("tangents")
        if tangents is None:
            tangents = curves.catmull_rom_tangents(times, values)
        return curves.Hermite(times, values, tangents)
    if interpolation == "catmull-rom":
        return curves.CatmullRom(times, values)
    if interpolation == "kochanek-bartels":
        return curves.KochanekBartels(times, values, **options)
    if interpolation == "polynomial":
        return curves.Polynomial(times, values)
    if interpolation == "bezier":
        return curves.Bezier(values)
    return curves.BSpline(values, degree=options.get("degree", min(3, n - 1)))


def _key_matrices(angles: np.ndarray, options: dict) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of angle triples, by the track's convention and order."""
    if options["convention"] == "fixed":
        return rotations.fixed_angles(angles, order=options["order"])
    return rotations.euler_angles(angles, order=options["order"])


class _Orientation:
    """The piecewise interpolation of an orientation track's key rotations."""

    def __init__(self, times: np.ndarray, angles: np.ndarray, interpolation: str, options: dict):
        self.interpolation = interpolation
        self.options = options
        self.keys = _key_matrices(angles, options)
        self.first_angles = angles[0]
        # the lerped key angles: the euler-lerp angles, and the segments (index, u) of t
        self.angle_curve = curves.Linear(times, angles) if times.size > 1 else None
        if interpolation == "slerp":
            self.quaternions = rotations.quat_from_matrix(self.keys)

    def matrices(self, t: np.ndarray) -> np.ndarray:
        """(m, 3, 3) for a flat t (m,)."""
        if self.angle_curve is None:
            return np.broadcast_to(self.keys[0], (t.size, 3, 3)).copy()
        if self.interpolation == "euler-lerp":
            return _key_matrices(self.angle_curve(t), self.options)
        index, u = self.angle_curve.segment(t)
        if self.interpolation == "slerp":  # rotations.slerp takes the shorter arc
            q = self.quaternions
            return rotations.quat_to_matrix(rotations.slerp(q[index], q[index + 1], u))
        lerped = rotations.matrix_lerp(self.keys[index], self.keys[index + 1], u)
        if self.interpolation == "matrix-lerp-reortho":
            return rotations.reorthonormalize(lerped, method=self.options["method"])
        return lerped

    def angles(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Angles (m, 3) and matrices (m, 3, 3) for a flat t (m,).

        "euler-lerp": the lerped angles. Otherwise the angles of the interpolated matrix (for a
        plain "matrix-lerp", which is no rotation, of the quaternion ``quat_from_matrix`` fits
        to it), taking of the equivalent angle triples the one nearest to the lerped key angles:
        so they run continuously and equal the key angles at the keys.
        """
        matrices = self.matrices(t)
        if self.angle_curve is None:
            return np.broadcast_to(self.first_angles, (t.size, 3)).copy(), matrices
        reference = self.angle_curve(t)
        if self.interpolation == "euler-lerp":
            return reference, matrices
        order, kind = self.options["order"], self.options["convention"]
        lerp = self.interpolation == "matrix-lerp"  # no rotation: the angles of its fit
        angles, _ = rotations.angles_from_matrix(
            matrices, order, kind, return_locked=True, _any_matrix=lerp
        )
        return _nearest_equivalent(angles, reference, order), matrices


# --------------------------------------------------------------------------------------------
# what a track builds must be finite: checked when it is made
# --------------------------------------------------------------------------------------------
_LOCAL = ("linear", "hermite", "catmull-rom", "kochanek-bartels")


def _check_built(track: Track, where: _Where) -> None:
    """Refuse a track whose curve can leave +-MAX_MAGNITUDE or is not finite where probed.

    Linear, Bezier, B-spline and orientation tracks stay within their key values (convex
    combinations); a cubic Hermite segment within ``max|P_i|, |P_i+1| + dt/4 (|m_i| + |m_i+1|)``
    (|H0|, |H1| <= 1, |H2|, |H3| <= 4/27); a polynomial within ``sum_j |P_j| prod_k T/|t_j - t_k|``
    (the Lagrange basis on [t_0, t_n], T = t_n - t_0). Then the track is evaluated at its keys
    and between them (a polynomial also just after each key), which catches what rounding inside
    a curve does; the evaluations of a track check their results again (``_finite``).
    """
    values, curve, times = track._values, track._curve, track._times
    with np.errstate(all="ignore"):
        if curve is not None and track._interpolation in _LOCAL:  # tangents first: the cause
            _check_segments(track, where)
    big = np.abs(values) > MAX_MAGNITUDE
    if big.any():
        i, j = (int(k) for k in np.argwhere(big)[0])
        index = f"[{i}]" if track.dimension == 1 else f"[{i}][{j}]"
        raise where.error(
            f"values{index}",
            f"= {_num(values[i, j])} is too large; key values are at most MAX_MAGNITUDE = "
            f"{MAX_MAGNITUDE:g} in size",
        )
    with np.errstate(all="ignore"):
        if curve is not None and track._interpolation == "polynomial":
            _check_polynomial(times, values, where)
        middles = (times[:-1] + times[1:]) / 2
        if track._kind == "orientation":  # rotations of key angles: the lerp between them
            probe = middles if times.size > 1 else times
        elif track._interpolation == "polynomial":  # barycentric: also just after each key
            probe = np.concatenate([times, np.nextafter(times[:-1], np.inf), middles])
        else:
            probe = np.concatenate([times, middles])
        try:
            if track._kind == "vector":
                result = np.abs(track._values_at(probe))
            else:
                angles, matrices = track._orientation.angles(probe)
                result = np.abs(np.hstack([angles, matrices.reshape(probe.size, 9)]))
        except KeyframeError:  # the guard of _values_at: a value beyond the float range
            result = np.full((probe.size, 1), np.inf)
        except (ValueError, ArithmeticError) as exc:
            raise where.error(
                "values",
                f"cannot be interpolated by {track._interpolation!r}: {exc or type(exc).__name__}",
            ) from None
    over = ~(result.reshape(probe.size, -1) <= MAX_MAGNITUDE).all(axis=1)  # NaN too
    if over.any():
        at = float(probe[int(np.argmax(over))])
        raise where.error(
            "values",
            f"are too large for these key times: the {track._interpolation!r} curve through them "
            f"is not finite (or beyond {MAX_MAGNITUDE:g}) at t = {at!r}",
        )


def _check_segments(track: Track, where: _Where) -> None:
    """The tangents of a cubic (or linear) track are finite and its segments stay bounded."""
    curve, n = track._curve, len(track)
    outgoing = getattr(curve, "outgoing_tangents", None)
    incoming = getattr(curve, "incoming_tangents", None)
    if outgoing is None or incoming is None:
        return
    outgoing = np.asarray(outgoing, dtype=float).reshape(n, -1)
    incoming = np.asarray(incoming, dtype=float).reshape(n, -1)
    bad = ~(np.isfinite(outgoing) & np.isfinite(incoming)).all(axis=1)
    given = "tangents" in track._options
    if bad.any():
        i = int(np.argmax(bad))
        raise where.error(
            "values" if not given else f"options.tangents[{i}]",
            f"are too large for these key times: the tangent at key {i} overflows"
            if not given
            else "makes the curve overflow",
        )
    values, dt = track._values, np.diff(track._times)[:, None]
    size = np.maximum(np.abs(values[:-1]), np.abs(values[1:]))
    bound = size + dt / 4 * (np.abs(outgoing[:-1]) + np.abs(incoming[1:]))
    worst = np.max(bound, axis=1)
    over = ~(worst <= MAX_MAGNITUDE)
    if over.any():
        i = int(np.argmax(over))
        raise where.error(
            "values",
            f"are too large for these key times: between key {i} and key {i + 1} the curve can "
            f"reach {float(worst[i]):.3g}; at most MAX_MAGNITUDE = {MAX_MAGNITUDE:g}",
        )


def _check_polynomial(times: np.ndarray, values: np.ndarray, where: _Where) -> None:
    """The polynomial through the keys stays within MAX_MAGNITUDE between t_0 and t_n."""
    span = times[-1] - times[0]
    gaps = np.abs(times[:, None] - times[None, :])
    np.fill_diagonal(gaps, span)
    log_basis = np.sum(np.log(span) - np.log(gaps), axis=1)  # log of prod_k T / |t_j - t_k|
    size = np.max(np.abs(values), axis=1)
    used = size > 0
    if not used.any():
        return
    terms = log_basis[used] + np.log(size[used])
    top = float(np.max(terms))
    log_bound = top + math.log(float(np.sum(np.exp(terms - top))))
    if not log_bound <= math.log(MAX_MAGNITUDE):
        raise where.error(
            "values",
            f"are too large for these key times: the polynomial through them can reach about "
            f"1e{log_bound / math.log(10):.0f} between the keys; at most MAX_MAGNITUDE = "
            f"{MAX_MAGNITUDE:g} (use fewer keys, or keys further apart)",
        )


# --------------------------------------------------------------------------------------------
# Track
# --------------------------------------------------------------------------------------------
class Track:
    """One avar over time: key ``times`` (s), key ``values`` and the interpolation between them.

    ``Track(name, times, values, interpolation=None, kind=None, options=None)``; ``kind`` is
    "vector" or "orientation" (default: "orientation" for the track named "orientation", else
    "vector"); ``interpolation`` defaults to "catmull-rom" (vector) or "slerp" (orientation).
    ``options``: "hermite" ``tangents`` (dP/dt per key; default the Catmull-Rom tangents),
    "kochanek-bartels" ``tension``, ``continuity``, ``bias`` (default 0), "bspline" ``degree``
    (default min(3, n - 1)); orientation tracks ``order`` (default "xyz") and ``convention``
    ("fixed" default, or "euler"), "matrix-lerp-reortho" ``method`` ("cross" default or "svd").

    Immutable: the arrays are read-only and every edit returns a new, validated Track (an invalid
    edit raises ``KeyframeError`` and leaves this one as it was). ``track(t)`` gives the values
    (shape ``(d,)`` for a scalar t, ``t.shape + (d,)`` for an array; orientation tracks give
    angles), ``track.matrices(t)`` the rotation matrices of an orientation track.
    """

    INTERPOLATIONS = {"vector": VECTOR_INTERPOLATIONS, "orientation": ORIENTATION_INTERPOLATIONS}

    def __init__(
        self,
        name: str,
        times: ArrayLike,
        values: ArrayLike,
        interpolation: str | None = None,
        kind: str | None = None,
        options: Mapping | None = None,
    ):
        where = _Where(f"track {_show(name)}" if isinstance(name, str) else "track")
        self._setup(name, times, values, interpolation, kind, options, where)

    @classmethod
    def _checked(cls, where: _Where, name, times, values, interpolation, kind, options) -> Track:
        """A Track whose messages name ``where`` (a file and ``tracks[i].``)."""
        track = cls.__new__(cls)
        track._setup(name, times, values, interpolation, kind, options, where)
        return track

    def _setup(self, name, times, values, interpolation, kind, options, where: _Where) -> None:
        self._name = _check_name(name, where)
        self._kind = _check_kind(kind, self._name, where)
        self._interpolation = _check_interpolation(interpolation, self._kind, where)
        self._times = readonly(_check_key_times(times, where))
        _check_key_count(self._times.size, self._interpolation, where)
        self._values = readonly(_check_key_values(values, self._times.size, self._kind, where))
        self._options = _check_options(
            options, self._interpolation, self._kind, self._values, where
        )
        try:
            with np.errstate(all="ignore"):
                if self._kind == "vector":
                    self._curve = _vector_curve(
                        self._interpolation, self._times, self._values, self._options
                    )
                    self._orientation = None
                else:
                    self._curve = None
                    self._orientation = _Orientation(
                        self._times, self._values, self._interpolation, self._options
                    )
        except KeyframeError:
            raise
        except (ValueError, ArithmeticError) as exc:  # overflow in a curve's construction
            raise where.error(
                "values",
                f"cannot be interpolated by {self._interpolation!r}: {exc or type(exc).__name__}",
            ) from None
        _check_built(self, where)

    # -- the data -------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self._name

    @property
    def kind(self) -> str:
        """Either "vector" or "orientation"."""
        return self._kind

    @property
    def interpolation(self) -> str:
        return self._interpolation

    @property
    def times(self) -> np.ndarray:
        """Key times in seconds, shape (n,), read-only."""
        return self._times

    @property
    def values(self) -> np.ndarray:
        """Key values, shape (n, d) (angles in radians for orientation tracks), read-only."""
        return self._values

    @property
    def options(self) -> dict:
        """A copy of the interpolation's options (defaults filled in)."""
        return copy.deepcopy(self._options)

    @property
    def dimension(self) -> int:
        """d: the number of values per key."""
        return self._values.shape[1]

    @property
    def curve(self):
        """The ``kfanim.curves`` curve of a vector track with 2 or more keys, else None."""
        return self._curve

    @property
    def tangents(self) -> np.ndarray | None:
        """dP/dt at the keys of a "hermite" track (given, or the Catmull-Rom ones), else None."""
        if self._interpolation != "hermite" or self._curve is None:
            return None
        return self._curve.tangents

    @property
    def start(self) -> float:
        return float(self._times[0])

    @property
    def end(self) -> float:
        return float(self._times[-1])

    def __len__(self) -> int:
        return self._times.size

    # -- evaluation -----------------------------------------------------------------------
    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The track's value at ``t`` (clamped to the keys): ``(d,)`` or ``t.shape + (d,)``."""
        flat, shape = _query(t)
        return self._values_at(flat).reshape(*shape, self.dimension)

    def matrices(self, t: ArrayLike) -> np.ndarray:
        """Rotation matrices of an orientation track at ``t``: ``(3, 3)`` or ``t.shape + (3, 3)``.

        "matrix-lerp" gives the plain lerp ``(1 - u) R_i + u R_{i+1}``, which in general is not
        a rotation (the lesson's point); the other modes give rotation matrices.
        """
        self._require_orientation("matrices")
        flat, shape = _query(t)
        return self._matrices_at(flat).reshape(*shape, 3, 3)

    def derivative(self, t: ArrayLike, order: int = 1) -> np.ndarray:
        """d^order P / dt^order of a vector track (zero outside the keys, where it holds).

        ``KeyframeError`` for an order that is not a whole number >= 0 and where the derivative
        is beyond the float range (a high order over short key intervals).
        """
        if self._kind != "vector":
            raise KeyframeError(
                f"track {self._name!r}: derivative() needs a vector track; this one is "
                f"an orientation track",
                source=f"track {self._name!r}",
            )
        where = _Where(f"track {self._name!r}")
        if isinstance(order, bool) or not isinstance(order, int | np.integer) or order < 0:
            raise where.error("order", f"must be a whole number >= 0; got {_describe(order)}")
        flat, shape = _query(t)
        d = self.dimension
        above_every_degree = max(
            MAX_POLYNOMIAL_TRACK_KEYS, MAX_BEZIER_TRACK_KEYS
        )  # degrees are below it
        if self._curve is None or order >= above_every_degree:
            return np.zeros((*shape, d))
        try:
            with np.errstate(all="ignore"):
                if self._interpolation not in ("bezier", "bspline"):
                    result = self._curve.derivative(flat, int(order))
                else:
                    span = self.end - self.start
                    u = np.clip((flat - self.start) / span, 0.0, 1.0)
                    scale = np.float64(span) ** min(int(order), 10_000)
                    result = self._curve.derivative(u, int(order)) / scale
                    inside = (flat >= self.start) & (flat <= self.end)
                    result = np.where(inside[:, None], result, 0.0)
        except (ValueError, ArithmeticError) as exc:
            raise where.error("order", f"= {_show(order)}: {exc or type(exc).__name__}") from None
        result = np.asarray(result, dtype=float).reshape(flat.size, d)
        return _finite(result, where.source, f"derivative of order {order}", flat).reshape(
            *shape, d
        )

    def _values_at(self, t: np.ndarray) -> np.ndarray:
        """(m, d) for a flat, finite t (m,); never NaN or infinity (else KeyframeError)."""
        if self._kind == "orientation":
            return self._angles_and_matrices(t)[0]
        if self._curve is None:
            return np.broadcast_to(self._values[0], (t.size, self.dimension)).copy()
        with np.errstate(all="ignore"):
            if self._interpolation in ("bezier", "bspline"):
                u = np.clip((t - self.start) / (self.end - self.start), 0.0, 1.0)
                result = self._curve(u)
            else:
                result = self._curve(t)
        result = np.asarray(result, dtype=float).reshape(t.size, self.dimension)
        return _finite(result, f"track {self._name!r}", "value", t)

    def _angles_and_matrices(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        with np.errstate(all="ignore"):
            angles, matrices = self._orientation.angles(t)
        _finite(matrices.reshape(t.size, 9), f"track {self._name!r}", "rotation", t)
        return _finite(angles, f"track {self._name!r}", "angles", t), matrices

    def _matrices_at(self, t: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"):
            matrices = self._orientation.matrices(t)
        return _finite(matrices.reshape(t.size, 9), f"track {self._name!r}", "rotation", t).reshape(
            t.size, 3, 3
        )

    def _require_orientation(self, what: str) -> None:
        if self._kind != "orientation":
            raise KeyframeError(
                f"track {self._name!r}: {what}() needs an orientation track; this one is a "
                f"vector track",
                source=f"track {self._name!r}",
            )

    # -- editing: every method returns a new Track ------------------------------------------
    def _replace(self, **changes) -> Track:
        parts = {
            "name": self._name,
            "times": self._times,
            "values": self._values,
            "interpolation": self._interpolation,
            "kind": self._kind,
            "options": self._options,
        }
        parts.update(changes)
        return Track(**parts)

    def _key_value(self, value, what: str) -> np.ndarray:
        where = _Where(f"track {self._name!r}")
        row = _as_array(value, where, what).reshape(-1)
        if row.size != self.dimension:
            raise where.error(
                what, f"has {row.size} numbers; this track needs {self.dimension} per key"
            )
        bad = _first_nonfinite(row)
        if bad is not None:
            raise where.error(f"{what}[{bad[0]}]", f"= {_num(row[bad])} is not finite")
        return row

    def _key_time(self, time, what: str = "time") -> float:
        where = _Where(f"track {self._name!r}")
        value = _as_array(time, where, what)
        if value.ndim != 0 or not math.isfinite(float(value)) or float(value) < 0:
            raise where.error(what, f"must be one finite number >= 0 (seconds); got {_show(time)}")
        if float(value) > MAX_KEY_TIME:
            raise where.error(
                what,
                f"= {_show(time)} is too late; key times are at most MAX_KEY_TIME = "
                f"{MAX_KEY_TIME:g} s (one day)",
            )
        return float(value)

    def _index(self, index, what: str = "index") -> int:
        n = len(self)
        integer = isinstance(index, int | np.integer) and not isinstance(index, bool)
        if not integer or not -n <= index < n:
            raise KeyframeError(
                f"track {self._name!r}: {what} = {index!r} is not a key index; the track has "
                f"{n} keys (0 to {n - 1})",
                source=f"track {self._name!r}",
                field=what,
            )
        return int(index) % n

    def _tangent_rows(self) -> np.ndarray | None:
        tangents = self._options.get("tangents")
        return None if tangents is None else np.asarray(tangents, dtype=float)

    def _with_keys(self, times, values, tangents) -> Track:
        order = np.argsort(times, kind="stable")
        options = dict(self._options)
        if tangents is not None:
            options["tangents"] = np.asarray(tangents)[order]
        return self._replace(
            times=np.asarray(times)[order], values=np.asarray(values)[order], options=options
        )

    def with_key(self, time: float, value: ArrayLike) -> Track:
        """A new Track with a key at ``time`` (replacing a key within 1e-9 s of it)."""
        time = self._key_time(time)
        row = self._key_value(value, "value")
        times, values = self._times.copy(), self._values.copy()
        tangents = self._tangent_rows()
        close = np.flatnonzero(np.abs(times - time) <= KEY_TIME_TOLERANCE)
        if close.size:
            values[close[0]] = row
            return self._with_keys(times, values, tangents)
        if tangents is not None:
            tangent = self.derivative(time) if self._curve is not None else np.zeros_like(row)
            tangents = np.vstack([tangents, tangent])
        return self._with_keys(np.append(times, time), np.vstack([values, row]), tangents)

    def without_key(self, index: int) -> Track:
        """A new Track without key ``index`` (a track keeps at least one key)."""
        index = self._index(index)
        if len(self) == 1:
            raise KeyframeError(
                f"track {self._name!r}: cannot delete key {index}: a track needs at least one "
                "key (delete the track instead)",
                source=f"track {self._name!r}",
            )
        keep = np.arange(len(self)) != index
        tangents = self._tangent_rows()
        return self._with_keys(
            self._times[keep], self._values[keep], None if tangents is None else tangents[keep]
        )

    def with_key_moved(self, index: int, time: float, value: ArrayLike | None = None) -> Track:
        """A new Track with key ``index`` moved to ``time`` (and given ``value``).

        The keys are re-sorted by time, so a key can be dragged past its neighbours; it must
        not land on another key's time.
        """
        index = self._index(index)
        time = self._key_time(time)
        times, values = self._times.copy(), self._values.copy()
        others = np.delete(times, index)
        clash = np.flatnonzero(np.abs(others - time) <= KEY_TIME_TOLERANCE)
        if clash.size:
            other = int(clash[0]) + (int(clash[0]) >= index)
            raise KeyframeError(
                f"track {self._name!r}: time = {time!r} is the time of key {other} "
                f"({_num(times[other])}); two keys cannot share a time",
                source=f"track {self._name!r}",
                field="time",
            )
        times[index] = time
        if value is not None:
            values[index] = self._key_value(value, "value")
        return self._with_keys(times, values, self._tangent_rows())

    def with_interpolation(self, name: str, **options) -> Track:
        """A new Track with another interpolation; options valid for it are kept, then updated.

        Switching to "hermite" without ``tangents`` gives the Catmull-Rom tangents.
        """
        if not isinstance(name, str) or name not in _OPTION_KEYS:
            _check_interpolation(name, self._kind, _Where(f"track {self._name!r}"))
        kept = {k: v for k, v in self._options.items() if k in _OPTION_KEYS[name]}
        return self._replace(interpolation=name, options={**kept, **options})

    def with_values(self, values: ArrayLike) -> Track:
        """A new Track with the same key times and new key values."""
        return self._replace(values=values)

    def with_name(self, name: str) -> Track:
        """The same track under another name."""
        return self._replace(name=name)

    # -- comparison and the file's form ----------------------------------------------------
    def to_dict(self) -> dict:
        """The track as in the file: plain lists of floats (d = 1: one number per key)."""
        values = self._values[:, 0] if self.dimension == 1 else self._values
        return {
            "name": self._name,
            "kind": self._kind,
            "interpolation": self._interpolation,
            "options": copy.deepcopy(self._options),
            "times": self._times.tolist(),
            "values": values.tolist(),
        }

    def __eq__(self, other) -> bool:
        if not isinstance(other, Track):
            return NotImplemented
        return (
            self._name == other._name
            and self._kind == other._kind
            and self._interpolation == other._interpolation
            and self._options == other._options
            and np.array_equal(self._times, other._times)
            and np.array_equal(self._values, other._values)
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"Track({self._name!r}, {len(self)} keys in [{self.start:g}, {self.end:g}] s, "
            f"{self._kind} of {self.dimension}, {self._interpolation!r})"
        )


def _query(t: ArrayLike) -> tuple[np.ndarray, tuple]:
    """A flat, finite float array of times and the shape to give results."""
    if isinstance(t, list | tuple) and _holds_bool(t):
        raise ValueError(f"t must be real numbers, not True/False; got {_show(t)}")
    try:
        query = check_finite("t", as_float_array("t", t))
    except OverflowError:
        raise ValueError(f"t must be numbers within the float range; got {_show(t)}") from None
    return query.ravel(), query.shape


def _finite(result: np.ndarray, source: str, what: str, t: np.ndarray) -> np.ndarray:
    """``result`` (m, ...) for the times ``t`` (m,), or ``KeyframeError`` if any is not finite.

    Tracks are checked when they are made, so this is a guard: never NaN from finite input.
    """
    bad = ~np.isfinite(result)
    if bad.any():
        at = float(t[int(np.argwhere(bad.reshape(t.size, -1).any(axis=1))[0][0])])
        raise KeyframeError(
            f"{source}: the {what} at t = {at!r} is beyond the float range", source=source
        )
    return result


def _wrap_near(angles: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """angles + 2 pi k, each nearest to reference."""
    return angles + 2 * np.pi * np.round((reference - angles) / (2 * np.pi))


def _nearest_equivalent(angles: np.ndarray, reference: np.ndarray, order: str) -> np.ndarray:
    """Of the two angle triples of a rotation, shifted by multiples of 2 pi, the one nearest
    to ``reference``: (a, b, c) and (a + pi, pi - b, c + pi) for Tait-Bryan orders like xyz,
    (a + pi, -b, c + pi) for proper Euler orders like xyx."""
    first = _wrap_near(angles, reference)
    other = angles.copy()
    other[..., 0] += np.pi
    other[..., 1] = (-other[..., 1]) if order[0] == order[2] else (np.pi - other[..., 1])
    other[..., 2] += np.pi
    second = _wrap_near(other, reference)
    use_second = np.sum((second - reference) ** 2, axis=-1) < np.sum(
        (first - reference) ** 2, axis=-1
    )
    return np.where(use_second[..., None], second, first)


# --------------------------------------------------------------------------------------------
# Animation
# --------------------------------------------------------------------------------------------
class Samples(NamedTuple):
    """All frames of an animation: ``times`` (F,), ``poses`` (F, 4, 4), ``avars`` name -> (F, d)."""

    times: np.ndarray
    poses: np.ndarray
    avars: dict[str, np.ndarray]


_POSE_SIZES = {
    "position": ((3,), "3 numbers per key (x, y, z)"),
    "scale": ((1, 3), "1 (uniform) or 3 (per object axis) numbers per key"),
}


def _check_pose_track(track: Track, where: _Where) -> None:
    """The pose tracks: position (vector of 3), orientation (orientation), scale (1 or 3)."""
    if track.name == "orientation" and track.kind != "orientation":
        raise where.error(
            "kind", "= 'vector' is not allowed for the 'orientation' track; use 'orientation'"
        )
    if track.name not in _POSE_SIZES:
        return
    sizes, needed = _POSE_SIZES[track.name]
    if track.kind != "vector":
        raise where.error(
            "kind",
            f"= {track.kind!r} is not allowed for the {track.name!r} track; it is a vector track "
            f"of {needed}",
        )
    if track.dimension not in sizes:
        raise where.error(
            "values[0]", f"has {track.dimension} numbers; the {track.name!r} track needs {needed}"
        )


def _check_fps(fps, where: _Where, field: str | None = "fps") -> float:
    if isinstance(fps, bool | np.bool_) or not isinstance(fps, _REAL_TYPES):
        raise where.error(field, f"must be a number of frames per second; got {_describe(fps)}")
    try:
        number = float(fps)
    except OverflowError:
        number = math.inf
    if not (math.isfinite(number) and number > 0):
        shown = _show(fps) if isinstance(fps, int) and number == math.inf else _num(number)
        raise where.error(field, f"= {shown} must be a finite number > 0 (frames per second)")
    if not MIN_FPS <= number <= MAX_FPS:
        raise where.error(
            field,
            f"= {_num(number)} is out of range; frames per second are in [MIN_FPS, MAX_FPS] = "
            f"[{MIN_FPS:g}, {MAX_FPS:g}]",
        )
    return number


class Animation:
    """Named tracks of avars, a frame rate and a name. Immutable; edits return new objects.

    ``Animation(tracks, fps=30.0, name="")``: ``tracks`` is a dict name -> Track (or a list of
    Tracks). The tracks "position", "orientation" and "scale" make the pose
    ``[[R @ diag(s), p], [0, 0, 0, 1]]`` (missing ones: p = 0, R = I, s = 1); any other track is
    an extra avar. The animation starts at 0 s and lasts ``duration`` = the latest last key.
    """

    def __init__(
        self, tracks: Mapping[str, Track] | Iterable[Track] = (), fps: float = 30.0, name: str = ""
    ):
        self._setup(tracks, fps, name, _Where("animation"))

    def _setup(self, tracks, fps, name, where: _Where) -> None:
        self._name = _check_text(name, where, "name", nonempty=False)
        self._fps = _check_fps(fps, where)
        if isinstance(tracks, str) or not isinstance(tracks, Mapping | Iterable):
            raise where.error(
                "tracks",
                f"must be a dict name -> Track or a list of Tracks; got {_describe(tracks)}",
            )
        items = (
            list(tracks.items())
            if isinstance(tracks, Mapping)
            else [(None, track) for track in itertools.islice(tracks, MAX_TRACKS + 1)]
        )
        if len(items) > MAX_TRACKS:
            raise where.error(
                "tracks", f"has more than {MAX_TRACKS} tracks; at most MAX_TRACKS = {MAX_TRACKS}"
            )
        checked: dict[str, Track] = {}
        for key, track in items:
            label = f"tracks[{key!r}]" if key is not None else f"tracks[{len(checked)}]"
            if not isinstance(track, Track):
                raise where.error(label, f"must be a Track; got {_describe(track)}")
            if key is not None and key != track.name:
                raise where.error(label, f"holds a track named {track.name!r}; the names differ")
            if track.name in checked:
                raise where.error(
                    label, f"is a second track named {track.name!r}; track names must be unique"
                )
            _check_pose_track(track, _Where(where.source, f"{label}."))
            checked[track.name] = track
        self._tracks = MappingProxyType(checked)

    # -- the data -------------------------------------------------------------------------
    @property
    def tracks(self) -> Mapping[str, Track]:
        """Read-only mapping name -> Track, in the order they were given."""
        return self._tracks

    @property
    def fps(self) -> float:
        return self._fps

    @property
    def name(self) -> str:
        return self._name

    @property
    def duration(self) -> float:
        """Seconds from 0 to the latest last key of any track (0 without tracks)."""
        return max((track.end for track in self._tracks.values()), default=0.0)

    @property
    def avar_names(self) -> tuple[str, ...]:
        """The names of the tracks that are not pose tracks."""
        return tuple(n for n in self._tracks if n not in POSE_TRACKS)

    def __getitem__(self, name: str) -> Track:
        return self._tracks[name]

    def __contains__(self, name) -> bool:
        return isinstance(name, str) and name in self._tracks

    def frame_count(self, fps: float | None = None) -> int:
        """F = ceil(duration * fps) (at least 1): the number of frames ``frame_times`` gives.

        Always a modest whole number (key times <= MAX_KEY_TIME, fps <= MAX_FPS), so a slider
        can use ``frame_count() - 1`` as its last frame; ``frame_times`` and ``sample`` refuse
        more than MAX_FRAMES.
        """
        fps = self._fps if fps is None else _check_fps(fps, _Where("sample"))
        return max(1, math.ceil(self.duration * fps * (1.0 - 1e-12)))

    def frame_times(self, fps: float | None = None) -> np.ndarray:
        """Frame times ``k / fps`` for k = 0 .. F-1, F = ``frame_count(fps)``.

        A 6 s animation at 30 fps has 180 frames, the last at 5.967 s: the frame at the end
        time would begin the next loop. More than MAX_FRAMES frames raise ``KeyframeError``.
        """
        fps = self._fps if fps is None else _check_fps(fps, _Where("sample"))
        count = self.frame_count(fps)
        if count > MAX_FRAMES:
            raise KeyframeError(
                f"sample: fps = {fps!r} gives {count:,} frames for {self.duration:g} s; at most "
                f"MAX_FRAMES = {MAX_FRAMES:,}",
                source="sample",
                field="fps",
            )
        return np.arange(count) / fps

    # -- evaluation -----------------------------------------------------------------------
    def pose(self, t: ArrayLike) -> np.ndarray:
        """The 4x4 pose ``[[R(t) @ diag(s(t)), p(t)], [0, 0, 0, 1]]``: (4, 4) or t.shape+(4, 4)."""
        flat, shape = _query(t)
        values, matrices = self._evaluate(flat, POSE_TRACKS, angles=False)
        poses = _finite(self._compose(flat.size, values, matrices), "animation", "pose", flat)
        return poses.reshape(*shape, 4, 4)

    def avars(self, t: ArrayLike) -> dict[str, np.ndarray]:
        """Every track's value at ``t`` by name: (d,) or t.shape + (d,) each."""
        flat, shape = _query(t)
        values, _ = self._evaluate(flat, tuple(self._tracks))
        return {name: v.reshape(*shape, v.shape[-1]) for name, v in values.items()}

    def sample(self, fps: float | None = None) -> Samples:
        """Every frame at once (``frame_times(fps)``; default the animation's fps).

        Each track is evaluated in one vectorized call for all frames. ``KeyframeError`` for
        more than MAX_FRAMES frames or MAX_SAMPLE_NUMBERS numbers (frames x (16 + values)).
        """
        fps_value = self._fps if fps is None else _check_fps(fps, _Where("sample"))
        width = 16 + sum(track.dimension for track in self._tracks.values())
        times = self.frame_times(fps_value)  # at most MAX_FRAMES
        count = times.size
        if count * width > MAX_SAMPLE_NUMBERS:
            raise KeyframeError(
                f"sample: fps = {fps_value!r} gives {count:,} frames of {width} numbers for "
                f"{self.duration:g} s; at most MAX_SAMPLE_NUMBERS = {MAX_SAMPLE_NUMBERS:,} in all",
                source="sample",
                field="fps",
            )
        values, matrices = self._evaluate(times, tuple(self._tracks))
        poses = _finite(self._compose(times.size, values, matrices), "animation", "pose", times)
        return Samples(times, poses, values)

    def _evaluate(self, t: np.ndarray, names, angles: bool = True):
        """Values by name (m, d) of the tracks ``names`` at a flat t (m,), and the orientation's
        matrices (m, 3, 3) or None; ``angles=False`` skips the orientation's angles."""
        values: dict[str, np.ndarray] = {}
        matrices = None
        for name in names:
            track = self._tracks.get(name)
            if track is None:
                continue
            if name == "orientation" and angles:
                values[name], matrices = track._angles_and_matrices(t)
            elif name == "orientation":
                matrices = track._matrices_at(t)
            else:
                values[name] = track._values_at(t)
        return values, matrices

    @staticmethod
    def _compose(count: int, values: dict, matrices: np.ndarray | None) -> np.ndarray:
        poses = np.zeros((count, 4, 4))
        poses[:, 3, 3] = 1.0
        linear = np.broadcast_to(np.eye(3), (count, 3, 3)) if matrices is None else matrices
        scale = values.get("scale")
        if scale is not None:
            linear = linear * scale[:, None, :]  # R @ diag(s): column j times s_j
        poses[:, :3, :3] = linear
        if "position" in values:
            poses[:, :3, 3] = values["position"]
        return poses

    # -- editing --------------------------------------------------------------------------
    def with_track(self, track: Track) -> Animation:
        """A new Animation with ``track`` added, or replacing the track of its name."""
        tracks = dict(self._tracks)
        tracks[getattr(track, "name", None)] = track
        return Animation(tracks, self._fps, self._name)

    def without_track(self, name: str) -> Animation:
        """A new Animation without the track ``name``."""
        if not isinstance(name, str) or name not in self._tracks:
            known = ", ".join(repr(n) for n in self._tracks) or "none"
            raise KeyframeError(
                f"animation: there is no track {_show(name)} to remove; tracks: {known}",
                source="animation",
                field="tracks",
            )
        return Animation(
            {n: t for n, t in self._tracks.items() if n != name}, self._fps, self._name
        )

    def with_fps(self, fps: float) -> Animation:
        return Animation(self._tracks, fps, self._name)

    def with_name(self, name: str) -> Animation:
        return Animation(self._tracks, self._fps, name)

    # -- the file's form ------------------------------------------------------------------
    def to_dict(self) -> dict:
        """The animation as the JSON file holds it."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "name": self._name,
            "fps": self._fps,
            "units": dict(UNITS),
            "tracks": [track.to_dict() for track in self._tracks.values()],
        }

    @classmethod
    def from_dict(cls, data: Mapping, source: str = "<dict>") -> Animation:
        """Validate ``data`` (the parsed file) field by field; ``KeyframeError`` names the field."""
        return _animation_from_dict(data, source)

    def __eq__(self, other) -> bool:
        if not isinstance(other, Animation):
            return NotImplemented
        return (
            self._name == other._name
            and self._fps == other._fps
            and dict(self._tracks) == dict(other._tracks)
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        names = ", ".join(self._tracks)
        return (
            f"Animation({self._name!r}, {self.duration:g} s at {self._fps:g} fps, tracks: "
            f"{names or 'none'})"
        )


# --------------------------------------------------------------------------------------------
# reading the parsed file, field by field
# --------------------------------------------------------------------------------------------
class _NonFinite:
    """Stands for a NaN / Infinity literal in the JSON text (rejected with its field's name)."""

    def __init__(self, text: str):
        self.text = text

    def __repr__(self) -> str:
        return self.text


class _JSONObject(dict):
    """A parsed JSON object that remembers keys given twice."""

    duplicate_keys: tuple = ()


def _object_pairs(pairs) -> _JSONObject:
    obj = _JSONObject()
    twice = []
    for key, value in pairs:
        if key in obj:
            twice.append(key)
        obj[key] = value
    if twice:
        obj.duplicate_keys = tuple(twice)
    return obj


def _check_object(value, where: _Where, field: str | None, allowed, required) -> Mapping:
    """An object with the ``required`` fields, no others than ``allowed``, none twice."""
    top = field is None and not where.prefix  # the file itself
    if not isinstance(value, Mapping):
        what = "the file must hold a JSON object {...}" if top else "must be an object"
        raise where.error(field, f"{what}; got {_describe(value)}")
    for key in getattr(value, "duplicate_keys", ()):
        raise where.error(field, f"has the field {key!r} twice")
    for key in required:
        if key not in value:
            problem = f"the field {key!r} is missing" if top else f"is missing the field {key!r}"
            raise where.error(field, f"{problem} (required: {', '.join(required)})")
    for key in value:
        if key not in allowed:
            problem = f"has an unknown field {key!r}; allowed fields: {', '.join(allowed)}"
            raise where.error(field, f"the file {problem}" if top else problem)
    return value


def _json_number(value, where: _Where, field: str) -> float:
    return _real(value, where, field)


def _json_list(value, where: _Where, field: str, limit: int | None = None, name: str = "") -> list:
    if not isinstance(value, list | tuple):
        raise where.error(field, f"must be a list; got {_describe(value)}")
    if limit is not None and len(value) > limit:
        raise where.error(field, f"has {len(value):,} entries; at most {name} = {limit:,}")
    return value


def _json_numbers(items: list, where: _Where, field: str) -> np.ndarray:
    """A flat list of JSON numbers as floats: one pass when all are plain finite numbers, else
    the first bad one named (true/false, text, null, NaN, 1e999, an integer of 400 digits)."""
    if all(type(x) is float or type(x) is int for x in items):
        try:
            array = np.array(items, dtype=float)
        except OverflowError:
            array = None
        if array is not None and np.isfinite(array).all():
            return array
    return np.array([_real(x, where, f"{field}[{i}]") for i, x in enumerate(items)], float)


def _json_times(value, where: _Where, limit: int = MAX_KEYS, name: str = "MAX_KEYS"):
    items = _json_list(value, where, "times", limit, name)
    return _json_numbers(items, where, "times")


def _json_values(
    value, where: _Where, field: str = "values", limit: int = MAX_KEYS, name: str = "MAX_KEYS"
):
    items = _json_list(value, where, field, limit, name)
    if not items:
        return np.zeros((0, 1))
    if not isinstance(items[0], list | tuple):
        return _json_numbers(items, where, field)
    width = len(items[0])
    _check_width(width, where)
    plain = all(type(row) is list and len(row) == width for row in items) and all(
        type(x) is float or type(x) is int for row in items for x in row
    )
    if plain:  # the common case in one pass; else the first bad entry is named below
        try:
            array = np.array(items, dtype=float).reshape(len(items), width)
        except OverflowError:
            array = None
        if array is not None and np.isfinite(array).all():
            return array
    rows = []
    for i, row in enumerate(items):
        row = _json_list(row, where, f"{field}[{i}]")
        if len(row) != width:
            raise where.error(
                f"{field}[{i}]",
                f"has {len(row)} numbers; every key of this track needs {width} (like "
                f"{where.field(f'{field}[0]')})",
            )
        rows.append(_json_numbers(row, where, f"{field}[{i}]"))
    return np.array(rows, float).reshape(len(rows), width)


def _not_null(data: Mapping, key: str, where: _Where, what: str):
    """An optional field: absent gives None (the default); null is never a value."""
    if key in data and data[key] is None:
        raise where.error(key, f"must be {what}; got null (leave the field out for the default)")
    return data.get(key)


def _json_track(data, where: _Where) -> Track:
    _check_object(data, where, None, _TRACK_FIELDS, _TRACK_REQUIRED)
    name = _check_name(data["name"], where)
    kind = _not_null(data, "kind", where, "'vector' or 'orientation'")
    interpolation = _not_null(data, "interpolation", where, "a text")
    options = _not_null(data, "options", where, "an object (a dict)")
    kind = _check_kind(kind, name, where)
    interpolation = _check_interpolation(interpolation, kind, where)
    if isinstance(options, Mapping):
        for key in getattr(options, "duplicate_keys", ()):
            raise where.error("options", f"has the key {_show(key)} twice")
        if interpolation == "hermite" and options.get("tangents") is not None:
            tangents = _json_values(options["tangents"], where, "options.tangents")
            options = {**options, "tangents": tangents}
    limit, limit_name = _max_keys(interpolation)
    times = _json_times(data["times"], where, limit, limit_name)
    values = _json_values(data["values"], where, limit=limit, name=limit_name)
    return Track._checked(where, name, times, values, interpolation, kind, options)


def _check_format_and_version(data: Mapping, where: _Where) -> None:
    if "format" not in data:
        raise where.error(
            None,
            f"the field 'format' is missing; a kfanim animation file starts with "
            f'{{"format": "{FORMAT}", "version": {VERSION}, ...}}',
        )
    if not (isinstance(data["format"], str) and data["format"] == FORMAT):
        raise where.error(
            "format",
            f"= {_show(data['format'])} is not {FORMAT!r}; this is not a kfanim animation",
        )
    if "version" not in data:
        raise where.error(None, f"the field 'version' is missing (this kfanim reads {VERSION})")
    version = data["version"]
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise where.error("version", f"must be a whole number >= 1; got {_describe(version)}")
    if version > VERSION:
        raise where.error(
            None,
            f"version {_show(version)} is newer than this kfanim understands ({VERSION}); "
            "update kfanim to read this file",
        )


def _check_units(units, where: _Where) -> None:
    _check_object(units, where, "units", tuple(UNITS), ())
    for key, expected in UNITS.items():
        if key in units and not (isinstance(units[key], str) and units[key] == expected):
            raise where.error(
                f"units.{key}",
                f"= {_show(units[key])} is not supported; version {VERSION} files use {expected!r}",
            )


def _animation_from_dict(data, source: str) -> Animation:
    where = _Where(source)
    if not isinstance(data, Mapping):
        raise where.error(None, f"the file must hold a JSON object {{...}}; got {_describe(data)}")
    _check_format_and_version(data, where)
    _check_object(data, where, None, _TOP_FIELDS, _TOP_REQUIRED)
    name = _not_null(data, "name", where, "a text")
    name = _check_text("" if name is None else name, where, "name", nonempty=False)
    fps = _not_null(data, "fps", where, "a number of frames per second")
    fps = _check_fps(30.0 if fps is None else fps, where)
    units = _not_null(data, "units", where, "an object")
    _check_units({} if units is None else units, where)
    items = _json_list(data["tracks"], where, "tracks", MAX_TRACKS, "MAX_TRACKS")
    tracks: dict[str, Track] = {}
    first_index: dict[str, int] = {}
    for i, item in enumerate(items):
        track_where = _Where(source, f"tracks[{i}].")
        track = _json_track(item, track_where)
        if track.name in tracks:
            raise track_where.error(
                "name",
                f"= {track.name!r} is also the name of tracks[{first_index[track.name]}]; "
                "track names must be unique",
            )
        _check_pose_track(track, track_where)
        tracks[track.name] = track
        first_index[track.name] = i
    animation = Animation.__new__(Animation)
    animation._setup(tracks, fps, name, where)
    return animation


# --------------------------------------------------------------------------------------------
# the file
# --------------------------------------------------------------------------------------------
def _parse_json(text: str, source: str):
    where = _Where(source)
    text = text.removeprefix("\ufeff")  # a byte order mark, as in bytes read with utf-8-sig
    if not text.strip():
        raise where.error(None, "the file is empty; expected a kfanim animation (a JSON object)")
    try:
        return json.loads(text, parse_constant=_NonFinite, object_pairs_hook=_object_pairs)
    except json.JSONDecodeError as exc:
        truncated = exc.pos >= len(text.rstrip())
        hint = " (the file ends too early: is it truncated?)" if truncated else ""
        raise KeyframeError(
            f"{source}: invalid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}{hint}",
            source=source,
        ) from None
    except RecursionError:
        raise where.error(None, "invalid JSON: nested too deeply") from None
    except ValueError as exc:
        raise where.error(None, f"invalid JSON: {exc}") from None


def loads_animation(
    data: str | bytes, source: str = "<upload>", max_bytes: int = DEFAULT_MAX_BYTES
) -> Animation:
    """An Animation from the text or bytes of a file (e.g. an upload), validated field by field.

    ``KeyframeError`` (naming ``source``) for more than ``max_bytes`` bytes, text that is not
    UTF-8 or not JSON (with line and column), and every invalid field.
    """
    where = _Where(source)
    if isinstance(data, str):
        size = len(data.encode("utf-8", "surrogatepass"))
    elif isinstance(data, bytes | bytearray | memoryview):
        data = bytes(data)
        size = len(data)
    else:
        raise TypeError(f"data must be str or bytes; got {type(data).__name__}")
    if size > max_bytes:
        raise where.error(
            None, f"the file is too large: {size:,} bytes; at most max_bytes = {max_bytes:,}"
        )
    if isinstance(data, bytes):
        try:
            data = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise where.error(
                None,
                f"the file is not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset "
                f"{exc.start}); expected a JSON animation",
            ) from None
    return Animation.from_dict(_parse_json(data, source), source)


def load_animation(path: str | os.PathLike, max_bytes: int = DEFAULT_MAX_BYTES) -> Animation:
    """Read and validate an animation file; ``KeyframeError`` names the file, field and problem."""
    source = os.fspath(path)
    where = _Where(source)
    try:
        size = os.stat(source).st_size
        if os.path.isdir(source):
            raise where.error(None, "is a directory, not an animation file")
        if size > max_bytes:
            raise where.error(
                None, f"the file is too large: {size:,} bytes; at most max_bytes = {max_bytes:,}"
            )
        with open(source, "rb") as file:
            # one byte past the size the file had: a file that grew since is still caught, and
            # a small file costs its own size, not max_bytes
            raw = file.read(min(size, max_bytes) + 1)
    except FileNotFoundError:
        raise where.error(None, "no such file") from None
    except OSError as exc:
        raise where.error(None, f"cannot be read: {exc.strerror or exc}") from None
    return loads_animation(raw, source, max_bytes)


def _dumps(data: dict) -> str:
    """The file's text: one field per line, one key value per line (floats exact: repr);
    the values of a scalar track on one line."""

    def leaf(value) -> str:
        return json.dumps(value, allow_nan=False, ensure_ascii=False)

    def track_text(track: dict) -> str:
        lines = [f'      "{key}": {leaf(track[key])}' for key in _TRACK_FIELDS[:-1]]
        values = track["values"]
        if values and isinstance(values[0], list):
            body = ",\n".join(f"        {leaf(v)}" for v in values)
            lines.append(f'      "values": [\n{body}\n      ]')
        else:  # one number per key: one line, like the times
            lines.append(f'      "values": {leaf(values)}')
        return "    {\n" + ",\n".join(lines) + "\n    }"

    head = [f'  "{key}": {leaf(data[key])}' for key in _TOP_FIELDS[:-1]]
    tracks = ",\n".join(track_text(track) for track in data["tracks"])
    head.append(f'  "tracks": [\n{tracks}\n  ]' if data["tracks"] else '  "tracks": []')
    return "{\n" + ",\n".join(head) + "\n}\n"


_temp_counter = itertools.count()


def _open_temp(path: str) -> tuple[int, str]:
    """A new file next to ``path`` (same directory, so os.replace is atomic)."""
    directory, base = os.path.split(os.path.abspath(path))
    for _ in range(1000):
        temp = os.path.join(directory, f".{base}.{os.getpid()}.{next(_temp_counter)}.tmp")
        try:
            return os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666), temp
        except FileExistsError:
            continue
    raise FileExistsError(f"cannot create a temporary file next to {path}")


def _write_text(file, text: str) -> None:
    file.write(text)


def dumps_animation(animation: Animation) -> str:
    """The text that ``save_animation`` writes (for a download link or an upload round trip)."""
    if not isinstance(animation, Animation):
        raise TypeError(f"animation must be an Animation; got {type(animation).__name__}")
    return _dumps(animation.to_dict())


def save_animation(animation: Animation, path: str | os.PathLike) -> None:
    """Write ``animation`` as JSON, atomically.

    The text goes to a temporary file in the same directory, is flushed and fsync'ed, and then
    replaces ``path`` with ``os.replace``. If anything fails, the old file is untouched and the
    temporary file is removed. Floats are written with ``repr``, so they load back exactly.
    """
    text = dumps_animation(animation)
    path = os.fspath(path)
    descriptor, temp = _open_temp(path)
    try:
        with os.fdopen(descriptor, "w", encoding="utf-8", newline="\n") as file:
            _write_text(file, text)
            file.flush()
            os.fsync(file.fileno())
        if os.path.exists(path):
            os.chmod(temp, stat.S_IMODE(os.stat(path).st_mode))
        os.replace(temp, path)
    except BaseException:
        try:
            os.unlink(temp)
        except FileNotFoundError:
            pass
        raise
    _sync_directory(os.path.dirname(os.path.abspath(path)))


def _sync_directory(directory: str) -> None:
    """Make the rename durable where the system allows it (POSIX); ignored elsewhere."""
    try:
        descriptor = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(descriptor)
    except OSError:
        pass
    finally:
        os.close(descriptor)


@functools.lru_cache(maxsize=1)
def default_animation() -> Animation:
    """The bundled animation (an airplane flying a loop, about 6 s), validated like any file."""
    return load_animation(_DATA / "default_animation.json")
