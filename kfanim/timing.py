"""Timing: ease-in / ease-out curves, and re-parametrisation by arc length.

Easing curves map normalized time ``u`` in [0, 1] to ``E(u)`` in [0, 1] with ``E(0) = 0``,
``E(1) = 1`` and ``E`` non-decreasing; they change *when* an object is where, not *where* it
goes. "ease-in" starts at speed 0, "ease-out" stops at speed 0, "ease-in-out" does both.
The cubic ones are Hermite segments (``kfanim.curves.hermite_basis``) with end slopes 0 or 1;
the sine ones are pieces of a cosine.

``ArcLength(curve)`` tabulates ``s(t) = integral |P'(t)| dt`` and inverts it, so
``curve(arc.constant_speed_times(n))`` are n points equally far apart along the path: the
object moves at constant speed.

``PathTiming(path, distance)`` separates *where* from *when*: a fixed path, and a distance-time
curve ``f(t)`` (the share of the path's length covered at time t) that moves an object along it,
``position(t) = path(w(L f(t)))`` with ``w`` the inverse of the arc length and ``L`` the whole
length. Its speed along the path is exactly ``L f'(t)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ._validate import _fmt, as_float_array, check_finite, check_integer, check_parameter

__all__ = [
    "Easing",
    "EASINGS",
    "ease_in",
    "ease_out",
    "ease_in_out",
    "sine_in",
    "sine_out",
    "sine_in_out",
    "ease",
    "retime",
    "ArcLength",
    "PathTiming",
    "MAX_ARC_SAMPLES",
    "MAX_ARC_REFINE",
]


class Easing:
    """An easing curve ``E(u)`` on [0, 1]: ``easing(u)`` and ``easing.derivative(u)``.

    ``u`` must lie in [0, 1] (scalar or array of any shape); ``formula`` is the LaTeX of ``E``.
    """

    def __init__(self, name: str, function: Callable, derivative: Callable, formula: str):
        self.name = name
        self._function = function
        self._derivative = derivative
        self.formula = formula

    def __call__(self, u: ArrayLike) -> np.ndarray:
        return _on_unit_interval(self._function, u)

    def derivative(self, u: ArrayLike) -> np.ndarray:
        """dE/du."""
        return _on_unit_interval(self._derivative, u)

    def __repr__(self) -> str:
        return f"Easing({self.name!r}: E(u) = {self.formula})"


def _on_unit_interval(function: Callable, u: ArrayLike) -> np.ndarray:
    """``function(u)`` for ``u`` in [0, 1] of any shape."""
    u = as_float_array("u", u)
    return function(check_parameter("u", u.ravel()).reshape(u.shape))


_HALF_PI = math.pi / 2

linear = Easing("linear", lambda u: u * 1.0, lambda u: np.ones_like(u * 1.0), "u")
# Hermite: E(0) = 0, E(1) = 1, E'(0) = 0, E'(1) = 1  ->  H2 + H3 = 2u^2 - u^3
ease_in = Easing(
    "ease-in", lambda u: u * u * (2.0 - u), lambda u: u * (4.0 - 3.0 * u), "2u^2 - u^3"
)
# E'(0) = 1, E'(1) = 0  ->  H1 + H3 = u + u^2 - u^3  (= 1 - ease_in(1 - u))
ease_out = Easing(
    "ease-out",
    lambda u: u * (1.0 + u - u * u),
    lambda u: 1.0 + 2.0 * u - 3.0 * u * u,
    "u + u^2 - u^3",
)
# E'(0) = E'(1) = 0  ->  H3 = 3u^2 - 2u^3 (smoothstep)
ease_in_out = Easing(
    "ease-in-out", lambda u: u * u * (3.0 - 2.0 * u), lambda u: 6.0 * u * (1.0 - u), "3u^2 - 2u^3"
)
sine_in = Easing(
    "sine-in",
    lambda u: 1.0 - np.cos(_HALF_PI * u),
    lambda u: _HALF_PI * np.sin(_HALF_PI * u),
    r"1 - \cos(\pi u / 2)",
)
sine_out = Easing(
    "sine-out",
    lambda u: np.sin(_HALF_PI * u),
    lambda u: _HALF_PI * np.cos(_HALF_PI * u),
    r"\sin(\pi u / 2)",
)
sine_in_out = Easing(
    "sine-in-out",
    lambda u: 0.5 * (1.0 - np.cos(math.pi * u)),
    lambda u: _HALF_PI * np.sin(math.pi * u),
    r"(1 - \cos(\pi u)) / 2",
)

#: Every easing curve by name.
EASINGS = {
    e.name: e for e in (linear, ease_in, ease_out, ease_in_out, sine_in, sine_out, sine_in_out)
}


def _easing(easing: str | Easing) -> Easing:
    if isinstance(easing, Easing):
        return easing
    if not isinstance(easing, str) or easing not in EASINGS:
        names = ", ".join(repr(n) for n in EASINGS)
        raise ValueError(f"easing must be one of {names}; got {easing!r}")
    return EASINGS[easing]


def ease(u: ArrayLike, easing: str | Easing = "ease-in-out") -> np.ndarray:
    """``E(u)`` for the easing curve named ``easing`` (see ``EASINGS``)."""
    return _easing(easing)(u)


def retime(
    t: ArrayLike, start: float, end: float, easing: str | Easing = "ease-in-out"
) -> np.ndarray:
    """Eased time: ``start + (end - start) E((t - start) / (end - start))`` on [start, end].

    Outside [start, end] ``t`` is held at the nearer end (like a track outside its keys).
    Evaluate a track at ``retime(t, t_i, t_j)`` to ease its motion between two times.
    """
    start, end = _number("start", start), _number("end", end)
    if not end > start:
        raise ValueError(f"end must be > start; got start = {start!r}, end = {end!r}")
    if not math.isfinite(end - start):
        raise ValueError(
            f"end - start must lie within the float range; got start = {start!r}, end = {end!r}"
        )
    t = check_finite("t", as_float_array("t", t))
    u = np.clip((t - start) / (end - start), 0.0, 1.0)
    return start + (end - start) * _easing(easing)(u)


def _number(name: str, value) -> float:
    """One finite real number."""
    number = as_float_array(name, value)
    if number.ndim:
        raise ValueError(f"{name} must be one number; got shape {number.shape}")
    return float(check_finite(name, number))


# --------------------------------------------------------------------------------------------
# arc length
# --------------------------------------------------------------------------------------------
def _curve_domain(curve, t0, t1) -> tuple[float, float]:
    domain = getattr(curve, "domain", None)
    if domain is None:
        times = getattr(curve, "times", None)
        domain = (times[0], times[-1]) if times is not None else (0.0, 1.0)
    t0 = domain[0] if t0 is None else _number("t0", t0)
    t1 = domain[1] if t1 is None else _number("t1", t1)
    t0, t1 = float(t0), float(t1)
    if not t1 > t0:
        raise ValueError(f"t1 must be > t0; got t0 = {t0!r}, t1 = {t1!r}")
    if not math.isfinite(t1 - t0):
        raise ValueError(f"t1 - t0 must lie within the float range; got t0 = {t0!r}, t1 = {t1!r}")
    low, high = domain
    if not getattr(curve, "holds_ends", True) and (t0 < low or t1 > high):
        raise ValueError(
            f"t0 and t1 must lie in the curve's domain [{_fmt(low)}, {_fmt(high)}]; got "
            f"t0 = {t0!r}, t1 = {t1!r}"
        )
    return t0, t1


# 3-point Gauss-Legendre on [-1, 1]
_GAUSS_NODES = np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
_GAUSS_WEIGHTS = np.array([5.0, 8.0, 5.0]) / 9.0


def _table_times(curve, t0: float, t1: float, samples: int) -> np.ndarray:
    """``samples + 1`` equally spaced times, plus the curve's key times (or B-spline knots)
    inside (t0, t1): the speed of a piecewise curve may jump there, so no interval of the
    quadrature straddles one."""
    times = np.linspace(t0, t1, samples + 1)
    breaks = getattr(curve, "times", None)
    if breaks is None:
        breaks = getattr(curve, "knots", None)
    if breaks is None:
        return times
    breaks = np.asarray(breaks, dtype=float).ravel()
    inside = breaks[(breaks > t0) & (breaks < t1)]
    merged = np.unique(np.concatenate([times, inside]))
    keep = np.concatenate([[True], np.diff(merged) > 1e-12 * (t1 - t0)])
    return merged[keep]


def _as_points(values: np.ndarray, count: int) -> np.ndarray:
    """Curve values as (m, d) points (scalar curves: d = 1), checked finite: a user's curve
    may return anything."""
    points = as_float_array("curve(t)", values)
    if points.size % max(count, 1) or (count and points.size == 0):
        raise ValueError(
            f"curve(t) must return one value or point per time ({count}); got shape {points.shape}"
        )
    return check_finite("curve(t)", points.reshape(count, -1))


def _norms(vectors: np.ndarray) -> np.ndarray:
    """Row lengths of (m, d), scaled by the largest entry of each row: no overflow for
    entries of 1e200, no underflow for 1e-200."""
    peak = np.abs(vectors).max(axis=1) if vectors.shape[1] else np.zeros(vectors.shape[0])
    safe = np.where(peak > 0, peak, 1.0)
    with np.errstate(over="ignore"):
        return np.linalg.norm(vectors / safe[:, None], axis=1) * peak


#: Most table intervals of an ``ArcLength`` (a lesson uses the default 2048) and Newton steps.
MAX_ARC_SAMPLES = 1 << 17
MAX_ARC_REFINE = 50


class ArcLength:
    """The arc length ``s(t) = integral_{t0}^{t} |P'(tau)| dtau`` of a curve, and its inverse.

    ``curve`` is anything with ``curve(t) -> (m,) or (m, d)`` for an array t (every
    ``kfanim.curves`` curve, a vector ``Track``); ``t0``, ``t1`` default to its ``domain``
    (or key ``times``, or [0, 1]). The table holds ``s`` at ``samples + 1`` equally spaced
    times, plus the curve's key times (or knots) so that no interval straddles a key where the
    speed may jump. With ``curve.derivative`` every interval [a, b] adds the 3-point
    Gauss-Legendre rule ``(b - a)/2 * sum_j w_j |P'(m + (b - a)/2 x_j)|`` (m the midpoint,
    x = (-sqrt(3/5), 0, sqrt(3/5)), w = (5, 8, 5)/9; exact for polynomial speeds of degree 5,
    like Simpson's rule but never evaluating P' on a key, where it jumps) (``method =
    "gauss"``); otherwise the sum of chord lengths ``|P(t_{k+1}) - P(t_k)|`` (``method =
    "chords"``).

    ``samples`` is at most ``MAX_ARC_SAMPLES`` and ``refine`` at most ``MAX_ARC_REFINE``; a
    curve whose length overflows the float range raises ``ValueError``.

    ``time_at(s)`` inverts the table by linear interpolation, then takes ``refine`` Newton
    steps ``t <- t - (s(t) - s) / |P'(t)|`` (Gauss method only).
    """

    def __init__(
        self,
        curve,
        t0: float | None = None,
        t1: float | None = None,
        samples: int = 2048,
        refine: int = 2,
    ):
        if not callable(curve):
            raise ValueError(
                f"curve must be a curve, called as curve(t) (a kfanim.curves curve or a vector "
                f"Track); got {curve!r:.60}"
            )
        self.curve = curve
        self.samples = check_integer("samples", samples, 2, MAX_ARC_SAMPLES)
        self.refine = check_integer("refine", refine, 0, MAX_ARC_REFINE)
        self.t0, self.t1 = _curve_domain(curve, t0, t1)
        self.method = "gauss" if callable(getattr(curve, "derivative", None)) else "chords"
        self.times = _table_times(curve, self.t0, self.t1, self.samples)
        if self.method == "gauss":
            pieces = self._integral(self.times[:-1], self.times[1:])
        else:
            points = self._points(self.times)
            with np.errstate(over="ignore", invalid="ignore"):
                pieces = _norms(np.diff(points, axis=0))
        with np.errstate(over="ignore", invalid="ignore"):
            self.lengths = np.concatenate([[0.0], np.cumsum(pieces)])
        if not np.isfinite(self.lengths[-1]):
            raise ValueError(
                f"curve is too long: its arc length over [{self.t0:g}, {self.t1:g}] overflows "
                f"the float range; scale its values down"
            )
        self.lengths.flags.writeable = False
        self.times.flags.writeable = False

    @property
    def length(self) -> float:
        """The whole arc length ``s(t1)``."""
        return float(self.lengths[-1])

    def _points(self, t: np.ndarray) -> np.ndarray:
        return _as_points(self.curve(t), t.size)

    def speed(self, t: ArrayLike) -> np.ndarray:
        """``|P'(t)|`` (needs ``curve.derivative``)."""
        t = check_finite("t", as_float_array("t", t))
        flat = t.ravel()
        velocity = _as_points(self.curve.derivative(flat), flat.size)
        return _norms(velocity).reshape(t.shape)

    def _integral(self, start: np.ndarray, end: np.ndarray) -> np.ndarray:
        """``integral_start^end |P'|`` by 3-point Gauss-Legendre (exact for degree 5)."""
        half = 0.5 * (end - start)
        middle = start + half  # not (start + end) / 2: that overflows for huge times
        nodes = middle[None, :] + half[None, :] * _GAUSS_NODES[:, None]
        speeds = self.speed(nodes.ravel()).reshape(nodes.shape)
        return half * (_GAUSS_WEIGHTS @ speeds)

    def length_at(self, t: ArrayLike) -> np.ndarray:
        """``s(t)`` for t in [t0, t1]: the table, plus the piece from the table time below t."""
        t = check_parameter("t", t, self.t0, self.t1)
        flat = np.atleast_1d(t)
        index = np.clip(np.searchsorted(self.times, flat, "right") - 1, 0, self.times.size - 2)
        start = self.times[index]
        if self.method == "gauss":
            piece = self._integral(start, flat)
        else:
            both = self._points(np.concatenate([start, flat]))
            with np.errstate(over="ignore", invalid="ignore"):
                piece = _norms(both[flat.size :] - both[: flat.size])
        result = self.lengths[index] + piece
        return result.reshape(t.shape)[()] if t.ndim == 0 else result

    def time_at(self, s: ArrayLike) -> np.ndarray:
        """The time ``t`` with ``s(t) = s``, for s in [0, length] (scalar or array)."""
        s = check_finite("s", as_float_array("s", s))
        if s.ndim > 1:
            raise ValueError(f"s must be a scalar or one-dimensional; got shape {s.shape}")
        slack = 1e-9 * self.length  # rounding in the caller's s
        outside = (s < -slack) | (s > self.length + slack)
        if outside.any():
            bad = float(s[outside].flat[0]) if s.ndim else float(s)
            raise ValueError(f"s must lie in [0, length = {self.length:.6g}]; got s = {bad!r}")
        flat = np.clip(np.atleast_1d(s), 0.0, self.length)
        t = np.interp(flat, self.lengths, self.times)
        if self.method == "gauss" and self.refine:
            last = self.times.size - 2
            index = np.clip(np.searchsorted(self.lengths, flat, "right") - 1, 0, last)
            low, high = self.times[index], self.times[index + 1]
            for _ in range(self.refine):
                error = self.length_at(t) - flat
                speed = self.speed(t)
                moving = speed > 1e-300
                step = np.where(moving, error / np.where(moving, speed, 1.0), 0.0)
                t = np.clip(t - step, low, high)
        return t.reshape(s.shape)[()] if s.ndim == 0 else t

    def constant_speed_times(self, n: int) -> np.ndarray:
        """n times (t0 first, t1 last) at which the curve's points are equally far apart
        along the path: evaluating ``curve`` there moves it at constant speed."""
        n = check_integer("n", n, 2)
        if self.length == 0.0:  # the curve stands still: every time is as good
            return np.linspace(self.t0, self.t1, n)
        times = self.time_at(np.linspace(0.0, self.length, n))
        times[0], times[-1] = self.t0, self.t1
        return times

    def __repr__(self) -> str:
        return (
            f"ArcLength(length {self.length:.6g} over t in [{self.t0:g}, {self.t1:g}], "
            f"{self.samples} samples, {self.method})"
        )


