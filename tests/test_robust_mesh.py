"""Robustness of the mesh loaders: any bytes give a Mesh or a ValueError, in bounded time.

The fuzz tests mutate small valid files of every format (byte flips, truncation, tokens
replaced by huge numbers, NaN and infinity, header and count mutations) and generate PLY
headers; the property is the documented contract of ``load_mesh``/``loads_mesh``: a ``Mesh``
with finite vertices and in-range int64 faces, or a ``ValueError`` with a message; never another
exception, never a call slower than ``SLOW`` seconds. Each defect found once has a named
regression test below the fuzz tests.
"""

from __future__ import annotations

import collections
import re
import struct
import time
import tracemalloc
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import kfanim.mesh as km
from kfanim.mesh import Mesh, load_mesh, loads_mesh

SLOW = 2.0  # seconds: the hang guard of every fuzzed call

TETRA = Mesh(
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]],
    [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    name="tetra",
)
PLY_SQUARE = (
    "ply\nformat {fmt} 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
)


def _ply_binary_mixed(endian: str) -> bytes:
    """A square and a triangle (rows of two sizes: the row by row reader) in binary PLY."""
    fmt = "binary_little_endian" if endian == "<" else "binary_big_endian"
    body = struct.pack(f"{endian}12f", 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0)
    body += struct.pack(f"{endian}B4i", 4, 0, 1, 2, 3) + struct.pack(f"{endian}B3i", 3, 0, 1, 2)
    return PLY_SQUARE.format(fmt=fmt).encode() + body


SEEDS = {
    "obj": [
        km._obj_bytes(TETRA, False),
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf -1 -2 -3\n",
    ],
    "ply-ascii": [
        km._ply_bytes(TETRA, False),
        (
            PLY_SQUARE.format(fmt="ascii") + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 2\n"
        ).encode(),
    ],
    "ply-binary": [km._ply_bytes(TETRA, True), _ply_binary_mixed("<"), _ply_binary_mixed(">")],
    "stl-ascii": [km._stl_bytes(TETRA, False)],
    "stl-binary": [km._stl_bytes(TETRA, True)],
}
SUFFIX = {"obj": ".obj", "ply-ascii": ".ply", "ply-binary": ".ply", "stl-ascii": ".stl",
          "stl-binary": ".stl"}  # fmt: skip
HUGE = [b"nan", b"NaN", b"inf", b"-inf", b"1e400", b"-1e400", b"18446744073709551616",
        b"9223372036854775808", b"-9223372036854775809", b"1" + b"0" * 400, b"1" + b"0" * 5000,
        b"-1", b"0", b"-0", b"1.7", b"1e3", b"4294967295", b"1000000000", b"x", b"", b"3",
        b"255", b"256", b"\xff", b"1_0"]  # fmt: skip

#: (format, outcome) -> count, over every fuzzed call of this module (reported at the end).
OUTCOMES: collections.Counter = collections.Counter()
WORST: dict = {}  # format -> (slowest seconds, that input's size, largest traced peak)


def _category(message: str) -> str:
    """A short name of an error message for the counts: its first words, numbers dropped."""
    text = re.sub(r"^mesh file '[^']*': ", "", message)
    text = re.sub(r"'[^']*'|\d[\d,.]*", "#", text)
    return " ".join(text.split()[:6])


def check_load(data: bytes, fmt: str, measure_memory: bool = False) -> Mesh | None:
    """The contract: a valid Mesh or a ValueError with a message, within SLOW seconds."""
    if measure_memory:
        tracemalloc.start()
    start = time.perf_counter()
    try:
        mesh = loads_mesh(data, f"fuzz{SUFFIX[fmt]}")
    except ValueError as exc:
        mesh, outcome = None, "ValueError: " + _category(str(exc))
        assert str(exc).startswith("mesh file 'fuzz"), str(exc)
        assert len(str(exc)) > len("mesh file 'fuzz.obj': ")
    finally:
        elapsed = time.perf_counter() - start
        peak = tracemalloc.get_traced_memory()[1] if measure_memory else 0
        if measure_memory:
            tracemalloc.stop()
    assert elapsed < SLOW, f"{fmt}: {len(data)} bytes took {elapsed:.2f} s"
    seconds, size, most = WORST.get(fmt, (0.0, 0, 0))
    WORST[fmt] = (elapsed, len(data), max(peak, most)) if elapsed > seconds else (
        seconds, size, max(peak, most))  # fmt: skip
    if mesh is not None:
        outcome = "Mesh"
        assert mesh.vertices.dtype == np.float64 and mesh.vertices.shape[1] == 3
        assert np.isfinite(mesh.vertices).all()
        assert mesh.faces.dtype == np.int64 and mesh.faces.shape[1] == 3 and mesh.n_faces > 0
        assert mesh.faces.min() >= 0 and mesh.faces.max() < mesh.n_vertices
    OUTCOMES[fmt, outcome] += 1
    return mesh


