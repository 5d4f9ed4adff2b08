"""Nothing a user types, loads or uploads breaks the animation model or its file (issue 7).

A fuzz suite of mutated animation files (fields replaced by NaN, huge numbers, true/false, null,
text, lists, objects or lone surrogates; fields deleted or given twice; bytes cut, flipped or
prefixed with a BOM) with one property: loading either gives an Animation that saves, loads back
equal and samples to finite poses, or raises KeyframeError with a message; no other exception,
no call slower than 2 s. Then one named regression test per defect found.
"""

from __future__ import annotations

import collections
import copy
import json
import math
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kfanim import keyframes
from kfanim.animation_format import (
    _DATA,
    dumps_animation,
    load_animation,
    loads_animation,
    save_animation,
)
from kfanim.keyframes import Animation, KeyframeError, Track

SLOW = 2.0  # seconds: the hang guard for any one load (or edit) and its round trip
OUTCOMES: collections.Counter = collections.Counter()

HOP = {
    "format": "kfanim-animation",
    "version": 1,
    "name": "hop",
    "fps": 24.0,
    "units": {"time": "s", "angle": "rad", "length": "m"},
    "tracks": [
        {
            "name": "position",
            "kind": "vector",
            "interpolation": "catmull-rom",
            "options": {},
            "times": [0.0, 0.5, 1.0, 2.0],
            "values": [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 0.0, 0.0], [3.0, 1.0, 1.0]],
        },
        {
            "name": "orientation",
            "kind": "orientation",
            "interpolation": "slerp",
            "options": {"order": "xyz", "convention": "fixed"},
            "times": [0.0, 1.0, 2.0],
            "values": [[0.0, 0.0, 0.0], [0.0, 0.0, 1.5708], [0.0, 0.0, 3.1416]],
        },
        {
            "name": "scale",
            "interpolation": "hermite",
            "options": {"tangents": [0.0, 1.0]},
            "times": [0.0, 2.0],
            "values": [1.0, 0.5],
        },
        {
            "name": "flaps",
            "interpolation": "kochanek-bartels",
            "options": {"tension": 0.0, "continuity": 0.0, "bias": 0.5},
            "times": [0.0, 1.0, 2.0],
            "values": [0.0, 0.3, 0.0],
        },
        {
            "name": "bend",
            "interpolation": "bspline",
            "options": {"degree": 1},
            "times": [0, 1],
            "values": [0, 1],
        },
    ],
}
DEFAULT = json.loads((_DATA / "default_animation.json").read_text(encoding="utf-8"))
SEEDS = {"hop": HOP, "default": DEFAULT}

NASTY = [
    math.nan,
    math.inf,
    -math.inf,
    10**400,
    -(10**400),
    1e308,
    -1e308,
    1e300,
    5e-324,
    2**63,
    -1,
    0,
    0.5,
    2,
    16,
    3000.0,
    86_400.0,
    86_401.0,
    True,
    False,
    None,
    "",
    " ",
    "x",
    "\ud800",
    "\ufeffposition",
    "orientation",
    "position",
    "polynomial",
    "bezier",
    "bspline",
    "hermite",
    "matrix-lerp-reortho",
    "euler-lerp",
    "euler",
    "zyx",
    [],
    [0],
    [1, 2],
    [[0, 0, 0]],
    [True, 0],
    [None],
    {},
    {"tension": 1},
    {"degree": 200},
    {"a": 1},
]


class Twice:
    """A JSON object written with its first field given twice."""

    def __init__(self, data: dict):
        self.data = data


