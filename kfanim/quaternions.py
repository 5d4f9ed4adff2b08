"""Quaternions ``(w, x, y, z)``: products, axis-angle, quaternion <-> matrix, nlerp and slerp,
and the angular speed of a path of rotations (lesson 10).

Conventions as in ``kfanim.rotations`` (radians, right-handed, column vectors, vectorized over
leading axes); every name here is importable from ``kfanim.rotations`` too. Quaternions need
not be unit length: they are scaled by their largest component before any norm is taken (a
quaternion of size 1e-160 or 1e200 is still a rotation), and a result that overflows the float
range raises ``ValueError``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._rotation_checks import (
    _BLOCK,
    _as_angles,
    _as_matrices,
    _as_vectors,
    _blocks,
    _cos_sin,
    _finite_result,
    _first_index,
    _paired_shape,
    _scaled,
)
from ._validate import as_float_array, check_finite, check_parameter
from .matrix_interpolation import _nearest_rotations, _not_a_rotation, is_rotation

__all__ = [
    "ROTATION_TOLERANCE",
    "angular_speed",
    "angular_velocity",
    "nlerp",
    "quat_apply",
    "quat_conjugate",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_inverse",
    "quat_multiply",
    "quat_normalize",
    "quat_to_axis_angle",
    "quat_to_matrix",
    "rotation_angle",
    "rotation_vector",
    "slerp",
    "total_angle",
]

#: A matrix whose entries differ from those of a rotation by more than this is no rotation.
ROTATION_TOLERANCE = 1e-6


# --------------------------------------------------------------------------------------------
# quaternions (w, x, y, z)


def _as_quaternions(name: str, quaternions: ArrayLike) -> np.ndarray:
    """Finite (..., 4) quaternions, none of them zero."""
    q = _as_vectors(name, quaternions, 4)
    zero = ~np.any(q != 0.0, axis=-1)  # not |q|^2 == 0: that underflows for |q| < 1e-162
    if zero.any():
        raise ValueError(
            f"{name}{_first_index(zero)} is the zero quaternion (0, 0, 0, 0); it has no rotation"
        )
    return q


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
