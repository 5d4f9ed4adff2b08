"""kfanim.mesh: the originally loaded mesh, its transformed copy, and the file formats.

Oracles: scipy.spatial.transform.Rotation for the transform, pyvista's own writers and readers
for the files (an independent implementation of OBJ, PLY and STL).
"""

from __future__ import annotations

import struct

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import kfanim as kf
from kfanim.mesh import DEFAULT_MESH_AXES, Mesh, default_mesh, load_mesh, save_mesh

SQUARE = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TWO_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]])


@pytest.fixture(scope="module")
def tetrahedron() -> Mesh:
    vertices = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return Mesh(vertices, faces, name="tetra")


# -- the data structure -----------------------------------------------------------------------
def test_mesh_copies_and_freezes_the_original_vertices():
    source = SQUARE.copy()
    mesh = Mesh(source, TWO_TRIANGLES)
    source[0] = 99.0
    assert np.array_equal(mesh.vertices, SQUARE)
    with pytest.raises(ValueError, match="read-only"):
        mesh.vertices[0, 0] = 5.0
    with pytest.raises(ValueError, match="read-only"):
        mesh.faces[0, 0] = 1
    assert mesh.faces.dtype == np.int64
    assert (mesh.n_vertices, mesh.n_faces) == (4, 2)


def test_bounds_center_and_radius_follow_their_definitions(tetrahedron):
    assert np.array_equal(tetrahedron.bounds, [[0, 0, 0], [1, 2, 3]])
    assert np.allclose(tetrahedron.center, [0.5, 1.0, 1.5])
    distances = np.linalg.norm(tetrahedron.vertices - [0.5, 1.0, 1.5], axis=1)
    assert tetrahedron.radius == pytest.approx(distances.max())


@pytest.mark.parametrize(
    ("vertices", "faces", "message"),
    [
        (np.zeros((4, 2)), TWO_TRIANGLES, r"vertices must have shape \(N, 3\)"),
        (np.zeros((0, 3)), np.zeros((0, 3), int), r"vertices must have shape \(N, 3\) with N >= 1"),
        (np.where(SQUARE == 1.0, np.nan, SQUARE), TWO_TRIANGLES, r"vertices must be finite"),
        (SQUARE, np.array([[0, 1, 2, 3]]), r"faces must have shape \(M, 3\)"),
        (SQUARE, np.array([[0, 1, 4]]), r"faces\[0, 2\] = 4 is out of range; vertex indices "
                                        r"must lie in \[0, 3\]"),
        (SQUARE, np.array([[0, -1, 2]]), r"faces\[0, 1\] = -1 is out of range"),
        (SQUARE, np.array([[0.0, 1.5, 2.0]]), r"faces must hold integer vertex indices"),
    ],
)  # fmt: skip
def test_bad_meshes_are_refused_with_a_message(vertices, faces, message):
    with pytest.raises(ValueError, match=message):
        Mesh(vertices, faces)


def test_integral_float_faces_are_accepted():
    assert Mesh(SQUARE, TWO_TRIANGLES.astype(float)).faces.dtype == np.int64


# -- the transformed copy (the render model) --------------------------------------------------
rotation_vectors = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)
translations = st.lists(st.floats(-5.0, 5.0), min_size=3, max_size=3)


@given(rotation_vectors, translations, st.floats(0.1, 3.0))
def test_transformed_equals_scipy_rotation_then_translation(rotvec, shift, scale):
    mesh = default_mesh()
    rotation = Rotation.from_rotvec(rotvec)
    expected = rotation.apply(scale * mesh.vertices) + shift
    result = mesh.transformed(rotation.as_matrix(), shift, scale=scale)
    assert np.allclose(result, expected, atol=1e-12)


def test_transformed_writes_into_out_and_never_changes_the_mesh(tetrahedron):
    before = tetrahedron.vertices.copy()
    out = np.empty_like(before)
    matrix = kf.rot_z(0.3)
    result = tetrahedron.transformed(matrix, (1.0, 2.0, 3.0), out=out)
    assert result is out
    assert np.allclose(out, before @ matrix.T + [1.0, 2.0, 3.0])
    assert np.array_equal(tetrahedron.vertices, before)


