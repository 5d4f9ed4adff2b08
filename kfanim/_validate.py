"""Small validation helpers shared by the core modules.

Every error is a ``ValueError`` whose message names the argument, the bad value and what is
expected (DESIGN.md, Conventions).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def _fmt(x) -> str:
    """Format a number or small array for an error message."""
    arr = np.asarray(x)
    if arr.ndim == 0:
        return repr(arr.item())
    return np.array2string(arr, precision=6, threshold=12)


def check_finite(name: str, array: np.ndarray) -> np.ndarray:
    """Raise if ``array`` holds NaN or infinity, naming the first bad entry."""
    bad = ~np.isfinite(array)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        where = index[0] if len(index) == 1 else index
        raise ValueError(
            f"{name} must be finite; {name}[{', '.join(map(str, np.atleast_1d(where)))}] = "
            f"{_fmt(array[index])}"
        )
    return array


def as_float_array(name: str, value: ArrayLike) -> np.ndarray:
    """Convert to a float64 array, with a clear message when that is impossible."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric; got {value!r:.80}") from exc
    return arr


def check_times(name: str, times: ArrayLike, minimum: int = 2) -> np.ndarray:
    """Key times: 1-D, finite, strictly increasing, at least ``minimum`` of them."""
    t = as_float_array(name, times)
    if t.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional; got shape {t.shape}")
    if t.size < minimum:
        raise ValueError(
            f"{name} needs at least {minimum} key{'s' if minimum != 1 else ''}; got {t.size}"
        )
    check_finite(name, t)
    steps = np.diff(t)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0)) + 1
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{i}] = {_fmt(t[i])} is not > "
            f"{name}[{i - 1}] = {_fmt(t[i - 1])}"
        )
    return t


def check_values(name: str, values: ArrayLike, count: int | None = None, what: str = "keys"):
    """Key values: shape (n,) or (n, d), finite; ``count`` rows when given.

    Returns ``(array2d, scalar)`` where ``array2d`` has shape (n, d) and ``scalar`` says whether
    the input was one-dimensional (so results should drop the last axis).
    """
    v = as_float_array(name, values)
    if v.ndim not in (1, 2):
        raise ValueError(f"{name} must have shape (n,) or (n, d); got shape {v.shape}")
    scalar = v.ndim == 1
    v2 = v[:, None] if scalar else v
    if count is not None and v2.shape[0] != count:
        raise ValueError(
            f"{name} must have one row per {what[:-1] if what.endswith('s') else what} "
            f"({count}); got {v2.shape[0]} (shape {v.shape})"
        )
    check_finite(name, v2)
    return v2, scalar


def check_parameter(name: str, u: ArrayLike, low: float = 0.0, high: float = 1.0) -> np.ndarray:
    """A curve parameter that must lie in [low, high]; scalar or 1-D."""
    arr = as_float_array(name, u)
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a scalar or one-dimensional; got shape {arr.shape}")
    check_finite(name, arr)
    outside = (arr < low) | (arr > high)
    if outside.any():
        bad = arr[outside].flat[0] if arr.ndim else arr.item()
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}]; got {name} = {_fmt(bad)}")
    return arr


def check_choice(name: str, value, choices) -> None:
    """A value that must be one of ``choices``."""
    if value not in choices:
        options = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {options}; got {value!r}")
