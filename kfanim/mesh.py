"""Triangle meshes: the originally loaded vertices, and transformed copies for the render model.

The lesson's in-class coding holds "the originally loaded mesh" (vertices and triangles) and, on
every key press, transforms its vertices into the render model. ``Mesh`` is that data structure:
its ``vertices`` are never modified; ``transformed(R, t)`` returns (or writes into ``out``) the
points ``x -> R (s x) + t`` for the renderer.

``load_mesh`` reads Wavefront OBJ, PLY (ascii, binary little and big endian) and STL (ascii and
binary); ``save_mesh`` writes them. ``default_mesh()`` is the bundled airplane.

Axes of the bundled airplane (the lesson's yaw-pitch-roll axes): nose along +z (roll axis),
up along +y (yaw axis), wings along x (pitch axis); centred on its bounding box, longest side 1.
"""

from __future__ import annotations

import functools
import os
import re
import struct
import tempfile
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ._validate import as_float_array, check_finite
from .rotations import apply_rigid

__all__ = ["Mesh", "load_mesh", "save_mesh", "default_mesh", "DEFAULT_MESH_AXES"]

_DATA = Path(__file__).parent / "data"
_DEFAULT_MESH_FILE = "airplane.obj"

#: The body axes of the bundled airplane: which world axis each body direction points along.
DEFAULT_MESH_AXES = {"nose": "+z", "up": "+y", "left wing": "+x"}


class Mesh:
    """A triangle mesh: vertices (N, 3) float and faces (M, 3) int indices into the vertices.

    Both arrays are copied and made read-only: the originally loaded mesh is never modified.
    ``transformed`` makes the moved copy the renderer shows.
    """

    def __init__(self, vertices: ArrayLike, faces: ArrayLike, name: str = "mesh") -> None:
        points = as_float_array("vertices", vertices)
        if points.ndim != 2 or points.shape[1] != 3 or points.shape[0] == 0:
            raise ValueError(
                f"vertices must have shape (N, 3) with N >= 1; got shape {points.shape}"
            )
        check_finite("vertices", points)
        triangles = np.asarray(faces)
        if triangles.size == 0:
            triangles = triangles.reshape(0, 3)
        if triangles.ndim != 2 or triangles.shape[1] != 3:
            raise ValueError(f"faces must have shape (M, 3); got shape {triangles.shape}")
        if triangles.dtype.kind not in "iu":
            if triangles.dtype.kind != "f" or not np.all(triangles == np.round(triangles)):
                raise ValueError(
                    f"faces must hold integer vertex indices; got dtype {triangles.dtype}"
                )
        triangles = triangles.astype(np.int64)
        _check_indices(triangles, len(points), "faces")
        self._vertices = np.array(points, dtype=float, order="C")
        self._faces = np.array(triangles, order="C")
        self._vertices.flags.writeable = False
        self._faces.flags.writeable = False
        self.name = str(name)

    # -- the data ------------------------------------------------------------------------
    @property
    def vertices(self) -> np.ndarray:
        """The originally loaded vertices, shape (N, 3), read-only."""
        return self._vertices

    @property
    def faces(self) -> np.ndarray:
        """The triangles, shape (M, 3): indices into ``vertices``, read-only."""
        return self._faces

    @property
    def n_vertices(self) -> int:
        return len(self._vertices)

    @property
    def n_faces(self) -> int:
        return len(self._faces)

    @property
    def bounds(self) -> np.ndarray:
        """Axis-aligned bounding box as a (2, 3) array: row 0 the minimum, row 1 the maximum."""
        return np.stack([self._vertices.min(axis=0), self._vertices.max(axis=0)])

    @property
    def center(self) -> np.ndarray:
        """Centre of the bounding box, shape (3,)."""
        low, high = self.bounds
        return (low + high) / 2.0

    @property
    def radius(self) -> float:
        """Largest distance of a vertex from ``center`` (the bounding sphere's radius)."""
        return float(np.sqrt(((self._vertices - self.center) ** 2).sum(axis=1).max()))

    # -- the render model ----------------------------------------------------------------
    def transformed(
        self,
        rotation: ArrayLike | None = None,
        translation: ArrayLike | None = None,
        scale: ArrayLike = 1.0,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """The vertices moved by ``x -> R (s * x) + t``, shape (N, 3); the mesh is unchanged.

        ``rotation`` is any 3x3 matrix (default the identity; a matrix that is not a rotation,
        such as a lerped one, shears the copy as the lesson shows), ``translation`` a 3-vector,
        ``scale`` a number or a 3-vector of per-axis factors applied in the object's own frame.
        ``out`` (float64, shape (N, 3), C-contiguous) receives the result without allocating.
        """
        matrix = np.eye(3) if rotation is None else as_float_array("rotation", rotation)
        if matrix.shape != (3, 3):
            raise ValueError(f"rotation must have shape (3, 3); got shape {matrix.shape}")
        check_finite("rotation", matrix)
        factors = as_float_array("scale", scale)
        if factors.shape not in ((), (1,), (3,)):
            raise ValueError(f"scale must be a number or a 3-vector; got shape {factors.shape}")
        check_finite("scale", factors)
        linear = matrix * np.broadcast_to(factors, (3,))[None, :]
        shift = np.zeros(3)
        if translation is not None:
            shift = as_float_array("translation", translation)
            if shift.shape != (3,):
                raise ValueError(f"translation must have shape (3,); got shape {shift.shape}")
            check_finite("translation", shift)
        if out is None:
            out = np.empty_like(self._vertices)
        elif (
            out.shape != self._vertices.shape
            or out.dtype != np.float64
            or not out.flags.c_contiguous
        ):
            raise ValueError(
                f"out must be a C-contiguous float64 array of shape {self._vertices.shape}; "
                f"got {out.dtype} of shape {out.shape}"
            )
        return apply_rigid(linear, shift, self._vertices, out=out)  # blocked, cache-friendly

    def normalized(self, size: float = 1.0) -> Mesh:
        """A new mesh centred on its bounding box with its longest side ``size``."""
        extent = float(np.ptp(self._vertices, axis=0).max())
        if extent == 0.0:
            raise ValueError("cannot normalize a mesh whose vertices all coincide")
        return Mesh((self._vertices - self.center) * (size / extent), self._faces, self.name)

    def __repr__(self) -> str:
        return f"Mesh({self.name!r}: {self.n_vertices} vertices, {self.n_faces} triangles)"


def _check_indices(faces: np.ndarray, count: int, what: str, where: str = "") -> None:
    """Every index must lie in [0, count)."""
    if faces.size == 0:
        return
    bad = (faces < 0) | (faces >= count)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{where}{what}[{row}, {col}] = {int(faces[row, col])} is out of range; "
            f"vertex indices must lie in [0, {count - 1}] (the mesh has {count} vertices)"
        )


