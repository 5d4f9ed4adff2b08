"""Tangent rules of the local key-frame curves (lesson 03 and 04), numpy only.

A rule computes the tangent ``m_i = dP/dt`` at every key from the keys around it; the curve is
then the cubic Hermite curve through the keys with those tangents (``kf.CatmullRom``,
``kf.KochanekBartels``, ``kf.CubicSpline``). Notation of the lessons: ``h_i = t_{i+1} - t_i``,
the chord slopes ``v_i = (P_{i+1} - P_i) / h_i``.

Local rules (``CATMULL_ROM_TANGENTS``), at an inner key from its two neighbours:

- ``"quadratic"``: the derivative at ``t_i`` of the quadratic through keys i - 1, i, i + 1;
- ``"finite-difference"``: the slide's ``(P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})``;
- ``"monotone"``: PCHIP (Fritsch-Carlson), no overshoot on monotone keys.

End conditions (``END_CONDITIONS``) say what the end keys, with one neighbour, get. The global
rule (the C2 cubic spline) solves a tridiagonal system for all tangents at once.
``path_knots`` turns a path of points into key times (uniform, centripetal, chordal).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._validate import (
    _fmt,
    as_float_array,
    check_choice,
    check_finite,
    check_times,
    check_values,
)

__all__ = [
    "CATMULL_ROM_TANGENTS",
    "END_CONDITIONS",
    "catmull_rom_tangents",
    "kochanek_bartels_tangents",
    "monotone_tangents",
    "path_knots",
]

#: The names of ``CatmullRom``'s tangent rules (the ``tangents=`` option), the default first.
CATMULL_ROM_TANGENTS = ("quadratic", "finite-difference", "monotone")

#: The end conditions of the local rules (the ``ends=`` option), the default first.
END_CONDITIONS = ("one-sided", "natural", "clamped", "closed")


# --------------------------------------------------------------------------------------------
# Catmull-Rom and monotone tangents
# --------------------------------------------------------------------------------------------
def catmull_rom_tangents(
    times: ArrayLike,
    values: ArrayLike,
    tangents: str = "quadratic",
    ends: str = "one-sided",
    end_tangents: ArrayLike | None = None,
) -> np.ndarray:
    """The Catmull-Rom tangents m_i = dP/dt at the keys, by the rule named ``tangents``.

    With ``h_{i-1} = t_i - t_{i-1}``, ``h_i = t_{i+1} - t_i`` and the chord slopes
    ``v_k = (P_{k+1} - P_k) / h_k``, at an inner key:

    ``"quadratic"`` (the default, Catmull-Rom / Barry-Goldman on any times)
        ``m_i = (h_i v_{i-1} + h_{i-1} v_i) / (h_{i-1} + h_i)``: the derivative at ``t_i`` of
        the quadratic through the keys ``i - 1``, ``i``, ``i + 1``. A quadratic is reproduced
        exactly, whatever the spacing (``splines.CatmullRom(values, grid=times)`` has the same
        tangents at the inner keys).
    ``"finite-difference"`` (the slide's formula)
        ``m_i = (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})``, the slope of the chord between the
        neighbours: it ignores where ``t_i`` lies between them.
    ``"monotone"`` (PCHIP, Fritsch-Carlson; see ``monotone_tangents``)
        ``m_i = 0`` where ``v_{i-1}`` and ``v_i`` differ in sign or one is 0, else their
        weighted harmonic mean: the curve never overshoots monotone keys.

    On uniform times the first two are ``(P_{i+1} - P_{i-1}) / (2 h)``. ``ends`` (one of
    ``END_CONDITIONS``) sets the end keys' tangents:

    ``"one-sided"`` (default)
        the chord slopes ``m_0 = v_0``, ``m_n = v_{n-1}``; for ``"monotone"``, PCHIP's own
        shape-preserving three-point end rule (exactly ``scipy.interpolate.PchipInterpolator``).
    ``"natural"``
        second derivative 0 at both ends: ``m_0 = (3 v_0 - m_1) / 2``,
        ``m_n = (3 v_{n-1} - m_{n-1}) / 2``.
    ``"clamped"``
        ``end_tangents = (m_0, m_n)``, each shaped like one value (default zeros).
    ``"closed"``
        a loop: ``values[0]`` must equal ``values[-1]``; the end keys get the inner rule across
        the wrap (the key before key 0 is key n - 1, ``h_{-1} = h_{n-1}``), so the curve is C1
        where it closes.

    Same shape as ``values``; needs at least 2 keys (with 2, ``"one-sided"`` and ``"natural"``
    give the straight line).
    """
    times = check_times("times", times, minimum=2)
    values2d, scalar = check_values("values", values, count=times.size)
    rule = _check_tangent_rule(tangents)
    ends, given = _check_ends(ends, end_tangents, values2d, scalar)
    result = _local_tangents(times, values2d, rule, ends, given)
    return result[:, 0] if scalar else result


def monotone_tangents(times: ArrayLike, values: ArrayLike) -> np.ndarray:
    """PCHIP tangents dP/dt: those of ``scipy.interpolate.PchipInterpolator``, per coordinate.

    At an inner key, with the chord slopes ``v_{i-1}``, ``v_i`` (Fritsch-Carlson's condition,
    Fritsch-Butland / Brodlie's weighted harmonic mean)::

        m_i = 0                                      if v_{i-1} v_i <= 0
        (w1 + w2) / m_i = w1 / v_{i-1} + w2 / v_i    else, w1 = 2 h_i + h_{i-1},
                                                           w2 = h_i + 2 h_{i-1}

    so ``|m_i| <= 3 min(|v_{i-1}|, |v_i|)`` and each segment stays between its two key values
    when the keys are monotone. End keys: the three-point estimate
    ``d = ((2 h_0 + h_1) v_0 - h_0 v_1) / (h_0 + h_1)``, set to 0 if its sign differs from
    ``v_0``'s and to ``3 v_0`` if ``v_0`` and ``v_1`` differ in sign and ``|d| > 3 |v_0|``.
    With 2 keys: the chord slope. Same as ``catmull_rom_tangents(times, values, "monotone")``.
    """
    return catmull_rom_tangents(times, values, "monotone")


def _check_tangent_rule(tangents) -> str:
    if not isinstance(tangents, str):
        raise ValueError(
            f"tangents must name a rule, one of {', '.join(map(repr, CATMULL_ROM_TANGENTS))}; "
            f"got {_short_repr(tangents)} (for tangents given as numbers use kf.Hermite)"
        )
    check_choice("tangents", tangents, CATMULL_ROM_TANGENTS)
    return tangents


def _short_repr(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_ends(ends, end_tangents, values2d: np.ndarray, scalar: bool, choices=END_CONDITIONS):
    """``(ends, (m_0, m_n) or None)``: the end condition by name and, for "clamped", the end
    tangents as an array (2, d); "closed" needs equal first and last values."""
    check_choice("ends", ends, choices)
    if ends != "clamped":
        if end_tangents is not None:
            raise ValueError(
                f"end_tangents is only used with ends='clamped'; got ends={ends!r} and "
                f"end_tangents={_short_repr(end_tangents)}"
            )
        if ends == "closed" and not np.array_equal(values2d[0], values2d[-1]):
            raise ValueError(
                f"ends='closed' needs the first and the last key values equal (a loop); got "
                f"values[0] = {_fmt(values2d[0, 0] if scalar else values2d[0])} and values[-1] = "
                f"{_fmt(values2d[-1, 0] if scalar else values2d[-1])}"
            )
        return ends, None
    d = values2d.shape[1]
    if end_tangents is None:
        return ends, np.zeros((2, d))
    given = as_float_array("end_tangents", end_tangents)
    expected = (2,) if scalar else (2, d)
    if given.shape != expected:
        raise ValueError(
            f"end_tangents must be (m_0, m_n), shape {expected} (one tangent like one value at "
            f"each end); got shape {given.shape}"
        )
    return ends, check_finite("end_tangents", given).reshape(2, d)


def _chord_slopes(times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``v_k = (P_{k+1} - P_k) / (t_{k+1} - t_k)``, shape ``(n - 1, d)``."""
    with np.errstate(over="ignore", invalid="ignore"):  # checked by the callers
        return np.diff(values, axis=0) / np.diff(times)[:, None]


def _inner_rule(rule: str, steps: np.ndarray, slopes: np.ndarray) -> np.ndarray:
    """Tangents at the keys between consecutive segments: ``steps`` (k + 1, 1) and ``slopes``
    (k + 1, d) of the segments around them give k tangents."""
    before, after = steps[:-1], steps[1:]
    v_before, v_after = slopes[:-1], slopes[1:]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if rule == "quadratic":
            weight = before / (before + after)
            return (1.0 - weight) * v_before + weight * v_after
        if rule == "finite-difference":  # (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})
            return (before * v_before + after * v_after) / (before + after)
        return _pchip_inner(before, after, v_before, v_after)


def _pchip_inner(before, after, v_before, v_after) -> np.ndarray:
    """Fritsch-Carlson: 0 at an extremum, else the weighted harmonic mean of the slopes,
    computed with both slopes and weights scaled to at most 1 (nothing overflows)."""
    sign = np.sign(v_before)
    same = (sign == np.sign(v_after)) & (v_before != 0) & (v_after != 0)
    a, b = np.abs(v_before), np.abs(v_after)
    largest = np.where(same, np.maximum(a, b), 1.0)
    span = before + after
    w1, w2 = (2 * after + before) / span, (after + 2 * before) / span  # w1 + w2 = 3
    mean = 3.0 / (w1 / np.where(same, a / largest, 1.0) + w2 / np.where(same, b / largest, 1.0))
    return np.where(same, sign * largest * mean, 0.0)


def _pchip_end(h0, h1, m0, m1) -> np.ndarray:
    """PCHIP's end tangent (scipy's shape-preserving three-point estimate)."""
    with np.errstate(over="ignore", invalid="ignore"):
        d = ((2 * h0 + h1) / (h0 + h1)) * m0 - (h0 / (h0 + h1)) * m1
        d = np.where(np.sign(d) != np.sign(m0), 0.0, d)
        clip = (np.sign(m0) != np.sign(m1)) & (np.abs(d) > 3.0 * np.abs(m0))
        return np.where(clip, 3.0 * m0, d)


def _local_tangents(times, values, rule: str, ends: str, end_tangents) -> np.ndarray:
    """Inner keys by ``rule``, end keys by ``ends``; shape (n, d), finite or ValueError."""
    steps = np.diff(times)[:, None]
    slopes = _chord_slopes(times, values)
    tangents = np.empty_like(values)
    tangents[1:-1] = _inner_rule(rule, steps, slopes)
    with np.errstate(over="ignore", invalid="ignore"):  # checked below
        if ends == "closed":
            tangents[0] = tangents[-1] = _inner_rule(rule, steps[[-1, 0]], slopes[[-1, 0]])[0]
        elif ends == "clamped":
            tangents[0], tangents[-1] = end_tangents
        elif times.size == 2:  # one segment: the straight line (one-sided or natural)
            tangents[:] = slopes[0]
        elif ends == "natural":  # P'' = 0 at the end keys
            tangents[0] = (3 * slopes[0] - tangents[1]) / 2
            tangents[-1] = (3 * slopes[-1] - tangents[-2]) / 2
        elif rule == "monotone":
            tangents[0] = _pchip_end(steps[0], steps[1], slopes[0], slopes[1])
            tangents[-1] = _pchip_end(steps[-1], steps[-2], slopes[-1], slopes[-2])
        else:
            tangents[0], tangents[-1] = slopes[0], slopes[-1]
    return _check_tangents("tangent", tangents)


def _check_tangents(what: str, tangents: np.ndarray) -> np.ndarray:
    """Refuse tangents built from finite keys that overflowed, naming the key."""
    bad = ~np.isfinite(tangents)
    if bad.any():
        key = int(np.argwhere(bad)[0][0])
        raise ValueError(
            f"values too large for the time steps: {what} at key {key} overflows the float "
            f"range; use smaller values or longer time steps"
        )
    return tangents


# --------------------------------------------------------------------------------------------
# the C2 cubic spline: a tridiagonal system
# --------------------------------------------------------------------------------------------
def _spline_tangents(times, values, ends: str, end_tangents) -> np.ndarray:
    """Tangents of the interpolating C2 cubic spline. Each inner row, divided by
    ``h_{i-1} + h_i`` (so every coefficient is at most 2)::

        h_i m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_{i-1} m_{i+1} = 3 (h_i v_{i-1} + h_{i-1} v_i)

    natural ends ``2 m_0 + m_1 = 3 v_0`` (P''(t_0) = 0), clamped ones given, closed ones the
    same row across the wrap (a cyclic system). Strictly diagonally dominant: Thomas'
    algorithm without pivoting is stable; O(n d).
    """
    steps = np.diff(times)
    slopes = _chord_slopes(times, values)
    n = times.size
    if ends == "closed":
        before, after = np.roll(steps, 1), steps  # h_{i-1}, h_i at the keys 0 .. n - 2
        lower, upper = after / (before + after), before / (before + after)
        around = np.r_[steps[-1:], steps][:, None]  # the segment before key 0 is segment n - 1
        with np.errstate(over="ignore", invalid="ignore"):
            rhs = 3 * _inner_rule("quadratic", around, np.vstack([slopes[-1:], slopes]))
        _check_tangents("tangent", rhs)
        with np.errstate(over="ignore", invalid="ignore"):  # checked below
            solved = _solve_cyclic(lower, np.full(n - 1, 2.0), upper, rhs)
        tangents = np.vstack([solved, solved[:1]])
        return _check_tangents("tangent", tangents)
    lower, diag, upper = np.empty(n), np.full(n, 2.0), np.empty(n)
    rhs = np.empty_like(values)
    before, after = steps[:-1], steps[1:]
    lower[1:-1], upper[1:-1] = after / (before + after), before / (before + after)
    with np.errstate(over="ignore", invalid="ignore"):
        rhs[1:-1] = 3 * _inner_rule("quadratic", steps[:, None], slopes)
        if ends == "natural":
            lower[-1], upper[0] = 1.0, 1.0
            rhs[0], rhs[-1] = 3 * slopes[0], 3 * slopes[-1]
        else:  # clamped: the rows m_0 = given, m_n = given
            lower[-1], upper[0], diag[0], diag[-1] = 0.0, 0.0, 1.0, 1.0
            rhs[0], rhs[-1] = end_tangents
    _check_tangents("tangent", rhs)
    with np.errstate(over="ignore", invalid="ignore"):  # checked next
        solved = _solve_tridiagonal(lower, diag, upper, rhs)
    return _check_tangents("tangent", solved)


def _solve_tridiagonal(lower, diag, upper, rhs) -> np.ndarray:
    """Thomas' algorithm: row i is ``lower[i] x_{i-1} + diag[i] x_i + upper[i] x_{i+1}``."""
    k = diag.size
    c = np.empty(k)
    x = np.array(rhs, dtype=float)
    c[0] = upper[0] / diag[0]
    x[0] = x[0] / diag[0]
    for i in range(1, k):
        pivot = diag[i] - lower[i] * c[i - 1]
        c[i] = upper[i] / pivot if i < k - 1 else 0.0
        x[i] = (x[i] - lower[i] * x[i - 1]) / pivot
    for i in range(k - 2, -1, -1):
        x[i] -= c[i] * x[i + 1]
    return x


def _solve_cyclic(lower, diag, upper, rhs) -> np.ndarray:
    """A cyclic tridiagonal system (``lower[0]`` multiplies x_{k-1}, ``upper[-1]`` x_0), by
    Sherman-Morrison on Thomas' algorithm; systems of at most 3 unknowns densely."""
    k = diag.size
    if k <= 3:
        matrix = np.diag(diag)
        for i in range(k):
            matrix[i, (i - 1) % k] += lower[i]
            matrix[i, (i + 1) % k] += upper[i]
        return np.linalg.solve(matrix, rhs)
    top, bottom = lower[0], upper[-1]  # A[0, k-1] and A[k-1, 0]
    gamma = -diag[0]
    changed = diag.copy()
    changed[0] -= gamma
    changed[-1] -= bottom * top / gamma
    x = _solve_tridiagonal(lower, changed, upper, rhs)
    u = np.zeros((k, 1))
    u[0], u[-1] = gamma, bottom
    z = _solve_tridiagonal(lower, changed, upper, u)
    factor = (x[0] + top * x[-1] / gamma) / (1 + z[0, 0] + top * z[-1, 0] / gamma)
    return x - factor[None, :] * z


# --------------------------------------------------------------------------------------------
# Kochanek-Bartels
# --------------------------------------------------------------------------------------------
def kochanek_bartels_tangents(
    times: ArrayLike,
    values: ArrayLike,
    tension: ArrayLike = 0.0,
    continuity: ArrayLike = 0.0,
    bias: ArrayLike = 0.0,
):
    """Incoming and outgoing Kochanek-Bartels tangents (dP/dt) at every key.

    At an inner key with tension τ (tau), continuity c, bias b, the time steps
    ``h_{i-1} = t_i - t_{i-1}``, ``h_i = t_{i+1} - t_i``, the span
    ``Δ_i = h_{i-1} + h_i = t_{i+1} - t_{i-1}`` and the chord slopes
    ``v_{i-1} = (P_i - P_{i-1}) / h_{i-1}``, ``v_i = (P_{i+1} - P_i) / h_i``::

        m_i^in  = (1-τ) [(1-c)(1+b) h_i v_{i-1} + (1+c)(1-b) h_{i-1} v_i] / Δ_i
        m_i^out = (1-τ) [(1+c)(1+b) h_i v_{i-1} + (1-c)(1-b) h_{i-1} v_i] / Δ_i

    the non-uniform Kochanek-Bartels tangents of the ``splines`` package
    (``splines.KochanekBartels(values, grid=times, tcb=...)`` at the inner keys). On uniform
    times ``h_i v_{i-1} = P_i - P_{i-1}`` and ``h_{i-1} v_i = P_{i+1} - P_i``: the classic
    formula with the chords divided by ``Δ_i = 2h``. With τ = c = b = 0 both are
    ``CatmullRom``'s default tangent on any times. At the end keys: ``(1 - τ)`` times the
    one-sided chord slope. Returns ``(incoming, outgoing)``, each shaped like ``values``.
    """
    times = check_times("times", times, minimum=2)
    values2d, scalar = check_values("values", values, count=times.size)
    parameters = _kb_parameters(times.size, tension, continuity, bias)
    incoming, outgoing = _kb_tangents(times, values2d, *parameters)
    if scalar:
        return incoming[:, 0], outgoing[:, 0]
    return incoming, outgoing


def _check_shape_parameter(name: str, value: ArrayLike, count: int) -> np.ndarray:
    """A Kochanek-Bartels parameter: a finite scalar or one number per key."""
    arr = as_float_array(name, value)
    if arr.ndim == 0:
        arr = np.full(count, float(arr))
    elif arr.shape != (count,):
        raise ValueError(
            f"{name} must be a scalar or have one entry per key ({count},); got shape {arr.shape}"
        )
    return check_finite(name, arr)


def _kb_parameters(count: int, tension, continuity, bias) -> list[np.ndarray]:
    """Tension, continuity and bias, each as one number per key (count,)."""
    given = {"tension": tension, "continuity": continuity, "bias": bias}
    return [_check_shape_parameter(name, value, count) for name, value in given.items()]


def _kb_tangents(times, values, tension, continuity, bias):
    t, c, b = tension[:, None], continuity[:, None], bias[:, None]
    incoming = np.empty_like(values)
    outgoing = np.empty_like(values)
    slopes = _chord_slopes(times, values)
    steps = np.diff(times)[:, None]
    span = steps[:-1] + steps[1:]
    ti, ci, bi = t[1:-1], c[1:-1], b[1:-1]
    with np.errstate(over="ignore", invalid="ignore"):  # checked below
        before = steps[1:] * slopes[:-1]  # h_i v_{i-1}
        after = steps[:-1] * slopes[1:]  # h_{i-1} v_i
        incoming[1:-1] = (
            (1 - ti) * ((1 - ci) * (1 + bi) * before + (1 + ci) * (1 - bi) * after) / span
        )
        outgoing[1:-1] = (
            (1 - ti) * ((1 + ci) * (1 + bi) * before + (1 - ci) * (1 - bi) * after) / span
        )
        incoming[0] = outgoing[0] = (1 - t[0]) * slopes[0]
        incoming[-1] = outgoing[-1] = (1 - t[-1]) * slopes[-1]
    why = "incoming tangent (values, tension, continuity or bias too large)"
    _check_tangents(why, incoming)
    _check_tangents(why.replace("incoming", "outgoing"), outgoing)
    return incoming, outgoing


# --------------------------------------------------------------------------------------------
# paths without key times
# --------------------------------------------------------------------------------------------
def path_knots(points: ArrayLike, alpha: float) -> np.ndarray:
    """Key times for a path of points: ``t_0 = 0``, ``t_{i+1} = t_i + |P_{i+1} - P_i|^alpha``.

    ``alpha`` in [0, 1]: 0 uniform (steps of 1), 1/2 centripetal, 1 chordal (the chord
    lengths). Centripetal Catmull-Rom never forms a cusp or a loop inside a segment (Yuksel,
    Schaefer and Keyser 2011). ``points`` has shape (n, d) (or (n,) for a path on a line),
    n >= 2; two equal consecutive points are refused (a path has no direction there).
    Returns the n knots, strictly increasing.
    """
    points2d, _ = check_values("points", points)
    if points2d.shape[0] < 2:
        raise ValueError(f"points needs at least 2 points; got {points2d.shape[0]}")
    alpha = _check_alpha(alpha)
    with np.errstate(over="ignore", invalid="ignore"):
        chords = np.diff(points2d, axis=0)
        largest = np.abs(chords).max(axis=1)
    if not np.isfinite(largest).all():
        i = int(np.argmax(~np.isfinite(largest)))
        raise ValueError(
            f"points {i} and {i + 1} are too far apart: their difference overflows the float range"
        )
    if (largest == 0).any():
        i = int(np.argmax(largest == 0))
        raise ValueError(
            f"points must not repeat: points[{i}] and points[{i + 1}] are the same point "
            f"{_fmt(points2d[i])} (a path has no direction there); remove one of them"
        )
    scaled = np.sqrt(((chords / largest[:, None]) ** 2).sum(axis=1))  # |chord| / largest
    with np.errstate(over="ignore"):  # |chord|^alpha without overflow or underflow of |chord|
        knots = np.concatenate([[0.0], np.cumsum(largest**alpha * scaled**alpha)])
    if not np.isfinite(knots[-1]) or (np.diff(knots) <= 0).any():
        raise ValueError(
            f"points: the path's knots (sums of |P_(i+1) - P_i|^{alpha:g}) do not fit the float "
            f"range or two are equal in floating point; scale the points"
        )
    return knots


def _check_alpha(alpha) -> float:
    value = as_float_array("alpha", alpha)
    if value.ndim != 0 or not np.isfinite(value) or not 0.0 <= value <= 1.0:
        raise ValueError(
            f"alpha must be a number in [0, 1] (0 uniform, 0.5 centripetal, 1 chordal); "
            f"got alpha = {_short_repr(alpha)}"
        )
    return float(value)