def test_transformed_takes_any_matrix_and_per_axis_scale(tetrahedron):
    sheared = 0.5 * (np.eye(3) + np.array([[0, 1, 0], [0, 0, 1], [1, 0, 0]]))
    expected = (tetrahedron.vertices * [1.0, 2.0, 3.0]) @ sheared.T
    assert np.allclose(tetrahedron.transformed(sheared, scale=(1.0, 2.0, 3.0)), expected)
    assert np.array_equal(tetrahedron.transformed(), tetrahedron.vertices)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"rotation": np.eye(2)}, r"rotation must have shape \(3, 3\); got shape \(2, 2\)"),
        ({"rotation": np.full((3, 3), np.inf)}, r"rotation must be finite"),
        ({"translation": (1.0, 2.0)}, r"translation must have shape \(3,\)"),
        ({"scale": (1.0, 2.0)}, r"scale must be a number or a 3-vector"),
        ({"out": np.empty((4, 3), dtype=np.float32)}, r"out must be a C-contiguous float64 array"),
    ],
)
def test_transformed_refuses_bad_arguments(tetrahedron, arguments, message):
    with pytest.raises(ValueError, match=message):
        tetrahedron.transformed(**arguments)


def test_normalized_centres_and_scales_to_the_longest_side(tetrahedron):
    unit = tetrahedron.normalized()
    assert np.allclose(unit.center, 0.0)
    assert np.ptp(unit.vertices, axis=0).max() == pytest.approx(1.0)
    with pytest.raises(ValueError, match="all coincide"):
        Mesh(np.zeros((3, 3)), [[0, 1, 2]]).normalized()


# -- the bundled airplane ---------------------------------------------------------------------
def test_default_mesh_is_small_unit_sized_and_centred():
    mesh = default_mesh()
    assert mesh.n_vertices > 500 and mesh.n_faces > 1000
    assert np.allclose(mesh.center, 0.0, atol=1e-5)
    assert np.ptp(mesh.vertices, axis=0).max() == pytest.approx(1.0, abs=1e-5)
    path = kf.mesh._DATA / kf.mesh._DEFAULT_MESH_FILE
    assert path.stat().st_size < 300_000


def test_default_mesh_axes_are_nose_z_up_y_wings_x():
    """The lesson's axes: roll about the nose (z), yaw about up (y), pitch about the wings (x)."""
    mesh = default_mesh()
    vertices = mesh.vertices
    nose = vertices[np.argmax(vertices[:, 2])]
    assert abs(nose[0]) < 0.02 and abs(nose[1]) < 0.1  # the nose is on the z axis
    fin_top = vertices[np.argmax(vertices[:, 1])]
    assert fin_top[2] < -0.3  # the highest point (the tail fin) is at the back
    width, height, length = np.ptp(vertices, axis=0)
    assert width > length > height  # wings along x are the longest side, the plane is flat in y
    assert DEFAULT_MESH_AXES == {"nose": "+z", "up": "+y", "left wing": "+x"}


# -- files: reading ---------------------------------------------------------------------------
def write(tmp_path, name: str, content) -> str:
    path = tmp_path / name
    if isinstance(content, str):
        path.write_text(content)
    else:
        path.write_bytes(content)
    return path


def test_obj_with_quads_negative_indices_and_extras(tmp_path):
    text = (
        "# a unit square and one more triangle\nmtllib x.mtl\no square\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
        "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
        "v 0 0 1\nf -1 -5//1 -4\n"
    )
    mesh = load_mesh(write(tmp_path, "square.obj", text))
    assert mesh.name == "square"
    assert np.array_equal(mesh.vertices[:4], SQUARE)
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 2, 3], [4, 0, 1]]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("v 0 0\nf 1 1 1\n", r"line 1: a vertex needs 3 coordinates"),
        ("v 0 a 0\n", r"line 1: vertex coordinates must be numbers; got '0 a 0'"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", r"line 4: face index 4 is out of range; 3 "
                                                  r"vertices are defined before this line"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", r"line 4: face index 0 is out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", r"line 4: a face needs at least 3 corners"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", r"line 4: face corner 'x' is not a vertex index"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", r"it has no triangles"),
        ("# nothing\n", r"it has no vertices"),
    ],
)  # fmt: skip
def test_bad_obj_files_name_the_file_the_line_and_the_problem(tmp_path, text, message):
    path = write(tmp_path, "bad.obj", text)
    with pytest.raises(ValueError, match=rf"mesh file '.*bad\.obj': {message}"):
        load_mesh(path)


