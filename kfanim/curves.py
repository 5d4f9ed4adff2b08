"""Interpolating curves of the lesson: local (linear, Hermite, Catmull-Rom, Kochanek-Bartels,
the C2 cubic spline) and global (polynomial, Bezier, B-spline), all numpy only. The tangent
rules are in :mod:`kfanim.tangents`, the protocol's base classes in ``kfanim._curve_protocol``.

One protocol for every curve (learn it once)
--------------------------------------------
``curve(t)``
    The curve's value. A scalar ``t`` gives one value: shape ``()`` for keys of shape ``(n,)``
    and ``(d,)`` for keys of shape ``(n, d)``. An array of shape ``(m,)`` gives ``(m,)`` or
    ``(m, d)`` (any shape ``s`` of ``t`` gives ``s`` or ``s + (d,)``).
``curve.derivative(t, order=1)``
    The ``order``-th derivative with respect to the curve's parameter (dP/dt for key-frame
    curves, dP/du for Bezier and B-spline curves). Every curve here is made of polynomial
    pieces, so derivatives beyond the pieces' degree exist and are zero.
``curve.evaluate(t, order=0)``
    Both of the above in one call (like ``splines``' ``evaluate(t, n)``).
``curve.domain``
    ``(start, end)`` of the parameter: ``(t_0, t_n)`` for key-frame curves, ``(0, 1)`` for
    Bezier curves and B-splines with default knots.

Key-frame curves (``Linear``, ``Hermite``, ``CatmullRom``, ``KochanekBartels``,
``CubicSpline``, ``Polynomial``) take strictly increasing, possibly non-uniform ``times`` and
``values`` of shape ``(n,)`` or ``(n, d)``; they keep both as read-only attributes ``times`` and
``values``. The local ones also have ``tangents`` (m_i = dP/dt at the keys) and
``segment(t) -> (index, u)`` with the lesson's local parameter
``u(t) = (t - t_i) / (t_{i+1} - t_i)``.

Evaluation outside the keys
---------------------------
Key-frame curves *hold* their end keys: for ``t < t_0`` the value is ``P_0``, for ``t > t_n`` it
is ``P_n``, and every derivative is zero there (an animation stands still before its first and
after its last key). At ``t_0`` and ``t_n`` themselves the derivative is the one-sided derivative
from inside. ``segment(t)`` gives ``(0, 0.0)`` before the first key and ``(n - 1, 1.0)`` after the
last. Bezier curves and B-splines have a parameter ``u`` that must lie in their domain
(``[0, 1]``); outside it they raise ``ValueError`` naming ``u``, except for rounding (within
1e-12 of an end, like ``u = 1 + 1e-15``), which counts as the end. At an interior key a piecewise
curve is right-continuous: a derivative that jumps there takes the value of the segment after it.

Robustness: a curve that constructs returns finite values and derivatives for every finite t.
Constructors check what they build: tangents (a message names the key), and for every
polynomial piece of length h the bounds ``sum_{k >= r} k!/(k-r)! |c_k| h^(k-r)`` of its r-th
derivative, for every r. So keys near the largest float (1.8e308), or time steps so short that a
derivative would exceed it (``Hermite([0, 1e-300], [0, 1], [0, 0])``: P'' ~ 6 / h^2), raise
``ValueError`` at construction; ``Linear([0, 1e-300], [0, 1])`` (slope 1e300) is fine. Size
limits, refused before any large work: ``MAX_POLYNOMIAL_KEYS``, ``MAX_POLYNOMIAL_WORK``,
``MAX_BEZIER_DEGREE``, ``MAX_CASTELJAU_NUMBERS``, ``MAX_BSPLINE_DEGREE``,
``MAX_BSPLINE_POINTS``.

Speed: every curve is converted at construction to polynomial pieces in ``s = t - t_i`` and
evaluated with Horner's rule in numpy. Sorted samples are evaluated one segment slice at a time
(no gathers); unsorted ones with ``searchsorted``. There is no Python loop over ``t``.

The notebooks ``02_linear_and_hermite``, ``03_catmull_rom`` and ``04_global_methods`` derive
the formulas.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ._curve_protocol import Curve, _KeyCurve, _Pieces
from ._validate import (
    as_float_array,
    check_choice,
    check_finite,
    check_integer,
    check_parameter,
    check_result,
    check_values,
    readonly,
)
from .bases import (  # noqa: F401 (the bases' public names are re-exported, as before)
    _BLOCK_SIZE,
    _POLYNOMIAL_BLOCK,
    _SAMPLES_PER_SEGMENT,
    MAX_BEZIER_DEGREE,
    MAX_CASTELJAU_NUMBERS,
    _bezier_power_coefficients,
    _casteljau_point,
    _check_bezier_count,
    _check_knots,
    _check_piece_bounds,
    _clamped_uniform_knots,
    _de_boor,
    _derivative_coefficients,
    _evaluate_pieces,
    _float,
    _hermite_coefficients,
    _log_barycentric_weights,
    bernstein,
    de_casteljau,
    hermite_basis,
    hermite_basis_derivative,
    hermite_matrix,
)
from .tangents import (  # noqa: F401 (the tangent rules' public names are re-exported)
    CATMULL_ROM_TANGENTS,
    END_CONDITIONS,
    _check_ends,
    _check_tangent_rule,
    _check_tangents,
    _kb_parameters,
    _kb_tangents,
    _local_tangents,
    _spline_tangents,
    catmull_rom_tangents,
    kochanek_bartels_tangents,
    monotone_tangents,
    path_knots,
)

__all__ = [
    "Curve",
    "Linear",
    "Hermite",
    "CatmullRom",
    "KochanekBartels",
    "Polynomial",
    "Bezier",
    "BSpline",
    "MAX_BSPLINE_DEGREE",
    "MAX_BSPLINE_POINTS",
    "MAX_POLYNOMIAL_KEYS",
    "MAX_POLYNOMIAL_WORK",
    "CubicSpline",
    "bezier_control_points",
]

# Bezier curves up to this degree are evaluated in the power basis (fast); higher ones by
# de Casteljau's algorithm (stable).
_POWER_BASIS_MAX_DEGREE = 10


# --------------------------------------------------------------------------------------------
# small private helpers
# --------------------------------------------------------------------------------------------
def _check_same_shape(name: str, array: np.ndarray, other: str, shape: tuple) -> None:
    if array.shape != shape:
        raise ValueError(
            f"{name} must have the same shape as {other} {shape}; got shape {array.shape}"
        )


class _LocalCurve(_KeyCurve):
    """A local key-frame curve: one Hermite-like piece per pair of neighbouring keys."""

    incoming_tangents: np.ndarray  # dP/dt at the end of the segment before each key
    outgoing_tangents: np.ndarray  # dP/dt at the start of the segment after each key

    @property
    def tangents(self) -> np.ndarray:
        """dP/dt at the keys (the outgoing tangent where incoming and outgoing differ)."""
        return self.outgoing_tangents

    def segment(self, t: ArrayLike):
        """``(index, u)``: the segment ``i`` with ``t_i <= t <= t_{i+1}`` and the local parameter
        ``u = (t - t_i) / (t_{i+1} - t_i)`` in [0, 1] (clamped outside the keys).

        A scalar ``t`` gives ``(int, float)``; an array gives two arrays of its shape.
        """
        query = check_finite("t", as_float_array("t", t))
        times = self.times
        index = np.clip(np.searchsorted(times, query, "right") - 1, 0, times.size - 2)
        u = (np.clip(query, times[0], times[-1]) - times[index]) / (times[index + 1] - times[index])
        if query.ndim == 0:
            return int(index), float(u)
        return index, u

    def segment_geometry(self, i: int) -> np.ndarray:
        """The geometry vector ``G = [P_i, h_i m_i, P_{i+1}, h_i m_{i+1}]`` of segment ``i``.

        In the order of ``hermite_matrix()``'s vector, so that on segment i
        ``P(t_i + u h) = [u^3, u^2, u, 1] @ hermite_matrix() @ G``, with ``h = t_{i+1} - t_i``.
        The tangents are dP/dt (the outgoing one at key i, the incoming one at key i + 1);
        ``h *`` turns them into dP/du (chain rule). Shape ``(4,)`` for scalar values, ``(4, d)``
        for values of shape ``(n, d)``. ``i`` is a whole number in ``[0, n - 2]``.
        """
        segments = self.times.size - 1
        i = check_integer("i", i, 0)
        if i >= segments:
            raise ValueError(
                f"i must be a segment index in [0, {segments - 1}] ({segments} segments); "
                f"got i = {i}"
            )
        h = self.times[i + 1] - self.times[i]
        outgoing, incoming = self.outgoing_tangents[i], self.incoming_tangents[i + 1]
        return np.array([self.values[i], h * outgoing, self.values[i + 1], h * incoming])

    def _set_hermite(self, times, values2d, outgoing, incoming) -> None:
        self._set_pieces(times, _hermite_coefficients(times, values2d, outgoing, incoming))
        self.outgoing_tangents = self._values_shape(outgoing)
        self.incoming_tangents = self._values_shape(incoming)


# --------------------------------------------------------------------------------------------
# local key-frame curves
# --------------------------------------------------------------------------------------------
class Linear(_LocalCurve):
    """Piecewise linear interpolation: ``P(u) = (1 - u) P_i + u P_{i+1}``, u the local parameter.

    Needs at least 2 keys. ``tangents`` are the outgoing slopes ``(P_{i+1} - P_i)/(t_{i+1} - t_i)``
    (the last key repeats the last slope); ``incoming_tangents`` the slopes before each key.
    """

    def __init__(self, times: ArrayLike, values: ArrayLike):
        times, values2d = self._set_keys(times, values, minimum=2)
        with np.errstate(over="ignore", invalid="ignore"):  # checked below
            slopes = np.diff(values2d, axis=0) / np.diff(times)[:, None]
        _check_tangents("the slope after", slopes)
        self._set_pieces(times, np.stack([values2d[:-1], slopes]).transpose(0, 2, 1))
        self.outgoing_tangents = self._values_shape(np.vstack([slopes, slopes[-1:]]))
        self.incoming_tangents = self._values_shape(np.vstack([slopes[:1], slopes]))


class Hermite(_LocalCurve):
    """Cubic Hermite interpolation through ``values`` with ``tangents`` = dP/dt at the keys.

    On segment i with local parameter u and ``h = t_{i+1} - t_i``::

        P(u) = P_i H0(u) + h m_i H1(u) + h m_{i+1} H2(u) + P_{i+1} H3(u)

    The slide writes the derivatives with respect to u (``P'_0(u)``); a key's tangent dP/dt
    becomes ``h * tangent`` in the segment's u (chain rule), so a tangent means the same on a
    short and a long segment. Needs at least 2 keys; ``tangents`` has the shape of ``values``.
    """

    def __init__(self, times: ArrayLike, values: ArrayLike, tangents: ArrayLike):
        times, values2d = self._set_keys(times, values, minimum=2)
        given = as_float_array("tangents", tangents)
        _check_same_shape("tangents", given, "values", self.values.shape)
        tangents2d, _ = check_values("tangents", given, count=times.size)
        self._set_hermite(times, values2d, tangents2d, tangents2d)


_OMITTED = type("Omitted", (), {"__repr__": lambda self: "<omitted>"})()  # CatmullRom(points)


class CatmullRom(_LocalCurve):
    """Catmull-Rom: Hermite interpolation with tangents computed from the neighbouring keys.

    ``tangents`` names the rule (one of ``CATMULL_ROM_TANGENTS``; formulas in
    ``catmull_rom_tangents``):

    - ``"quadratic"`` (default): m_i is the derivative at ``t_i`` of the quadratic through
      keys ``i - 1, i, i + 1``, ``(h_i v_{i-1} + h_{i-1} v_i) / (h_{i-1} + h_i)`` with the chord
      slopes ``v_k`` and time steps ``h_k``. This is the Catmull-Rom (Barry-Goldman) spline on
      non-uniform times; it reproduces any quadratic exactly between ``t_1`` and ``t_{n-1}``.
    - ``"finite-difference"``: the slide's ``(P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})``.
    - ``"monotone"``: PCHIP (``monotone_tangents``), equal to
      ``scipy.interpolate.PchipInterpolator``; no overshoot between monotone keys.

    ``ends`` (one of ``END_CONDITIONS``): ``"one-sided"`` (default: the chord slopes
    ``v_0``, ``v_{n-1}``; PCHIP's own end rule for ``"monotone"``), ``"natural"`` (P'' = 0 at
    the end keys), ``"clamped"`` (``end_tangents = (m_0, m_n)``, default zeros) or
    ``"closed"`` (a loop: equal first and last values, C1 where it closes).

    A path without key times: ``CatmullRom(points, alpha=0.5)`` (``values`` omitted) takes
    the times ``path_knots(points, alpha)``: ``alpha`` 0 uniform, 1/2 centripetal, 1 chordal.
    With the quadratic rule this is Barry and Goldman's construction of Catmull-Rom curves.

    With 2 keys (and one-sided or natural ends) this is the straight line between them. The
    tangents are dP/dt; ``tangent_rule``, ``ends`` and ``alpha`` (None for key times) keep the
    options. Another rule name (or tangents given as numbers: use ``Hermite``) raises
    ``ValueError``. Needs at least 2 keys.
    """

    def __init__(
        self,
        times: ArrayLike,
        values: ArrayLike = _OMITTED,
        tangents: str = "quadratic",
        ends: str = "one-sided",
        end_tangents: ArrayLike | None = None,
        alpha: float | None = None,
    ):
        rule = _check_tangent_rule(tangents)
        if alpha is not None:
            if values is not _OMITTED:
                raise ValueError(
                    "with alpha the first argument is the path's points and values must be "
                    "omitted: CatmullRom(points, alpha=0.5); for keys with times leave out alpha"
                )
            times, values = path_knots(times, alpha), times
        elif values is _OMITTED:
            raise ValueError(
                "values is missing: give CatmullRom(times, values), or CatmullRom(points, "
                "alpha=0.5) for a path of points without key times"
            )
        times, values2d = self._set_keys(times, values, minimum=2)
        self.ends, given = _check_ends(ends, end_tangents, values2d, self._scalar)
        self.tangent_rule = rule
        self.alpha = None if alpha is None else float(alpha)
        result = _local_tangents(times, values2d, rule, self.ends, given)
        self._set_hermite(times, values2d, result, result)


class KochanekBartels(_LocalCurve):
    """Hermite interpolation with Kochanek-Bartels (TCB) tangents.

    ``tension`` (τ), ``continuity`` (c) and ``bias`` (b) are scalars or one number per key
    (typically in [-1, 1]); the formulas are in ``kochanek_bartels_tangents``. Segment i starts
    with the outgoing tangent of key i and ends with the incoming tangent of key i+1, so
    ``continuity`` != 0 makes a corner. All zero gives ``CatmullRom``'s default (quadratic)
    tangents exactly, on uniform and non-uniform times. ``tangents`` is ``outgoing_tangents``.
    Needs at least 2 keys.
    """

    def __init__(
        self,
        times: ArrayLike,
        values: ArrayLike,
        tension: ArrayLike = 0.0,
        continuity: ArrayLike = 0.0,
        bias: ArrayLike = 0.0,
    ):
        times, values2d = self._set_keys(times, values, minimum=2)
        parameters = _kb_parameters(times.size, tension, continuity, bias)
        self.tension, self.continuity, self.bias = map(readonly, parameters)
        incoming, outgoing = _kb_tangents(times, values2d, *parameters)
        self._set_hermite(times, values2d, outgoing, incoming)


_SPLINE_ENDS = ("natural", "clamped", "closed")


class CubicSpline(_LocalCurve):
    """The interpolating C2 cubic spline: Hermite with the tangents that make P'' continuous.

    At every inner key the second derivatives of the two segments meet, which gives one
    equation per key (h_i = t_{i+1} - t_i, v_i the chord slopes)::

        h_i m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_{i-1} m_{i+1} = 3 (h_i v_{i-1} + h_{i-1} v_i)

    and ``ends`` gives the two missing ones: ``"natural"`` (default: P'' = 0 at the end keys,
    ``2 m_0 + m_1 = 3 v_0``), ``"clamped"`` (``end_tangents = (m_0, m_n)``, default zeros) or
    ``"closed"`` (a loop: equal first and last values, C2 where it closes). The tridiagonal
    system is solved in O(n); ``tangents`` holds the result. Every tangent depends on every key:
    a global method with a local curve's evaluation. Equal to ``scipy.interpolate.CubicSpline``
    with ``bc_type="natural"``, ``((1, m_0), (1, m_n))`` or ``"periodic"``. Needs at least 2
    keys.
    """

    def __init__(
        self,
        times: ArrayLike,
        values: ArrayLike,
        ends: str = "natural",
        end_tangents: ArrayLike | None = None,
    ):
        times, values2d = self._set_keys(times, values, minimum=2)
        self.ends, given = _check_ends(ends, end_tangents, values2d, self._scalar, _SPLINE_ENDS)
        result = _spline_tangents(times, values2d, self.ends, given)
        self._set_hermite(times, values2d, result, result)


def bezier_control_points(curve: _LocalCurve, segment: int) -> np.ndarray:
    """The 4 cubic Bezier control points of segment ``segment`` of a local cubic curve.

    For ``Hermite``, ``CatmullRom``, ``KochanekBartels``, ``CubicSpline`` (and ``Linear``),
    with ``h = t_{i+1} - t_i``, the outgoing tangent m_i of key i and the incoming one of key
    i + 1::

        P_i,   P_i + h m_i / 3,   P_{i+1} - h m_{i+1} / 3,   P_{i+1}

    so that ``Bezier(points)(u) == curve(t_i + u h)``: the handles of a curve editor.
    Shape ``(4,)`` for values of shape (n,), ``(4, d)`` for (n, d). ``segment`` is a whole
    number in [0, n - 2].
    """
    if not isinstance(curve, _LocalCurve):
        raise ValueError(
            f"curve must be a local key-frame curve (Hermite, CatmullRom, KochanekBartels, "
            f"CubicSpline or Linear); got {type(curve).__name__}"
        )
    segments = curve.times.size - 1
    i = check_integer("segment", segment, 0)
    if i >= segments:
        raise ValueError(
            f"segment must be an index in [0, {segments - 1}] ({segments} segments); "
            f"got segment = {i}"
        )
    h = curve.times[i + 1] - curve.times[i]
    start, end = curve.values[i], curve.values[i + 1]
    with np.errstate(over="ignore", invalid="ignore"):
        first = start + h * curve.outgoing_tangents[i] / 3
        second = end - h * curve.incoming_tangents[i + 1] / 3
    points = np.array([start, first, second, end])
    return check_result("a control point", points, "values too large")


# --------------------------------------------------------------------------------------------
# global polynomial
# --------------------------------------------------------------------------------------------
class Polynomial(_KeyCurve):
    """The global interpolating polynomial of degree n - 1 through n keys (barycentric form).

    ``P(t) = sum_j w_j P_j / (t - t_j)  /  sum_j w_j / (t - t_j)``,
    ``w_j = 1 / prod_{k != j} (t_j - t_k)`` (the second barycentric formula, numerically
    stable). The weights are computed as logarithms ``-sum_k log|t_j - t_k|`` and scaled so the
    largest is 1 (``weights``): a common factor cancels, and with thousands of keys the products
    would overflow or underflow. Derivatives: the k-th derivative is the polynomial of degree
    n - 1 - k through ``D^k P`` at the keys, with the differentiation matrix
    ``D_ij = (w_j / w_i) / (t_i - t_j)``, ``D_ii = -sum_{j != i} D_ij`` (applied in blocks of
    rows: memory O(n), time O(k n^2) for order k).

    Limits (refused with ``ValueError``): at most ``MAX_POLYNOMIAL_KEYS`` keys; a derivative of
    order k with ``k n^2 > MAX_POLYNOMIAL_WORK``; values or derivatives beyond the float range
    (a polynomial through many keys can grow far beyond its keys between them: Runge). With
    many equally spaced keys the polynomial is ill-conditioned near the ends (its Lebesgue
    constant grows like 2^n), so rounding dominates there; the lesson shows why.
    Needs at least 1 key (one key gives a constant). Holds its end keys outside them.
    """

    def __init__(self, times: ArrayLike, values: ArrayLike):
        count = _key_count(times)
        if count > MAX_POLYNOMIAL_KEYS:
            raise ValueError(
                f"times has {count} keys; Polynomial takes at most MAX_POLYNOMIAL_KEYS = "
                f"{MAX_POLYNOMIAL_KEYS} (a global polynomial of that degree is numerically "
                f"meaningless; use a local curve such as CatmullRom)"
            )
        times, values2d = self._set_keys(times, values, minimum=1)
        self._log_weights, self._signs = _log_barycentric_weights(times)
        self.weights = readonly(self._signs * np.exp(self._log_weights))
        self._derivative_values = {0: values2d}
        self.domain = (float(times[0]), float(times[-1]))

    def _key_derivatives(self, order: int) -> np.ndarray:
        """Values of the order-th derivative at the keys, shape (n, d)."""
        n = self.times.size
        if order >= n:
            return np.zeros((n, self._derivative_values[0].shape[1]))
        if order * n * n > MAX_POLYNOMIAL_WORK:
            raise ValueError(
                f"order must be at most {MAX_POLYNOMIAL_WORK // (n * n)} for a Polynomial "
                f"through {n} keys (order * n^2 <= MAX_POLYNOMIAL_WORK = {MAX_POLYNOMIAL_WORK}); "
                f"got order = {order}"
            )
        for k in range(1, order + 1):
            if k not in self._derivative_values:
                previous = self._derivative_values[k - 1]
                current = self._apply_differentiation(previous)
                check_result(
                    f"the derivative of order {k} at the keys",
                    current,
                    f"a Polynomial through {n} keys is too ill-conditioned for this derivative "
                    f"(use fewer keys or a local curve)",
                )
                self._derivative_values[k] = current
        return self._derivative_values[order]

    def _apply_differentiation(self, keys: np.ndarray) -> np.ndarray:
        """``D @ keys`` in blocks of rows (memory O(n * block))."""
        x, log_w, sign = self.times, self._log_weights, self._signs
        n = x.size
        out = np.empty_like(keys)
        rows = max(1, _POLYNOMIAL_BLOCK // n)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            for a in range(0, n, rows):
                b = min(a + rows, n)
                diff = x[a:b, None] - x[None, :]
                index = np.arange(a, b)
                diff[index - a, index] = 1.0
                # (w_j / w_i) / (t_i - t_j), as one exponential: no overflow of the ratio alone
                magnitude = np.exp(log_w[None, :] - log_w[a:b, None] - np.log(np.abs(diff)))
                matrix = (sign[None, :] * sign[a:b, None]) * np.sign(diff) * magnitude
                matrix[index - a, index] = 0.0
                # sum_j D_ij (P_j - P_i), which is D @ P with D_ii = -sum_{j != i} D_ij
                out[a:b] = matrix @ keys - matrix.sum(axis=1)[:, None] * keys[a:b]
        return out

    def _evaluate(self, t: np.ndarray, order: int, inside: bool) -> np.ndarray:
        keys = self._key_derivatives(order)
        out = np.empty((keys.shape[1], t.size))
        query = t if inside else np.clip(t, *self.domain)
        scale = np.abs(keys).max(axis=0)  # keys scaled to [-1, 1]: the sums cannot overflow
        scale[scale == 0] = 1.0
        scaled = keys / scale
        chunk = max(1, _POLYNOMIAL_BLOCK // self.times.size)
        for start in range(0, t.size, chunk):
            part = query[start : start + chunk]
            with np.errstate(over="ignore", invalid="ignore"):  # checked by evaluate
                out[:, start : start + part.size] = (self._barycentric(part, scaled) * scale).T
        if not inside and order > 0:
            out[:, (t < self.domain[0]) | (t > self.domain[1])] = 0.0
        return out

    def _barycentric(self, t: np.ndarray, keys: np.ndarray) -> np.ndarray:
        diff = t[:, None] - self.times[None, :]
        exact = diff == 0.0
        diff[exact] = 1.0
        # multiply every term of a row by its smallest |t - t_j|: no term can overflow
        nearest = np.abs(diff).min(axis=1, keepdims=True)
        q = self.weights * (nearest / diff)
        with np.errstate(divide="ignore", invalid="ignore"):  # rows at a key are replaced below
            result = (q @ keys) / q.sum(axis=1)[:, None]
        rows, cols = np.nonzero(exact)
        result[rows] = keys[cols]
        return result


#: Most keys of a ``Polynomial``: a lesson shows Runge's phenomenon with about 5 to 20 keys;
#: beyond a few dozen a global polynomial is numerically meaningless.
MAX_POLYNOMIAL_KEYS = 5000
#: Most work ``order * n^2`` of one ``Polynomial`` derivative (under a second): every order
#: below n up to about 400 keys, order 2 at ``MAX_POLYNOMIAL_KEYS``.
MAX_POLYNOMIAL_WORK = 1 << 26


def _key_count(times) -> int:
    """The number of keys, read in O(1) from the length when there is one (before conversion)."""
    try:
        return len(times)
    except TypeError:
        return 0


# --------------------------------------------------------------------------------------------
# Bezier curves
# --------------------------------------------------------------------------------------------


class Bezier(_Pieces):
    """The Bezier curve ``P(u) = sum_i B_{i,n}(u) P_i`` of degree n = len(points) - 1.

    ``u`` must lie in [0, 1]. ``method``: ``"power"`` evaluates precomputed power-basis
    coefficients with Horner's rule (fast; well conditioned up to degree ~10),
    ``"casteljau"`` runs de Casteljau's algorithm (stable at any degree), ``"auto"`` (default)
    picks power up to degree 10. The derivative is the Bezier curve of ``derivative_points``:
    ``n (P_{i+1} - P_i)`` for the first; a derivative whose control points overflow the float
    range raises ``ValueError`` (values of a curve are convex combinations of its points and
    cannot overflow). Needs 2 to ``MAX_BEZIER_DEGREE + 1`` points.
    """

    parameter = "u"
    holds_ends = False

    def __init__(self, points: ArrayLike, method: str = "auto"):
        points2d, self._scalar = check_values("points", points)
        if points2d.shape[0] < 2:
            raise ValueError(f"points needs at least 2 points; got {points2d.shape[0]}")
        _check_bezier_count(points2d.shape[0])
        check_choice("method", method, ("auto", "power", "casteljau"))
        self.points = self._values_shape(points2d)
        self.degree = points2d.shape[0] - 1
        if method == "auto":
            method = "power" if self.degree <= _POWER_BASIS_MAX_DEGREE else "casteljau"
        self.method = method
        self._points2d = points2d
        if method == "power":
            coef = _bezier_power_coefficients(points2d)[:, :, None]
            self._set_pieces(np.array([0.0, 1.0]), coef, "Bezier(points, method='power')")
        else:  # de Casteljau: convex combinations of the points, bounded by them
            self.domain = (0.0, 1.0)

    def derivative_points(self, order: int = 1) -> np.ndarray:
        """Control points of the ``order``-th derivative (a Bezier curve of degree n - order):
        ``n (n-1) ... (n-order+1) Delta^order P_i``. Beyond the degree: one zero point."""
        order = check_integer("order", order, 0)
        pts = self._derivative_points2d(order)
        return pts[:, 0] if self._scalar else pts

    def _derivative_points2d(self, order: int) -> np.ndarray:
        n = self.degree
        if order > n:
            return np.zeros((1, self._points2d.shape[1]))
        with np.errstate(over="ignore", invalid="ignore"):
            points = _float(math.perm(n, order)) * np.diff(self._points2d, n=order, axis=0)
        return check_result(
            f"the control points of the derivative of order {order}", points, "points too large"
        )

    def _evaluate(self, t: np.ndarray, order: int, inside: bool) -> np.ndarray:
        if self.method == "power":
            return super()._evaluate(t, order, inside)
        points = self._derivative_points2d(order)
        out = np.empty((points.shape[1], t.size))
        block = max(1024, _BLOCK_SIZE // points.size)
        for start in range(0, t.size, block):  # blocks keep the work array in cache
            part = t[start : start + block]
            out[:, start : start + part.size] = _casteljau_point(points, part)
        return out

    def _describe(self) -> str:
        return f"degree {self.degree}, points shape {self.points.shape}"


# --------------------------------------------------------------------------------------------
# B-splines
# --------------------------------------------------------------------------------------------


class BSpline(_Pieces):
    """The B-spline curve ``P(u) = sum_i N_{i,degree}(u) P_i`` (de Boor's algorithm).

    ``degree`` is any integer from 1 to len(points) - 1 and at most ``MAX_BSPLINE_DEGREE``;
    at most ``MAX_BSPLINE_POINTS`` points. Knot spans so short that a derivative could overflow
    are refused (``ValueError``). Default ``knots``: clamped and uniform
    (degree + 1 zeros, equally spaced inner knots, degree + 1 ones), so the curve starts at
    ``P_0``, ends at ``P_n`` and ``u`` runs over [0, 1]. User ``knots``: len(points) + degree + 1
    non-decreasing numbers; ``u`` then runs over the domain ``[knots[degree], knots[n]]``
    (``domain``). At construction each knot span is converted by de Boor's algorithm (values
    and derivatives at its start) to a polynomial piece; evaluation is Horner's rule.
    """

    parameter = "u"
    holds_ends = False

    def __init__(self, points: ArrayLike, degree: int = 3, knots: ArrayLike | None = None):
        points2d, self._scalar = check_values("points", points)
        count = points2d.shape[0]
        if count < 2:
            raise ValueError(f"points needs at least 2 points; got {count}")
        if count > MAX_BSPLINE_POINTS:
            raise ValueError(
                f"points has {count} points; a BSpline takes at most MAX_BSPLINE_POINTS = "
                f"{MAX_BSPLINE_POINTS}"
            )
        degree = check_integer("degree", degree, 1, MAX_BSPLINE_DEGREE)
        if degree >= count:
            raise ValueError(
                f"degree must be < len(points) = {count} (at most {count - 1}); "
                f"got degree = {degree}"
            )
        knots = _clamped_uniform_knots(count, degree) if knots is None else knots
        knots = _check_knots(knots, count, degree)
        self.points = self._values_shape(points2d)
        self.degree = degree
        self.knots = readonly(knots)
        self._points2d = points2d
        breaks = np.unique(knots[degree : count + 1])
        spans = np.searchsorted(knots, breaks[:-1], "right") - 1
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # checked next
            coef = self._span_coefficients(breaks[:-1], spans)
        self._set_pieces(breaks, coef)

    def _span_coefficients(self, starts: np.ndarray, spans: np.ndarray) -> np.ndarray:
        """Taylor coefficients P^(r)(start) / r! of every knot span, shape (degree+1, d, nseg)."""
        knots, points, degree = self.knots, self._points2d, self.degree
        coef = np.empty((degree + 1, points.shape[1], starts.size))
        for r in range(self.degree + 1):
            coef[r] = _de_boor(knots, points, degree, starts, spans - r).T / math.factorial(r)
            if degree > 0:
                gaps = knots[degree + 1 : degree + points.shape[0]] - knots[1 : points.shape[0]]
                safe = np.where(gaps > 0, gaps, 1.0)[:, None]
                points = np.where(gaps[:, None] > 0, degree * np.diff(points, axis=0) / safe, 0)
                knots, degree = knots[1:-1], degree - 1
        return coef

    def basis(self, u: ArrayLike) -> np.ndarray:
        """The basis functions ``N_{i,degree}(u)``: shape ``(len(points),)`` for a scalar u,
        ``(m, len(points))`` for u of shape (m,). They sum to 1 on the domain.

        The Cox-de Boor recurrence for the ``degree + 1`` functions that are not zero at each u
        (The NURBS Book, algorithm A2.2), vectorized over u: O(m degree^2) work.
        """
        count = self._points2d.shape[0]
        query = as_float_array("u", u)
        if query.ndim > 1:
            raise ValueError(f"u must be a scalar or one-dimensional; got shape {query.shape}")
        flat = check_parameter("u", np.atleast_1d(query), *self.domain)
        knots, p = self.knots, self.degree
        span = np.clip(np.searchsorted(knots, flat, "right") - 1, p, count - 1)
        while True:  # u at the end of the domain belongs to the last non-empty span
            empty = knots[span + 1] <= knots[span]
            if not empty.any():
                break
            span = np.where(empty, span - 1, span)
        values = np.zeros((flat.size, p + 1))
        values[:, 0] = 1.0
        left = np.empty((flat.size, p + 1))
        right = np.empty((flat.size, p + 1))
        for j in range(1, p + 1):
            left[:, j] = flat - knots[span + 1 - j]
            right[:, j] = knots[span + j] - flat
            saved = np.zeros(flat.size)
            for r in range(j):
                temp = values[:, r] / (right[:, r + 1] + left[:, j - r])
                values[:, r] = saved + right[:, r + 1] * temp
                saved = left[:, j - r] * temp
            values[:, j] = saved
        out = np.zeros((flat.size, count))
        columns = span[:, None] - p + np.arange(p + 1)
        np.put_along_axis(out, columns, values, axis=1)
        return out[0] if query.ndim == 0 else out

    def _describe(self) -> str:
        return f"degree {self.degree}, points shape {self.points.shape}, {self.knots.size} knots"


#: Highest B-spline degree: a lesson uses degrees 1 to about 5 (construction costs
#: O(degree^3) per knot span).
MAX_BSPLINE_DEGREE = 20
#: Most B-spline control points (a lesson drags a few dozen).
MAX_BSPLINE_POINTS = 5000
