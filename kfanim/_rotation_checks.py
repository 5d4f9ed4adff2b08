"""Shared private helpers of the orientation modules (``rotations``, ``quaternions``,
``matrix_interpolation``): input checks, the finite-result guard and the blocked kernels' pieces.

Not part of the public API. The imports run one way only: ``rotations`` imports
``quaternions``, which imports ``matrix_interpolation``; all three import from here, and this
module imports none of them.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike

from ._validate import as_float_array, check_finite


def _as_matrices(name: str, matrices: ArrayLike) -> np.ndarray:
    """A finite float array of shape (..., 3, 3)."""
    m = as_float_array(name, matrices)
    if m.ndim < 2 or m.shape[-2:] != (3, 3):
        raise ValueError(f"{name} must have shape (3, 3) or (..., 3, 3); got shape {m.shape}")
    return check_finite(name, m)


def _as_vectors(name: str, vectors: ArrayLike, size: int) -> np.ndarray:
    """A finite float array of shape (..., size)."""
    v = as_float_array(name, vectors)
    if v.ndim < 1 or v.shape[-1] != size:
        raise ValueError(f"{name} must have shape ({size},) or (..., {size}); got shape {v.shape}")
    return check_finite(name, v)


def _as_angles(name: str, angles: ArrayLike) -> np.ndarray:
    a = as_float_array(name, angles)
    return check_finite(name, a)


def _paired_shape(*stacks: tuple[str, np.ndarray, int]) -> tuple[int, ...]:
    """The common leading shape of ``(name, array, item_ndim)`` stacks that pair up item by item
    (numpy broadcasting of everything before the last ``item_ndim`` axes)."""
    leads = [array.shape[: array.ndim - item_ndim] for _, array, item_ndim in stacks]
    try:
        return np.broadcast_shapes(*leads)
    except ValueError:
        names = [name for name, _, _ in stacks]
        given = ", ".join(f"{name} of shape {array.shape}" for name, array, _ in stacks)
        raise ValueError(
            f"{', '.join(names[:-1])} and {names[-1]} must pair up item by item; got {given}: "
            f"their leading shapes {', '.join(map(str, leads))} must be equal (or 1, or missing)"
        ) from None


def _finite_result(function):
    """Check that a public function's result is finite (DESIGN: never inf or NaN from finite
    input); if rounding of huge inputs overflowed, raise ``ValueError`` instead.

    The inputs are checked finite on the way in; the functions scale what is scale-free
    (quaternions, axes, vectors of ``angle_between``) so that only a result that really
    exceeds the float range (a product of quaternions of size 1e200) gets here.
    """

    @functools.wraps(function)
    def checked(*args, **kwargs):
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # checked next
            result = function(*args, **kwargs)
        parts = result if isinstance(result, tuple) else (result,)
        for part in parts:
            if isinstance(part, np.ndarray | float) and not np.isfinite(part).all():
                raise ValueError(
                    f"{function.__name__}: the inputs are too large (or too small) for the float "
                    f"range: the result overflows; scale the inputs towards 1"
                )
        return result

    return checked


def _scaled(q: np.ndarray) -> np.ndarray:
    """``q / max|q_i|`` along the last axis (the same direction; its norm cannot overflow or
    underflow). Zero vectors stay zero."""
    peak = np.abs(q).max(axis=-1, keepdims=True)
    return q / np.where(peak > 0, peak, 1.0)


def _index_text(index) -> str:
    """``"[i, j]"`` for an index into a stack, ``""`` for a single item."""
    return f"[{', '.join(str(int(i)) for i in index)}]" if len(index) else ""


def _first_index(mask: np.ndarray) -> str:
    """The index text of the first True entry of ``mask``."""
    return _index_text(np.argwhere(mask)[0]) if mask.ndim else ""


_BLOCK = 16384  # rows per block in the vectorized kernels: temporaries stay in cache


def _blocks(n: int):
    """Slices of ``range(n)`` in blocks of ``_BLOCK`` rows."""
    for start in range(0, n, _BLOCK):
        yield slice(start, min(start + _BLOCK, n))


def _cos_sin(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``cos`` and ``sin`` from one tangent: ``t = tan(theta/2)``, ``cos = (1 - t^2)/(1 + t^2)``,
    ``sin = 2t/(1 + t^2)``.

    Within two ulps of ``np.cos``/``np.sin`` (tested), and several times faster here, because
    numpy's float64 ``tan`` is vectorized while its ``sin`` and ``cos`` are not. At
    ``theta = pi`` the tangent is about 1.6e16, still finite, and the formulas give -1 and 1e-16.
    """
    t = np.multiply(theta, 0.5)
    np.tan(t, out=t)
    t_squared = t * t
    scale = np.add(t_squared, 1.0)
    np.divide(1.0, scale, out=scale)
    cos = np.subtract(1.0, t_squared, out=t_squared)
    cos *= scale
    sin = np.multiply(t, 2.0, out=t)
    sin *= scale
    return cos, sin