def to_json(value) -> str:
    """JSON text that may hold what ``json.dumps`` refuses or repairs: NaN, huge integers,
    lone surrogates (written as escapes), a field given twice."""
    if isinstance(value, Twice):
        pairs = list(value.data.items())
        pairs = pairs[:1] + pairs if pairs else pairs
        return "{" + ", ".join(f"{json.dumps(k)}: {to_json(v)}" for k, v in pairs) + "}"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)}: {to_json(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(to_json(v) for v in value) + "]"
    return json.dumps(value)  # numbers (NaN, Infinity, 10**400), text (\\ud800), true, null


def has_twice(value) -> bool:
    if isinstance(value, Twice):
        return True
    if isinstance(value, dict):
        return any(has_twice(v) for v in value.values())
    return isinstance(value, list) and any(has_twice(v) for v in value)


def dump(value) -> str:
    return to_json(value) if has_twice(value) else json.dumps(value)


def paths(value, prefix=()):
    """Every place in a parsed file: tuples of keys and indices."""
    yield prefix
    if isinstance(value, dict):
        for key, item in value.items():
            yield from paths(item, (*prefix, key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from paths(item, (*prefix, i))


def mutate(data, path, operation: str, nasty):
    """``data`` with the place ``path`` replaced, deleted, given twice or grown 3000-fold; the
    containers along the path are copied, the rest is shared."""
    if not path:
        return nasty if operation == "replace" else data
    data = copy.copy(data)
    parent = data
    for step in path[:-1]:
        parent[step] = copy.copy(parent[step])
        parent = parent[step]
    last = path[-1]
    if operation == "replace":
        parent[last] = nasty
    elif operation == "delete":
        del parent[last]
    elif operation == "twice":
        if isinstance(parent, list):
            parent.insert(last, parent[last])
        elif isinstance(parent[last], dict):
            parent[last] = Twice(parent[last])
    elif operation == "grow" and isinstance(parent[last], list):
        parent[last] = parent[last] * 3000
    return data


def check(data: str | bytes, label: str) -> None:
    """The property: an Animation that saves, loads back equal and samples finite; or a
    KeyframeError with a message. Counts the outcome."""
    start = time.perf_counter()
    try:
        animation = loads_animation(data, "fuzz.json")
    except KeyframeError as exc:
        elapsed = time.perf_counter() - start
        assert str(exc).startswith("fuzz.json") and len(str(exc)) > len("fuzz.json: ")
        OUTCOMES[f"{label}: refused"] += 1
    else:
        text = dumps_animation(animation)
        again = loads_animation(text.encode("utf-8"), "again.json")  # what save writes
        assert again == animation
        try:
            samples = animation.sample()
        except KeyframeError as exc:  # more frames than MAX_FRAMES at its fps: fewer
            assert "at most MAX_" in str(exc)
            samples = animation.sample(keyframes.MIN_FPS)
            assert np.isfinite(samples.poses).all()
            OUTCOMES[f"{label}: loaded, sampled at MIN_FPS (too many frames at its fps)"] += 1
        else:
            assert np.isfinite(samples.poses).all()
            assert all(np.isfinite(v).all() for v in samples.avars.values())
            OUTCOMES[f"{label}: loaded"] += 1
        elapsed = time.perf_counter() - start
    assert elapsed < SLOW, f"{label}: {elapsed:.2f} s"


# --------------------------------------------------------------------------------------------
# the fuzz suite
# --------------------------------------------------------------------------------------------
HOP_PATHS = list(paths(HOP))


@pytest.mark.parametrize("index", range(0, len(NASTY), 1))
def test_every_field_of_a_small_file_replaced_by_every_nasty_value(index):
    """Exhaustive: each place of the README's kind of file, replaced by NASTY[index]."""
    for path in HOP_PATHS:
        check(dump(mutate(HOP, path, "replace", NASTY[index])), "sweep: replace")


def test_every_field_of_a_small_file_deleted_given_twice_or_grown():
    for path in HOP_PATHS:
        for operation in ("delete", "twice", "grow"):
            check(dump(mutate(HOP, path, operation, None)), f"sweep: {operation}")


@st.composite
def mutated_files(draw):
    seed = draw(st.sampled_from(sorted(SEEDS)))
    data = SEEDS[seed]
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(list(paths(data))))
        operation = draw(st.sampled_from(["replace"] * 4 + ["delete", "twice", "grow"]))
        data = mutate(data, path, operation, draw(st.sampled_from(NASTY)))
    return to_json(data)


@settings(max_examples=200)
@given(text=mutated_files())
def test_fuzz_mutated_fields(text):
    check(text, "fuzz: fields")


@st.composite
def broken_bytes(draw):
    seed = draw(st.sampled_from(sorted(SEEDS)))
    raw = bytearray(to_json(SEEDS[seed]).encode("utf-8"))
    for _ in range(draw(st.integers(1, 3))):
        operation = draw(st.sampled_from(["truncate", "flip", "bom", "insert"]))
        at = draw(st.integers(0, len(raw)))
        if operation == "truncate":
            del raw[at:]
        elif operation == "flip" and at < len(raw):
            raw[at] ^= draw(st.integers(1, 255))
        elif operation == "bom":
            raw[0:0] = b"\xef\xbb\xbf"
        else:
            raw[at:at] = draw(
                st.sampled_from([b"\xff", b"\xed\xa0\x80", b"\x00", b"}", b",", b"9" * 400])
            )
    as_text = draw(st.booleans())
    if as_text:  # the str of an upload: undecodable bytes as lone surrogates
        return bytes(raw).decode("utf-8", "surrogateescape")
    return bytes(raw)


@settings(max_examples=200)
@given(data=broken_bytes())
def test_fuzz_broken_bytes(data):
    check(data, "fuzz: bytes")


vector_interpolations = st.sampled_from(Track.INTERPOLATIONS["vector"])


@st.composite
def small_animations(draw):
    """Small valid animations (as files): every interpolation, 1 to 6 keys."""
    tracks = []
    for i in range(draw(st.integers(0, 3))):
        n = draw(st.integers(1, 6))
        times = np.cumsum(draw(st.lists(st.floats(1e-6, 50.0), min_size=n, max_size=n)))
        kind = draw(st.sampled_from(["vector", "vector", "orientation"]))
        d = 3 if kind == "orientation" else draw(st.integers(1, 3))
        values = draw(
            st.lists(st.lists(st.floats(-1e6, 1e6), min_size=d, max_size=d), min_size=n, max_size=n)
        )
        if kind == "vector":
            interpolation = draw(vector_interpolations)
        else:
            interpolation = draw(st.sampled_from(Track.INTERPOLATIONS["orientation"]))
        if n == 1 and interpolation in ("bezier", "bspline"):
            interpolation = "linear"
        try:
            tracks.append(Track(f"t{i}", times, values, interpolation, kind))
        except KeyframeError:
            continue
    fps = draw(st.sampled_from([24.0, 30.0, 60.0, 0.5]))
    return json.loads(dumps_animation(Animation(tracks, fps=fps)))


@settings(max_examples=100)
@given(data=small_animations(), choice=st.data())
def test_fuzz_mutated_small_generated_files(data, choice):
    path = choice.draw(st.sampled_from(list(paths(data))))
    operation = choice.draw(st.sampled_from(["replace"] * 4 + ["delete", "twice", "grow"]))
    check(dump(mutate(data, path, operation, choice.draw(st.sampled_from(NASTY)))), "fuzz: small")


def test_fuzz_outcomes_are_counted_and_both_kinds_happen():
    """Reported with ``-rP``: how many files were tried and what became of them."""
    total = sum(OUTCOMES.values())
    print(f"\nmutated files tried: {total}")
    for label, count in sorted(OUTCOMES.items()):
        print(f"  {label}: {count}")
    if total:  # this test alone (with -k) has nothing to count
        assert any(k.endswith("refused") for k in OUTCOMES)
        assert any(k.endswith("loaded") for k in OUTCOMES)


# --------------------------------------------------------------------------------------------
# the API: tracks, animations and edits refuse what they cannot hold, and stay as they were
# --------------------------------------------------------------------------------------------
api_values = st.sampled_from(NASTY) | st.floats() | st.integers()


def _track_or_error(call):
    start = time.perf_counter()
    try:
        result = call()
    except KeyframeError as exc:
        assert str(exc)
        result = None
    assert time.perf_counter() - start < SLOW
    return result


@settings(max_examples=200)
@given(
    interpolation=vector_interpolations,
    field=st.sampled_from(["time", "value", "tension", "degree", "tangent", "name", "index"]),
    nasty=api_values,
)
def test_edits_give_a_valid_track_or_keyframe_error_and_leave_the_original(
    interpolation, field, nasty
):
    options = {"tangents": [0.0, 1.0, 0.0]} if interpolation == "hermite" else {}
    track = Track("flaps", [0.0, 1.0, 2.0], [0.0, 1.0, 0.0], interpolation, options=options)
    before = track.to_dict()
    edits = {
        "time": lambda: track.with_key(nasty, 0.5),
        "value": lambda: track.with_key_moved(1, 1.5, nasty),
        "tension": lambda: track.with_interpolation("kochanek-bartels", tension=nasty),
        "degree": lambda: track.with_interpolation("bspline", degree=nasty),
        "tangent": lambda: track.with_interpolation("hermite", tangents=[0.0, nasty, 0.0]),
        "name": lambda: track.with_name(nasty),
        "index": lambda: track.without_key(nasty),
    }
    result = _track_or_error(edits[field])
    assert track.to_dict() == before
    if result is not None:
        assert np.isfinite(result(np.linspace(-1.0, 3.0, 41))).all()
        assert np.isfinite(result.derivative(np.linspace(-1.0, 3.0, 41))).all()
        animation = _track_or_error(lambda: Animation([result], fps=24.0))
        if animation is not None:
            assert loads_animation(dumps_animation(animation)) == animation
            assert np.isfinite(animation.sample(1.0).poses).all()  # <= 86400 frames


@settings(max_examples=100)
@given(fps=api_values, name=api_values)
def test_animation_fps_and_name_give_an_animation_or_keyframe_error(fps, name):
    animation = _track_or_error(lambda: Animation([], fps=fps, name=name))
    if animation is not None:
        assert 0 < animation.frame_count() <= keyframes.MAX_FRAMES
        assert loads_animation(dumps_animation(animation).encode("utf-8")) == animation


# --------------------------------------------------------------------------------------------
# regression tests, one per defect
# --------------------------------------------------------------------------------------------
def file_with(**changes) -> dict:
    data = copy.deepcopy(HOP)
    data.update(changes)
    return data


def track_file(**track) -> str:
    return to_json(file_with(tracks=[{"name": "flaps", **track}]))


def test_huge_integer_fps_and_tension_are_keyframe_errors():
    huge = 10**400
    with pytest.raises(KeyframeError, match=r"fuzz.json: fps = an integer of 401 digits must be"):
        loads_animation(to_json(file_with(fps=huge)), "fuzz.json")
    with pytest.raises(KeyframeError, match=r"animation: fps = an integer of 401 digits"):
        Animation([], fps=huge)
    text = track_file(
        interpolation="kochanek-bartels", options={"tension": huge}, times=[0, 1], values=[0, 1]
    )
    with pytest.raises(KeyframeError, match=r"tracks\[0\].options.tension = an integer of 401"):
        loads_animation(text, "fuzz.json")
    with pytest.raises(KeyframeError, match=r"options.tension = an integer of 401 digits"):
        Track("flaps", [0, 1], [0, 1], "kochanek-bartels", options={"tension": huge})
    with pytest.raises(KeyframeError, match=r"times\[1\] = an integer of 401 digits"):
        loads_animation(track_file(times=[0, huge], values=[0, 1]), "fuzz.json")


def test_fps_out_of_range_is_refused():
    for fps in (1e308, 1e-300, keyframes.MAX_FPS * 2):
        with pytest.raises(KeyframeError, match=r"fps = .* is out of range; frames per second"):
            Animation([], fps=fps)


def test_a_bezier_track_of_1030_keys_is_refused_before_its_binomials_overflow():
    n = 1030
    text = track_file(interpolation="bezier", times=list(range(n)), values=[0.0] * n)
    with pytest.raises(
        KeyframeError,
        match=r"tracks\[0\].times has 1,030 entries; at most MAX_BEZIER_TRACK_KEYS = 64",
    ):
        loads_animation(text, "fuzz.json")
    with pytest.raises(
        KeyframeError, match=r"'bezier' track has at most MAX_BEZIER_TRACK_KEYS = 64"
    ):
        Track("flaps", np.arange(n), np.zeros(n), "bezier")


def test_key_times_are_bounded_so_sampling_cannot_explode():
    with pytest.raises(KeyframeError, match=r"times\[1\] = 1e\+307 is too late; key times are at"):
        Track("flaps", [0, 1e307], [0, 1])
    with pytest.raises(KeyframeError, match=r"tracks\[0\].times\[1\] = 1e\+307 is too late"):
        loads_animation(track_file(times=[0, 1e307], values=[0, 1]), "fuzz.json")
    long = Animation([Track("flaps", [0, keyframes.MAX_KEY_TIME], [0, 1])], fps=30.0)
    assert long.frame_count() == 30 * 86_400  # a number, not an allocation
    with pytest.raises(KeyframeError, match=r"frames for 86400 s; at most MAX_FRAMES"):
        long.sample()
    with pytest.raises(KeyframeError, match=r"at most MAX_SAMPLE_NUMBERS"):
        Animation([Track("flaps", [0, 20_000], np.zeros((2, 60)))], fps=30.0).sample()


def test_values_whose_curve_overflows_are_refused_naming_why():
    with pytest.raises(KeyframeError, match=r"track 'flaps': values .*tangent at key \d overflows"):
        Track("flaps", [0, 1, 2], [0, 1e308, -1e308])
    with pytest.raises(KeyframeError, match=r"tracks\[0\].values .*tangent at key \d overflows"):
        loads_animation(track_file(times=[0, 1, 2], values=[-1e308, 1e308, -1e308]), "fuzz.json")
    with pytest.raises(KeyframeError, match=r"values\[0\] = 1e\+301 is too large; key values"):
        Track("flaps", [0], [1e301])
    with pytest.raises(KeyframeError, match=r"between key 0 and key 1 the curve can reach"):
        Track("flaps", [0, 1, 2], [0, 1e301, 0], "linear")
    with pytest.raises(KeyframeError, match=r"values\[1\]\[2\] = -1e\+301 is too large"):
        Track("orientation", [0, 1], [[0, 0, 0], [0, 0, -1e301]])
    with pytest.raises(KeyframeError, match=r"between key 0 and key 1 the curve can reach"):
        Track("flaps", [0, 10], [0, 1e299], "hermite", options={"tangents": [1e300, 1e300]})
    with pytest.raises(KeyframeError, match=r"the polynomial through them can reach about 1e"):
        Track(
            "flaps", [0, 1e-9, 2e-9, *range(1, 40)], 1e290 * (-1.0) ** np.arange(42), "polynomial"
        )


def test_large_but_safe_values_still_work():
    track = Track("flaps", [0, 1, 2], [0, 1e200, -1e200])
    assert np.isfinite(track(np.linspace(0, 2, 101))).all()


def test_polynomial_and_bspline_limits_are_checked_before_the_work():
    n = 30_000
    start = time.perf_counter()
    text = track_file(interpolation="polynomial", times=list(range(n)), values=[0.0] * n)
    with pytest.raises(KeyframeError, match=r"times has 30,000 entries; at most MAX_POLYNOMIAL"):
        loads_animation(text, "fuzz.json")
    with pytest.raises(
        KeyframeError, match=r"'polynomial' track has at most MAX_POLYNOMIAL_TRACK_KEYS"
    ):
        Track("flaps", np.arange(n), np.zeros(n), "polynomial")
    with pytest.raises(KeyframeError, match=r"options.degree = 120 is too high; at most MAX_BSP"):
        Track("flaps", np.arange(200), np.zeros(200), "bspline", options={"degree": 120})
    text = track_file(
        interpolation="bspline", options={"degree": 120}, times=list(range(200)), values=[0] * 200
    )
    with pytest.raises(KeyframeError, match=r"tracks\[0\].options.degree = 120 is too high"):
        loads_animation(text, "fuzz.json")
    with pytest.raises(KeyframeError, match=r"at most MAX_KEYS = 10,000"):
        Track("flaps", np.arange(20_000), np.zeros(20_000), "linear")
    with pytest.raises(KeyframeError, match=r"at most MAX_VALUES_PER_KEY = 64"):
        Track("flaps", [0], np.zeros((1, 65)))
    with pytest.raises(KeyframeError, match=r"tracks has 101 entries; at most MAX_TRACKS = 100"):
        loads_animation(to_json(file_with(tracks=[{}] * 101)), "fuzz.json")
    with pytest.raises(KeyframeError, match=r"at most MAX_TRACKS = 100"):
        Animation(Track(f"t{i}", [0], [0]) for i in range(101))
    assert time.perf_counter() - start < SLOW


def test_lone_surrogates_are_refused_where_they_could_not_be_saved(tmp_path):
    with pytest.raises(KeyframeError, match=r"fuzz.json: name = '\\ud800' holds a lone surrogate"):
        loads_animation(to_json(file_with(name="\ud800")), "fuzz.json")
    with pytest.raises(KeyframeError, match=r"tracks\[0\].name = 'a\\udfff' holds a lone"):
        loads_animation(track_file(name="a\udfff", times=[0], values=[0]), "fuzz.json")
    with pytest.raises(KeyframeError, match=r"holds a lone surrogate"):
        Track("\ud800", [0], [0])
    with pytest.raises(KeyframeError, match=r"animation: name = .* holds a lone surrogate"):
        Animation([], name="x\ud800")
    with pytest.raises(KeyframeError, match=r"holds a lone surrogate"):
        Track("flaps", [0], [0]).with_name("\udc80")
    with pytest.raises(KeyframeError, match=r"at most MAX_NAME_LENGTH = 256"):
        Animation([], name="x" * 1000)
    # a name that is fine saves and loads back
    animation = Animation([Track("é ü 🎬", [0], [0])], name="ok 🎬")
    save_animation(animation, tmp_path / "a.json")
    assert load_animation(tmp_path / "a.json") == animation


def test_a_byte_order_mark_is_accepted_in_text_as_in_bytes():
    text = to_json(HOP)
    expected = loads_animation(text)
    assert loads_animation("\ufeff" + text) == expected
    assert loads_animation(b"\xef\xbb\xbf" + text.encode("utf-8")) == expected


def test_booleans_are_not_numbers_in_any_numeric_field():
    cases = [
        (dict(interpolation="hermite", options={"tangents": [True, 0]}), r"options.tangents\[0\]"),
        (dict(interpolation="kochanek-bartels", options={"bias": False}), r"options.bias"),
        (dict(interpolation="bspline", options={"degree": True}), r"options.degree"),
    ]
    for track, field in cases:
        text = track_file(times=[0, 1], values=[0, 1], **track)
        with pytest.raises(KeyframeError, match=rf"tracks\[0\].{field} must be"):
            loads_animation(text, "fuzz.json")
    with pytest.raises(KeyframeError, match=r"options.tangents must be real numbers, not True"):
        Track("flaps", [0, 1], [0, 1], "hermite", options={"tangents": [True, 0]})
    with pytest.raises(KeyframeError, match=r"values must be real numbers, not True/False"):
        Track("flaps", [0, 1], [[0, True], [1, 0]])
    with pytest.raises(KeyframeError, match=r"fps must be a number of frames per second; got"):
        loads_animation(to_json(file_with(fps=True)))


@pytest.mark.parametrize(
    ("where", "field"),
    [
        ("top", "name"),
        ("top", "fps"),
        ("top", "units"),
        ("track", "kind"),
        ("track", "interpolation"),
        ("track", "options"),
        ("options", "tension"),
    ],
)
def test_null_is_never_a_value_of_an_optional_field(where, field):
    data = copy.deepcopy(HOP)
    place = {"top": data, "track": data["tracks"][0], "options": data["tracks"][3]["options"]}
    place[where][field] = None
    with pytest.raises(KeyframeError, match=rf"{field} .*null"):
        loads_animation(to_json(data), "fuzz.json")
    del place[where][field]  # leaving the field out is fine
    assert isinstance(loads_animation(to_json(data)), Animation)


def test_edits_with_huge_times_are_keyframe_errors_and_leave_the_track():
    track = Track("flaps", [0.0, 1.0], [0.0, 1.0], "hermite", options={"tangents": [0, 0]})
    before = track.to_dict()
    for edit in (
        lambda: track.with_key(1e308, 1.0),
        lambda: track.with_key_moved(1, 1e308),
        lambda: track.with_key(10**400, 1.0),
        lambda: track.with_key(0.5, 10**400),
        lambda: track.with_key(0.5, 1e308),
        lambda: track.with_values([0.0, 1e308]),
        lambda: track.with_interpolation(["not", "hashable"]),
        lambda: track.derivative(0.5, order=True),
    ):
        with pytest.raises(KeyframeError):
            edit()
    assert track.to_dict() == before
    animation = Animation([track], fps=30.0)
    with pytest.raises(KeyframeError):
        animation.without_track(["not", "hashable"])
    assert ["x"] not in animation
    assert animation.frame_count() == 30
    assert np.isfinite(track.derivative(0.5, order=10**6)).all()


def test_huge_query_times_clamp_or_raise_value_error():
    track = Track("flaps", [0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "polynomial")
    np.testing.assert_array_equal(track(np.array([-1e308, 1e308])), [[0.0], [0.0]])
    with pytest.raises(ValueError, match=r"t must be"):
        track(10**400)
    with pytest.raises(ValueError, match=r"t must be real numbers, not True/False"):
        track([True, 0.5])