def test_missing_unknown_and_binary_garbage_files(tmp_path):
    with pytest.raises(ValueError, match=r"mesh file '.*nowhere\.obj' does not exist"):
        load_mesh(tmp_path / "nowhere.obj")
    with pytest.raises(ValueError, match=r"unknown format '\.off'; expected \.obj, \.ply or \.stl"):
        load_mesh(write(tmp_path, "x.off", "OFF\n"))
    with pytest.raises(ValueError, match=r"not a text file \(byte 0 is not UTF-8\)"):
        load_mesh(write(tmp_path, "x.obj", b"\xff\xfe\x00v"))
    (tmp_path / "folder.obj").mkdir()
    with pytest.raises(ValueError, match=r"does not exist \(or is not a file\)"):
        load_mesh(tmp_path / "folder.obj")


PLY_HEADER = (
    "ply\nformat {fmt} 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nproperty uchar red\nelement face 2\n"
    "property list uchar int vertex_indices\nend_header\n"
)


def test_ply_ascii_with_an_extra_property(tmp_path):
    body = "0 0 0 255\n1 0 0 0\n1 1 0 7\n0 1 0 1\n3 0 1 2\n4 0 1 2 3\n"
    mesh = load_mesh(write(tmp_path, "a.ply", PLY_HEADER.format(fmt="ascii") + body))
    assert np.array_equal(mesh.vertices, SQUARE)
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 1, 2], [0, 2, 3]]


@pytest.mark.parametrize(("fmt", "endian"), [("binary_little_endian", "<"),
                                             ("binary_big_endian", ">")])  # fmt: skip
def test_ply_binary_both_endians_and_mixed_polygons(tmp_path, fmt, endian):
    body = b"".join(struct.pack(f"{endian}fffB", *row, 9) for row in SQUARE)
    body += struct.pack(f"{endian}B3i", 3, 0, 1, 2) + struct.pack(f"{endian}B4i", 4, 0, 1, 2, 3)
    mesh = load_mesh(write(tmp_path, "b.ply", PLY_HEADER.format(fmt=fmt).encode() + body))
    assert np.array_equal(mesh.vertices, SQUARE)
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 1, 2], [0, 2, 3]]


def test_ply_binary_triangles_take_the_fast_path_and_truncation_is_caught(tmp_path):
    header = PLY_HEADER.format(fmt="binary_little_endian")
    body = b"".join(struct.pack("<fffB", *row, 0) for row in SQUARE)
    body += struct.pack("<B3i", 3, 0, 1, 2) + struct.pack("<B3i", 3, 0, 2, 3)
    mesh = load_mesh(write(tmp_path, "t.ply", header.encode() + body))
    assert mesh.faces.tolist() == TWO_TRIANGLES.tolist()
    with pytest.raises(ValueError, match=r"t2\.ply': element 'face': the file ends early"):
        load_mesh(write(tmp_path, "t2.ply", header.encode() + body[:-6]))
    with pytest.raises(ValueError, match=r"element 'vertex': the file ends early"):
        load_mesh(write(tmp_path, "t3.ply", header.encode() + body[:20]))


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("solid x\n", r"not a PLY file"),
        ("ply\nformat binary_middle_endian 1.0\nend_header\n",
         r"format 'binary_middle_endian' is not one of"),
        ("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n0\n",
         r"unknown property type 'quad'"),
        ("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "end_header\n0 0\n", r"the vertex element has no property 'z'"),
        (PLY_HEADER.format(fmt="ascii") + "0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n3 0 1 9\n3 0 1 2\n",
         r"faces\[0, 2\] = 9 is out of range"),
        (PLY_HEADER.format(fmt="ascii") + "0 0 0 1\n1 0 0 1\n1 1 0 1\n", r"ends early"),
    ],
)  # fmt: skip
def test_bad_ply_files(tmp_path, content, message):
    with pytest.raises(ValueError, match=rf"mesh file '.*bad\.ply': .*{message}"):
        load_mesh(write(tmp_path, "bad.ply", content))


def test_ply_format_check_accepts_version_1_only_for_known_formats(tmp_path):
    text = "ply\nformat ascii 2.0\nelement vertex 0\nend_header\n"
    # the version number is not checked; the missing coordinates are
    with pytest.raises(ValueError, match="no property 'x'"):
        load_mesh(write(tmp_path, "v.ply", text))


