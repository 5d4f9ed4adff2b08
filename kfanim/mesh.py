"""Triangle meshes: the originally loaded vertices, and transformed copies for the render model.

The lesson's in-class coding holds "the originally loaded mesh" (vertices and triangles) and, on
every key press, transforms its vertices into the render model. ``Mesh`` is that data structure:
its ``vertices`` are never modified; ``transformed(R, t)`` returns (or writes into ``out``) the
points ``x -> R (s x) + t`` for the renderer.

``load_mesh`` reads Wavefront OBJ, PLY (ascii, binary little and big endian) and STL (ascii and
binary), ``loads_mesh`` the bytes of an uploaded file; ``save_mesh`` writes them.
``default_mesh()`` is the bundled airplane. A loader returns a valid ``Mesh`` or raises a
``ValueError`` naming the file, the line (or element and row) and what is wrong; its time and
memory grow in proportion to the file's size. A file beyond the limits ``MAX_MESH_BYTES``,
``MAX_VERTICES``, ``MAX_FACES`` or ``MAX_POLYGON_CORNERS``, or a header that claims more rows
than its body can hold, is refused before its body is read.

Axes of the bundled airplane (the lesson's yaw-pitch-roll axes): nose along +z (roll axis),
up along +y (yaw axis), wings along x (pitch axis); centred on its bounding box, longest side 1.
"""

from __future__ import annotations

import functools
import os
import struct
import tempfile
from array import array
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ._mesh_limits import Limits, _check_count, _fan, _index
from ._ply import _PLY_TYPES as _PLY_TYPES  # noqa: F401 - re-exported
from ._ply import read_ply
from ._validate import as_float_array, check_finite, check_integer
from .rotations import apply_rigid

__all__ = [
    "Mesh", "load_mesh", "loads_mesh", "save_mesh", "default_mesh", "DEFAULT_MESH_AXES",
    "MAX_COORDINATE", "MAX_MESH_BYTES", "MAX_VERTICES", "MAX_FACES", "MAX_POLYGON_CORNERS",
]  # fmt: skip

_DATA = Path(__file__).parent / "data"
_DEFAULT_MESH_FILE = "airplane.obj"

#: The body axes of the bundled airplane: which world axis each body direction points along.
DEFAULT_MESH_AXES = {"nose": "+z", "up": "+y", "left wing": "+x"}


#: The largest coordinate a mesh may have (and the largest entry of a rotation matrix or scale
#: factor it is moved by): far beyond any model (a kilometre in micrometres is 1e9), and small
#: enough that its bounding box, radius and every moved copy (at most 3 * 1e12 * 1e12 * 1e12
#: plus a translation of at most 1e24) stay finite.
MAX_COORDINATE = 1e12


def _check_magnitude(name: str, array: np.ndarray, limit: float) -> None:
    """Refuse entries beyond ``limit`` in size, naming the first one."""
    big = np.abs(array) > limit
    if big.any():
        index = tuple(int(i) for i in np.argwhere(big)[0]) if array.ndim else ()
        where = f"{name}[{', '.join(map(str, index))}]" if index else name
        raise ValueError(
            f"{where} = {array[index].item()!r} is too large; entries must lie within +-{limit:g}"
        )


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
        _check_magnitude("vertices", points, MAX_COORDINATE)
        triangles = _as_faces(faces, len(points))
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
        _check_magnitude("rotation", matrix, MAX_COORDINATE)
        _check_magnitude("scale", factors, MAX_COORDINATE)
        linear = matrix * np.broadcast_to(factors, (3,))[None, :]
        shift = np.zeros(3)
        if translation is not None:
            shift = as_float_array("translation", translation)
            if shift.shape != (3,):
                raise ValueError(f"translation must have shape (3,); got shape {shift.shape}")
            check_finite("translation", shift)
            _check_magnitude("translation", shift, MAX_COORDINATE**2)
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


def _as_faces(faces: ArrayLike, count: int) -> np.ndarray:
    """Faces as int64 (M, 3): integers (or integral finite floats) in [0, count)."""
    try:
        triangles = np.asarray(faces)
    except (TypeError, ValueError):  # ragged nested lists
        raise ValueError(
            f"faces must be a regular (M, 3) array of vertex indices; got {faces!r:.80}"
        ) from None
    if triangles.size == 0:
        triangles = triangles.reshape(0, 3)
    if triangles.ndim != 2 or triangles.shape[1] != 3:
        raise ValueError(f"faces must have shape (M, 3); got shape {triangles.shape}")
    kind = triangles.dtype.kind
    if kind == "f":
        bad = ~np.isfinite(triangles) | (triangles != np.round(triangles))
        if bad.any():
            row, col = (int(i) for i in np.argwhere(bad)[0])
            raise ValueError(
                f"faces must hold integer vertex indices; got dtype {triangles.dtype} with "
                f"faces[{row}, {col}] = {triangles[row, col].item()!r}"
            )
    elif kind not in "iu":
        raise ValueError(
            f"faces must hold integer vertex indices; got dtype {triangles.dtype}"
            + (" (True/False)" if kind == "b" else "")
        )
    _check_indices(triangles, count, "faces")  # in the given dtype: no wrap-around of int64
    return triangles.astype(np.int64)