@pytest.fixture(scope="module", autouse=True)
def report_outcomes(request):
    """After the module: inputs tried per format, and each outcome's count."""
    yield
    plugins = request.config.pluginmanager
    reporter, capture = plugins.get_plugin("terminalreporter"), plugins.get_plugin("capturemanager")
    if reporter is None or capture is None or not OUTCOMES:
        return
    with capture.global_and_fixture_disabled():
        reporter.write_line("")
        for fmt in SEEDS:
            rows = sorted(((n, o) for (f, o), n in OUTCOMES.items() if f == fmt), reverse=True)
            seconds, size, _ = WORST.get(fmt, (0.0, 0, 0))
            reporter.write_line(
                f"mesh fuzz {fmt}: {sum(n for n, _ in rows)} inputs; slowest "
                f"{seconds * 1e3:.1f} ms ({size:,} bytes)"
            )
            for n, outcome in rows:
                reporter.write_line(f"    {n:5d}  {outcome}")


# -- mutations --------------------------------------------------------------------------------
formats = st.sampled_from(sorted(SEEDS))


@st.composite
def seeds(draw, fmt=None):
    fmt = fmt or draw(formats)
    return fmt, draw(st.sampled_from(SEEDS[fmt]))


ALL_SEEDS = [(fmt, data) for fmt, datas in SEEDS.items() for data in datas]


@given(st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 255)), min_size=1, max_size=8))
def test_fuzz_byte_flips(flips):
    """The same flips in every seed file."""
    for fmt, data in ALL_SEEDS:
        raw = bytearray(data)
        for where, value in flips:
            raw[where % len(raw)] = value
        check_load(bytes(raw), fmt)


@given(st.integers(0, 10**6))
def test_fuzz_truncation(cut):
    for fmt, data in ALL_SEEDS:
        check_load(data[: cut % (len(data) + 1)], fmt)


@given(
    seeds(), st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(HUGE)), min_size=1,
                      max_size=4)
)  # fmt: skip
def test_fuzz_tokens_replaced_by_huge_numbers_nan_and_inf(seed, replacements):
    """Any token of a text file (header tokens of PLY included) becomes an extreme value."""
    fmt, data = seed
    if fmt in ("ply-binary", "stl-binary"):
        fmt, data = ("ply-ascii", SEEDS["ply-ascii"][0]) if fmt == "ply-binary" else (
            "stl-ascii", SEEDS["stl-ascii"][0])  # fmt: skip
    tokens = re.split(rb"([ \n])", data)
    words = [i for i, t in enumerate(tokens) if t.strip()]
    for where, value in replacements:
        tokens[words[where % len(words)]] = value
    check_load(b"".join(tokens), fmt)


@given(
    st.integers(0, 10**6),
    st.sampled_from([0, 1, 2, 3, 255, 2**16 - 1, 2**31 - 1, 2**31, 2**32 - 1]),
    st.sampled_from(["<I", ">I", "<i", "<f", "<B", "<H"]),
)
def test_fuzz_binary_words(where, value, layout):
    """A count, an index or a coordinate of a file becomes an extreme word (every seed)."""
    if layout[-1] == "f":
        value = [np.nan, np.inf, 1e38][value % 3]
    else:
        bits = 8 * struct.calcsize(layout)
        value %= 2**bits
        value -= 2**bits if layout[-1] == "i" and value >= 2 ** (bits - 1) else 0
    word = struct.pack(layout, value)
    for fmt, data in ALL_SEEDS:
        raw = bytearray(data)
        at = where % len(raw)
        raw[at : at + len(word)] = word
        check_load(bytes(raw[: len(data)]), fmt)