# --------------------------------------------------------------------------------------------
# timing along a path
# --------------------------------------------------------------------------------------------
class PathTiming:
    """An object moved along a fixed ``path`` by a distance-time curve ``distance``.

    ``path`` is a curve of points (``path(w)`` of shape ``(m, d)``, with ``derivative``);
    ``distance(t)`` gives the share of the path's arc length covered at time ``t`` (0 at the
    start of the path, 1 at its end). Then::

        position(t) = path(w(L * distance(t)))      speed(t) = L * distance'(t)

    with ``L`` the path's length and ``w(s)`` the path parameter at arc length ``s``
    (``ArcLength.time_at``). The speed is signed: negative while the distance curve goes down
    (the object moves back along the path). Where ``distance(t)`` leaves [0, 1] (an
    interpolant that overshoots) the object stands at that end of the path.

    The times run over ``distance.times`` (its keys); ``samples`` as for ``ArcLength``, or
    ``arc``: the path's ``ArcLength``, made once for many timings of one path.
    """

    def __init__(self, path, distance, samples: int = 2048, arc: ArcLength | None = None):
        if not callable(distance) or not callable(getattr(distance, "derivative", None)):
            raise ValueError(
                f"distance must be a curve of time with a derivative (a kfanim.curves curve); "
                f"got {distance!r:.60}"
            )
        if arc is not None and arc.curve is not path:
            raise ValueError("arc must be the ArcLength of this path")
        self.arc = ArcLength(path, samples=samples) if arc is None else arc
        self.path, self.distance = path, distance
        times = getattr(distance, "times", None)
        if times is None:
            raise ValueError("distance must be a key-framed curve (with key times)")
        self.t0, self.t1 = float(times[0]), float(times[-1])
        if self.arc.length == 0.0:
            raise ValueError("path has length 0: an object cannot move along it")

    @property
    def length(self) -> float:
        """The path's arc length ``L``."""
        return self.arc.length

    def covered(self, t: ArrayLike) -> np.ndarray:
        """The arc length covered at ``t``: ``L * distance(t)``, held in [0, L]."""
        t = check_finite("t", as_float_array("t", t))
        share = np.asarray(self.distance(t), dtype=float)
        return np.clip(share * self.length, 0.0, self.length)

    def parameter(self, t: ArrayLike) -> np.ndarray:
        """The path parameter ``w`` at ``t`` (where the object is on the path)."""
        covered = self.covered(t)
        flat = np.atleast_1d(covered).ravel()
        w = self.arc.time_at(flat)
        return w.reshape(covered.shape)[()] if covered.ndim == 0 else w.reshape(covered.shape)

    def position(self, t: ArrayLike) -> np.ndarray:
        """The object's position at ``t``: ``(d,)`` for a scalar t, ``(m, d)`` for an array."""
        return np.asarray(self.path(self.parameter(t)), dtype=float)

    def speed(self, t: ArrayLike) -> np.ndarray:
        """The signed speed along the path, ``L * distance'(t)`` (0 where it is held at an end)."""
        t = check_finite("t", as_float_array("t", t))
        share = np.asarray(self.distance(t), dtype=float)
        rate = self.length * np.asarray(self.distance.derivative(t), dtype=float)
        held = ((share <= 0.0) & (rate < 0.0)) | ((share >= 1.0) & (rate > 0.0))
        held |= (share < 0.0) | (share > 1.0)
        return np.where(held, 0.0, rate)

    def __repr__(self) -> str:
        return f"PathTiming(a path of length {self.length:.6g}, times {self.t0:g} to {self.t1:g})"