ASCII_STL = """solid square
  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 1 1 0
    endloop
  endfacet
  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 1 0
      vertex 0 1 0
    endloop
  endfacet
endsolid square
"""


def binary_stl(corners: np.ndarray, header: bytes = b"binary") -> bytes:
    rows = [struct.pack("<3f", 0, 0, 1) + corners[i].astype("<f4").tobytes() + b"\0\0"
            for i in range(len(corners))]  # fmt: skip
    return header.ljust(80, b" ") + struct.pack("<I", len(corners)) + b"".join(rows)


def test_stl_ascii_and_binary_share_equal_corners(tmp_path):
    for name, content in (
        ("a.stl", ASCII_STL),
        ("b.stl", binary_stl(SQUARE[TWO_TRIANGLES])),
        ("c.stl", binary_stl(SQUARE[TWO_TRIANGLES], b"solid but binary")),
    ):
        mesh = load_mesh(write(tmp_path, name, content))  # fmt: skip
        assert mesh.n_vertices == 4 and mesh.n_faces == 2
        assert np.array_equal(mesh.vertices[mesh.faces], SQUARE[TWO_TRIANGLES])


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"\x00" * 90, r"not an STL file: binary STL needs 84 \+ 50 \* \(triangle count\) bytes "
                       r"and this file has 90"),
        ("solid x\nvertex 0 0 0\nvertex 1 0 0\nendsolid\n", r"2 vertex lines is not a whole "
                                                            r"number of triangles"),
        ("solid x\nvertex 0 0\n", r"line 2: a vertex needs 3 coordinates"),
        ("solid x\nendsolid x\n", r"it has no 'vertex x y z' lines"),
    ],
)  # fmt: skip
def test_bad_stl_files(tmp_path, content, message):
    with pytest.raises(ValueError, match=rf"mesh file '.*bad\.stl': {message}"):
        load_mesh(write(tmp_path, "bad.stl", content))


# -- files: writing and round trips -----------------------------------------------------------
@pytest.mark.parametrize(("suffix", "binary"), [(".obj", False), (".ply", False), (".ply", True),
                                                (".stl", False), (".stl", True)])  # fmt: skip
def test_save_then_load_gives_the_same_mesh(tmp_path, suffix, binary):
    mesh = default_mesh()
    path = tmp_path / f"plane{suffix}"
    save_mesh(mesh, path, binary=binary)
    back = load_mesh(path)
    if suffix == ".stl":  # float32 corners, equal corners merged: compare the triangles
        assert np.allclose(back.vertices[back.faces], mesh.vertices[mesh.faces], atol=1e-7)
    else:
        assert np.array_equal(back.vertices, mesh.vertices)
        assert np.array_equal(back.faces, mesh.faces)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary file left


def test_save_mesh_refuses_an_unknown_suffix(tmp_path, tetrahedron):
    with pytest.raises(ValueError, match=r"unknown format; expected \.obj, \.ply or \.stl"):
        save_mesh(tetrahedron, tmp_path / "x.fbx")


@pytest.mark.parametrize(("suffix", "binary"), [(".ply", False), (".ply", True), (".stl", False),
                                                (".stl", True), (".obj", False)])  # fmt: skip
def test_files_written_by_pyvista_read_back_the_same(tmp_path, suffix, binary):
    """pyvista (VTK's writers) as an independent oracle for the file formats."""
    pv = pytest.importorskip("pyvista")
    mesh = default_mesh()
    poly = pv.PolyData.from_regular_faces(np.array(mesh.vertices), np.array(mesh.faces))
    path = tmp_path / f"vtk{suffix}"
    poly.save(path, binary=binary) if suffix != ".obj" else poly.save(path)
    back = load_mesh(path)
    corners = back.vertices[back.faces]
    assert corners.shape == (mesh.n_faces, 3, 3)
    assert np.allclose(corners, mesh.vertices[mesh.faces], atol=1e-6)
    reread = pv.read(path)  # and our files read by VTK
    ours = tmp_path / f"ours{suffix}"
    save_mesh(mesh, ours, binary=binary)
    assert pv.read(ours).n_cells == reread.n_cells == mesh.n_faces