def _ply_header_lines(data: bytes) -> tuple[list[bytes], bytes]:
    head, body = data.split(b"end_header\n", 1)
    return head.split(b"\n")[:-1], body


HEADER_LINES = [
    b"property", b"property float", b"property list", b"property list uchar int",
    b"property list float int vertex_indices", b"property list uchar float vertex_indices",
    b"property int vertex_indices", b"property float x", b"property double x", b"property quad q",
    b"element", b"element vertex", b"element vertex -1", b"element vertex 1.5",
    b"element vertex 99999999999999999999", b"element junk 1000000000", b"element face 4000001",
    b"element vertex 2000000", b"element face 3999999", b"format", b"format ascii",
    b"format binary_little_endian 1.0", b"format binary_big_endian 1.0", b"format ascii 1.0",
    b"comment", b"obj_info x", b"end_header", b"ply", b"\xff\xfe", b"   ", b"element face 0",
]  # fmt: skip


@given(
    st.sampled_from(["ply-ascii", "ply-binary"]).flatmap(
        lambda fmt: st.tuples(st.just(fmt), st.sampled_from(SEEDS[fmt]))
    ),
    st.lists(
        st.tuples(st.sampled_from(["insert", "replace", "delete", "duplicate"]),
                  st.integers(0, 100), st.sampled_from(HEADER_LINES)),
        min_size=1, max_size=4,
    ),
)  # fmt: skip
def test_fuzz_ply_header_mutations(seed, edits):
    fmt, data = seed
    lines, body = _ply_header_lines(data)
    for action, where, line in edits:
        at = 1 + where % max(1, len(lines) - 1)
        if action == "insert":
            lines.insert(at, line)
        elif action == "replace" and at < len(lines):
            lines[at] = line
        elif action == "delete" and at < len(lines):
            del lines[at]
        elif action == "duplicate" and at < len(lines):
            lines.insert(at, lines[at])
    check_load(b"\n".join(lines) + b"\nend_header\n" + body, fmt)


@given(
    st.sampled_from(["ply-ascii", "ply-binary"]),
    st.sampled_from([0, 1, 3, 5, 255, 10**6, 3_999_999, 4_000_000, 4_000_001, 10**9, 2**32,
                     10**19 - 1]),
    st.sampled_from(["vertex", "face"]),
)  # fmt: skip
def test_fuzz_ply_count_mutations(fmt, count, element):
    """The header claims any count, far beyond the body too: refused at once, not read."""
    data = SEEDS[fmt][0]
    data = re.sub(rb"element " + element.encode() + rb" \d+",
                  f"element {element} {count}".encode(), data, count=1)  # fmt: skip
    check_load(data, fmt)


@given(st.integers(0, 2**32 - 1), st.integers(0, 200))
def test_fuzz_stl_binary_count_mismatch(count, keep):
    data = SEEDS["stl-binary"][0]
    raw = data[:80] + struct.pack("<I", count) + data[84 : 84 + keep]
    check_load(raw, "stl-binary")


ply_types = st.sampled_from(sorted(km._PLY_TYPES) + ["quad", "list"])
ply_properties = st.one_of(
    st.tuples(st.just("property"), ply_types,
              st.sampled_from(["x", "y", "z", "red", "vertex_indices"])),
    st.tuples(st.just("property list"), ply_types, ply_types,
              st.sampled_from(["vertex_indices", "vertex_index", "x", "texcoord"])),
)  # fmt: skip
ply_elements = st.tuples(
    st.sampled_from(["vertex", "face", "edge", "junk"]),
    st.sampled_from([0, 1, 2, 3, 4, 7, 100, 10**6, 10**9]),
    st.lists(ply_properties, max_size=5),
)


