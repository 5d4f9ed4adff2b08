"""Orientation: rotation matrices, fixed and Euler angles, rigid transforms, quaternions.

Conventions (DESIGN.md): radians, right-handed axes, column vectors (``x -> R x + t``),
quaternions ``(w, x, y, z)``. Every function is vectorized over leading axes: angles of shape
``(..., 3)`` give matrices of shape ``(..., 3, 3)``; a stack behaves like one rotation, as in
``scipy.spatial.transform.Rotation``.

Axis orders are three of the letters ``x``, ``y``, ``z``: the six Tait-Bryan orders
(``xyz``, ``xzy``, ``yxz``, ``yzx``, ``zxy``, ``zyx``) and the six proper Euler orders
(``xyx``, ``xzx``, ``yxy``, ``yzy``, ``zxz``, ``zyz``).

- *Fixed angles* turn about the fixed world axes, first about ``order[0]``:
  ``fixed_angles((a, b, c), "xyz") = R_z(c) R_y(b) R_x(a)`` (the lesson's slide).
- *Euler angles* turn about the object's own moving axes, first about ``order[0]``:
  ``euler_angles((a, b, c), "yxz") = R_y(a) R_x(b) R_z(c)`` (the lesson's yaw-pitch-roll).
- The two agree with the order and the angles reversed:
  ``fixed_angles((a, b, c), "xyz") == euler_angles((c, b, a), "zyx")``.

Robustness: quaternions, axes and the vectors of ``angle_between`` are scaled by their largest
component before any norm is taken (a quaternion of size 1e-160 or 1e200 is still a rotation);
every public function checks that its result is finite and raises ``ValueError`` when huge
inputs made it overflow (``quat_multiply`` of quaternions of size 1e200). ``apply_rigid`` does
not scan its points (speed), as documented there.

The lessons that derive these formulas are notebooks 05-09.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ._validate import as_float_array, check_choice, check_finite, check_parameter

__all__ = [
    "AXIS_ORDERS",
    "GIMBAL_LOCK_TOLERANCE",
    "GimbalLockWarning",
    "Orthonormality",
    "PROPER_EULER_ORDERS",
    "ROTATION_TOLERANCE",
    "RigidTransform",
    "TAIT_BRYAN_ORDERS",
    "angle_between",
    "angle_rate_jacobian",
    "angles_from_matrix",
    "angular_speed",
    "angular_velocity",
    "apply_rigid",
    "axis_rotation",
    "check_order",
    "compose_rigid",
    "euler_angles",
    "euler_angles_from_matrix",
    "fixed_angles",
    "fixed_angles_from_matrix",
    "gimbal_lock_measure",
    "invert_rigid",
    "is_rotation",
    "matrix_lerp",
    "nlerp",
    "orthonormality",
    "quat_apply",
    "quat_conjugate",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_inverse",
    "quat_multiply",
    "quat_normalize",
    "quat_to_axis_angle",
    "quat_to_matrix",
    "reorthonormalize",
    "rigid",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotation_angle",
    "rotation_axes",
    "rotation_vector",
    "slerp",
    "total_angle",
]

TAIT_BRYAN_ORDERS = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
PROPER_EULER_ORDERS = ("xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
AXIS_ORDERS = TAIT_BRYAN_ORDERS + PROPER_EULER_ORDERS

#: Middle angle within this many radians of the lock value counts as gimbal lock.
GIMBAL_LOCK_TOLERANCE = 1e-9
#: A matrix whose entries differ from those of a rotation by more than this is no rotation.
ROTATION_TOLERANCE = 1e-6

_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
_KINDS = ("fixed", "euler")


class GimbalLockWarning(UserWarning):
    """Angles recovered from a matrix in gimbal lock: only a sum or difference is defined."""


# --------------------------------------------------------------------------------------------
# validation


def check_order(order: str) -> str:
    """Return ``order`` if it is one of the twelve axis orders, else raise ``ValueError``.

    An order with the same axis twice in a row (``"xxy"``) is refused: two successive rotations
    about one axis add up to a single rotation, so only two degrees of freedom remain.
    """
    if isinstance(order, str) and order != order.lower() and order.lower() in AXIS_ORDERS:
        raise ValueError(
            f"order must be lowercase letters x, y, z; got {order!r}. For turns about the moving "
            f"axes (scipy's uppercase {order!r}) use euler_angles or kind='euler' with "
            f"{order.lower()!r}"
        )
    if not isinstance(order, str) or len(order) != 3 or set(order) - set("xyz"):
        raise ValueError(
            f"order must be three of the letters x, y, z (lowercase), such as 'xyz' or 'zxz'; "
            f"got {order!r}"
        )
    for first, second in zip(order, order[1:], strict=False):
        if first == second:
            raise ValueError(
                f"order {order!r} turns about the {first} axis twice in a row; two successive "
                f"rotations about the same axis collapse into one, so only two degrees of freedom "
                f"remain. Use one of {', '.join(AXIS_ORDERS)}"
            )
    return order


def _check_kind(kind: str) -> str:
    check_choice("kind", kind, _KINDS)
    return kind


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


def _check_atol(atol) -> float:
    if isinstance(atol, bool) or not isinstance(atol, int | float | np.integer | np.floating):
        raise ValueError(f"atol must be a number >= 0; got atol = {atol!r}")
    if not atol >= 0 or not np.isfinite(atol):
        raise ValueError(f"atol must be a finite number >= 0; got atol = {atol!r}")
    return float(atol)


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


def _as_quaternions(name: str, quaternions: ArrayLike) -> np.ndarray:
    """Finite (..., 4) quaternions, none of them zero."""
    q = _as_vectors(name, quaternions, 4)
    zero = ~np.any(q != 0.0, axis=-1)  # not |q|^2 == 0: that underflows for |q| < 1e-162
    if zero.any():
        raise ValueError(
            f"{name}{_first_index(zero)} is the zero quaternion (0, 0, 0, 0); it has no rotation"
        )
    return q


# --------------------------------------------------------------------------------------------
# elementary rotations and angle triples


@_finite_result
def axis_rotation(axis: str, theta: ArrayLike) -> np.ndarray:
    """Rotation by ``theta`` about the world axis ``"x"``, ``"y"`` or ``"z"`` (right-handed).

    Shape ``(..., 3, 3)`` for ``theta`` of shape ``(...)``.
    """
    check_choice("axis", axis, tuple(_AXIS_INDEX))
    theta = _as_angles("theta", theta)
    i = _AXIS_INDEX[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    c, s = np.cos(theta), np.sin(theta)
    out = np.zeros(theta.shape + (3, 3))
    out[..., i, i] = 1.0
    out[..., j, j] = c
    out[..., k, k] = c
    out[..., j, k] = -s
    out[..., k, j] = s
    return out


def rot_x(theta: ArrayLike) -> np.ndarray:
    """Rotation about x: ``[[1, 0, 0], [0, cos, -sin], [0, sin, cos]]`` (as on the slide)."""
    return axis_rotation("x", theta)


def rot_y(theta: ArrayLike) -> np.ndarray:
    """Rotation about y, right-handed: ``[[cos, 0, sin], [0, 1, 0], [-sin, 0, cos]]``.

    Note (slides): the slide prints ``[[cos, 0, -sin], [0, 1, 0], [sin, 0, cos]]``, which has
    the signs of the sines swapped: that matrix is ``R_y(-theta)``, a left-handed turn.
    """
    return axis_rotation("y", theta)


def rot_z(theta: ArrayLike) -> np.ndarray:
    """Rotation about z: ``[[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]]``.

    Note (slides): the slide's entry ``-sin(alpha)`` is a typo for ``-sin(theta)``.
    """
    return axis_rotation("z", theta)


def _sequence_info(sequence: str) -> tuple[tuple[int, int, int], float, bool]:
    """For a moving-axes sequence: the axis permutation, its sign and whether it is proper.

    ``R_i(a) R_j(b) R_k(c) = P B(s a, s b, s c) P^T`` where ``B`` is the base sequence
    (``xyz`` or, for proper Euler orders, ``xyx``), ``P`` sends x, y, z to axes
    ``perm`` and ``s = det P``. A reflection ``P`` turns every rotation the other way.
    """
    i, j, k = (_AXIS_INDEX[letter] for letter in sequence)
    proper = i == k
    if proper:
        k = 3 - i - j
    parity = 1.0 if (j - i) % 3 == 1 else -1.0
    return (i, j, k), parity, proper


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


def _base_entries(cos: np.ndarray, sin: np.ndarray, proper: bool, put) -> None:
    """Write the nine entries of ``R_x(a) R_y(b) R_z(c)`` (or ``R_x(a) R_y(b) R_x(c)`` when
    ``proper``) with ``put(row, col)`` giving the output array of that entry."""
    ca, cb, cc = cos
    sa, sb, sc = sin
    tmp = np.empty_like(ca)
    if proper:  # [[cb, sb sc, sb cc], [sa sb, ., .], [-ca sb, ., .]]
        np.copyto(put(0, 0), cb)
        np.multiply(sb, sc, out=put(0, 1))
        np.multiply(sb, cc, out=put(0, 2))
        np.multiply(sa, sb, out=put(1, 0))
        np.multiply(ca, sb, out=tmp)
        np.negative(tmp, out=put(2, 0))
        first, second = sa * cb, ca * cb  # sa cb, ca cb
        np.multiply(ca, cc, out=tmp)
        np.subtract(tmp, np.multiply(first, sc, out=put(1, 1)), out=put(1, 1))
        np.multiply(ca, sc, out=tmp)
        tmp += np.multiply(first, cc, out=first)
        np.negative(tmp, out=put(1, 2))
        np.multiply(sa, cc, out=tmp)
        np.add(tmp, np.multiply(second, sc, out=put(2, 1)), out=put(2, 1))
        np.multiply(sa, sc, out=tmp)
        np.subtract(np.multiply(second, cc, out=second), tmp, out=put(2, 2))
    else:  # [[cb cc, -cb sc, sb], [., ., -sa cb], [., ., ca cb]]
        np.multiply(cb, cc, out=put(0, 0))
        np.multiply(cb, sc, out=tmp)
        np.negative(tmp, out=put(0, 1))
        np.copyto(put(0, 2), sb)
        np.multiply(sa, cb, out=tmp)
        np.negative(tmp, out=put(1, 2))
        np.multiply(ca, cb, out=put(2, 2))
        first, second = sa * sb, ca * sb  # sa sb, ca sb
        np.multiply(ca, sc, out=tmp)
        np.add(tmp, np.multiply(first, cc, out=put(1, 0)), out=put(1, 0))
        np.multiply(ca, cc, out=tmp)
        np.subtract(tmp, np.multiply(first, sc, out=put(1, 1)), out=put(1, 1))
        np.multiply(sa, sc, out=tmp)
        np.subtract(tmp, np.multiply(second, cc, out=put(2, 0)), out=put(2, 0))
        np.multiply(sa, cc, out=tmp)
        np.add(tmp, np.multiply(second, sc, out=put(2, 1)), out=put(2, 1))


def _sequence_matrices(angles: np.ndarray, sequence: str) -> np.ndarray:
    """``R_{seq[0]}(a) R_{seq[1]}(b) R_{seq[2]}(c)`` for angles (..., 3), closed form."""
    perm, parity, proper = _sequence_info(sequence)
    lead = angles.shape[:-1]
    flat = angles.reshape(-1, 3)
    out = np.empty((flat.shape[0], 3, 3))
    for rows in _blocks(flat.shape[0]):
        block = np.multiply(flat[rows].T, parity, order="C")  # (3, m); a mirror turns back
        cos, sin = _cos_sin(block)
        target = out[rows]
        _base_entries(cos, sin, proper, lambda r, c: target[:, perm[r], perm[c]])  # noqa: B023
    return out.reshape(lead + (3, 3))


@_finite_result
def fixed_angles(angles: ArrayLike, order: str = "xyz") -> np.ndarray:
    """Rotation matrix of fixed angles: turns about the fixed world axes, first ``order[0]``.

    For ``order="xyz"`` and ``angles = (alpha, beta, gamma)``:
    ``R = R_z(gamma) R_y(beta) R_x(alpha)`` (multiplied from right to left, as on the slide).
    Equals ``euler_angles(angles[..., ::-1], order[::-1])``: fixed angles in order xyz are
    Euler angles in order zyx with the angles reversed.

    Parameters
    ----------
    angles : (..., 3) radians, the angle about ``order[0]`` first.
    order : one of the twelve axis orders (``AXIS_ORDERS``).
    """
    check_order(order)
    angles = _as_vectors("angles", angles, 3)
    return _sequence_matrices(angles[..., ::-1], order[::-1])


@_finite_result
def euler_angles(angles: ArrayLike, order: str = "yxz") -> np.ndarray:
    """Rotation matrix of Euler angles: turns about the object's moving axes, first ``order[0]``.

    For ``order="yxz"`` (yaw, pitch, roll, the lesson's derivation) and
    ``angles = (alpha, beta, gamma)``: ``R = R_y(alpha) R_x(beta) R_z(gamma)``. Each later turn
    is about an axis already moved by the earlier ones, which multiplies on the right.
    The aeronautics standard ``R_x(alpha) R_y(beta) R_z(gamma)`` is ``order="xyz"``.
    """
    check_order(order)
    angles = _as_vectors("angles", angles, 3)
    return _sequence_matrices(angles, order)


# --------------------------------------------------------------------------------------------
# angles from a matrix


def _wrap(angles: np.ndarray) -> np.ndarray:
    """Wrap into [-pi, pi]."""
    return np.remainder(angles + np.pi, 2.0 * np.pi) - np.pi


def _sequence_angles(quats: np.ndarray, sequence: str) -> tuple[np.ndarray, ...]:
    """Moving-axes angles (a, b, c) of unit quaternions (n, 4), the lock mask and lock sign.

    The quaternion is expressed in the base frame (xyz or xyx), then the half-angle formulas
    give ``a + c`` and ``a - c`` from well-conditioned pairs, accurate right up to the lock.
    """
    perm, parity, proper = _sequence_info(sequence)
    w = quats[:, 0]
    x, y, z = (parity * quats[:, 1 + p] for p in perm)
    # s = (a + c) / 2, d = (a - c) / 2, cb2 = cos(b / 2), sb2 = sin(b / 2)
    if proper:  # q = (cb2 cos s, cb2 sin s, sb2 cos d, sb2 sin d)
        sums, diffs = (w, x), (y, z)
        b = 2.0 * np.arctan2(np.hypot(*diffs), np.hypot(*sums))
    else:  # (w + y, x + z) = (cb2 + sb2)(cos s, sin s), (w - y, x - z) = (cb2 - sb2)(cos d, sin d)
        sums, diffs = (w + y, x + z), (w - y, x - z)
        b = 2.0 * np.arctan2(np.hypot(*sums), np.hypot(*diffs)) - np.pi / 2
    half_sum = np.arctan2(sums[1], sums[0])
    half_diff = np.arctan2(diffs[1], diffs[0])
    a = half_sum + half_diff
    c = half_sum - half_diff
    if parity < 0:
        a, b, c = -a, -b, -c
        if proper:  # keep b in [0, pi]: (a, b, c) ~ (a + pi, -b, c + pi)
            a, b, c = a + np.pi, -b, c + np.pi
    if proper:
        lock_sign = np.cos(b)
        locked = (b < GIMBAL_LOCK_TOLERANCE) | (b > np.pi - GIMBAL_LOCK_TOLERANCE)
    else:
        lock_sign = parity * np.sin(b)
        locked = np.abs(np.abs(b) - np.pi / 2) < GIMBAL_LOCK_TOLERANCE
    return np.stack([a, b, c], axis=-1), locked, np.sign(lock_sign)


@_finite_result
def angles_from_matrix(
    R: ArrayLike,
    order: str = "xyz",
    kind: str = "fixed",
    return_locked: bool = False,
    _stacklevel: int = 2,
    _any_matrix: bool = False,
):
    """Angles of ``kind`` (``"fixed"`` or ``"euler"``) in ``order`` that give the rotation ``R``.

    Ranges: first and last angle in [-pi, pi]; the middle angle in [-pi/2, pi/2] for Tait-Bryan
    orders and in [0, pi] for proper Euler orders (the same as scipy's ``as_euler``).

    Gimbal lock (middle angle within ``GIMBAL_LOCK_TOLERANCE`` of +-pi/2, or of 0 or pi for proper
    orders): the first and last axes line up and only their sum (or difference) is defined. The
    **last angle** ``angles[..., 2]`` **is set to 0** and the first angle absorbs the rest, so the
    matrix is still reproduced (to about twice the distance from the lock, at most ~2e-9).
    Outside the tolerance the half-angle formulas are accurate to rounding right up to the lock.
    A ``GimbalLockWarning`` is emitted when any matrix is locked, unless ``return_locked=True``:
    then ``(angles, locked)`` is returned with ``locked`` a boolean array of the leading shape,
    and no warning (what an explorer should use).

    ``R`` must be a rotation (as in ``quat_from_matrix``; see ``reorthonormalize`` for a matrix
    that is not).
    """
    check_order(order)
    _check_kind(kind)
    # _any_matrix: the angles of the quaternion fitted to any matrix (a matrix-lerp track's)
    quats = _quaternions(_as_matrices("R", R), None if _any_matrix else "R")
    lead = quats.shape[:-1]
    flat = quats.reshape(-1, 4)
    sequence = order if kind == "euler" else order[::-1]
    angles, locked, lock_sign = _sequence_angles(flat, sequence)
    # In lock R_i(a) R_j(b) R_k(c) = R_i(a + s c) R_j(b) = R_j(b) R_k(c + s a).
    if kind == "euler":
        angles[:, 0] = np.where(locked, angles[:, 0] + lock_sign * angles[:, 2], angles[:, 0])
        angles[:, 2] = np.where(locked, 0.0, angles[:, 2])
    else:  # the moving-axes triple is reversed: its first angle is our last
        angles[:, 2] = np.where(locked, angles[:, 2] + lock_sign * angles[:, 0], angles[:, 2])
        angles[:, 0] = np.where(locked, 0.0, angles[:, 0])
        angles = angles[:, ::-1]
    angles[:, 0::2] = _wrap(angles[:, 0::2])  # the middle angle is already in range
    angles = angles.reshape(lead + (3,))
    locked = locked.reshape(lead)
    if return_locked:
        return angles, locked
    if locked.any():
        warnings.warn(
            f"gimbal lock in {int(locked.sum())} of {locked.size} matrices ({kind} angles, "
            f"order {order!r}): the last angle is set to 0 and the first absorbs the rest",
            GimbalLockWarning,
            stacklevel=_stacklevel,
        )
    return angles


def fixed_angles_from_matrix(R: ArrayLike, order: str = "xyz", return_locked: bool = False):
    """Fixed angles in ``order`` of the rotation ``R`` (inverse of ``fixed_angles``).

    ``angles_from_matrix(R, order, "fixed")``; see there for ranges and gimbal lock.
    """
    return angles_from_matrix(R, order, "fixed", return_locked, _stacklevel=3)


def euler_angles_from_matrix(R: ArrayLike, order: str = "yxz", return_locked: bool = False):
    """Euler angles in ``order`` of the rotation ``R`` (inverse of ``euler_angles``).

    ``angles_from_matrix(R, order, "euler")``; see there for ranges and gimbal lock.
    """
    return angles_from_matrix(R, order, "euler", return_locked, _stacklevel=3)


# --------------------------------------------------------------------------------------------
# gimbal lock


@_finite_result
def angle_rate_jacobian(
    angles: ArrayLike, order: str = "xyz", kind: str = "fixed", frame: str = "world"
) -> np.ndarray:
    """The 3x3 map ``J`` from angle rates to angular velocity: ``omega = J @ d(angles)/dt``.

    Its columns are the axes the three angles turn about, at these angles. For Euler angles
    ``R = R_i(a) R_j(b) R_k(c)``: ``[e_i, R_i(a) e_j, R_i(a) R_j(b) e_k]`` in the world frame,
    where ``dR/dt R^T = [omega]_x``. ``frame="body"`` gives ``R^T J`` (the object's own axes).
    Shape ``(..., 3, 3)``.
    """
    check_order(order)
    _check_kind(kind)
    check_choice("frame", frame, ("world", "body"))
    angles = _as_vectors("angles", angles, 3)
    if kind == "fixed":
        sequence, moving = order[::-1], angles[..., ::-1]
    else:
        sequence, moving = order, angles
    axes = [np.eye(3)[_AXIS_INDEX[letter]] for letter in sequence]
    first = axis_rotation(sequence[0], moving[..., 0])
    first_two = first @ axis_rotation(sequence[1], moving[..., 1])
    columns = [
        np.broadcast_to(axes[0], first.shape[:-1]),
        first[..., axes[1].argmax()],
        first_two[..., axes[2].argmax()],
    ]
    if kind == "fixed":
        columns = columns[::-1]
    jacobian = np.stack(columns, axis=-1)
    if frame == "body":
        jacobian = np.swapaxes(_sequence_matrices(moving, sequence), -1, -2) @ jacobian
    return jacobian


@_finite_result
def gimbal_lock_measure(angles: ArrayLike, order: str = "xyz", kind: str = "fixed") -> np.ndarray:
    """How far an angle triple is from gimbal lock: 1 = far, 0 = locked.

    The smallest singular value of ``angle_rate_jacobian``. Its columns are unit axes, two pairs
    of them perpendicular; the first and last meet at cosine ``sin(b)`` (Tait-Bryan) or
    ``cos(b)`` (proper Euler) of the middle angle ``b``, so the value is
    ``sqrt(1 - |sin b|)`` or ``sqrt(1 - |cos b|)``: 0 at pitch +-90 degrees (Tait-Bryan).
    Shape: the leading shape of ``angles``.
    """
    check_order(order)
    _check_kind(kind)
    angles = _as_vectors("angles", angles, 3)
    middle = angles[..., 1]
    overlap = np.abs(np.cos(middle) if order[0] == order[2] else np.sin(middle))
    return np.sqrt(np.clip(1.0 - overlap, 0.0, 1.0))


def rotation_axes(angles: ArrayLike, order: str = "xyz", kind: str = "fixed") -> np.ndarray:
    """World-frame unit axes of the three elementary rotations, shape ``(..., 3, 3)``.

    ``axes[..., k, :]`` is the axis that angle ``k`` turns about, at these angles: for fixed
    angles the world axes themselves; for Euler angles ``R = R_i(a) R_j(b) R_k(c)`` the moving
    axes at the moment each turn is made, ``[e_i, R_i(a) e_j, R_i(a) R_j(b) e_k]``. These are the
    columns of ``angle_rate_jacobian`` (rows here). At gimbal lock the first and last coincide:
    ``angle_between(axes[..., 0, :], axes[..., 2, :])`` is 0 or pi.
    """
    return np.swapaxes(angle_rate_jacobian(angles, order, kind), -1, -2)


@_finite_result
def angle_between(u: ArrayLike, v: ArrayLike, undirected: bool = False) -> np.ndarray:
    """Angle in [0, pi] between 3-vectors ``u`` and ``v`` (any lengths but 0), broadcast over
    leading axes; ``undirected=True`` gives the angle between the lines along them, in
    [0, pi/2] (``min(angle, pi - angle)``).

    ``atan2(|u x v|, u . v)``: accurate near 0 and pi, unlike ``arccos`` of the cosine.
    """
    u, v = _as_vectors("u", u, 3), _as_vectors("v", v, 3)
    _paired_shape(("u", u, 1), ("v", v, 1))
    for name, vector in (("u", u), ("v", v)):
        zero = ~np.any(vector != 0.0, axis=-1)
        if zero.any():
            raise ValueError(f"{name}{_first_index(zero)} is the zero vector; it has no direction")
    u, v = _scaled(u), _scaled(v)  # the angle is scale-free; no overflow in the cross product
    angle = np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.sum(u * v, axis=-1))
    return np.minimum(angle, np.pi - angle) if undirected else angle


# --------------------------------------------------------------------------------------------
# rigid transformations


@dataclass(frozen=True)
class RigidTransform:
    """``x -> rotation @ x + translation``; ``second @ first`` applies ``first``, then ``second``.

    Made by ``rigid(R, t)``; call it on points (N, 3) (``out=`` as in ``apply_rigid``).
    """

    rotation: np.ndarray
    translation: np.ndarray

    def __call__(self, points: ArrayLike, out: np.ndarray | None = None) -> np.ndarray:
        return apply_rigid(self.rotation, self.translation, points, out=out)

    def __matmul__(self, first: RigidTransform) -> RigidTransform:
        rotation, translation = compose_rigid(
            self.rotation, self.translation, first.rotation, first.translation
        )
        return RigidTransform(rotation, translation)

    def inverse(self) -> RigidTransform:
        return RigidTransform(*invert_rigid(self.rotation, self.translation))

    def as_matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix ``[[R, t], [0, 1]]``."""
        matrix = np.eye(4)
        matrix[:3, :3] = self.rotation
        matrix[:3, 3] = self.translation
        return matrix


def _not_a_rotation(name: str, matrix: np.ndarray, index: tuple = (), purpose: str = ""):
    """The ValueError for ``matrix`` (``name[index]``), which should have been a rotation."""
    which = f"{name}{_index_text(index)} has" if index else "got"
    if np.abs(matrix).max() > 1e100:  # ||R^T R - I|| would overflow
        measured = f"an entry {np.abs(matrix).max():.3g} (a rotation's entries lie in [-1, 1])"
    else:
        report = orthonormality(matrix)
        measured = (
            f"||R^T R - I|| = {report.orthogonality_error:.3g}, det = {report.determinant:.6g}"
        )
    return ValueError(
        f"{name} must be a rotation (orthonormal, det +1){purpose}; {which} {measured} "
        f"(reorthonormalize gives the rotation nearest to a matrix)"
    )


def rigid(R: ArrayLike, t: ArrayLike = (0.0, 0.0, 0.0), atol: float = 1e-6) -> RigidTransform:
    """A rigid transformation ``x -> R x + t``; ``R`` must be a rotation (within ``atol``)."""
    rotation = _as_matrices("R", R)
    if rotation.shape != (3, 3):
        raise ValueError(f"R must have shape (3, 3); got shape {rotation.shape}")
    translation = _as_vectors("t", t, 3)
    if translation.shape != (3,):
        raise ValueError(f"t must have shape (3,); got shape {translation.shape}")
    if not is_rotation(rotation, atol):
        raise _not_a_rotation("R", rotation, purpose=" for a rigid transformation")
    return RigidTransform(rotation.copy(), translation.copy())


@_finite_result
def compose_rigid(
    R2: ArrayLike, t2: ArrayLike, R1: ArrayLike, t1: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """``(R2, t2)`` after ``(R1, t1)``: ``R2 (R1 x + t1) + t2 = (R2 R1) x + (R2 t1 + t2)``."""
    R2, R1 = _as_matrices("R2", R2), _as_matrices("R1", R1)
    t2, t1 = _as_vectors("t2", t2, 3), _as_vectors("t1", t1, 3)
    _paired_shape(("R2", R2, 2), ("t2", t2, 1), ("R1", R1, 2), ("t1", t1, 1))
    return R2 @ R1, (R2 @ t1[..., None])[..., 0] + t2


@_finite_result
def invert_rigid(R: ArrayLike, t: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of ``x -> R x + t``: ``x -> R^T x - R^T t`` (``R`` a rotation)."""
    R, t = _as_matrices("R", R), _as_vectors("t", t, 3)
    _paired_shape(("R", R, 2), ("t", t, 1))
    Rt = np.swapaxes(R, -1, -2)
    return Rt, -(Rt @ t[..., None])[..., 0]


_CHUNK_ROWS = 32768  # rows per block in apply_rigid: the block stays in cache for the add
_TILE = 2048  # translation repeated this often, so the add runs along long rows


def apply_rigid(
    R: ArrayLike, t: ArrayLike, points: ArrayLike, out: np.ndarray | None = None
) -> np.ndarray:
    """``x -> R x + t`` for each row of ``points`` (N, 3): ``points @ R.T + t``.

    Works for any 3x3 ``R`` (a lerped matrix shears the mesh; that is the point of lesson 06).
    ``out`` (N, 3), C-contiguous, of the dtype of ``points``, receives the result without
    allocating (for 10^6 mesh vertices per frame); it may be ``points`` itself. float32 points
    (as pyvista stores them) stay float32; anything else is computed in float64. The points
    are not scanned for NaN (speed); a NaN vertex gives a NaN result. One point (3,) gives
    (3,). ``R`` of shape (..., 3, 3) with ``t`` (..., 3) transforms ``points`` (..., N, 3) by
    broadcasting.
    """
    R, t = _as_matrices("R", R), _as_vectors("t", t, 3)
    single = isinstance(points, np.ndarray) and points.dtype == np.float32
    points = points if single else as_float_array("points", points)
    if points.ndim < 1 or points.shape[-1] != 3:
        raise ValueError(f"points must have shape (N, 3); got shape {points.shape}")
    rows = points[None] if points.ndim == 1 else points  # (..., N, 3)
    shape = _paired_shape(("R", R, 2), ("t", t, 1), ("points", rows, 2)) + rows.shape[-2:]
    if points.ndim == 1:
        shape = shape[:-2] + (3,)
    if out is None:
        out = np.empty(shape, dtype=points.dtype)
    elif not (
        isinstance(out, np.ndarray)
        and out.shape == shape
        and out.dtype == points.dtype
        and out.flags.c_contiguous
    ):
        got = f"shape {out.shape}, dtype {out.dtype}" if isinstance(out, np.ndarray) else out
        like = "like points" if shape == points.shape else "the shape of the result"
        raise ValueError(
            f"out must be a C-contiguous {points.dtype} array of shape {shape} ({like}); "
            f"got {got!s:.60}"
        )
    target = out[..., None, :] if points.ndim == 1 else out
    if R.shape == (3, 3) and t.shape == (3,) and rows.ndim == 2:
        _apply_one(R, t, rows, target)
    else:
        np.add(np.matmul(rows, np.swapaxes(R, -1, -2)), t[..., None, :], out=target)
    return out


def _apply_one(R: np.ndarray, t: np.ndarray, points: np.ndarray, out: np.ndarray) -> None:
    """``out = points @ R.T + t`` for points (N, 3), in cache-sized blocks."""
    rotation_t = np.ascontiguousarray(R.T, dtype=points.dtype)
    tiled = np.tile(t, _TILE).astype(points.dtype)
    for start in range(0, points.shape[0], _CHUNK_ROWS):
        block = out[start : start + _CHUNK_ROWS]
        np.matmul(points[start : start + _CHUNK_ROWS], rotation_t, out=block)
        whole = block.shape[0] // _TILE * _TILE
        rows = block[:whole].reshape(-1, 3 * _TILE)
        np.add(rows, tiled, out=rows)
        np.add(block[whole:], t, out=block[whole:])


# --------------------------------------------------------------------------------------------
# matrices that are (not) rotations


@dataclass(frozen=True)
class Orthonormality:
    """How far a matrix ``M = [a b c]`` is from a rotation (arrays over the leading shape).

    orthogonality_error : ``||M^T M - I||_F`` (0 for a rotation).
    determinant : ``det M`` (+1 for a rotation, -1 for a mirror).
    column_lengths : ``(|a|, |b|, |c|)``, shape (..., 3).
    column_angles : angles between ``(a, b)``, ``(b, c)``, ``(c, a)`` in **radians**, (..., 3);
        ``pi/2`` for a pair with a zero column (it has no direction).
    """

    orthogonality_error: np.ndarray
    determinant: np.ndarray
    column_lengths: np.ndarray
    column_angles: np.ndarray

    def is_rotation(self, atol: float = 1e-9) -> np.ndarray:
        atol = _check_atol(atol)
        return (self.orthogonality_error <= atol) & (np.abs(self.determinant - 1.0) <= atol)


def orthonormality(M: ArrayLike) -> Orthonormality:
    """Orthogonality error, determinant, column lengths and angles between columns of ``M``."""
    M = _as_matrices("M", M)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        gram = np.swapaxes(M, -1, -2) @ M
        error = np.linalg.norm(gram - np.eye(3), axis=(-2, -1))
        determinant = np.linalg.det(M)
    if not (np.isfinite(error).all() and np.isfinite(determinant).all()):
        raise ValueError(
            f"M is too large for its orthonormality to be measured: ||M^T M - I|| or det M "
            f"overflows the float range (largest entry {np.abs(M).max():.3g}); M should be "
            f"close to a rotation, with entries of about 1"
        )
    scaled = M / np.where((peak := np.abs(M).max(axis=-2, keepdims=True)) > 0, peak, 1.0)
    lengths = np.sqrt(np.einsum("...ii->...i", gram))
    unit = np.linalg.norm(scaled, axis=-2, keepdims=True)
    columns = scaled / np.where(unit > 0, unit, 1.0)  # zero columns stay zero
    pairs = ((0, 1), (1, 2), (2, 0))
    cosines = np.stack(
        [np.einsum("...k,...k->...", columns[..., :, i], columns[..., :, j]) for i, j in pairs],
        axis=-1,
    )
    angles = np.arccos(np.clip(cosines, -1.0, 1.0))  # pi/2 next to a zero column
    return Orthonormality(error, determinant, lengths, angles)


def is_rotation(M: ArrayLike, atol: float = 1e-9) -> np.ndarray:
    """True where ``M`` is a rotation: ``||M^T M - I||_F <= atol`` and ``|det M - 1| <= atol``."""
    M = _as_matrices("M", M)
    atol = _check_atol(atol)
    small = (np.abs(M) <= 2.0).all(axis=(-2, -1))  # a rotation's entries lie in [-1, 1]
    return orthonormality(np.where(small[..., None, None], M, 0.0)).is_rotation(atol) & small


@_finite_result
def matrix_lerp(R1: ArrayLike, R2: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Entry-by-entry interpolation ``(1 - u) R1 + u R2`` (in general not a rotation).

    ``u`` scalar gives one matrix, ``u`` of shape (m,) a stack (m, 3, 3) (leading shapes
    broadcast). The lesson's example: ``matrix_lerp(I, P, 0.5) = (I + P) / 2``.
    """
    R1, R2 = _as_matrices("R1", R1), _as_matrices("R2", R2)
    u = check_parameter("u", u)
    _paired_shape(("R1", R1, 2), ("R2", R2, 2), ("u", u, 0))
    u = u[..., None, None]
    return (1.0 - u) * R1 + u * R2


_DEGENERATE = 1e-10


def _index_text(index) -> str:
    """``"[i, j]"`` for an index into a stack, ``""`` for a single item."""
    return f"[{', '.join(str(int(i)) for i in index)}]" if len(index) else ""


def _first_index(mask: np.ndarray) -> str:
    """The index text of the first True entry of ``mask``."""
    return _index_text(np.argwhere(mask)[0]) if mask.ndim else ""


def _nearest_rotations(M: np.ndarray, method: str, name: str = "M") -> np.ndarray:
    """``reorthonormalize`` of checked matrices; messages name ``name``."""
    peak = np.abs(M).max(axis=(-2, -1), keepdims=True)
    M = M / np.where(peak > 0, peak, 1.0)  # both are scale-free: no overflow, no underflow
    if method == "cross":
        return _reorthonormalize_cross(M, name)
    return _reorthonormalize_svd(M, name)


def _reorthonormalize_cross(M: np.ndarray, name: str) -> np.ndarray:
    """The lesson's construction, with the handedness of step 2 corrected."""
    a_tilde, c_tilde = M[..., :, 0], M[..., :, 2]
    scale = np.linalg.norm(M, axis=(-2, -1))
    a_len = np.linalg.norm(a_tilde, axis=-1)
    c_len = np.linalg.norm(c_tilde, axis=-1)
    for bad, what in ((a_len <= _DEGENERATE * scale, "first column a~"),
                      (c_len <= _DEGENERATE * scale, "third column c~")):  # fmt: skip
        if bad.any():
            raise ValueError(
                f"{name}{_first_index(bad)} cannot be re-orthonormalized with method 'cross': its "
                f"{what} is zero, so it gives no direction"
            )
    a = a_tilde / a_len[..., None]
    b = np.cross(c_tilde, a)
    b_len = np.linalg.norm(b, axis=-1)
    parallel = b_len <= _DEGENERATE * c_len
    if parallel.any():
        raise ValueError(
            f"{name}{_first_index(parallel)} cannot be re-orthonormalized with method 'cross': its "
            f"columns a~ and c~ are parallel, so c~ x a~ = 0 gives no direction for b"
        )
    b /= b_len[..., None]
    c = np.cross(a, b)
    c /= np.linalg.norm(c, axis=-1)[..., None]
    return np.stack([a, b, c], axis=-1)


def _reorthonormalize_svd(M: np.ndarray, name: str) -> np.ndarray:
    U, sigma, Vt = np.linalg.svd(M)
    degenerate = sigma[..., 1] <= _DEGENERATE * np.maximum(sigma[..., 0], np.finfo(float).tiny)
    if degenerate.any():
        index = np.unravel_index(np.argmax(degenerate), degenerate.shape)
        raise ValueError(
            f"{name}{_first_index(degenerate)} cannot be re-orthonormalized with method 'svd': its "
            f"rank is below 2 (singular values {np.array2string(sigma[index], precision=4)}), so "
            f"no single nearest rotation exists"
        )
    sign = np.sign(np.linalg.det(U @ Vt))
    U = U.copy()
    U[..., :, 2] *= sign[..., None]
    return U @ Vt


@_finite_result
def reorthonormalize(M: ArrayLike, method: str = "cross") -> np.ndarray:
    """A rotation close to ``M`` (for example a matrix-lerped one).

    ``"cross"`` is the lesson's column-by-column construction from ``M = [a~ b~ c~]``:
    ``a = a~ / |a~|``, ``b = c~ x a`` normalized, ``c = a x b``. It keeps the direction of the
    first column and ignores ``b~``.
    Note (slides): the slide writes ``b = a x c~``, which points the other way (``-b``); then
    ``c = a x b`` is ``-c`` too: still a rotation (det +1) but turned 180 degrees about ``a``,
    far from ``M``. ``c~ x a`` gives the right-handed frame close to ``M``.

    ``"svd"``: the nearest rotation in the Frobenius norm, ``U diag(1, 1, det(U V^T)) V^T`` for
    ``M = U S V^T``.

    Raises ``ValueError`` for a degenerate ``M``: a zero column a~ or c~, or a~ parallel to c~
    ("cross"); rank below 2 ("svd").
    """
    check_choice("method", method, ("cross", "svd"))
    return _nearest_rotations(_as_matrices("M", M), method)


# --------------------------------------------------------------------------------------------
# quaternions (w, x, y, z)


def _unit(name: str, q: ArrayLike) -> np.ndarray:
    q = _scaled(_as_quaternions(name, q))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@_finite_result
def quat_normalize(q: ArrayLike) -> np.ndarray:
    """``q / |q|``; a zero quaternion raises ``ValueError``."""
    return _unit("q", q)


@_finite_result
def quat_conjugate(q: ArrayLike) -> np.ndarray:
    """``(w, -x, -y, -z)``: the inverse rotation of a unit quaternion."""
    q = _as_vectors("q", q, 4)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


@_finite_result
def quat_inverse(q: ArrayLike) -> np.ndarray:
    """``conj(q) / |q|^2``."""
    q = _as_quaternions("q", q)
    peak = np.abs(q).max(axis=-1, keepdims=True)
    unit = q / peak  # conj(q) / |q|^2 = conj(q / p) / |q / p|^2 / p: no underflow of |q|^2
    with np.errstate(over="ignore"):  # a result beyond the float range raises (decorator)
        return quat_conjugate(unit) / np.einsum("...i,...i->...", unit, unit)[..., None] / peak


@_finite_result
def quat_multiply(q1: ArrayLike, q2: ArrayLike) -> np.ndarray:
    """Hamilton product ``q1 q2``: the rotation ``q2`` first, then ``q1`` (like ``R1 @ R2``).

    ``(w1 w2 - v1.v2, w1 v2 + w2 v1 + v1 x v2)``; shapes broadcast.
    """
    q1, q2 = _as_vectors("q1", q1, 4), _as_vectors("q2", q2, 4)
    _paired_shape(("q1", q1, 1), ("q2", q2, 1))
    w1, v1 = q1[..., 0], q1[..., 1:]
    w2, v2 = q2[..., 0], q2[..., 1:]
    w = w1 * w2 - np.einsum("...i,...i->...", v1, v2)
    v = w1[..., None] * v2 + w2[..., None] * v1 + np.cross(v1, v2)
    return np.concatenate([w[..., None], v], axis=-1)


@_finite_result
def quat_apply(q: ArrayLike, vectors: ArrayLike) -> np.ndarray:
    """Rotate ``vectors`` (..., 3) by the quaternions ``q``: ``q v q*`` (shapes broadcast)."""
    q, vectors = _as_vectors("q", q, 4), _as_vectors("vectors", vectors, 3)
    _paired_shape(("q", q, 1), ("vectors", vectors, 1))
    return (quat_to_matrix(q) @ vectors[..., None])[..., 0]


@_finite_result
def quat_from_axis_angle(axis: ArrayLike, angle: ArrayLike) -> np.ndarray:
    """``(cos(angle/2), sin(angle/2) n)`` with ``n = axis / |axis|``; a zero axis raises."""
    axis = _as_vectors("axis", axis, 3)
    angle = _as_angles("angle", angle)
    _paired_shape(("axis", axis, 1), ("angle", angle, 0))
    axis = _scaled(axis)  # the direction only: no underflow of |axis| for tiny axes
    lengths = np.linalg.norm(axis, axis=-1)
    if (lengths == 0).any():
        raise ValueError(
            f"axis{_first_index(lengths == 0)} is the zero vector; it has no direction"
        )
    half = 0.5 * angle
    vector = axis / lengths[..., None] * np.sin(half)[..., None]
    w = np.broadcast_to(np.cos(half), vector.shape[:-1])
    return np.concatenate([w[..., None], vector], axis=-1)


@_finite_result
def quat_to_axis_angle(q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis (..., 3) and angle in [0, pi] of the rotation ``q``.

    ``angle = 2 atan2(|v|, |w|)``; for the identity (angle 0) the axis is (1, 0, 0).
    """
    q = quat_normalize(q)
    q = q * np.where(q[..., :1] < 0, -1.0, 1.0)
    w, v = q[..., 0], q[..., 1:]
    sin_half = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(sin_half, w)
    safe = np.where(sin_half > 0, sin_half, 1.0)
    axis = np.where((sin_half > 0)[..., None], v / safe[..., None], np.array([1.0, 0.0, 0.0]))
    return axis, angle


@_finite_result
def rotation_vector(R: ArrayLike) -> np.ndarray:
    """Axis times angle (..., 3) of rotation matrices ``R`` (scipy's ``as_rotvec``)."""
    axis, angle = quat_to_axis_angle(quat_from_matrix(R))
    return axis * angle[..., None]


@_finite_result
def quat_to_matrix(q: ArrayLike) -> np.ndarray:
    """Rotation matrix (..., 3, 3) of quaternions (..., 4); ``q`` need not be unit length.

    ``R = I + 2 w [v]_x + 2 [v]_x^2`` for the unit ``(w, v)``, written out entry by entry.
    """
    q = _as_quaternions("q", q)
    lead = q.shape[:-1]
    flat = q.reshape(-1, 4)
    out = np.empty((flat.shape[0], 3, 3))
    for rows in _blocks(flat.shape[0]):  # scaled: |q|^2 neither underflows nor overflows
        _matrices_of_quaternions(_scaled(flat[rows]), out[rows])
    return out.reshape(lead + (3, 3))


def _matrices_of_quaternions(block: np.ndarray, o: np.ndarray) -> None:
    """Rotation matrices of non-zero quaternions ``block`` (m, 4) into ``o`` (m, 3, 3)."""
    w, x, y, z = np.ascontiguousarray(block.T)
    scale = w * w + x * x + y * y + z * z
    np.divide(2.0, scale, out=scale)
    xs, ys, zs = x * scale, y * scale, z * scale
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    np.subtract(1.0, np.add(yy, zz, out=o[:, 0, 0]), out=o[:, 0, 0])
    np.subtract(xy, wz, out=o[:, 0, 1])
    np.add(xz, wy, out=o[:, 0, 2])
    np.add(xy, wz, out=o[:, 1, 0])
    np.subtract(1.0, np.add(xx, zz, out=o[:, 1, 1]), out=o[:, 1, 1])
    np.subtract(yz, wx, out=o[:, 1, 2])
    np.subtract(xz, wy, out=o[:, 2, 0])
    np.add(yz, wx, out=o[:, 2, 1])
    np.subtract(1.0, np.add(xx, yy, out=o[:, 2, 2]), out=o[:, 2, 2])


def _shepperd(block: np.ndarray, out: np.ndarray) -> None:
    """Quaternions of rotation matrices ``block`` (m, 9) into ``out`` (m, 4), ``w >= 0``."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = np.ascontiguousarray(block.T)
    trace = r00 + r11 + r22
    diagonal = (
        1.0 + trace,  # 4 w^2
        1.0 + 2.0 * r00 - trace,  # 4 x^2
        1.0 + 2.0 * r11 - trace,  # 4 y^2
        1.0 + 2.0 * r22 - trace,  # 4 z^2
    )
    d0, d1, d2 = r21 - r12, r02 - r20, r10 - r01  # 4 w x, 4 w y, 4 w z
    s01, s02, s12 = r01 + r10, r02 + r20, r12 + r21  # 4 x y, 4 x z, 4 y z
    # 4 q_k q for k = x, y, z; start from k = w and switch where a larger diagonal appears
    cases = ((d0, diagonal[1], s01, s02), (d1, s01, diagonal[2], s12), (d2, s02, s12, diagonal[3]))
    q = np.array([diagonal[0], d0, d1, d2])
    best = diagonal[0].copy()
    for k, case in enumerate(cases, start=1):
        better = diagonal[k] > best
        for component, value in zip(q, case, strict=True):
            np.copyto(component, value, where=better)
        np.maximum(best, diagonal[k], out=best)
    norm = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    np.sqrt(norm, out=norm)
    np.divide(1.0, norm, out=norm)
    np.copysign(norm, q[0], out=norm)
    np.multiply(q.T, norm[:, None], out=out)


@_finite_result
def quat_from_matrix(R: ArrayLike) -> np.ndarray:
    """Unit quaternion (..., 4) with ``w >= 0`` of rotation matrices (..., 3, 3).

    Shepperd's method: of ``4w^2 = 1 + tr``, ``4x^2 = 1 + 2 R_00 - tr``, ... the largest is
    computed from the diagonal and the other three from sums and differences of off-diagonal
    pairs divided by it; so it stays accurate near 180 degrees, where ``w`` is close to 0.
    A matrix that is not a rotation (an entry more than ``ROTATION_TOLERANCE`` away from the
    rotation of its quaternion: a mirror, a matrix lerp, a scaled matrix) raises ``ValueError``;
    ``reorthonormalize`` it first.
    """
    return _quaternions(_as_matrices("R", R), "R")


def _quaternions(R: np.ndarray, name: str | None) -> np.ndarray:
    """Shepperd's quaternions of (..., 3, 3); with a ``name``, refuse what is no rotation."""
    lead = R.shape[:-2]
    flat = R.reshape(-1, 9)
    if name and (np.abs(flat) > 2.0).any():  # no rotation has an entry beyond 1 (overflow)
        index = np.unravel_index(int(np.argmax((np.abs(flat) > 2.0).any(axis=1))), lead)
        raise _not_a_rotation(name, R[index], index)
    out = np.empty((flat.shape[0], 4))
    fitted = np.empty((min(flat.shape[0], _BLOCK), 3, 3)) if name else None
    for rows in _blocks(flat.shape[0]):
        _shepperd(flat[rows], out[rows])
        if fitted is not None:
            block = fitted[: rows.stop - rows.start]
            _matrices_of_quaternions(out[rows], block)
            # not "error > tolerance": a NaN error (overflow in huge entries) must fail too
            error = np.abs(block.reshape(-1, 9) - flat[rows]).max(axis=1)
            bad = ~(error <= ROTATION_TOLERANCE)
            if bad.any():
                index = np.unravel_index(rows.start + int(np.argmax(bad)), lead)
                raise _not_a_rotation(name, R[index], index)
    return out.reshape(lead + (4,))


@_finite_result
def nlerp(q1: ArrayLike, q2: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Normalized linear interpolation along the shorter arc: ``normalize((1-u) q1 + u q2')``.

    ``q2' = -q2`` when ``q1 . q2 < 0``. Shapes broadcast like ``slerp``.
    """
    q1, q2 = _unit("q1", q1), _unit("q2", q2)
    u = check_parameter("u", u)
    _paired_shape(("q1", q1, 1), ("q2", q2, 1), ("u", u, 0))
    u = u[..., None]
    dot = np.einsum("...i,...i->...", q1, q2)
    q2 = q2 * np.where(dot < 0, -1.0, 1.0)[..., None]
    q = (1.0 - u) * q1 + u * q2
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@_finite_result
def slerp(q1: ArrayLike, q2: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Spherical linear interpolation along the shorter arc, at constant angular speed.

    ``q(u) = (sin((1-u) W) q1 + sin(u W) q2') / sin W`` with ``q2' = -q2`` when
    ``q1 . q2 < 0`` and ``W = 2 atan2(|q1 - q2'|, |q1 + q2'|)`` the angle between them (the
    rotation turns by ``2 W``). Below ``W = 1e-9`` it is nlerp (the same to rounding).
    Shapes broadcast: keys (4,) and ``u`` (m,) give (m, 4); keys (n, 4) and ``u`` (n,) pair up.
    """
    q1, q2 = _scaled(_as_quaternions("q1", q1)), _scaled(_as_quaternions("q2", q2))
    u = check_parameter("u", u)
    if q1.ndim == 1 and q2.ndim == 1:  # two keys: the weights are all that depends on u
        q1, q2 = q1 / np.linalg.norm(q1), q2 / np.linalg.norm(q2)
        q2 = -q2 if q1 @ q2 < 0 else q2
        omega = 2.0 * np.arctan2(np.linalg.norm(q1 - q2), np.linalg.norm(q1 + q2))
        return _slerp_two_keys(q1, q2, float(omega), u)
    lead = _paired_shape(("q1", q1, 1), ("q2", q2, 1), ("u", u, 0))
    starts = np.broadcast_to(q1, lead + (4,)).reshape(-1, 4)
    ends = np.broadcast_to(q2, lead + (4,)).reshape(-1, 4)
    params = np.broadcast_to(u, lead).reshape(-1)
    out = np.empty((params.size, 4))
    for rows in _blocks(params.size):
        _slerp_pairs(starts[rows], ends[rows], params[rows], out[rows])
    return out.reshape(lead + (4,))


def _slerp_pairs(q1: np.ndarray, q2: np.ndarray, u: np.ndarray, out: np.ndarray) -> None:
    """Slerp of key pairs (m, 4), each at its own ``u`` (m,), into ``out`` (m, 4)."""
    a = np.array(q1.T, order="C")  # (4, m): one contiguous row per component
    b = np.array(q2.T, order="C")
    a /= np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3])
    b /= np.sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3])
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    b *= np.where(dot < 0, -1.0, 1.0)  # the shorter arc
    apart, together = a - b, a + b
    omega = np.arctan2(
        np.sqrt(np.einsum("ij,ij->j", apart, apart)),
        np.sqrt(np.einsum("ij,ij->j", together, together)),
    )
    omega *= 2.0
    small = omega < 1e-9
    safe = np.where(small, 1.0, omega)
    scale = 1.0 / _cos_sin(safe)[1]
    before = _cos_sin((1.0 - u) * safe)[1] * scale
    after = _cos_sin(u * safe)[1] * scale
    np.copyto(before, 1.0 - u, where=small)
    np.copyto(after, u, where=small)
    a *= before
    b *= after
    np.add(a, b, out=out.T)


def _slerp_two_keys(q1: np.ndarray, q2: np.ndarray, omega: float, u: np.ndarray) -> np.ndarray:
    """Slerp between two keys: only the two weights depend on ``u``; blocks of (m, 2) @ (2, 4)."""
    if omega < 1e-9:
        return (1.0 - u)[..., None] * q1 + u[..., None] * q2
    if u.ndim == 0:
        return (np.sin((1.0 - u) * omega) * q1 + np.sin(u * omega) * q2) / np.sin(omega)
    flat = u.reshape(-1)
    out = np.empty((flat.size, 4))
    keys = np.stack([q1, q2]) / np.sin(omega)
    weights = np.empty((min(flat.size, _BLOCK), 2))
    for rows in _blocks(flat.size):
        m = rows.stop - rows.start
        angle = np.multiply(flat[rows], omega)
        _, sin_after = _cos_sin(angle)
        np.subtract(omega, angle, out=angle)
        _, sin_before = _cos_sin(angle)
        weights[:m, 0] = sin_before
        weights[:m, 1] = sin_after
        np.matmul(weights[:m], keys, out=out[rows])
    return out.reshape(u.shape + (4,))


# --------------------------------------------------------------------------------------------
# angles between rotations, speed along a path


@_finite_result
def rotation_angle(R1: ArrayLike, R2: ArrayLike | None = None) -> np.ndarray:
    """Geodesic angle in [0, pi] between rotations: the angle of ``R1^T R2`` (of ``R1`` alone).

    ``atan2(|axis|, tr - 1)`` with ``axis = (R21 - R12, R02 - R20, R10 - R01)`` (``|axis| = 2 sin``,
    ``tr - 1 = 2 cos``): accurate near 0 and near pi, unlike ``arccos((tr - 1) / 2)``.
    """
    R1 = _as_matrices("R1", R1)
    if R2 is not None:
        R2 = _as_matrices("R2", R2)
        _paired_shape(("R1", R1, 2), ("R2", R2, 2))
    relative = R1 if R2 is None else np.swapaxes(R1, -1, -2) @ R2
    axis = np.stack(
        [
            relative[..., 2, 1] - relative[..., 1, 2],
            relative[..., 0, 2] - relative[..., 2, 0],
            relative[..., 1, 0] - relative[..., 0, 1],
        ],
        axis=-1,
    )
    trace = np.einsum("...ii->...", relative)
    return np.arctan2(np.linalg.norm(axis, axis=-1), trace - 1.0)


def _path_matrices(rotations: ArrayLike) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of a sampled path (matrices or quaternions)."""
    arr = as_float_array("rotations", rotations)
    if arr.ndim == 2 and arr.shape[-1] == 4:
        matrices = quat_to_matrix(_unit("rotations", arr))
    elif arr.ndim == 3 and arr.shape[-2:] == (3, 3):
        matrices = _as_matrices("rotations", arr)
        if not is_rotation(matrices, atol=1e-9).all():
            matrices = _nearest_rotations(matrices, "svd", "rotations")
    else:
        raise ValueError(
            f"rotations must have shape (n, 3, 3) or (n, 4) (quaternions); got shape {arr.shape}"
        )
    return matrices


def _path_rotations(rotations: ArrayLike, u: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Rotation matrices (n, 3, 3) of a sampled path (matrices or quaternions) and u (n,)."""
    matrices = _path_matrices(rotations)
    u = as_float_array("u", u)
    if u.shape != (matrices.shape[0],) or u.size < 2:
        raise ValueError(
            f"u must have one value per rotation, at least 2 ({matrices.shape[0]}); got shape "
            f"{u.shape}"
        )
    check_finite("u", u)
    if (np.diff(u) <= 0).any():
        i = int(np.argmax(np.diff(u) <= 0)) + 1
        raise ValueError(
            f"u must be strictly increasing; u[{i}] = {u[i]} is not > u[{i - 1}] = {u[i - 1]}"
        )
    return matrices, u


def _at_samples(per_interval: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Central differences at the samples, one-sided at the two ends."""
    steps = np.diff(u)
    rates = per_interval / steps.reshape((-1,) + (1,) * (per_interval.ndim - 1))
    out = np.empty((u.size,) + per_interval.shape[1:])
    out[0], out[-1] = rates[0], rates[-1]
    both = steps[:-1] + steps[1:]
    out[1:-1] = (per_interval[:-1] + per_interval[1:]) / both.reshape(
        (-1,) + (1,) * (per_interval.ndim - 1)
    )
    return out


@_finite_result
def angular_speed(rotations: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Angular speed (radians per unit of ``u``) of a sampled path, one value per sample.

    The geodesic angle between successive samples over the step in ``u``, averaged over the two
    neighbouring steps (one-sided at the ends). ``rotations``: matrices (n, 3, 3) or quaternions
    (n, 4). Matrices that are not rotations (a matrix lerp) are replaced by their nearest
    rotation (SVD) first, so this measures how fast the *orientation* turns.
    """
    matrices, u = _path_rotations(rotations, u)
    return _at_samples(rotation_angle(matrices[:-1], matrices[1:]), u)


@_finite_result
def angular_velocity(rotations: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Angular velocity (n, 3) in the world frame of a sampled path (see ``angular_speed``).

    Per step the rotation vector of ``R_{i+1} R_i^T`` over the step in ``u``.
    """
    matrices, u = _path_rotations(rotations, u)
    steps = rotation_vector(matrices[1:] @ np.swapaxes(matrices[:-1], -1, -2))
    return _at_samples(steps, u)


@_finite_result
def total_angle(rotations: ArrayLike) -> float:
    """Total angle turned (radians) along a sampled path: ``sum_i angle(R_i^T R_{i+1})``.

    The sum of the geodesic angles (``rotation_angle``) between successive samples; for a fine
    sampling, the integral of ``angular_speed`` over u (on uniform u the trapezoid rule of
    ``angular_speed`` gives exactly this sum). ``rotations``: matrices (n, 3, 3) or quaternions
    (n, 4), n >= 1; non-rotations are replaced by their nearest rotation (SVD) first. A geodesic
    path (slerp) turns exactly the angle between its ends; any other path turns more.
    """
    matrices = _path_matrices(rotations)
    return float(rotation_angle(matrices[:-1], matrices[1:]).sum())