# -- files ------------------------------------------------------------------------------------
@functools.cache
def default_mesh() -> Mesh:
    """The bundled airplane (no download): nose +z, up +y, wings along x, longest side 1.

    Read once and shared: a ``Mesh`` never changes (its arrays are read-only).
    """
    return load_mesh(_DATA / _DEFAULT_MESH_FILE)


def load_mesh(path: str | os.PathLike) -> Mesh:
    """Read a triangle mesh from ``.obj``, ``.ply`` or ``.stl`` (chosen by the suffix).

    Polygons with more than three corners are split into a fan of triangles. Any problem (a
    missing or unreadable file, a malformed line, an index out of range, no triangles) raises a
    ``ValueError`` that names the file and what is wrong.
    """
    file = Path(path)
    suffix = file.suffix.lower()
    readers = {".obj": _read_obj, ".ply": _read_ply, ".stl": _read_stl}
    if suffix not in readers:
        raise ValueError(
            f"mesh file '{file}': unknown format {file.suffix!r}; expected .obj, .ply or .stl"
        )
    if not file.is_file():
        raise ValueError(f"mesh file '{file}' does not exist (or is not a file)")
    try:
        data = file.read_bytes()
    except OSError as exc:
        raise ValueError(f"mesh file '{file}' cannot be read: {exc.strerror or exc}") from exc
    try:
        vertices, faces = readers[suffix](data)
        if len(faces) == 0:
            raise ValueError("it has no triangles")
        return Mesh(vertices, faces, name=file.stem)
    except ValueError as exc:
        raise ValueError(f"mesh file '{file}': {exc}") from None


def _text_lines(data: bytes):
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"not a text file (byte {exc.start} is not UTF-8)") from None
    return text.splitlines()


def _floats(parts: list[str], line_no: int, what: str) -> list[float]:
    try:
        return [float(p) for p in parts]
    except ValueError:
        got = " ".join(parts)
        raise ValueError(f"line {line_no}: {what} must be numbers; got {got!r}") from None