@given(
    st.sampled_from(["ascii", "binary_little_endian", "binary_big_endian", "binary_middle"]),
    st.lists(ply_elements, max_size=4),
    st.binary(max_size=300),
    st.lists(st.sampled_from(["0", "1", "2", "3", "4", "-1", "nan", "1.5", "255", "1e9"]),
             max_size=60),
)  # fmt: skip
def test_fuzz_generated_ply_headers(fmt, elements, raw_body, words):
    """Headers built from any elements and properties, with a body of random bytes or words."""
    lines = ["ply", f"format {fmt} 1.0"]
    for name, count, props in elements:
        lines.append(f"element {name} {count}")
        lines += [" ".join(p) for p in props]
    body = (" ".join(words) + "\n").encode() if fmt == "ascii" else raw_body
    data = ("\n".join(lines) + "\nend_header\n").encode() + body
    check_load(data, "ply-ascii" if fmt == "ascii" else "ply-binary")


@given(
    st.lists(
        st.one_of(
            st.tuples(st.just("v"), st.lists(st.sampled_from(["0", "1", "-2.5", "nan", "inf",
                                                              "1e400", "x", "1_0"]),
                                             min_size=2, max_size=5)),
            st.tuples(st.just("f"), st.lists(st.sampled_from(["1", "2", "3", "-1", "-4", "0",
                                                              "5", "2/1/1", "3//2", "-99",
                                                              "18446744073709551616", "1.5",
                                                              "1" + "0" * 400]),
                                             min_size=2, max_size=6)),
            st.tuples(st.sampled_from(["vt", "vn", "#", "o", "g", "usemtl"]),
                      st.lists(st.just("0"), max_size=3)),
        ),
        max_size=12,
    )
)  # fmt: skip
def test_fuzz_generated_obj_files(lines):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n" + "\n".join(f"{k} {' '.join(p)}" for k, p in lines)
    check_load(text.encode(), "obj")


@given(
    st.lists(st.lists(st.sampled_from(["0", "1", "2.5", "nan", "-inf", "1e400", "x"]),
                      min_size=3, max_size=3), min_size=0, max_size=10),
    st.sampled_from(["0 0 1", "nan nan nan", "inf 0 0", ""]),
)  # fmt: skip
def test_fuzz_generated_ascii_stl(corners, normal):
    facets = []
    for i in range(0, len(corners), 3):
        facets.append(f"facet normal {normal}\nouter loop")
        facets += [f"vertex {' '.join(c)}" for c in corners[i : i + 3]]
        facets.append("endloop\nendfacet")
    check_load(("solid s\n" + "\n".join(facets) + "\nendsolid s\n").encode(), "stl-ascii")


@given(st.lists(st.sampled_from([0.0, 1.0, -2.0, np.nan, np.inf, 3e38]), min_size=12,
                max_size=12), st.integers(1, 3))  # fmt: skip
def test_fuzz_binary_stl_nan_normals_and_corners(values, count):
    record = struct.pack("<12f", *values) + b"\0\0"
    check_load(b"s".ljust(80) + struct.pack("<I", count) + record * count, "stl-binary")


# -- Mesh(vertices, faces) directly -----------------------------------------------------------
dtypes = st.sampled_from([np.float64, np.float32, np.int64, np.int32, np.uint64, np.uint8,
                          np.bool_, np.float16, np.complex128, np.object_])  # fmt: skip


def _filled(dtype, shape, fill) -> np.ndarray:
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # nan to int, 1e300 to float16: whatever numpy gives
        return np.full(shape, fill).astype(dtype, copy=False)


arrays = st.builds(
    _filled,
    dtypes,
    hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4),
    st.sampled_from([0, 1, 2, 3, -1, 1.5, np.nan, np.inf, 2**63 - 1, 1e300]),
)


@given(
    st.one_of(arrays, st.just([[0, 0, 0], [1, 0]]), st.just(None), st.just("abc")),
    st.one_of(arrays, st.just([[0, 1, 2**64]]), st.just([[0, 1], [2]]), st.just(None),
              st.just([[True, False, True]])),
)  # fmt: skip
def test_fuzz_mesh_constructor(vertices, faces):
    try:
        with np.errstate(all="ignore"):
            mesh = Mesh(vertices, faces)
    except ValueError as exc:
        assert str(exc)
        return
    assert np.isfinite(mesh.vertices).all() and mesh.vertices.shape[1] == 3
    assert mesh.faces.dtype == np.int64
    assert mesh.n_faces == 0 or 0 <= mesh.faces.min() <= mesh.faces.max() < mesh.n_vertices


