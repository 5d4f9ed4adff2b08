"""The curve protocol every curve of :mod:`kfanim.curves` follows (the core: numpy only).

``Curve``: ``curve(t)``, ``curve.derivative(t, order)``, ``curve.evaluate(t, order)`` and
``domain``, with the checks of the parameter and the shaping of results in one place;
``_Pieces``: a curve made of polynomial pieces, evaluated with Horner's rule; ``_KeyCurve``: a
key-frame curve (``times``, ``values``) that holds its end keys. The protocol itself is
described in :mod:`kfanim.curves`, which gives ``Curve`` under its own name.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._validate import (
    _fmt,
    as_float_array,
    check_finite,
    check_integer,
    check_parameter,
    check_times,
    check_values,
    readonly,
)
from .bases import _check_piece_bounds, _derivative_coefficients, _evaluate_pieces

__all__ = ["Curve"]


class Curve:
    """Base class of every curve: ``curve(t)``, ``curve.derivative(t, order)``, ``domain``.

    Subclasses implement ``_evaluate(t, order, inside)`` for a flat, finite float array ``t``
    (within the domain unless the curve holds its ends; ``inside`` says whether all of ``t`` is
    within it) and return an array of shape (d, m); ``evaluate`` checks ``t`` and shapes the
    result.
    """

    parameter = "t"  # the parameter's name, used in messages
    holds_ends = True  # False: a parameter outside the domain raises
    domain: tuple[float, float]
    _scalar: bool  # values were given with shape (n,): drop the last axis of results

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The curve's value at ``t`` (scalar or array)."""
        return self.evaluate(t, 0)

    def derivative(self, t: ArrayLike, order: int = 1) -> np.ndarray:
        """The ``order``-th derivative at ``t``; zero beyond the degree of the pieces."""
        return self.evaluate(t, order)

    def evaluate(self, t: ArrayLike, order: int = 0) -> np.ndarray:
        """Value (``order=0``) or ``order``-th derivative at ``t``."""
        order = check_integer("order", order, 0)
        name = self.parameter
        query = as_float_array(name, t)
        shape = query.shape
        flat = query.ravel()
        start, end = self.domain
        inside = True
        if flat.size:
            low, high = flat.min(), flat.max()
            if not (np.isfinite(low) and np.isfinite(high)):
                check_finite(name, query)
            inside = bool(low >= start and high <= end)
            if not inside and not self.holds_ends:  # raises, or moves rounding onto the ends
                flat, inside = check_parameter(name, flat, start, end), True
        out = self._evaluate(flat, order, inside)
        if not np.isfinite(out).all():  # a safety net: constructors refuse what could overflow
            i = int(np.argwhere(~np.isfinite(out))[0][1])
            what = "value" if order == 0 else f"derivative of order {order}"
            raise ValueError(
                f"the curve's {what} at {name} = {_fmt(flat[i])} overflows the float range "
                f"({self!r}); use smaller values or fewer keys"
            )
        if self._scalar:
            return out[0].reshape(shape)[()]
        if not shape:
            return out[:, 0].copy()
        return out.T.reshape(*shape, out.shape[0])

    def _evaluate(self, t: np.ndarray, order: int, inside: bool) -> np.ndarray:
        raise NotImplementedError

    def _describe(self) -> str:
        return ""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._describe()})"


class _Pieces(Curve):
    """A curve made of polynomial pieces in ``s = t - breaks[i]`` (precomputed coefficients)."""

    _breaks: np.ndarray  # (nseg + 1,)
    _coef: np.ndarray  # (K, d, nseg), power basis in s, lowest power first

    def _set_pieces(self, breaks: np.ndarray, coef: np.ndarray, what: str = "") -> None:
        self._breaks = np.ascontiguousarray(breaks, dtype=float)
        self._coef = np.ascontiguousarray(coef, dtype=float)
        _check_piece_bounds(self._breaks, self._coef, what or type(self).__name__)
        self._cache: dict[int, np.ndarray] = {0: self._coef}
        self.domain = (float(breaks[0]), float(breaks[-1]))

    def _coefficients(self, order: int) -> np.ndarray:
        if order not in self._cache:
            self._cache[order] = np.ascontiguousarray(_derivative_coefficients(self._coef, order))
        return self._cache[order]

    def _evaluate(self, t: np.ndarray, order: int, inside: bool) -> np.ndarray:
        out = _evaluate_pieces(self._breaks, self._coefficients(order), t, inside)
        if not inside:  # only key-frame curves get here: hold the end keys, derivatives vanish
            start, end = self.domain
            first, last = self._held_values
            out[:, t < start] = first[:, None] if order == 0 else 0.0
            out[:, t > end] = last[:, None] if order == 0 else 0.0
        return out

    def _values_shape(self, array2d: np.ndarray) -> np.ndarray:
        return readonly(array2d[:, 0] if self._scalar else array2d)


class _KeyCurve(_Pieces):
    """A key-frame curve: ``times``, ``values``, and holds its end keys outside them."""

    times: np.ndarray
    values: np.ndarray

    def _set_keys(self, times: ArrayLike, values: ArrayLike, minimum: int):
        times = check_times("times", times, minimum=minimum)
        values2d, self._scalar = check_values("values", values, count=times.size)
        self.times = readonly(times)
        self.values = self._values_shape(values2d)
        self._held_values = (values2d[0], values2d[-1])  # before the first and after the last key
        return times, values2d

    def _describe(self) -> str:
        shape = self.values.shape
        return (
            f"{self.times.size} keys, t in [{_fmt(self.times[0])}, {_fmt(self.times[-1])}], "
            f"values shape {shape}"
        )