def _check_indices(faces: np.ndarray, count: int, what: str, where: str = "") -> None:
    """Every index must lie in [0, count)."""
    if faces.size == 0:
        return
    bad = (faces < 0) | (faces >= count)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{where}{what}[{row}, {col}] = {faces[row, col].item()!r} is out of range; "
            f"vertex indices must lie in [0, {count - 1}] (the mesh has {count} vertices)"
        )


# -- files ------------------------------------------------------------------------------------
#: Limits of the loaders, far above any lesson mesh (the bundled airplane: 77 KB, ~1,000
#: vertices): a file beyond one is refused at once, before its body is parsed.
MAX_MESH_BYTES = 32 * 1024 * 1024
MAX_VERTICES = 2_000_000
MAX_FACES = 4_000_000  # triangles, after polygons are split into fans
MAX_POLYGON_CORNERS = 256
MAX_PLY_HEADER_BYTES = 64 * 1024


@functools.cache
def default_mesh() -> Mesh:
    """The bundled airplane (no download): nose +z, up +y, wings along x, longest side 1.

    Read once and shared: a ``Mesh`` never changes (its arrays are read-only).
    """
    return load_mesh(_DATA / _DEFAULT_MESH_FILE)


def _reader(source: str):
    suffix = Path(source).suffix.lower()
    readers = {".obj": _read_obj, ".ply": _read_ply, ".stl": _read_stl}
    if suffix not in readers:
        raise ValueError(
            f"mesh file '{source}': unknown format {Path(source).suffix!r}; "
            "expected .obj, .ply or .stl"
        )
    return readers[suffix]


def _check_size(source: str, size: int, max_bytes: int) -> None:
    if size > max_bytes:
        raise ValueError(
            f"mesh file '{source}': the file is too large: {size:,} bytes; "
            f"at most max_bytes = {max_bytes:,}"
        )


def load_mesh(path: str | os.PathLike, max_bytes: int = MAX_MESH_BYTES) -> Mesh:
    """Read a triangle mesh from ``.obj``, ``.ply`` or ``.stl`` (chosen by the suffix).

    Polygons with more than three corners are split into a fan of triangles. Any problem (a
    missing or unreadable file, a malformed line, an index out of range, no triangles, a file
    beyond the limits ``max_bytes``, ``MAX_VERTICES``, ``MAX_FACES``, ``MAX_POLYGON_CORNERS``)
    raises a ``ValueError`` that names the file and what is wrong. Time and memory grow in
    proportion to the file's size.
    """
    max_bytes = check_integer("max_bytes", max_bytes, 1)
    file = Path(path)
    reader = _reader(str(file))
    if not file.is_file():
        raise ValueError(f"mesh file '{file}' does not exist (or is not a file)")
    try:
        size = file.stat().st_size
        _check_size(str(file), size, max_bytes)
        with open(file, "rb") as stream:  # read(max_bytes + 1) would allocate max_bytes at once
            data = stream.read(size + 1)
            if len(data) > size:  # the file grew since stat: read on, up to the limit
                data += stream.read(max_bytes + 1 - len(data))
    except OSError as exc:
        raise ValueError(f"mesh file '{file}' cannot be read: {exc.strerror or exc}") from exc
    _check_size(str(file), len(data), max_bytes)
    return _parse(reader, data, str(file), file.stem)


def loads_mesh(data: bytes, source: str, max_bytes: int = MAX_MESH_BYTES) -> Mesh:
    """A mesh from the bytes of a file (an upload); ``source``'s suffix picks the format.

    The same checks and messages as ``load_mesh``, which names ``source`` as the file.
    """
    max_bytes = check_integer("max_bytes", max_bytes, 1)
    reader = _reader(str(source))
    if not isinstance(data, bytes | bytearray | memoryview):
        raise ValueError(f"data must be bytes; got {type(data).__name__}")
    data = bytes(data)
    _check_size(str(source), len(data), max_bytes)
    return _parse(reader, data, str(source), Path(source).stem)


def _parse(reader, data: bytes, source: str, name: str) -> Mesh:
    try:
        vertices, faces = reader(data)
        if len(faces) == 0:
            raise ValueError("it has no triangles")
        return Mesh(vertices, faces, name=name)
    except ValueError as exc:
        raise ValueError(f"mesh file '{source}': {exc}") from None


def _text_lines(data: bytes) -> list[str]:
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