# -- regressions: one per defect found ----------------------------------------------------------
def ply(body: str, face_property: str = "property list uchar int vertex_indices", fmt="ascii"):
    return (
        f"ply\nformat {fmt} 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        f"property float z\nelement face 1\n{face_property}\nend_header\n{body}"
    ).encode()


TRIANGLE = "0 0 0\n1 0 0\n0 1 0\n"
TRIANGLE_BINARY = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)


def refused(data: bytes, name: str, message: str) -> None:
    with pytest.raises(ValueError, match=rf"mesh file '{re.escape(name)}': .*{message}"):
        loads_mesh(data, name)


def test_ply_list_count_inf_is_a_value_error_not_overflow():
    refused(ply(TRIANGLE + "inf 0 1 2\n"), "a.ply", r"element 'face' row 0: list "
            r"'vertex_indices' needs an integer length >= 0.*'inf'")  # fmt: skip
    data = ply("", "property list float int vertex_indices", "binary_little_endian")
    refused(data + TRIANGLE_BINARY + struct.pack("<f3i", np.inf, 0, 1, 2), "b.ply",
            r"header line 8: a list length must have an integer type; got 'float'")  # fmt: skip


def test_ascii_face_index_2_64_is_a_value_error_not_overflow():
    refused(ply(TRIANGLE + "3 0 1 18446744073709551616\n"), "a.ply",
            r"row 0: vertex index '18446744073709551616' is out of range")  # fmt: skip
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 18446744073709551616\n", "a.obj",
            r"line 4: face index 18446744073709551616 is out of range")  # fmt: skip
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1" + b"0" * 400 + b"\n", "a.obj",
            r"line 4: face index 1000.*\.\.\. is out of range")  # fmt: skip


def cost(data: bytes, name: str) -> tuple[float, int]:
    """Seconds and peak traced bytes of a load that must fail."""
    tracemalloc.start()
    start = time.perf_counter()
    try:
        with pytest.raises(ValueError):
            loads_mesh(data, name)
    finally:
        elapsed = time.perf_counter() - start
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return elapsed, peak


