"""The bases of the lesson's curves and the constructions on them, numpy only.

Every curve of ``kfanim.curves`` is built from what this module computes:

- polynomial pieces in the power basis ``sum_k c_k s^k`` (``s = t - t_i``), evaluated by
  Horner's rule, with the bounds that keep every value and derivative finite;
- the Hermite basis ``H0, H1, H2, H3`` and its matrix (``hermite_basis``,
  ``hermite_basis_derivative``, ``hermite_matrix``);
- the Bernstein basis and de Casteljau's construction (``bernstein``, ``de_casteljau``) behind
  Bezier curves;
- B-spline knots and de Boor's algorithm;
- the barycentric weights of the Lagrange basis behind the global polynomial.

``kfanim.curves`` re-exports the public names, so ``kfanim.curves.hermite_basis`` still works.
The notebooks ``02_linear_and_hermite`` and ``04_global_methods`` derive the formulas.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ._validate import (
    _fmt,
    as_float_array,
    check_finite,
    check_integer,
    check_parameter,
    check_result,
    check_values,
)

__all__ = [
    "MAX_BEZIER_DEGREE",
    "MAX_CASTELJAU_NUMBERS",
    "hermite_basis",
    "hermite_basis_derivative",
    "hermite_matrix",
    "bernstein",
    "de_casteljau",
]

# Sorted samples are evaluated slice by slice when a segment holds this many samples on average.
_SAMPLES_PER_SEGMENT = 64
# Sorted samples are evaluated in blocks of about this many numbers, so they stay in cache.
_BLOCK_SIZE = 1 << 15


# --------------------------------------------------------------------------------------------
# polynomial pieces in the power basis
# --------------------------------------------------------------------------------------------
def _derivative_coefficients(coef: np.ndarray, order: int) -> np.ndarray:
    """Coefficients (K - order, d, nseg) of the order-th derivative of sum_k coef[k] s^k."""
    count = coef.shape[0]
    if order == 0:
        return coef
    if order >= count:
        return np.zeros((1, *coef.shape[1:]))
    k = np.arange(order, count)
    falling = np.ones(count - order)
    for j in range(order):
        falling *= k - j
    return coef[order:] * falling[:, None, None]


def _check_piece_bounds(breaks: np.ndarray, coef: np.ndarray, what: str) -> None:
    """Refuse pieces whose values or derivatives could overflow anywhere on their interval.

    On piece i of length h the r-th derivative is bounded by
    ``M_r = sum_{k >= r} k! / (k - r)! |c_k| h^(k - r)``; the partial sums of Horner's rule are
    bounded by the same numbers. So when every ``M_r`` is finite (with a margin for rounding),
    every value and every derivative, and every intermediate of their evaluation, is finite for
    every t. O(K^2 d n) at construction; K <= 4 for the local curves.
    """
    count = coef.shape[0]
    if not np.isfinite(coef).all():
        index = np.argwhere(~np.isfinite(coef))[0]
        power, segment = int(index[0]), int(index[2])
        raise ValueError(
            f"{what} cannot be built: values too large for the time steps: the coefficient of "
            f"s^{power} on segment {segment} (keys {segment} and {segment + 1}) overflows"
        )
    h = np.diff(breaks)
    magnitude = np.abs(coef)
    with np.errstate(over="ignore", invalid="ignore"):
        for r in range(count):
            bound = np.zeros(coef.shape[1:])
            for k in range(count - 1, r - 1, -1):  # Horner in h on |c_k| k!/(k-r)!
                bound = bound * h + magnitude[k] * float(math.perm(k, r))
            bad = ~np.isfinite(bound * _ROUNDING_MARGIN)
            if bad.any():
                segment = int(np.argwhere(bad)[0][1])
                what_r = "values" if r == 0 else f"derivative of order {r}"
                raise ValueError(
                    f"{what} cannot be built: values too large for the time steps: the {what_r} "
                    f"on segment {segment} (from {_fmt(breaks[segment])} to "
                    f"{_fmt(breaks[segment + 1])}) may overflow the float range; use smaller "
                    f"values or longer time steps"
                )


# Bounds must stay finite when multiplied by this (rounding in Horner's rule is far smaller).
_ROUNDING_MARGIN = 1.0 + 1e-9


def _horner(count: int, term, s: np.ndarray, out: np.ndarray) -> None:
    """out (d, L) = sum_k term(k) s^k by Horner's rule; ``term(k)`` broadcasts to (d, L)."""
    if count == 1:
        out[...] = term(0)
        return
    np.multiply(term(count - 1), s, out=out)
    for k in range(count - 2, -1, -1):
        out += term(k)
        if k:
            out *= s