def _fan(corners: list[int]) -> list[list[int]]:
    """Triangles of a convex polygon: (c0, c1, c2), (c0, c2, c3), ..."""
    return [[corners[0], corners[i], corners[i + 1]] for i in range(1, len(corners) - 1)]


def _read_obj(data: bytes):
    vertices: list[list[float]] = []
    faces: list[list[int]] = []
    for line_no, line in enumerate(_text_lines(data), start=1):
        parts = line.split("#", 1)[0].split()
        if not parts:
            continue
        if parts[0] == "v":
            if len(parts) not in (4, 5):
                raise ValueError(f"line {line_no}: a vertex needs 3 coordinates; got {line!r}")
            vertices.append(_floats(parts[1:4], line_no, "vertex coordinates"))
        elif parts[0] == "f":
            if len(parts) < 4:
                raise ValueError(f"line {line_no}: a face needs at least 3 corners; got {line!r}")
            corners = []
            for item in parts[1:]:
                head = item.split("/", 1)[0]
                try:
                    index = int(head)
                except ValueError:
                    raise ValueError(
                        f"line {line_no}: face corner {item!r} is not a vertex index"
                    ) from None
                count = len(vertices)
                resolved = index - 1 if index > 0 else count + index  # OBJ: 1-based, or relative
                if index == 0 or not 0 <= resolved < count:
                    raise ValueError(
                        f"line {line_no}: face index {index} is out of range; "
                        f"{count} vertices are defined before this line (indices 1..{count})"
                    )
                corners.append(resolved)
            if len(corners) == 3:
                faces.append(corners)
            else:
                faces.extend(_fan(corners))
    if not vertices:
        raise ValueError("it has no vertices ('v x y z' lines)")
    return np.array(vertices), np.array(faces, dtype=np.int64).reshape(-1, 3)


# -- PLY --------------------------------------------------------------------------------------
_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip


def _ply_type(name: str) -> str:
    if name not in _PLY_TYPES:
        raise ValueError(f"header: unknown property type {name!r}")
    return _PLY_TYPES[name]


def _read_ply_header(data: bytes):
    end = re.search(rb"end_header\r?\n", data)
    if not data.startswith(b"ply") or end is None:
        raise ValueError("not a PLY file (it must start with 'ply' and have an 'end_header' line)")
    header = data[: end.start()].decode("ascii", errors="replace").splitlines()
    fmt, elements = None, []
    for line in header[1:]:
        parts = line.split()
        if not parts or parts[0] in ("comment", "obj_info"):
            continue
        if parts[0] == "format":
            fmt = parts[1] if len(parts) > 1 else ""
        elif parts[0] == "element" and len(parts) == 3 and parts[2].isdigit():
            elements.append((parts[1], int(parts[2]), []))
        elif parts[0] == "property" and elements:
            if parts[1] == "list" and len(parts) == 5:
                prop = (parts[4], (_ply_type(parts[2]), _ply_type(parts[3])))
            elif len(parts) == 3:
                prop = (parts[2], _ply_type(parts[1]))
            else:
                raise ValueError(f"header: malformed property line {line!r}")
            elements[-1][2].append(prop)
        else:
            raise ValueError(f"header: unexpected line {line!r}")
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ValueError(
            f"header: format {fmt!r} is not one of 'ascii', 'binary_little_endian', "
            "'binary_big_endian'"
        )
    return fmt, elements, data[end.end() :]


def _ply_result(columns: dict, faces: list):
    for axis in "xyz":
        if axis not in columns:
            raise ValueError(f"the vertex element has no property {axis!r}")
    vertices = np.stack([np.asarray(columns[a], dtype=float) for a in "xyz"], axis=1)
    return vertices, (np.concatenate(faces) if faces else np.empty((0, 3), dtype=np.int64))


def _faces_from_lists(lists) -> np.ndarray:
    triangles = [tri for corners in lists for tri in _fan([int(c) for c in corners])]
    return np.array(triangles, dtype=np.int64).reshape(-1, 3)


def _read_ply(data: bytes):
    fmt, elements, body = _read_ply_header(data)
    if fmt == "ascii":
        return _read_ply_ascii(elements, body)
    return _read_ply_binary(elements, body, "<" if fmt == "binary_little_endian" else ">")