def test_ascii_ply_with_10_9_rows_of_no_properties_is_refused_at_once():
    """204 bytes that took 17-38 s and 2.9 GB: refused from the header, in O(1)."""
    data = (
        b"ply\nformat ascii 1.0\nelement junk 1000000000\nelement vertex 3\nproperty float x\n"
        b"property float y\nproperty float z\nelement face 1\n"
        b"property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    )
    refused(data, "j.ply", r"header line 3: element 'junk' has 1,000,000,000 rows: more than "
                           r"MAX_FACES = 4,000,000")  # fmt: skip
    elapsed, peak = cost(data, "j.ply")
    assert elapsed < 0.05 and peak < 100_000
    # Rows without properties hold no bytes: a count within the limit costs nothing either.
    small = data.replace(b"junk 1000000000", b"junk 3999999")
    start = time.perf_counter()
    assert loads_mesh(small, "j.ply").n_faces == 1
    assert time.perf_counter() - start < 0.05


def test_binary_ply_claiming_more_faces_than_its_body_holds_is_refused_at_once():
    """10^9 faces with a 4 MB body took 8-13 s and 923 MB."""
    rows = struct.pack("<B3i", 3, 0, 1, 2) * (4_000_000 // 13)
    for count, message in [
        (10**9, r"header line 7: element 'face' has 1,000,000,000 rows: more than MAX_FACES"),
        (3_800_000, r"element 'face': the file ends early \(or its count is wrong\): the header "
                    r"claims 3,800,000 rows of at least 13 bytes each, but the body after "
                    r"'end_header' has only 4,000,032 bytes"),
    ]:  # fmt: skip
        data = ply("", fmt="binary_little_endian").replace(b"face 1", f"face {count}".encode())
        refused(data + TRIANGLE_BINARY + rows, "f.ply", message)
        elapsed, peak = cost(data + TRIANGLE_BINARY + rows, "f.ply")
        assert elapsed < 0.1 and peak < 1_000_000 + len(rows)


def test_ascii_ply_claiming_more_rows_than_its_body_holds_is_refused_at_once():
    data = ply(TRIANGLE + "3 0 1 2\n").replace(b"vertex 3", b"vertex 1999999")
    refused(data, "v.ply", r"element 'vertex': the file ends early \(or its count is wrong\)")
    elapsed, peak = cost(data, "v.ply")
    assert elapsed < 0.05 and peak < 100_000


def test_binary_stl_whose_count_disagrees_with_its_size_is_refused_at_once():
    data = b"s".ljust(80) + struct.pack("<I", 2**32 - 1) + b"\0" * 4_000_000
    refused(data, "s.stl", r"its header claims 4,294,967,295 triangles")
    elapsed, peak = cost(data, "s.stl")
    assert elapsed < 0.1 and peak < 1_000_000 + len(data)


def test_a_scalar_vertex_indices_property_is_refused_not_read_as_digits():
    refused(ply(TRIANGLE + "123\n", "property int vertex_indices"), "s.ply",
            r"face property 'vertex_indices' must be a list of vertex indices")  # fmt: skip


@pytest.mark.parametrize("fmt", ["binary_little_endian", "binary_big_endian", "ascii"])
def test_float_vertex_indices_are_refused_in_every_ply_format(fmt):
    endian = "<" if fmt == "binary_little_endian" else ">"
    body = "3 0 1.7 2\n"
    if fmt != "ascii":
        body = struct.pack(f"{endian}9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
        body += struct.pack(f"{endian}B3f", 3, 0, 1.7, 2)
    data = ply("", "property list uchar float vertex_indices", fmt)
    data += (TRIANGLE + body).encode() if fmt == "ascii" else body
    refused(data, "f.ply", r"face property 'vertex_indices' holds float numbers; vertex indices "
                           r"must have an integer type")  # fmt: skip


@pytest.mark.parametrize("index", ["1.7", "1.0", "1e0", "0x1", "1_0"])
def test_non_integral_or_non_decimal_ascii_indices_are_refused(index):
    refused(ply(TRIANGLE + f"3 0 {index} 2\n"), "i.ply", rf"vertex index '{index}' is not an "
                                                         r"integer")  # fmt: skip


def test_a_duplicate_property_is_refused():
    data = ply(TRIANGLE + "3 0 1 2\n").replace(b"property float x\n", b"property float x\n" * 2)
    refused(data, "d.ply", r"header line 5: element 'vertex' has property 'x' twice")
    data = ply(TRIANGLE + "3 0 1 2\n").replace(b"element face 1\n", b"element vertex 1\n")
    refused(data, "d.ply", r"header line 7: element 'vertex' is declared twice")


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("property", r"expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE "
                     r"NAME'; got 'property'"),
        ("property float", r"expected 'property TYPE NAME'"),
        ("property list uchar int", r"expected 'property TYPE NAME'"),
        ("property list x", r"expected 'property TYPE NAME'"),
        ("property quad q", r"unknown property type 'quad'"),
        ("property list uchar quad q", r"unknown property type 'quad'"),
        ("element", r"expected 'element NAME COUNT' with a count >= 0; got 'element'"),
        ("element junk", r"expected 'element NAME COUNT'"),
        ("element junk -1", r"expected 'element NAME COUNT'"),
        ("element junk 1.5", r"expected 'element NAME COUNT'"),
        ("element junk 99999999999999999999", r"expected 'element NAME COUNT'"),
        ("format", r"format '' is not one of"),
        ("format ascii 1.0", r"format 'ascii' is not one of .*\(expected one line"),
        ("vertex 3", r"unexpected line 'vertex 3'; expected comment, format, element"),
    ],
)  # fmt: skip
def test_every_malformed_header_line_is_a_value_error_naming_the_line(line, message):
    data = ply(TRIANGLE + "3 0 1 2\n").replace(
        b"element face 1\n", f"{line}\nelement face 1\n".encode()
    )
    refused(data, "h.ply", rf"header line 7: {message}")


def test_a_property_before_any_element_names_the_line():
    refused(b"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "p.ply",
            r"header line 3: a property before any element")  # fmt: skip


def test_header_errors_outside_a_line():
    refused(b"ply\nelement vertex 0\nend_header\n", "n.ply", r"header: no 'format' line")
    refused(b"plyx\nformat ascii 1.0\nend_header\n", "n.ply", r"not a PLY file")
    refused(b"ply\n" + b"comment x\n" * 10_000 + b"end_header\n", "n.ply",
            r"within its first 65,536 bytes")  # fmt: skip


# -- the limits -----------------------------------------------------------------------------
def test_the_file_size_limit_is_checked_before_reading(tmp_path):
    path = tmp_path / "big.obj"
    path.write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n" + b"#" * 1000)
    assert load_mesh(path).n_faces == 1
    with pytest.raises(ValueError, match=r"big\.obj': the file is too large: 1,032 bytes; at "
                                         r"most max_bytes = 1,000"):  # fmt: skip
        load_mesh(path, max_bytes=1000)
    with pytest.raises(ValueError, match=r"too large"):
        loads_mesh(path.read_bytes(), "up.obj", max_bytes=1000)
    with pytest.raises(ValueError, match=r"max_bytes must be an integer >= 1; got max_bytes = 0"):
        load_mesh(path, max_bytes=0)
    assert km.MAX_MESH_BYTES >= 20_000_000  # above what the Studio accepts for an upload


def test_polygons_beyond_max_polygon_corners_are_refused():
    n = km.MAX_POLYGON_CORNERS + 1
    corners = " ".join(str(i % 3 + 1) for i in range(n))
    refused(f"v 0 0 0\nv 1 0 0\nv 0 1 0\nf {corners}\n".encode(), "p.obj",
            r"line 4: a face of more than MAX_POLYGON_CORNERS = 256 corners")  # fmt: skip
    refused(ply(TRIANGLE + f"{n} " + " ".join(["0"] * n) + "\n"), "p.ply",
            rf"element 'face' row 0: a face of {n} corners; a face needs 3 to "
            r"MAX_POLYGON_CORNERS = 256 corners")  # fmt: skip
    refused(ply(TRIANGLE + "2 0 1" + " " * 8), "p.ply", r"a face of 2 corners; a face needs 3 to")
    binary = ply("", "property list ushort int vertex_indices", "binary_little_endian")
    binary += TRIANGLE_BINARY + struct.pack("<H", n) + struct.pack(f"<{n}i", *([0] * n))
    refused(binary, "p.ply", rf"a face of {n} corners")
    assert loads_mesh(ply(TRIANGLE + "256 " + "0 1 2 " * 85 + "0\n"), "p.ply").n_faces == 254
    corners = " ".join(str(i % 3 + 1) for i in range(n - 1))
    assert loads_mesh(f"v 0 0 0\nv 1 0 0\nv 0 1 0\nf {corners}\n".encode(), "p.obj").n_faces == 254


def test_vertex_and_face_counts_beyond_the_limits_are_refused(monkeypatch):
    monkeypatch.setattr(km, "MAX_VERTICES", 4)
    monkeypatch.setattr(km, "MAX_FACES", 2)
    refused(b"v 0 0 0\n" * 5, "l.obj", r"line 5: more than MAX_VERTICES = 4")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 3\n", "l.obj",
            r"line 6: more than MAX_FACES triangles = 2")  # fmt: skip
    refused(ply(TRIANGLE + "3 0 1 2\n").replace(b"vertex 3", b"vertex 5"), "l.ply",
            r"element 'vertex' has 5 rows: more than MAX_VERTICES = 4")  # fmt: skip
    refused(
        ply(TRIANGLE + "5 0 1 2 0 1\n"),
        "l.ply",
        r"element 'face': 1 faces of 5 corners: more than MAX_FACES triangles = 2",
    )
    assert loads_mesh(ply(TRIANGLE + "4 0 1 2 0\n"), "l.ply").n_faces == 2


