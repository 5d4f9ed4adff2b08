"""The PLY reader of :mod:`kfanim.mesh` (private core module: numpy and the standard library).

``read_ply(data, limits)`` reads ascii, binary little endian and binary big endian PLY: the
header line by line (``_read_ply_header``, every message naming the header line), a check that
the body can hold the rows the header claims (``_check_claims``, before the body is read), then
each element either as one table (every row the same size: numpy reads it at once) or row by
row (lists of varying length; a face's polygons become triangle fans). Only the vertices' x, y, z
and the faces' vertex index lists are kept; other elements and properties are skipped.
"""

from __future__ import annotations

import re
import struct
from array import array
from typing import NamedTuple

import numpy as np

from ._mesh_limits import _INDEX_DIGITS, Limits, _check_count, _fan, _index

# -- types and header -------------------------------------------------------------------------
_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip
_STRUCT = {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I", "f4": "f", "f8": "d"}
_SIZES = {code: int(code[1]) for code in _STRUCT}
_PLY_FORMATS = ("ascii", "binary_little_endian", "binary_big_endian")
_FACE_KEYS = ("vertex_indices", "vertex_index")


class _Property(NamedTuple):
    name: str
    kind: str  # numpy type code of a scalar, or of a list's items
    count_kind: str | None = None  # numpy type code of a list's length; None for a scalar

    @property
    def min_bytes(self) -> int:
        """Bytes of a binary value: a scalar, or a list's length (the list may be empty)."""
        return _SIZES[self.count_kind or self.kind]

    @property
    def item_bytes(self) -> int:
        return _SIZES[self.kind]


class _Element(NamedTuple):
    name: str
    count: int
    props: list


def _ply_type(name: str, line_no: int, line: str, integer: bool = False) -> str:
    if name not in _PLY_TYPES:
        raise ValueError(f"header line {line_no}: unknown property type {name!r} in {line!r}")
    kind = _PLY_TYPES[name]
    if integer and kind[0] == "f":
        raise ValueError(
            f"header line {line_no}: a list length must have an integer type; got {name!r} "
            f"in {line!r}"
        )
    return kind


def _ply_element_line(
    parts: list[str], line_no: int, line: str, elements: list, limits: Limits
) -> _Element:
    if len(parts) != 3 or not re.fullmatch(r"[0-9]{1,19}", parts[2]):
        raise ValueError(
            f"header line {line_no}: expected 'element NAME COUNT' with a count >= 0; got {line!r}"
        )
    name, count = parts[1], int(parts[2])
    if any(e.name == name for e in elements):
        raise ValueError(f"header line {line_no}: element {name!r} is declared twice")
    limit, what = {"vertex": (limits.vertices, "MAX_VERTICES")}.get(
        name, (limits.faces, "MAX_FACES")
    )
    _check_count(f"header line {line_no}: element {name!r} has {count:,} rows", count, limit, what)
    return _Element(name, count, [])


def _ply_property_line(parts: list[str], line_no: int, line: str, elements: list) -> _Property:
    if not elements:
        raise ValueError(f"header line {line_no}: a property before any element: {line!r}")
    if len(parts) == 5 and parts[1] == "list":
        count_kind = _ply_type(parts[2], line_no, line, integer=True)
        prop = _Property(parts[4], _ply_type(parts[3], line_no, line), count_kind)
    elif len(parts) == 3 and parts[1] != "list":
        prop = _Property(parts[2], _ply_type(parts[1], line_no, line))
    else:
        raise ValueError(
            f"header line {line_no}: expected 'property TYPE NAME' or 'property list "
            f"COUNT_TYPE ITEM_TYPE NAME'; got {line!r}"
        )
    if any(p.name == prop.name for p in elements[-1].props):
        raise ValueError(
            f"header line {line_no}: element {elements[-1].name!r} has property {prop.name!r} twice"
        )
    return prop


def _read_ply_header(data: bytes, limits: Limits):
    head = data[: limits.ply_header_bytes + 16]
    end = re.search(rb"^end_header[ \t]*(?:\r?\n|\Z)", head, re.MULTILINE)
    if not re.match(rb"ply[ \t]*\r?\n", head) or end is None:
        raise ValueError(
            "not a PLY file (it must start with a line 'ply' and have an 'end_header' line "
            f"within its first {limits.ply_header_bytes:,} bytes)"
        )
    lines = data[: end.start()].decode("ascii", errors="replace").split("\n")
    fmt, elements = None, []
    for line_no, line in enumerate(lines[1:], start=2):
        line = line.rstrip("\r")
        parts = line.split()
        if not parts or parts[0] in ("comment", "obj_info"):
            continue
        if parts[0] == "format":
            if fmt is not None or len(parts) != 3 or parts[1] not in _PLY_FORMATS:
                shown = parts[1] if len(parts) > 1 else ""
                raise ValueError(
                    f"header line {line_no}: format {shown!r} is not one of "
                    f"{', '.join(map(repr, _PLY_FORMATS))} (expected one line 'format FORMAT "
                    f"1.0'); got {line!r}"
                )
            fmt = parts[1]
        elif parts[0] == "element":
            elements.append(_ply_element_line(parts, line_no, line, elements, limits))
        elif parts[0] == "property":
            prop = _ply_property_line(parts, line_no, line, elements)
            elements[-1].props.append(prop)
        else:
            raise ValueError(
                f"header line {line_no}: unexpected line {line!r}; expected comment, format, "
                "element, property or end_header"
            )
    if fmt is None:
        raise ValueError(f"header: no 'format' line; expected one of {', '.join(_PLY_FORMATS)}")
    _check_ply_meaning(elements)
    return fmt, elements, data[end.end() :]


def _check_ply_meaning(elements: list) -> None:
    """The vertex element has scalar x, y, z; the face element has an integer index list."""
    by_name = {e.name: e for e in elements}
    vertex = {p.name: p for p in by_name["vertex"].props} if "vertex" in by_name else {}
    for axis in "xyz":
        if axis not in vertex:
            raise ValueError(f"the vertex element has no property {axis!r}")
        if vertex[axis].count_kind is not None:
            raise ValueError(f"vertex property {axis!r} must be a number, not a list")
    if "face" not in by_name:
        return
    key = _face_key(by_name["face"])
    if key is None:
        raise ValueError("the face element has no 'vertex_indices' list")
    if key.count_kind is None:
        raise ValueError(
            f"face property {key.name!r} must be a list of vertex indices "
            f"('property list uchar int {key.name}'); got a single number"
        )
    if key.kind[0] == "f":
        raise ValueError(
            f"face property {key.name!r} holds float numbers; vertex indices must have an "
            "integer type (char, uchar, short, ushort, int, uint)"
        )


def _face_key(element: _Element) -> _Property | None:
    props = {p.name: p for p in element.props}
    return next((props[k] for k in _FACE_KEYS if k in props), None)


def _check_claims(elements: list, available: int, ascii: bool) -> None:
    """Refuse at once a header that claims more rows than the body can hold.

    A binary row takes at least the sum of its properties' ``min_bytes``; an ascii row at
    least one token per property, two bytes with its separator (one for the file's last).
    """
    needed = -1 if ascii else 0
    for element in elements:
        key = _face_key(element) if element.name == "face" else None
        extra = 0 if key is None else 3  # a face has at least 3 corners
        if ascii:
            row = 2 * (len(element.props) + extra)
        else:
            row = sum(p.min_bytes for p in element.props) + extra * (key.item_bytes if key else 0)
        needed += element.count * row
        if needed > available:
            raise ValueError(
                f"element {element.name!r}: the file ends early (or its count is wrong): the "
                f"header claims {element.count:,} rows of at least {row} bytes each, but the "
                f"body after 'end_header' has only {available:,} bytes"
            )


def read_ply(data: bytes, limits: Limits):
    """The vertices (N, 3) and triangles (M, 3) of a PLY file, within ``limits``."""
    fmt, elements, body = _read_ply_header(data, limits)
    if fmt == "ascii":
        _check_claims(elements, len(body), ascii=True)
        return _read_ply_ascii(elements, body, limits)
    _check_claims(elements, len(body), ascii=False)
    endian = "<" if fmt == "binary_little_endian" else ">"
    return _read_ply_binary(elements, body, endian, limits)


def _ply_result(vertices: np.ndarray | None, faces: np.ndarray | None):
    """What was read, with an empty table for an element of no rows."""
    if vertices is None:
        vertices = np.empty((0, 3))
    return vertices, (faces if faces is not None else np.empty((0, 3), dtype=np.int64))


def _rows_out(element: _Element):
    """What the row by row readers keep: the vertices' x, y, z, or the faces' triangles."""
    if element.name == "vertex":
        return array("d"), {p.name: "xyz".index(p.name) for p in element.props if p.name in "xyz"}
    return (array("q") if element.name == "face" else None), {}


def _rows_result(element: _Element, out, vertices, faces):
    if element.name == "vertex":
        return np.frombuffer(out).reshape(-1, 3), faces
    if element.name == "face":
        return vertices, np.frombuffer(out, np.int64).reshape(-1, 3)
    return vertices, faces


def _polygon_size(n: int, element: str, row: int, max_corners: int) -> None:
    if not 3 <= n <= max_corners:
        raise ValueError(
            f"element {element!r} row {row}: a face of {n} corners; a face needs 3 to "
            f"MAX_POLYGON_CORNERS = {max_corners} corners"
        )


def _fan_table(corners: np.ndarray, max_faces: int) -> np.ndarray:
    """``_fan`` for a table of polygons with the same number k of corners: (M * (k - 2), 3)."""
    count, k = corners.shape
    _check_count(
        f"element 'face': {count:,} faces of {k} corners",
        count * (k - 2),
        max_faces,
        "MAX_FACES triangles",
    )
    triangles = np.empty((count, k - 2, 3), dtype=np.int64)
    triangles[:, :, 0] = corners[:, :1]
    triangles[:, :, 1] = corners[:, 1:-1]
    triangles[:, :, 2] = corners[:, 2:]
    return triangles.reshape(-1, 3)


# -- PLY ascii --------------------------------------------------------------------------------
def _read_ply_ascii(elements: list, body: bytes, limits: Limits):
    tokens = body.split()
    needed = sum(e.count * len(e.props) for e in elements)
    if needed > len(tokens):
        raise ValueError(
            f"the header claims at least {needed:,} values but the body has {len(tokens):,} "
            "(the file ends early)"
        )
    position, vertices, faces = 0, None, None
    for element in elements:
        if not element.props or not element.count:
            continue
        if all(p.count_kind is None for p in element.props):
            width = len(element.props)
            if element.name == "vertex":
                vertices = _ascii_vertices(element, tokens, position)
            position += width * element.count
            continue
        fixed = _ascii_fixed_faces(element, tokens, position, limits.polygon_corners)
        if fixed is not None:
            table, position = fixed
            faces = _fan_table(table, limits.faces)
        else:
            position, out = _ascii_rows(element, tokens, position, limits)
            vertices, faces = _rows_result(element, out, vertices, faces)
    return _ply_result(vertices, faces)


def _ascii_vertices(element: _Element, tokens: list, position: int) -> np.ndarray:
    width = len(element.props)
    names = [p.name for p in element.props]
    end = position + width * element.count
    vertices = np.empty((element.count, 3))
    for axis, column in zip("xyz", range(3), strict=True):
        values = tokens[position + names.index(axis) : end : width]
        try:
            vertices[:, column] = np.array(values, dtype=float)
        except ValueError:
            bad = next(v for v in values if not _is_float(v))
            raise ValueError(
                f"vertex property {axis!r} must be numbers; got {_shown(bad)!r}"
            ) from None
    return vertices


def _shown(token: bytes) -> str:
    """A token of a file as text for a message, cut to 24 characters."""
    text = token.decode("ascii", "replace")
    return text if len(text) <= 24 else text[:20] + "..."


def _is_float(token: bytes) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _ascii_fixed_faces(element: _Element, tokens: list, position: int, max_corners: int):
    """Fast path: a face element of one index list, every row with the same count k."""
    if element.name != "face" or len(element.props) != 1:
        return None
    k = _index(tokens[position])
    if k is None or not 3 <= k <= max_corners:
        return None
    end = position + (k + 1) * element.count
    if end > len(tokens) or any(t != tokens[position] for t in tokens[position : end : k + 1]):
        return None
    rows = np.array(tokens[position:end]).reshape(element.count, k + 1)[:, 1:]
    if np.char.str_len(rows).max() > _INDEX_DIGITS or not np.all(
        np.char.isdigit(np.char.lstrip(rows, b"-"))
    ):
        return None  # the row by row reader names the bad value
    try:
        return rows.astype(np.int64), end
    except ValueError:  # "--5": the row by row reader names it
        return None


def _bad_ascii_index(items: list, corners: list, row: int, max_vertices: int) -> None:
    at = next(i for i, c in enumerate(corners) if c is None or not 0 <= c < max_vertices)
    if corners[at] is None:
        what = "is not an integer"
    else:
        what = f"is out of range; vertex indices lie in [0, MAX_VERTICES = {max_vertices:,})"
    raise ValueError(f"element 'face' row {row}: vertex index {_shown(items[at])!r} {what}")


def _ascii_rows(element: _Element, tokens: list, position: int, limits: Limits):
    """Rows with lists, one value at a time; the face list's polygons become triangles."""
    key = _face_key(element) if element.name == "face" else None
    out, axes = _rows_out(element)
    triangles = out if key is not None else None
    point = [0.0, 0.0, 0.0]
    for row in range(element.count):
        for prop in element.props:
            if prop.count_kind is None:
                if prop.name in axes:
                    point[axes[prop.name]] = _ascii_float(tokens[position], prop.name)
                position += 1
                continue
            n = _index(tokens[position]) if position < len(tokens) else None
            if n is None or n < 0 or position + 1 + n > len(tokens):
                got = tokens[position][:20] if position < len(tokens) else b"the end of the file"
                raise ValueError(
                    f"element {element.name!r} row {row}: list {prop.name!r} needs an integer "
                    f"length >= 0 followed by that many values; got {_shown(got)!r}"
                )
            if prop is key:
                _polygon_size(n, element.name, row, limits.polygon_corners)
                items = tokens[position + 1 : position + 1 + n]
                corners = [_index(t) for t in items]
                if not all(c is not None and 0 <= c < limits.vertices for c in corners):
                    _bad_ascii_index(items, corners, row, limits.vertices)
                triangles.extend(_fan(corners))
                _check_count(f"element 'face' row {row}", len(triangles) // 3, limits.faces,
                             "MAX_FACES triangles")  # fmt: skip
            position += 1 + n
        if axes:
            out.extend(point)
    return position, out


def _ascii_float(token: bytes, axis: str) -> float:
    try:
        return float(token)
    except ValueError:
        raise ValueError(
            f"vertex property {axis!r} must be numbers; got {_shown(token)!r}"
        ) from None


# -- PLY binary -------------------------------------------------------------------------------
def _read_ply_binary(elements: list, body: bytes, endian: str, limits: Limits):
    position, vertices, faces = 0, None, None
    for element in elements:
        if not element.props or not element.count:
            continue
        table = _binary_fixed_table(element, body, position, endian)
        if table is not None:
            if element.name == "vertex":
                vertices = np.stack([table[a].astype(float) for a in "xyz"], axis=1)
            elif element.name == "face":
                key = _face_key(element)
                corners = table[key.name].astype(np.int64)
                _polygon_size(corners.shape[1], "face", 0, limits.polygon_corners)
                faces = _fan_table(corners, limits.faces)
            position += table.dtype.itemsize * element.count
            continue
        position, out = _binary_rows(element, body, position, endian, limits)
        vertices, faces = _rows_result(element, out, vertices, faces)
    return _ply_result(vertices, faces)


def _binary_fixed_table(element: _Element, body: bytes, position: int, endian: str):
    """The element as one numpy table if every row has the same size (lists as long as in
    the first row), else None."""
    fields, lengths, offset = [], {}, position
    for prop in element.props:
        if prop.count_kind is None:
            fields.append((prop.name, endian + prop.kind))
            offset += prop.min_bytes
            continue
        if offset + prop.min_bytes > len(body):
            raise ValueError(
                f"element {element.name!r}: the file ends early (truncated binary data)"
            )
        (n,) = struct.unpack_from(endian + _STRUCT[prop.count_kind], body, offset)
        if n <= 0:
            return None
        lengths[prop.name] = n
        fields += [(f"{prop.name}#n", endian + prop.count_kind), (prop.name, endian + prop.kind, n)]
        offset += prop.min_bytes + n * prop.item_bytes
    row = offset - position
    if position + row * element.count > len(body):
        if not lengths:
            raise ValueError(
                f"element {element.name!r}: the file ends early (truncated binary data)"
            )
        return None
    table = np.frombuffer(body, dtype=np.dtype(fields), count=element.count, offset=position)
    if any(np.any(table[f"{name}#n"] != n) for name, n in lengths.items()):
        return None
    return table


def _binary_rows(element: _Element, body: bytes, position: int, endian: str, limits: Limits):
    """Rows of varying size, one value at a time; the face list's polygons become triangles."""
    key = _face_key(element) if element.name == "face" else None
    out, axes = _rows_out(element)
    triangles = out if key is not None else None
    point = [0.0, 0.0, 0.0]
    size = len(body)
    layout = [
        (p, p.min_bytes, p.count_kind and endian + _STRUCT[p.count_kind], _STRUCT[p.kind])
        for p in element.props
    ]
    for row in range(element.count):
        for prop, step, count_code, item_code in layout:
            if position + step > size:
                raise ValueError(
                    f"element {element.name!r}: the file ends early at row {row} "
                    "(truncated binary data)"
                )
            if count_code is None:
                if prop.name in axes:
                    (point[axes[prop.name]],) = struct.unpack_from(
                        endian + item_code, body, position
                    )
                position += step
                continue
            (n,) = struct.unpack_from(count_code, body, position)
            position += step
            if n < 0 or position + n * prop.item_bytes > size:
                raise ValueError(
                    f"element {element.name!r}: the file ends early at row {row}: list "
                    f"{prop.name!r} of length {n} does not fit in the {size - position:,} "
                    "bytes left"
                )
            if prop is key:
                _polygon_size(n, element.name, row, limits.polygon_corners)
                triangles.extend(
                    _fan(struct.unpack_from(f"{endian}{n}{item_code}", body, position))
                )
                if len(triangles) > 3 * limits.faces:
                    _check_count(f"element 'face' row {row}", len(triangles) // 3, limits.faces,
                                 "MAX_FACES triangles")  # fmt: skip
            position += n * prop.item_bytes
        if axes:
            out.extend(point)
    return position, out
