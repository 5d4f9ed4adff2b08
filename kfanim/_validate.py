"""Small validation helpers shared by the core modules.

Every error is a ``ValueError`` whose message names the argument, the bad value and what is
expected (DESIGN.md, Conventions).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

#: A parameter this far (relative to its interval) outside [low, high] is rounding: it is moved
#: onto the nearer end instead of raising (``u = 1 + 1e-15`` from a computed ratio is ``u = 1``).
PARAMETER_ROUNDING = 1e-12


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
        if np.ndim(array) == 0:
            raise ValueError(f"{name} must be finite; got {name} = {_fmt(array)}")
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{name} must be finite; {name}[{', '.join(map(str, index))}] = {_fmt(array[index])}"
        )
    return array


def as_float_array(name: str, value: ArrayLike) -> np.ndarray:
    """Convert to a float64 array, with a clear message when ``value`` is not real numbers.

    Refused (numpy would convert them silently): None, True/False, text (also ``"1.5"``),
    complex numbers and ragged nested lists.
    """
    if type(value) is np.ndarray and value.dtype == np.float64:
        return value
    try:
        raw = np.asarray(value)
    except ValueError as exc:  # ragged nested lists
        raise ValueError(
            f"{name} must be a regular array of numbers (rows of equal length); got {_short(value)}"
        ) from exc
    kind = raw.dtype.kind
    if kind == "O":  # a list mixing numbers with None, text, True/False or complex numbers
        kind = next((k for k in map(_element_kind, raw.flat) if k in "bcU"), "O")
    elif kind in "iuf" and isinstance(value, list | tuple) and _holds_bool(value):
        kind = "b"  # numpy reads [True, 0] as the integers [1, 0]
    if kind in "bc":
        what = "True/False" if kind == "b" else "complex numbers"
        raise ValueError(f"{name} must be real numbers, not {what}; got {_short(value)}")
    if kind in "USV":
        raise ValueError(f"{name} must be numeric; got {_short(value)}")
    try:
        return np.asarray(raw, dtype=float)
    except OverflowError as exc:  # a Python int beyond the float range, such as 10**400
        raise ValueError(
            f"{name} must be numbers within the float range (|x| < {_FLOAT_MAX:.3g}); got "
            f"{_short(value)}"
        ) from exc
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric; got {_short(value)}") from exc


#: The largest finite float64; results are checked against it (never inf from finite input).
_FLOAT_MAX = float(np.finfo(float).max)


def _holds_bool(value) -> bool:
    """True when a (nested) list or tuple holds True/False, including numpy booleans."""
    stack = [value]
    while stack:
        items = stack.pop()
        for item in items:
            if isinstance(item, bool | np.bool_):
                return True
            if isinstance(item, list | tuple):
                stack.append(item)
    return False


def _short(value) -> str:
    """``repr(value)`` cut to 80 characters (a 10**400 has 401 digits)."""
    try:
        text = repr(value)
    except ValueError:  # int -> str conversion limit of huge integers
        text = f"an integer of about {value.bit_length() * 0.30103:.0f} digits"
    return text if len(text) <= 80 else text[:77] + "..."


def _element_kind(item) -> str:
    """The numpy dtype kind of one element of an object array ("U" for None and text)."""
    if item is None or isinstance(item, str | bytes):
        return "U"
    return np.asarray(item).dtype.kind


def check_integer(name: str, value, minimum: int, maximum: int | None = None) -> int:
    """A whole number (int or numpy integer, not True/False) of at least ``minimum`` (and at
    most ``maximum`` when given)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {name} = {_short(value)}")
    if maximum is not None and value > maximum:
        raise ValueError(
            f"{name} must be an integer in [{minimum}, {maximum}]; got {name} = {_short(value)}"
        )
    return int(value)


def check_result(name: str, array: np.ndarray, why: str) -> np.ndarray:
    """Raise if a computed ``array`` (tangents, coefficients, a result) is not finite.

    ``why`` says in the message what made it overflow, e.g. "values too large".
    """
    bad = ~np.isfinite(array)
    if bad.any():
        where = ""
        if np.ndim(array):
            where = f" (first at index {', '.join(str(int(i)) for i in np.argwhere(bad)[0])})"
        raise ValueError(f"{why}: {name} overflows the float range{where}")
    return array


def readonly(array: ArrayLike) -> np.ndarray:
    """A read-only float64 copy (the arrays a curve or track keeps)."""
    array = np.array(array, dtype=float)
    array.flags.writeable = False
    return array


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
    with np.errstate(over="ignore"):
        steps = np.diff(t)
        span = t[-1] - t[0] if t.size else 0.0
    if np.isfinite(steps).all() and not np.isfinite(span):
        raise ValueError(
            f"{name} must span a range within the float range; {name}[-1] - {name}[0] = "
            f"{_fmt(t[-1])} - {_fmt(t[0])} overflows"
        )
    if not np.isfinite(steps).all():
        i = int(np.argmax(~np.isfinite(steps))) + 1
        raise ValueError(
            f"{name} must have steps within the float range; {name}[{i}] - {name}[{i - 1}] = "
            f"{_fmt(t[i])} - {_fmt(t[i - 1])} overflows"
        )
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0)) + 1
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{i}] = {_fmt(t[i])} is not > "
            f"{name}[{i - 1}] = {_fmt(t[i - 1])}"
        )
    return t


def check_values(name: str, values: ArrayLike, count: int | None = None):
    """Key values: shape (n,) or (n, d) with d >= 1, finite; ``count`` rows when given.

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
            f"{name} must have one row per key ({count}); got {v2.shape[0]} (shape {v.shape})"
        )
    if v2.shape[1] == 0:
        raise ValueError(f"{name} must have at least one number per row; got shape {v.shape}")
    check_finite(name, v2)
    return v2, scalar


def check_parameter(name: str, u: ArrayLike, low: float = 0.0, high: float = 1.0) -> np.ndarray:
    """A curve parameter that must lie in [low, high]; scalar or 1-D.

    Values outside by no more than rounding (``PARAMETER_ROUNDING`` times the interval's
    scale) are moved onto the nearer end; anything further out raises.
    """
    arr = as_float_array(name, u)
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a scalar or one-dimensional; got shape {arr.shape}")
    check_finite(name, arr)
    if (arr < low).any() or (arr > high).any():
        slack = PARAMETER_ROUNDING * max(high - low, abs(low), abs(high))
        outside = (arr < low - slack) | (arr > high + slack)
        if outside.any():
            bad = arr[outside].flat[0] if arr.ndim else arr.item()
            raise ValueError(f"{name} must lie in [{low:g}, {high:g}]; got {name} = {_fmt(bad)}")
        arr = np.asarray(np.clip(arr, low, high))
    return arr


def check_choice(name: str, value, choices) -> None:
    """A value that must be one of ``choices``."""
    try:
        known = value in choices
    except (TypeError, ValueError):  # unhashable, or an array compared entry by entry
        known = False
    if not known:
        options = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {options}; got {value!r}")