# -- OBJ, STL and the Mesh itself: the fuzzed cases by name -----------------------------------
@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", r"line 4: face index -4 is out of range"),
        ("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", r"line 3: face index 3 is out of range; 2 "
                                                  r"vertices are defined before this line"),
        ("v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"vertices must be finite; vertices\[0, 1\]"),
        ("v 0 1e400 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"vertices\[0, 1\] = inf"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1.5\n", r"face corner '1.5' is not a vertex index"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 ३\n", r"face corner '३' is not a vertex index"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", r"it has no triangles"),
    ],
)  # fmt: skip
def test_obj_nonsense_is_refused(text, message):
    refused(text.encode(), "o.obj", message)


def test_stl_nan_corners_are_named_and_nan_normals_ignored():
    record = struct.pack("<12f", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, np.nan, 0) + b"\0\0"
    refused(b"s".ljust(80) + struct.pack("<I", 1) + record, "n.stl",
            r"triangle 0 corner 2: coordinate y = nan must be finite")  # fmt: skip
    record = struct.pack("<12f", np.nan, np.inf, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\0\0"
    assert loads_mesh(b"s".ljust(80) + struct.pack("<I", 1) + record, "n.stl").n_faces == 1
    text = km._stl_bytes(TETRA, False).replace(b"vertex 0.0 2.0 0.0", b"vertex 0.0 nan 0.0", 1)
    refused(text, "n.stl", r"triangle 0 corner \d: coordinate y = nan must be finite")
    refused(km._stl_bytes(TETRA, True)[:-10], "t.stl", r"its header claims 4 triangles")


@pytest.mark.parametrize(
    ("faces", "message"),
    [
        (np.array([[True, False, True]]), r"faces must hold integer vertex indices; got dtype "
                                          r"bool \(True/False\)"),
        (np.array([[0, 1, 2**64 - 1]], dtype=np.uint64), r"faces\[0, 2\] = 18446744073709551615 "
                                                         r"is out of range"),
        (np.array([[0.0, 1.0, np.inf]]), r"faces\[0, 2\] = inf"),
        (np.array([[0.0, 1.0, np.nan]]), r"faces\[0, 2\] = nan"),
        (np.array([[0.0, 1.0, 1e300]]), r"faces\[0, 2\] = 1e\+300 is out of range"),
        ([[0, 1, 2**64]], r"faces must hold integer vertex indices; got dtype object"),
        ([[0, 1, 2], [0, 1]], r"faces must be a regular \(M, 3\) array"),
        ("012", r"faces must have shape \(M, 3\)"),
    ],
)  # fmt: skip
def test_mesh_refuses_faces_that_are_not_in_range_integers(faces, message):
    with pytest.raises(ValueError, match=message):
        Mesh(np.eye(3), faces)


def test_mesh_takes_degenerate_but_valid_input():
    assert Mesh([[0.0, 0.0, 0.0]], [[0, 0, 0]]).n_faces == 1  # one point, a zero-area triangle
    assert Mesh([[0.0, 0.0, 0.0]], np.zeros((0, 3), int)).n_faces == 0
    assert Mesh([[0.0, 0.0, 0.0]], []).faces.shape == (0, 3)
    with pytest.raises(ValueError, match=r"vertices must be real numbers, not True/False"):
        Mesh([[True, False, True]], [[0, 0, 0]])


# -- finite input, finite results: coordinates are bounded ---------------------------------------
def test_regression_huge_coordinates_are_refused_so_center_and_radius_stay_finite():
    """Coordinates near 1e308 are finite, but the bounding box's centre and radius overflowed."""
    with pytest.raises(ValueError, match=r"vertices\[1, 0\] = 1.7e\+308 is too large"):
        Mesh([[0, 0, 0], [1.7e308, 0, 0], [-1.7e308, 1, 0]], [[0, 1, 2]])
    big = km.MAX_COORDINATE
    mesh = Mesh([[-big, -big, -big], [big, big, big], [big, -big, big]], [[0, 1, 2]])
    assert np.isfinite(mesh.center).all() and np.isfinite(mesh.radius)
    moved = mesh.transformed(np.full((3, 3), big), [big**2] * 3, scale=big)
    assert np.isfinite(moved).all()
    for name, kwargs in (
        ("rotation", {"rotation": np.full((3, 3), 2 * big)}),
        ("scale", {"scale": 2 * big}),
        ("translation", {"translation": [0, 0, 2 * big**2]}),
    ):
        with pytest.raises(ValueError, match=f"{name}.* is too large"):
            mesh.transformed(**kwargs)