def _evaluate_pieces(breaks: np.ndarray, coef: np.ndarray, t: np.ndarray, inside: bool):
    """Evaluate polynomial pieces at t (m,); returns (d, m).

    Piece i is ``sum_k coef[k, :, i] (t - breaks[i])^k`` on ``[breaks[i], breaks[i+1])`` (the
    last piece includes its right end). Outside ``[breaks[0], breaks[-1]]`` the caller fills in.
    """
    count, dim, nseg = coef.shape
    m = t.size
    out = np.empty((dim, m))
    if m == 0:
        return out
    if m >= _SAMPLES_PER_SEGMENT * nseg and bool(np.all(t[1:] >= t[:-1])):
        starts = np.searchsorted(t, breaks[:-1], "left")
        stop = int(np.searchsorted(t, breaks[-1], "right"))
        ends = np.append(starts[1:], stop)
        block = max(1024, _BLOCK_SIZE // dim)
        for i in range(nseg):
            column = coef[:, :, i, None]  # (K, d, 1)
            for a in range(int(starts[i]), int(ends[i]), block):
                b = min(a + block, int(ends[i]))
                _horner(count, column.__getitem__, t[a:b] - breaks[i], out[:, a:b])
        return out
    index = np.searchsorted(breaks[1:-1], t, "right")
    s = t if inside else np.clip(t, breaks[0], breaks[-1])
    _horner(count, lambda k: coef[k][:, index], s - breaks[index], out)
    return out


# --------------------------------------------------------------------------------------------
# Hermite basis
# --------------------------------------------------------------------------------------------
# Columns: coefficients of H0, H1, H2, H3 on the powers [u^3, u^2, u, 1]. This is the slide's
# matrix; it multiplies the vector [P0, P0', P1', P1] of the slide's weighted sum.
_HERMITE_COLUMNS = np.array(
    [[2.0, 1.0, 1.0, -2.0], [-3.0, -2.0, -1.0, 3.0], [0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]]
)


def _power_row(u: np.ndarray, order: int) -> np.ndarray:
    """The order-th derivative of [u^3, u^2, u, 1], shape (..., 4)."""
    powers = np.array([3, 2, 1, 0])
    factor = np.ones(4)
    for j in range(min(order, 4)):  # zero beyond order 3 (also for order = 10**400)
        factor = factor * (powers - j)
    exponent = np.maximum(powers - order, 0)
    return factor * u[..., None] ** exponent


def hermite_basis(u: ArrayLike) -> np.ndarray:
    """The lesson's Hermite basis ``[H0, H1, H2, H3](u)``, shape ``u.shape + (4,)``.

    ``H0 = 2u^3 - 3u^2 + 1``, ``H1 = u^3 - 2u^2 + u``, ``H2 = u^3 - u^2``, ``H3 = -2u^3 + 3u^2``;
    the segment is ``P(u) = P0 H0 + P0' H1 + P1' H2 + P1 H3`` with P0', P1' = dP/du.
    """
    return hermite_basis_derivative(u, 0)


def hermite_basis_derivative(u: ArrayLike, order: int = 1) -> np.ndarray:
    """The ``order``-th u-derivative of ``[H0, H1, H2, H3]``, shape ``u.shape + (4,)``;
    zero beyond order 3."""
    order = min(check_integer("order", order, 0), 4)  # zero beyond order 3
    u = check_finite("u", as_float_array("u", u))
    with np.errstate(over="ignore", invalid="ignore"):  # checked next
        basis = _power_row(u, order) @ _HERMITE_COLUMNS
    return check_result("the Hermite basis", basis, "u too large")


def hermite_matrix() -> np.ndarray:
    """The 4x4 matrix M with ``P(u) = [u^3, u^2, u, 1] @ M @ [P0, P0', P1, P1']``.

    Its columns are the coefficient vectors of H0, H1, H3, H2 (in that order), matching the
    vector ``[P0, P0', P1, P1']``; P0', P1' are derivatives with respect to u (``h * dP/dt``)::

        [[ 2,  1, -2,  1],
         [-3, -2,  3, -1],
         [ 0,  1,  0,  0],
         [ 1,  0,  0,  0]]

    Note (slides): the slide's matrix has the columns of H0, H1, H2, H3, which belong to the
    order ``[P0, P0', P1', P1]`` of its weighted sum, but it multiplies the vector
    ``[P0, P0', P1, P1']``: its last two columns are swapped for that vector.
    """
    return _HERMITE_COLUMNS[:, [0, 1, 3, 2]].copy()


def _hermite_coefficients(times, values, outgoing, incoming) -> np.ndarray:
    """Power coefficients (4, d, n-1) in s = t - t_i of the cubic Hermite segments.

    With h = t_{i+1} - t_i, chord slope c = (P_{i+1} - P_i) / h, start tangent m0 and end
    tangent m1 (both dP/dt): P(s) = P_i + m0 s + (3c - 2 m0 - m1)/h s^2 + (m0 + m1 - 2c)/h^2 s^3.
    """
    h = np.diff(times)[:, None]
    p0, p1 = values[:-1], values[1:]
    m0, m1 = outgoing[:-1], incoming[1:]
    with np.errstate(over="ignore", invalid="ignore", under="ignore"):  # checked by the caller
        slope = (p1 - p0) / h
        c2 = (3.0 * slope - 2.0 * m0 - m1) / h
        c3 = (m0 + m1 - 2.0 * slope) / h / h
    return np.stack([p0, m0, c2, c3]).transpose(0, 2, 1)


# --------------------------------------------------------------------------------------------
# Bernstein basis and de Casteljau's construction
# --------------------------------------------------------------------------------------------
def bernstein(n: int, i: int, u: ArrayLike) -> np.ndarray:
    """The Bernstein polynomial ``B_{i,n}(u) = C(n, i) u^i (1 - u)^(n - i)``, 0 <= i <= n.

    Vectorized over ``u`` (any real u; the basis is used on [0, 1]); ``n`` at most
    ``MAX_BEZIER_DEGREE``. Where the direct product would overflow or underflow (``C(n, i)``
    passes 1e308 from n = 1030 on, while ``u^i`` underflows), it is computed from logarithms:
    ``exp(log C(n, i) + i log|u| + (n - i) log|1 - u|)`` with ``log C`` from the exact integer.
    A value beyond the float range (u far outside [0, 1]) raises ``ValueError``.
    """
    n = check_integer("n", n, 0, MAX_BEZIER_DEGREE)
    if isinstance(i, bool) or not isinstance(i, int | np.integer) or not 0 <= i <= n:
        raise ValueError(f"i must be an integer with 0 <= i <= n = {n}; got i = {i!r}")
    i = int(i)
    u = check_finite("u", as_float_array("u", u))
    comb = math.comb(n, i)
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        rest = 1.0 - u
        left, right = u**i, rest ** (n - i)
        direct = (float(comb) if comb < 2**1000 else np.inf) * left * right
        tiny = np.finfo(float).tiny
        normal = (np.abs(left) >= tiny) & (np.abs(right) >= tiny) & np.isfinite(direct)
        if normal.all():
            return direct
        log_value = (
            math.log(comb)
            + (i * np.log(np.abs(u)) if i else 0.0)
            + ((n - i) * np.log(np.abs(rest)) if n - i else 0.0)
        )
        sign = np.where((u < 0) & (i % 2 == 1), -1.0, 1.0)
        sign = np.where((rest < 0) & ((n - i) % 2 == 1), -sign, sign)
        result = np.where(normal, direct, sign * np.exp(log_value))
    return check_result(f"bernstein({n}, {i}, u)", result, "u too far outside [0, 1]")


#: Highest degree of a Bezier curve (and of ``bernstein``): de Casteljau's algorithm costs
#: O(n^2) per point, and a lesson draws curves of degree 1 to about 10.
MAX_BEZIER_DEGREE = 1100
#: Most numbers ``de_casteljau`` returns (every level of the construction at every u; 80 MB).
MAX_CASTELJAU_NUMBERS = 10_000_000


def de_casteljau(points: ArrayLike, u: ArrayLike) -> list[np.ndarray]:
    """Every level of de Casteljau's construction at parameter ``u`` in [0, 1].

    Level 0 is the control points, level r has ``n + 1 - r`` points
    ``P^r_i = (1 - u) P^(r-1)_i + u P^(r-1)_(i+1)``, and the last level holds one point: the
    curve point. For a scalar ``u`` level r has shape ``(n + 1 - r,)`` or ``(n + 1 - r, d)``
    (like ``points``); for ``u`` of shape ``(m,)`` every level has a leading u axis:
    ``(m, n + 1 - r)`` or ``(m, n + 1 - r, d)``. So the curve point is ``levels[-1][0]``
    (scalar u) or ``levels[-1][:, 0]`` (array u).
    """
    points2d, scalar = check_values("points", points)
    count = points2d.shape[0]
    if count < 1:
        raise ValueError("points needs at least 1 point; got 0")
    _check_bezier_count(count)
    uu = check_parameter("u", u)
    numbers = uu.size * count * (count + 1) // 2 * points2d.shape[1]
    if numbers > MAX_CASTELJAU_NUMBERS:
        raise ValueError(
            f"de_casteljau would return {numbers} numbers (every level at every u) for "
            f"{count} points and {uu.size} values of u; at most MAX_CASTELJAU_NUMBERS = "
            f"{MAX_CASTELJAU_NUMBERS}: use fewer u values, or Bezier(points)(u) for the curve"
        )
    weights = uu[..., None, None]
    level = np.broadcast_to(points2d, (*uu.shape, *points2d.shape)).copy()
    levels = [level]
    while level.shape[-2] > 1:
        level = (1.0 - weights) * level[..., :-1, :] + weights * level[..., 1:, :]
        levels.append(level)
    return [lvl[..., 0] for lvl in levels] if scalar else levels


def _casteljau_point(points: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The curve point only (no levels kept) at u (m,): shape (d, m), updated in place."""
    work = np.repeat(points[:, :, None], u.size, axis=2)  # (n + 1, d, m)
    for count in range(points.shape[0] - 1, 0, -1):
        low = work[:count]
        step = work[1 : count + 1] - low
        step *= u
        low += step  # P_i + u (P_{i+1} - P_i)
    return work[0]


def _check_bezier_count(count: int) -> None:
    if count > MAX_BEZIER_DEGREE + 1:
        raise ValueError(
            f"points has {count} points; at most MAX_BEZIER_DEGREE + 1 = {MAX_BEZIER_DEGREE + 1} "
            f"(degree {MAX_BEZIER_DEGREE}; evaluation costs O(degree^2) per point): use a "
            f"BSpline or a chain of low-degree curves"
        )


def _float(integer: int) -> float:
    """A Python integer as a float, ``inf`` beyond the float range (no OverflowError)."""
    try:
        return float(integer)
    except OverflowError:
        return math.inf


def _bezier_power_coefficients(points: np.ndarray) -> np.ndarray:
    """Power-basis coefficients a_j = C(n, j) Delta^j P_0, shape (n + 1, d)."""
    n = points.shape[0] - 1
    coef = np.empty_like(points)
    differences = points
    with np.errstate(over="ignore", invalid="ignore"):  # checked by _set_pieces
        for j in range(n + 1):
            coef[j] = _float(math.comb(n, j)) * differences[0]
            differences = np.diff(differences, axis=0)
    return coef


# --------------------------------------------------------------------------------------------
# B-spline knots and de Boor's algorithm
# --------------------------------------------------------------------------------------------
def _check_knots(knots: ArrayLike, count: int, degree: int) -> np.ndarray:
    """User knots: count + degree + 1 finite, non-decreasing numbers, none repeated more than
    degree + 1 times, with a non-empty domain knots[degree] < knots[count]."""
    knots = as_float_array("knots", knots)
    expected = count + degree + 1
    if knots.ndim != 1 or knots.size != expected:
        raise ValueError(
            f"knots must be a 1-D array of len(points) + degree + 1 = {count} + {degree} + 1 "
            f"= {expected} numbers; got shape {knots.shape}"
        )
    check_finite("knots", knots)
    steps = np.diff(knots)
    if (steps < 0).any():
        i = int(np.argmax(steps < 0)) + 1
        raise ValueError(
            f"knots must be non-decreasing; knots[{i}] = {_fmt(knots[i])} is < "
            f"knots[{i - 1}] = {_fmt(knots[i - 1])}"
        )
    _, first, repeats = np.unique(knots, return_index=True, return_counts=True)
    if (repeats > degree + 1).any():
        j = int(np.argmax(repeats > degree + 1))
        raise ValueError(
            f"knots must not repeat a value more than degree + 1 = {degree + 1} times; "
            f"knots[{first[j]}] = {_fmt(knots[first[j]])} appears {repeats[j]} times"
        )
    if not knots[degree] < knots[count]:
        raise ValueError(
            f"knots must give a non-empty domain knots[degree] < knots[len(points)]; got "
            f"knots[{degree}] = {_fmt(knots[degree])}, knots[{count}] = {_fmt(knots[count])}"
        )
    return knots


def _clamped_uniform_knots(count: int, degree: int) -> np.ndarray:
    """degree + 1 zeros, equally spaced inner knots, degree + 1 ones."""
    inner = np.linspace(0.0, 1.0, count - degree + 1)[1:-1]
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


def _de_boor(knots, points, degree, u, span) -> np.ndarray:
    """de Boor's algorithm at u (m,) in knot spans ``span`` (m,) (knots[span] <= u)."""
    k = degree
    d = points[span[:, None] - k + np.arange(k + 1)]  # (m, k + 1, dim)
    for r in range(1, k + 1):
        for i in range(k, r - 1, -1):
            left = knots[span + i - k]
            right = knots[span + 1 + i - r]
            alpha = ((u - left) / (right - left))[:, None]
            d[:, i] = (1.0 - alpha) * d[:, i - 1] + alpha * d[:, i]
    return d[:, k]


# --------------------------------------------------------------------------------------------
# Lagrange basis: barycentric weights
# --------------------------------------------------------------------------------------------
_POLYNOMIAL_BLOCK = 1 << 18  # numbers per block of the n-wide barycentric arrays (2 MiB)


def _log_barycentric_weights(times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``log|w_j| - max`` and ``sign w_j`` of ``w_j = 1 / prod_{k != j} (t_j - t_k)``.

    Sorted times: ``t_j - t_k < 0`` for the n - 1 - j keys after j, so the sign is
    ``(-1)^(n - 1 - j)``. Blocks of rows keep memory O(n).
    """
    n = times.size
    log_w = np.empty(n)
    rows = max(1, _POLYNOMIAL_BLOCK // n)
    for a in range(0, n, rows):
        b = min(a + rows, n)
        diff = np.abs(times[a:b, None] - times[None, :])
        index = np.arange(a, b)
        diff[index - a, index] = 1.0
        log_w[a:b] = -np.log(diff).sum(axis=1)
    log_w -= log_w.max()
    signs = np.where((n - 1 - np.arange(n)) % 2 == 0, 1.0, -1.0)
    return log_w, signs