def _read_ply_ascii(elements, body: bytes):
    tokens = body.decode("ascii", errors="replace").split()
    position, columns, faces = 0, {}, []
    for name, count, props in elements:
        rows = []
        for row in range(count):
            values = []
            for _, kind in props:
                try:
                    if isinstance(kind, tuple):
                        n = int(tokens[position])
                        items = tokens[position + 1 : position + 1 + n]
                        if len(items) != n:
                            raise IndexError
                        values.append(items)
                        position += 1 + n
                    else:
                        values.append(tokens[position])
                        position += 1
                except (IndexError, ValueError):
                    raise ValueError(
                        f"element {name!r} row {row}: the file ends early or a list count is "
                        "not an integer"
                    ) from None
            rows.append(values)
        if position > len(tokens):
            raise ValueError(f"element {name!r}: the file ends early")
        _collect_ply_element(name, props, rows, columns, faces)
    return _ply_result(columns, faces)


def _collect_ply_element(name, props, rows, columns, faces) -> None:
    """Keep the vertex coordinates and the face index lists of one parsed element."""
    names = [p[0] for p in props]
    if name == "vertex":
        for axis in "xyz":
            if axis in names:
                i = names.index(axis)
                try:
                    columns[axis] = [float(r[i]) for r in rows]
                except ValueError:
                    raise ValueError(f"vertex property {axis!r} must be numbers") from None
    elif name == "face":
        key = next((n for n in ("vertex_indices", "vertex_index") if n in names), None)
        if key is None:
            raise ValueError("the face element has no 'vertex_indices' list")
        i = names.index(key)
        try:
            faces.append(_faces_from_lists(r[i] for r in rows))
        except ValueError:
            raise ValueError("face vertex indices must be integers") from None


def _read_ply_binary(elements, body: bytes, endian: str):
    position, columns, faces = 0, {}, []
    for name, count, props in elements:
        has_list = any(isinstance(kind, tuple) for _, kind in props)
        if not has_list:
            dtype = np.dtype([(p, endian + kind) for p, kind in props])
            size = dtype.itemsize * count
            if position + size > len(body):
                raise ValueError(f"element {name!r}: the file ends early (truncated binary data)")
            table = np.frombuffer(body, dtype=dtype, count=count, offset=position)
            position += size
            if name == "vertex":
                for axis in "xyz":
                    if axis in table.dtype.names:
                        columns[axis] = table[axis].astype(float)
            continue
        triangles = _ply_binary_triangles(props, count, body, position, endian)
        if name == "face" and triangles is not None:
            table, position = triangles
            key = "vertex_indices" if "vertex_indices" in table.dtype.names else "vertex_index"
            faces.append(table[key].astype(np.int64))
            continue
        rows, position = _read_ply_binary_rows(name, count, props, body, position, endian)
        _collect_ply_element(name, props, rows, columns, faces)
    return _ply_result(columns, faces)


def _ply_binary_triangles(props, count, body, position, endian):
    """Fast path: every list has exactly 3 items, so each row has a fixed size."""
    names = [p for p, _ in props]
    if not {"vertex_indices", "vertex_index"} & set(names):
        return None
    fields = []
    for prop_name, kind in props:
        if isinstance(kind, tuple):
            fields += [(f"{prop_name}#n", endian + kind[0]), (prop_name, endian + kind[1], 3)]
        else:
            fields.append((prop_name, endian + kind))
    dtype = np.dtype(fields)
    if position + dtype.itemsize * count > len(body):
        return None
    table = np.frombuffer(body, dtype=dtype, count=count, offset=position)
    lists = [f"{p}#n" for p, kind in props if isinstance(kind, tuple)]
    if not all(np.all(table[n] == 3) for n in lists):
        return None
    return table, position + dtype.itemsize * count


def _read_ply_binary_rows(name, count, props, body, position, endian):
    """Rows of an element with list properties, read one value at a time."""
    rows = []
    try:
        for _ in range(count):
            values = []
            for _, kind in props:
                if isinstance(kind, tuple):
                    count_type, item_type = (np.dtype(endian + k) for k in kind)
                    n = int(np.frombuffer(body, count_type, 1, position)[0])
                    position += count_type.itemsize
                    values.append(np.frombuffer(body, item_type, n, position))
                    position += item_type.itemsize * n
                else:
                    item = np.dtype(endian + kind)
                    values.append(np.frombuffer(body, item, 1, position)[0])
                    position += item.itemsize
            rows.append(values)
    except ValueError:
        raise ValueError(f"element {name!r}: the file ends early (truncated binary data)") from None
    return rows, position


