"""Matrix interpolation: lerping rotation matrices, measuring how far a matrix is from a rotation
and re-orthonormalizing it (lesson 07).

``matrix_lerp`` blends two rotations entry by entry; the result is in general no rotation: its
columns shrink and stop being perpendicular (``orthonormality`` measures by how much).
``reorthonormalize`` gives a rotation close to it, by the lesson's cross-product construction or
the nearest one (SVD). Conventions as in ``kfanim.rotations``; every name here is importable
from ``kfanim.rotations`` too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ._rotation_checks import (
    _as_matrices,
    _finite_result,
    _first_index,
    _index_text,
    _paired_shape,
)
from ._validate import check_choice, check_parameter

__all__ = [
    "Orthonormality",
    "is_rotation",
    "matrix_lerp",
    "orthonormality",
    "reorthonormalize",
]


def _check_atol(atol) -> float:
    if isinstance(atol, bool) or not isinstance(atol, int | float | np.integer | np.floating):
        raise ValueError(f"atol must be a number >= 0; got atol = {atol!r}")
    if not atol >= 0 or not np.isfinite(atol):
        raise ValueError(f"atol must be a finite number >= 0; got atol = {atol!r}")
    return float(atol)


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