def _read_obj(data: bytes):
    vertices = array("d")
    faces = array("q")
    for line_no, line in enumerate(_text_lines(data), start=1):
        parts = line.split("#", 1)[0].split(None, MAX_POLYGON_CORNERS + 1)  # at most a face
        if not parts:
            continue
        if parts[0] == "v":
            if len(parts) not in (4, 5):
                raise ValueError(f"line {line_no}: a vertex needs 3 coordinates; got {line[:80]!r}")
            _check_count(f"line {line_no}", len(vertices) // 3 + 1, MAX_VERTICES, "MAX_VERTICES")
            vertices.extend(_floats(parts[1:4], line_no, "vertex coordinates"))
        elif parts[0] == "f":
            if len(parts) < 4:
                raise ValueError(f"line {line_no}: a face needs at least 3 corners; got {line!r}")
            if len(parts) > MAX_POLYGON_CORNERS + 1:  # split stopped: the rest is one part
                raise ValueError(
                    f"line {line_no}: a face of more than MAX_POLYGON_CORNERS = "
                    f"{MAX_POLYGON_CORNERS} corners; this loader stops there"
                )
            faces.extend(_fan(_obj_corners(parts[1:], len(vertices) // 3, line_no)))
            _check_count(f"line {line_no}", len(faces) // 3, MAX_FACES, "MAX_FACES triangles")
    if not vertices:
        raise ValueError("it has no vertices ('v x y z' lines)")
    return np.frombuffer(vertices).reshape(-1, 3), np.frombuffer(faces, np.int64).reshape(-1, 3)


def _obj_corners(items: list[str], count: int, line_no: int) -> list[int]:
    """0-based vertex indices of an OBJ face: 1-based, or negative = relative to the end."""
    corners = []
    for item in items:
        index = _index(item.split("/", 1)[0])
        if index is None:
            raise ValueError(f"line {line_no}: face corner {item[:40]!r} is not a vertex index")
        resolved = index - 1 if index > 0 else count + index
        if index == 0 or not 0 <= resolved < count:
            shown = item.split("/", 1)[0]
            shown = shown if len(shown) <= 24 else shown[:20] + "..."
            raise ValueError(
                f"line {line_no}: face index {shown} is out of range; "
                f"{count} vertices are defined before this line (indices 1..{count})"
            )
        corners.append(resolved)
    return corners


# -- PLY: the reader is kfanim._ply -----------------------------------------------------------
def _read_ply(data: bytes):
    """PLY within this module's limits, as they are at the time of the call."""
    limits = Limits(MAX_VERTICES, MAX_FACES, MAX_POLYGON_CORNERS, MAX_PLY_HEADER_BYTES)
    return read_ply(data, limits)


# -- STL --------------------------------------------------------------------------------------
_STL_RECORD = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])


def _read_stl(data: bytes):
    """Binary if the size is 84 + 50 * (the header's triangle count); else ascii ('solid')."""
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:
            corners = np.frombuffer(data, _STL_RECORD, count, 84)["corners"].reshape(-1, 3)
            return _merge_corners(corners.astype(float))
    if data.lstrip()[:5].lower() == b"solid":
        return _read_stl_ascii(data)
    if len(data) < 84:
        raise ValueError(
            f"not an STL file: {len(data)} bytes is shorter than a binary STL header (84 bytes) "
            "and an ascii STL must start with 'solid'"
        )
    raise ValueError(
        "not an STL file: binary STL needs 84 + 50 * (triangle count) bytes "
        f"and this file has {len(data)}; its header claims {count:,} triangles "
        f"({84 + 50 * count:,} bytes); ascii STL must start with 'solid'"
    )


def _read_stl_ascii(data: bytes):
    corners = array("d")
    for line_no, line in enumerate(_text_lines(data), start=1):
        parts = line.split()
        if parts and parts[0] == "vertex":
            if len(parts) != 4:
                raise ValueError(f"line {line_no}: a vertex needs 3 coordinates; got {line[:80]!r}")
            corners.extend(_floats(parts[1:], line_no, "vertex coordinates"))
    count = len(corners) // 3
    if count % 3:
        raise ValueError(f"{count} vertex lines is not a whole number of triangles")
    if not corners:
        raise ValueError("it has no 'vertex x y z' lines")
    return _merge_corners(np.frombuffer(corners).reshape(-1, 3))


def _merge_corners(corners: np.ndarray):
    """STL stores three corners per triangle; share the equal ones as one vertex."""
    bad = ~np.isfinite(corners)
    if bad.any():
        corner, axis = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"triangle {corner // 3} corner {corner % 3}: coordinate {'xyz'[axis]} = "
            f"{float(corners[corner, axis])!r} must be finite"
        )
    order = np.lexsort(corners.T[::-1])  # rows sorted by x, then y, then z
    ordered = corners[order]
    new = np.ones(len(ordered), dtype=bool)
    new[1:] = np.any(ordered[1:] != ordered[:-1], axis=1)
    inverse = np.empty(len(ordered), dtype=np.int64)
    inverse[order] = np.cumsum(new) - 1
    return ordered[new], inverse.reshape(-1, 3)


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