# -- STL --------------------------------------------------------------------------------------
def _read_stl(data: bytes):
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:
            record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
            corners = np.frombuffer(data, record, count, 84)["corners"].reshape(-1, 3)
            return _merge_corners(corners.astype(float))
    if data.lstrip().lower().startswith(b"solid"):
        return _read_stl_ascii(data)
    raise ValueError(
        "not an STL file: binary STL needs 84 + 50 * (triangle count) bytes "
        f"and this file has {len(data)}; ascii STL must start with 'solid'"
    )


def _read_stl_ascii(data: bytes):
    corners = []
    for line_no, line in enumerate(_text_lines(data), start=1):
        parts = line.split()
        if parts and parts[0] == "vertex":
            if len(parts) != 4:
                raise ValueError(f"line {line_no}: a vertex needs 3 coordinates; got {line!r}")
            corners.append(_floats(parts[1:], line_no, "vertex coordinates"))
    if len(corners) % 3:
        raise ValueError(f"{len(corners)} vertex lines is not a whole number of triangles")
    if not corners:
        raise ValueError("it has no 'vertex x y z' lines")
    return _merge_corners(np.array(corners))


def _merge_corners(corners: np.ndarray):
    """STL stores three corners per triangle; share the equal ones as one vertex."""
    vertices, inverse = np.unique(corners, axis=0, return_inverse=True)
    return vertices, inverse.reshape(-1, 3)


# -- writing ----------------------------------------------------------------------------------
def save_mesh(mesh: Mesh, path: str | os.PathLike, binary: bool = False) -> None:
    """Write ``mesh`` to ``.obj``, ``.ply`` or ``.stl`` (binary PLY/STL with ``binary=True``).

    Written atomically: a temporary file in the same folder, then renamed over ``path``.
    """
    file = Path(path)
    suffix = file.suffix.lower()
    writers = {".obj": _obj_bytes, ".ply": _ply_bytes, ".stl": _stl_bytes}
    if suffix not in writers:
        raise ValueError(f"path {str(file)!r}: unknown format; expected .obj, .ply or .stl")
    payload = writers[suffix](mesh, binary)
    handle, temp = tempfile.mkstemp(dir=file.parent, prefix=f".{file.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(payload)
        os.replace(temp, file)
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise


def _obj_bytes(mesh: Mesh, binary: bool) -> bytes:
    lines = [f"# {mesh.name}: {mesh.n_vertices} vertices, {mesh.n_faces} triangles"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in mesh.vertices.tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in mesh.faces.tolist()]
    return ("\n".join(lines) + "\n").encode("ascii")


def _ply_bytes(mesh: Mesh, binary: bool) -> bytes:
    fmt = "binary_little_endian" if binary else "ascii"
    header = (
        f"ply\nformat {fmt} 1.0\nelement vertex {mesh.n_vertices}\n"
        "property double x\nproperty double y\nproperty double z\n"
        f"element face {mesh.n_faces}\nproperty list uchar int vertex_indices\nend_header\n"
    ).encode("ascii")
    if not binary:
        rows = [f"{x!r} {y!r} {z!r}" for x, y, z in mesh.vertices.tolist()]
        rows += [f"3 {a} {b} {c}" for a, b, c in mesh.faces.tolist()]
        return header + ("\n".join(rows) + "\n").encode("ascii")
    face_rows = np.empty(mesh.n_faces, dtype=[("n", "u1"), ("corners", "<i4", 3)])
    face_rows["n"] = 3
    face_rows["corners"] = mesh.faces
    return header + mesh.vertices.astype("<f8").tobytes() + face_rows.tobytes()


def _stl_bytes(mesh: Mesh, binary: bool) -> bytes:
    corners = mesh.vertices[mesh.faces]  # (M, 3, 3)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, lengths, out=np.zeros_like(normals), where=lengths > 0)
    if binary:
        layout = np.dtype([("n", "<f4", 3), ("c", "<f4", (3, 3)), ("a", "<u2")])
        record = np.zeros(mesh.n_faces, layout)
        record["n"], record["c"] = normals, corners
        header = f"kfanim {mesh.name}".encode("ascii", "replace")[:80].ljust(80, b" ")
        return header + struct.pack("<I", mesh.n_faces) + record.tobytes()
    out = [f"solid {mesh.name}"]
    for normal, tri in zip(normals.tolist(), corners.tolist(), strict=True):
        out.append(f"  facet normal {normal[0]!r} {normal[1]!r} {normal[2]!r}\n    outer loop")
        out += [f"      vertex {x!r} {y!r} {z!r}" for x, y, z in tri]
        out.append("    endloop\n  endfacet")
    out.append(f"endsolid {mesh.name}")
    return ("\n".join(out) + "\n").encode("ascii")
