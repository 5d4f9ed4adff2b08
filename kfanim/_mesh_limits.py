"""The mesh loaders' limits and the small checks that keep them (private core module).

Shared by the OBJ and STL readers (:mod:`kfanim.mesh`) and the PLY reader (:mod:`kfanim._ply`).
The limits themselves (``MAX_VERTICES``, ...) are public in :mod:`kfanim.mesh`; a reader gets
them as one ``Limits`` per call, so it reads the values that module holds at the time.
"""

from __future__ import annotations

import re
from typing import NamedTuple

_INTEGER = re.compile(rb"[+-]?[0-9]+")
_INDEX_DIGITS = 18  # longer integers are out of range of any mesh (and of int64)


class Limits(NamedTuple):
    """What a reader may accept (``kfanim.mesh``'s ``MAX_*`` at the time of the call)."""

    vertices: int  # MAX_VERTICES
    faces: int  # MAX_FACES: triangles, after polygons are split into fans
    polygon_corners: int  # MAX_POLYGON_CORNERS
    ply_header_bytes: int  # MAX_PLY_HEADER_BYTES


def _index(token: bytes | str) -> int | None:
    """The integer written in ``token`` (ASCII digits only), or None if it is not one.

    More than 18 digits is out of range of any mesh: it reads as a number beyond int64.
    """
    raw = token.encode("ascii", "replace") if isinstance(token, str) else token
    if not _INTEGER.fullmatch(raw):
        return None
    digits = raw.lstrip(b"+-")
    if len(digits.lstrip(b"0")) > _INDEX_DIGITS:
        return -(2**63) if raw.startswith(b"-") else 2**63 - 1
    return int(raw)


def _check_count(what: str, count: int, limit: int, name: str) -> None:
    if count > limit:
        raise ValueError(f"{what}: more than {name} = {limit:,}; this loader stops there")


def _fan(corners) -> list[int]:
    """Triangles of a convex polygon, flat: (c0, c1, c2), (c0, c2, c3), ..."""
    flat = []
    for i in range(1, len(corners) - 1):
        flat += (corners[0], corners[i], corners[i + 1])
    return flat
