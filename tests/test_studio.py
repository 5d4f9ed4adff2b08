"""The Keyframe Studio without a browser: widgets driven from Python, mouse events synthesized.

Every edit checks the data (the immutable Animation) and what is drawn; every invalid edit or
input checks the message and that the studio's animation is the same object as before.
"""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent
from widget_helpers import upload

import kfanim as kf
from kfanim import studio as st


def posed(mesh, pose):
    """The oracle: x -> A x + t written out with numpy (A, t from the 4x4 pose)."""
    return np.asarray(mesh.vertices) @ pose[:3, :3].T + pose[:3, 3]


@pytest.fixture
def studio():
    app = st.Studio()
    yield app
    app.viewer.close()


def short_animation(fps=8.0, duration=1.0):
    position = kf.Track(
        "position",
        [0.0, duration / 2, duration],
        [[0, 0, 0], [0.5, 0.3, 0], [1, 0, 0]],
        interpolation="linear",
    )
    orientation = kf.Track("orientation", [0.0, duration], [[0, 0, 0], [0, 1.0, 0]])
    return kf.Animation([position, orientation], fps=fps, name="short")


def image_bytes(app) -> bytes:
    """The 3D view's last picture (whatever widget shows it in the page)."""
    return app.viewer.pixels().tobytes()


# -- opening ---------------------------------------------------------------------------------
def test_opens_offline_on_the_bundled_animation_and_mesh(studio):
    assert studio.animation == kf.default_animation()
    assert studio.mesh.vertices.shape == kf.default_mesh().vertices.shape
    assert studio.last_error is None
    fps = studio.animation.fps
    assert studio.play.interval == round(1000 / fps)
    assert studio.play.max == studio.frame.max == round(studio.animation.duration * fps)
    assert list(studio.track_chooser.options) == list(studio.animation.tracks)
    assert studio.track_name == "position"
    assert studio.viewer.widget in studio.view.children[0].children
    np.testing.assert_allclose(studio.body.points, posed(studio.mesh, studio.animation.pose(0.0)))
    assert studio.snapshot_png().startswith(b"\x89PNG")
    assert "Keyframe Studio" in repr(studio)


def test_studio_rejects_what_is_not_an_animation_or_mesh():
    with pytest.raises(TypeError, match="animation must be a kfanim Animation; got dict"):
        st.Studio(animation={})
    with pytest.raises(TypeError, match="mesh must be a kfanim Mesh; got str"):
        st.Studio(mesh="plane.obj")


# -- scrub and play -------------------------------------------------------------------------
def test_scrubbing_poses_the_mesh_and_moves_both_cursors(studio):
    before = image_bytes(studio)
    studio.frame.value = 60
    assert studio.time == pytest.approx(60 / studio.animation.fps)
    np.testing.assert_allclose(
        studio.body.points, posed(studio.mesh, studio.animation.pose(studio.time)), atol=1e-12
    )
    for cursor in (studio.timeline_cursor, studio.graph_cursor):
        assert cursor.get_xdata()[0] == pytest.approx(studio.time)
    assert image_bytes(studio) != before
    assert "t =  2.00 s" in studio.clock.value


def test_play_drives_the_slider_and_the_picture(studio):
    before = image_bytes(studio)
    for value in (15, 30, 45):
        studio.play.value = value
    assert studio.frame.value == 45
    assert studio.time == pytest.approx(1.5)
    assert image_bytes(studio) != before
    assert studio.last_error is None


def test_clicking_the_timeline_sets_the_time_on_a_frame(studio):
    press(studio, studio.timeline_ax, 2.91, 2.5)  # between two rows: no key there
    assert studio.time == pytest.approx(round(2.91 * 30) / 30)
    assert studio.frame.value == round(2.91 * 30)
    assert studio.selected is None


# -- editing keys ------------------------------------------------------------------------------
def test_add_key_keys_the_chosen_track_at_the_current_time(studio):
    original = studio.animation
    studio.frame.value = 117  # 3.9 s, between two position keys
    value = original["position"](3.9)
    studio.add_button.click()
    track = studio.animation["position"]
    assert len(track) == len(original["position"]) + 1
    index = int(np.argmin(np.abs(track.times - 3.9)))
    assert track.times[index] == pytest.approx(3.9)
    np.testing.assert_allclose(track.values[index], value)
    assert studio.selected == ("position", index)
    assert studio.key_time.value == pytest.approx(3.9)
    assert [f.value for f in studio.key_fields[:3]] == pytest.approx(list(value), abs=1e-6)
    assert original == kf.default_animation()  # the old animation is untouched
    x, y = studio.timeline_keys.get_data()
    assert len(x) == sum(len(t) for t in studio.animation.tracks.values())


def test_delete_key_removes_the_selected_key(studio):
    times = studio.animation["throttle"].times
    studio.select_key("throttle", 2)
    assert studio.track_name == "throttle"
    studio.delete_button.click()
    assert list(studio.animation["throttle"].times) == list(np.delete(times, 2))
    assert studio.selected is None
    assert studio.delete_button.disabled


def test_interpolation_chooser_changes_the_track_and_its_curve(studio):
    studio.track_chooser.value = "orientation"
    assert tuple(studio.interpolation_chooser.options) == kf.Track.INTERPOLATIONS["orientation"]
    assert studio.interpolation_chooser.value == "slerp"
    before = studio.curve_lines[0].get_ydata().copy()
    studio.interpolation_chooser.value = "euler-lerp"
    assert studio.animation["orientation"].interpolation == "euler-lerp"
    assert not np.allclose(studio.curve_lines[0].get_ydata(), before)
    expected = np.degrees(studio.animation["orientation"](studio.curve_lines[0].get_xdata()))
    np.testing.assert_allclose(studio.curve_lines[0].get_ydata(), expected[:, 0])
    assert "euler-lerp" in studio.graph_ax.get_title(loc="left")


def test_key_fields_show_degrees_and_write_radians(studio):
    studio.select_key("orientation", 5)
    track = studio.animation["orientation"]
    assert studio.key_fields[1].value == pytest.approx(np.degrees(track.values[5, 1]), abs=1e-6)
    assert studio.key_fields[0].description == "about y"  # the bundled order is "yxz"
    studio.key_fields[0].value = 30.0
    new = studio.animation["orientation"]
    assert new.values[5, 0] == pytest.approx(np.radians(30.0))
    np.testing.assert_array_equal(new.values[5, 1:], track.values[5, 1:])
    np.testing.assert_array_equal(np.delete(new.values, 5, 0), np.delete(track.values, 5, 0))


def test_key_time_field_moves_the_key(studio):
    studio.select_key("throttle", 1)
    old = studio.animation["throttle"]
    new_time = (old.times[1] + old.times[2]) / 2
    studio.key_time.value = new_time
    assert studio.animation["throttle"].times[1] == pytest.approx(new_time)
    np.testing.assert_array_equal(studio.animation["throttle"].values, old.values)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            lambda s, t: setattr(s.key_time, "value", float(t.times[3])),
            r"track 'position': time = .* is already the time of another key "
            r"\(the one at t = .*\); two keys cannot share a time",
        ),
        (
            lambda s, t: setattr(s.key_time, "value", -1.0),
            r"must be one finite number >= 0 \(seconds\); got -1.0",
        ),
        (
            lambda s, t: setattr(s.key_fields[0], "value", float("nan")),
            r"x = nan: must be a finite",
        ),
    ],
    ids=["time-of-another-key", "negative-time", "nan-value"],
)
def test_an_invalid_edit_shows_its_message_and_keeps_the_animation(studio, edit, message):
    studio.select_key("position", 2)
    before = studio.animation
    track = before["position"]
    edit(studio, track)
    assert re.search(message, studio.last_error), studio.last_error
    assert studio.animation is before
    assert "kfanim-error" in studio.status.value
    assert studio.key_time.value == pytest.approx(track.times[2])  # the fields show the data
    assert studio.key_fields[0].value == pytest.approx(track.values[2, 0])


def test_delete_without_selection_or_last_key_is_refused():
    single = kf.Animation([kf.Track("position", [0.0], [[0.0, 0.0, 0.0]])], name="still")
    app = st.Studio(animation=single)
    try:
        app._on_delete(None)
        assert "select a key first" in app.last_error
        app.select_key("position", 0)
        app.delete_button.click()
        assert "cannot delete key 0: a track needs at least one key" in app.last_error
        assert app.animation is single
    finally:
        app.viewer.close()


def test_an_interpolation_that_cannot_be_built_keeps_the_old_one(studio):
    studio.select_key("position", 0)
    before = studio.animation
    studio._on_interpolation({"new": "no-such-curve"})
    assert "interpolation" in studio.last_error and "no-such-curve" in studio.last_error
    assert studio.animation is before
    assert studio.interpolation_chooser.value == before["position"].interpolation


# -- dragging with the mouse ----------------------------------------------------------------
def pixel(ax, x, y):
    return ax.transData.transform((x, y))


def press(app, ax, x, y, kind="button_press_event"):
    canvas = app.figure.canvas
    px, py = pixel(ax, x, y)
    event = MouseEvent(kind, canvas, px, py, button=1)
    canvas.callbacks.process(kind, event)


def test_the_graph_legend_never_covers_its_title(studio):
    # The legend sits beside the title when there is room; with a long title it moves into
    # the axes. Either way the two do not overlap, for every track and interpolation.
    for name in studio.track_chooser.options:
        studio.track_chooser.value = name
        for interpolation in studio.interpolation_chooser.options:
            studio.interpolation_chooser.value = interpolation
            ax = studio.graph_ax
            renderer = ax.figure.canvas.get_renderer()
            title = ax._left_title.get_window_extent(renderer)
            legend = ax.get_legend().get_window_extent(renderer)
            assert title.width > 0 and legend.width > 0
            assert not legend.overlaps(title), (name, interpolation)
    studio.track_chooser.value = "position"


def test_dragging_a_key_in_the_graph_editor_changes_its_time_and_value(studio):
    studio.figure.canvas.draw()
    track = studio.animation["position"]
    t0, y0 = float(track.times[4]), float(track.values[4, 1])
    press(studio, studio.graph_ax, t0, y0)
    assert studio.selected == ("position", 4)
    target = y0 + 0.5 * (studio.graph_ax.get_ylim()[1] - y0)  # inside the graph
    press(studio, studio.graph_ax, t0 + 0.1, target, "motion_notify_event")
    press(studio, studio.graph_ax, t0 + 0.1, target, "button_release_event")
    moved = studio.animation["position"]
    assert moved.times[4] == pytest.approx(round((t0 + 0.1) * 30) / 30)
    assert moved.values[4, 1] == pytest.approx(target, abs=2e-3)
    np.testing.assert_array_equal(moved.values[4, [0, 2]], track.values[4, [0, 2]])
    assert studio.last_error is None
    assert studio._drag is None


def test_a_graph_key_dragged_past_the_top_stays_at_the_edge_and_the_limits_refit_after(studio):
    """While a key is dragged the graph's limits stay put (the key stays under the pointer);
    past the edge it is held at the edge; after the release the graph fits the new values."""
    studio.figure.canvas.draw()
    track = studio.animation["position"]
    t0, y0 = float(track.times[4]), float(track.values[4, 1])
    press(studio, studio.graph_ax, t0, y0)
    low, high = studio.graph_ax.get_ylim()
    for y in np.linspace(y0, high + 3.0 * (high - low), 12):  # far past the top
        press(studio, studio.graph_ax, t0, y, "motion_notify_event")
        assert studio.graph_ax.get_ylim() == (low, high)
    held = float(studio.animation["position"].values[4, 1])
    assert held == pytest.approx(high, abs=0.01 * (high - low))
    press(studio, studio.graph_ax, t0, high, "button_release_event")
    assert studio._drag is None and studio.graph_ax.get_ylim()[1] > held


def test_dragging_a_key_on_the_timeline_moves_it_in_time(studio):
    studio.figure.canvas.draw()
    throttle = studio.animation["throttle"]
    row = list(studio.animation.tracks).index("throttle")
    t0 = float(throttle.times[2])
    press(studio, studio.timeline_ax, t0, row)
    assert studio.selected == ("throttle", 2)
    press(studio, studio.timeline_ax, t0 + 0.3, row, "motion_notify_event")
    press(studio, studio.timeline_ax, t0 + 0.3, row, "button_release_event")
    assert studio.animation["throttle"].times[2] == pytest.approx(round((t0 + 0.3) * 30) / 30)
    np.testing.assert_array_equal(studio.animation["throttle"].values, throttle.values)


def test_a_timeline_key_dragged_below_the_figure_follows_the_pointers_time(studio):
    """Past the figure's edge there are no axes (matplotlib gives no xdata), but the page has
    captured the pointer: the key keeps following its time, held on its row."""
    studio.figure.canvas.draw()
    throttle = studio.animation["throttle"]
    row = list(studio.animation.tracks).index("throttle")
    t0 = float(throttle.times[2])
    press(studio, studio.timeline_ax, t0, row)
    canvas = studio.figure.canvas
    for dt in (0.1, 0.2, 0.3):
        px, _ = pixel(studio.timeline_ax, t0 + dt, row)
        below = MouseEvent("motion_notify_event", canvas, px, -40.0)  # under the figure
        assert below.inaxes is None and below.xdata is None
        canvas.callbacks.process("motion_notify_event", below)
        assert studio.animation["throttle"].times[2] == pytest.approx(round((t0 + dt) * 30) / 30)
    canvas.callbacks.process(
        "button_release_event", MouseEvent("button_release_event", canvas, px, -40.0, button=1)
    )
    assert studio._drag is None
    np.testing.assert_array_equal(studio.animation["throttle"].values, throttle.values)


# -- onion skin and path --------------------------------------------------------------------
def test_ghosts_are_copies_of_the_mesh_at_the_chosen_times(studio):
    studio.ghost_every.value = 1.0
    times = st.ghost_times(studio.animation.duration, 1.0)
    assert list(times) == [0, 1, 2, 3, 4, 5, 6]
    n = studio.mesh.vertices.shape[0]
    assert studio.ghosts.n_points == n * len(times)
    expected = posed(studio.mesh, studio.animation.pose(3.0))
    np.testing.assert_allclose(studio.ghosts.points[3 * n : 4 * n], expected, atol=1e-12)
    studio.ghost_every.value = 0.0
    assert studio.ghosts.n_points == 0


def test_motion_path_follows_the_position_track(studio):
    times = np.linspace(0, studio.animation.duration, studio.PATH_SAMPLES)
    np.testing.assert_allclose(studio.path.points, studio.animation["position"](times))
    studio.show_path.value = False
    assert not studio.viewer._actors[id(studio.path)].visibility


# -- load and save ---------------------------------------------------------------------------
def default_dict():
    return json.loads(json.dumps(kf.default_animation().to_dict()))


def broken_files():
    data = default_dict()
    text = json.dumps(data)
    cases = {"truncated.json": (text[: len(text) // 2].encode(), "invalid JSON")}
    wrong = default_dict()
    wrong["format"] = "blender-animation"
    cases["format.json"] = (json.dumps(wrong).encode(), "format")
    newer = default_dict()
    newer["version"] = 2
    cases["version.json"] = (json.dumps(newer).encode(), "version")
    nan = default_dict()
    nan["tracks"][0]["values"][1][0] = float("nan")
    cases["nan.json"] = (json.dumps(nan).encode(), "values")
    unknown = default_dict()
    unknown["tracks"][0]["interpolation"] = "cubic-magic"
    cases["interpolation.json"] = (json.dumps(unknown).encode(), "cubic-magic")
    order = default_dict()
    order["tracks"][0]["times"][2] = order["tracks"][0]["times"][1]
    cases["times.json"] = (json.dumps(order).encode(), "increasing")
    short = default_dict()
    short["tracks"][0]["values"][3] = [1.0, 2.0]
    cases["length.json"] = (json.dumps(short).encode(), "values")
    missing = default_dict()
    del missing["tracks"]
    cases["missing.json"] = (json.dumps(missing).encode(), "tracks")
    no_times = default_dict()
    del no_times["tracks"][2]["times"]
    cases["no-times.json"] = (json.dumps(no_times).encode(), "times")
    extra = default_dict()
    extra["colour"] = "red"
    cases["extra.json"] = (json.dumps(extra).encode(), "colour")
    cases["big.json"] = (b" " * (st.Studio.MAX_ANIMATION_BYTES + 1), "too large")
    return cases


@pytest.mark.parametrize("name", list(broken_files()))
def test_a_bad_animation_upload_leaves_the_animation_unchanged(studio, name):
    data, expected = broken_files()[name]
    before = studio.animation
    studio.frame.value = 30
    upload(studio.animation_upload, data, name)
    assert studio.last_error is not None and name in studio.last_error
    assert expected in studio.last_error, studio.last_error
    assert studio.animation is before
    assert studio.animation_upload.idle  # ready for the next try
    assert studio.frame.value == 30


def test_a_good_upload_replaces_the_animation(studio):
    new = short_animation(fps=24.0, duration=2.0)
    upload(studio.animation_upload, json.dumps(new.to_dict()).encode(), "short.json")
    assert studio.last_error is None, studio.last_error
    assert studio.animation == new
    assert studio.play.interval == round(1000 / 24)
    assert studio.frame.max == 48
    assert list(studio.track_chooser.options) == ["position", "orientation"]
    assert "loaded short.json" in studio.status.value


def test_the_download_link_holds_the_current_animation(studio):
    studio.frame.value = 100
    studio.add_button.click()
    match = re.search(
        r'download="([^"]+)" href="data:application/json;base64,([^"]+)"', studio.download.value
    )
    assert match and match.group(1) == "loop-the-loop.json"
    saved = kf.loads_animation(base64.b64decode(match.group(2)), source="download")
    assert saved == studio.animation


def test_the_bundled_default_button_starts_over(studio):
    studio.select_key("throttle", 1)
    studio.delete_button.click()
    assert studio.animation != kf.default_animation()
    studio.default_button.click()
    assert studio.animation == kf.default_animation()
    assert studio.selected is None


TETRAHEDRON_OBJ = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


@pytest.mark.parametrize(
    ("name", "data", "message"),
    [
        ("bad.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", r"bad\.obj"),
        ("empty.stl", b"", r"empty\.stl"),
        ("noise.ply", bytes(range(256)) * 4, r"noise\.ply"),
        ("notes.txt", b"hello", r"notes\.txt: a mesh file must end in \.obj, \.ply, \.stl"),
        ("huge.obj", b"#" * (st.Studio.MAX_MESH_BYTES + 1), r"huge\.obj: the file is too large"),
    ],
)
def test_a_bad_mesh_upload_leaves_the_mesh_unchanged(studio, name, data, message):
    mesh, points = studio.mesh, studio.body.points.copy()
    upload(studio.mesh_upload, data, name)
    assert studio.last_error is not None and re.search(message, studio.last_error), (
        studio.last_error
    )
    assert "kfanim-studio-" not in studio.last_error  # no temporary path in the message
    assert studio.mesh is mesh
    np.testing.assert_array_equal(studio.body.points, points)
    assert studio.mesh_upload.idle


def test_a_good_mesh_upload_replaces_the_render_model(studio):
    studio.frame.value = 45
    upload(studio.mesh_upload, TETRAHEDRON_OBJ, "tetra.obj")
    assert studio.last_error is None, studio.last_error
    assert studio.mesh.vertices.shape == (4, 3)
    np.testing.assert_allclose(studio.body.points, posed(studio.mesh, studio.animation.pose(1.5)))
    studio.frame.value = 90
    np.testing.assert_allclose(studio.body.points, posed(studio.mesh, studio.animation.pose(3.0)))


def test_render_button_writes_a_gif_with_duration_times_fps_frames():
    app = st.Studio(animation=short_animation(fps=8.0, duration=1.0))
    try:
        app.RENDER_SIZE = (64, 48)
        app.render_button.click()
        assert app.renderer.job.wait(60)
        assert app.last_error is None, app.last_error
        frames = iio.imread(app.last_render, index=None)
        assert frames.shape[:3] == (8, 48, 64)
        assert app.render_progress.value == app.render_progress.max == 8
        assert 'href="data:image/gif;base64,' in app.render_link.value
        assert not app.render_button.disabled
    finally:
        app.viewer.close()


# -- uploads through the upload button (kfanim.widgets._upload.FileButton) ------------------
def browser_refuses(button, name: str, size: int) -> None:
    """What the button's JavaScript sends for a file over ``max_bytes``: its name and size."""
    button._handle_custom_msg({"event": "refused", "name": name, "size": size}, [])


def test_each_upload_button_has_the_studio_limit_for_its_files(studio):
    assert studio.animation_upload.max_bytes == st.Studio.MAX_ANIMATION_BYTES == 1_000_000
    assert studio.mesh_upload.max_bytes == st.Studio.MAX_MESH_BYTES == 20_000_000
    assert studio.animation_upload.accept == ".json"
    assert studio.mesh_upload.accept == ".obj,.ply,.stl"
    assert studio.animation_upload.description == "Load animation"
    assert studio.mesh_upload.description == "Load mesh"
    # every piece fits in one websocket message of the servers (10 MiB)
    assert studio.mesh_upload.chunk_bytes < 10 * 2**20


def test_a_file_refused_in_the_browser_gets_the_kernels_own_message(studio):
    limit = st.Studio.MAX_ANIMATION_BYTES
    with pytest.raises(kf.KeyframeError) as kernel:
        studio.load_animation_bytes(b" " * (limit + 1), "big.json")  # the kernel-side check
    kernel_message = studio.last_error
    assert str(kernel.value) == kernel_message
    before = studio.animation
    browser_refuses(studio.animation_upload, "big.json", limit + 1)
    assert studio.last_error == kernel_message
    assert kernel_message == (
        "load an animation file: big.json: the file is too large: 1,000,001 bytes; "
        "the studio takes at most 1,000,000"
    )
    browser_refuses(studio.animation_upload, "film.json", 50 * 2**20)
    assert studio.last_error == (
        "load an animation file: film.json: the file is too large: 52,428,800 bytes; "
        "the studio takes at most 1,000,000"
    )
    assert studio.animation is before and studio.animation_upload.idle
    browser_refuses(studio.mesh_upload, "scan.stl", 50 * 2**20)
    assert studio.last_error == (
        "load a mesh file: scan.stl: the file is too large: 52,428,800 bytes; "
        "the studio takes at most 20,000,000"
    )


def test_uploads_keep_working_after_a_refusal_and_a_broken_file(studio):
    browser_refuses(studio.animation_upload, "film.json", 50 * 2**20)
    upload(studio.animation_upload, b'{"format": "kfanim-animation", "version": 1', "cut.json")
    assert "cut.json" in studio.last_error
    new = short_animation(fps=24.0, duration=2.0)
    upload(studio.animation_upload, json.dumps(new.to_dict()).encode(), "short.json")
    assert studio.last_error is None and studio.animation == new
    assert "loaded short.json" in studio.status.value


def test_a_file_arrives_in_pieces_and_is_joined_in_order(studio):
    button = studio.animation_upload
    button.chunk_bytes = 100
    data = json.dumps(short_animation(duration=3.0).to_dict()).encode()
    assert len(data) > 300  # several pieces
    seen = []
    button.on_upload(seen.append)
    upload(button, data, "pieces.json")
    assert seen[0].content == data and seen[0].size == len(data) and seen[0].refused is None
    assert studio.animation == short_animation(duration=3.0) and button.idle


@pytest.mark.parametrize(
    ("messages", "expected"),
    [
        # a browser that ignores max_bytes: the kernel refuses on the size it is told
        ([({"size": 2_000_000, "offset": 0}, b"{")], "the file is too large: 2,000,000 bytes"),
        ([({"size": 10, "offset": 4}, b"{}")], "its pieces arrived out of order"),
        ([({"size": 2, "offset": 0}, b"{}  ")], "more bytes arrived than the file holds"),
        ([({"size": -1, "offset": 0}, b"{}")], "the browser sent no file size"),
    ],
)
def test_the_kernel_checks_what_the_browser_sends(studio, messages, expected):
    before = studio.animation
    for fields, piece in messages:
        content = {"event": "chunk", "id": 7, "name": "odd.json", **fields}
        studio.animation_upload._handle_custom_msg(content, [memoryview(piece)])
    assert studio.last_error.startswith("load an animation file: odd.json: "), studio.last_error
    assert expected in studio.last_error
    assert studio.animation is before and studio.animation_upload.idle


def test_a_mesh_arrives_through_its_button(studio):
    studio.mesh_upload.chunk_bytes = 16
    upload(studio.mesh_upload, TETRAHEDRON_OBJ, "tetra.obj")
    assert studio.last_error is None, studio.last_error
    assert studio.mesh.vertices.shape == (4, 3)


# -- rendering in the background ------------------------------------------------------------
def gif_durations(path) -> list[int]:
    """Each frame's delay in ms as Pillow reads the GIF (the oracle: not kfanim's writer)."""
    from PIL import Image

    with Image.open(path) as image:
        durations = []
        for index in range(image.n_frames):
            image.seek(index)
            durations.append(image.info["duration"])
    return durations


def run_in_loop(app, scenario):
    """Run ``scenario(app)`` (a coroutine function) in an event loop, as the kernel runs the
    widgets' messages: the render's progress and its end are handed to that loop."""
    import asyncio

    return asyncio.run(scenario(app))


def test_the_studio_stays_live_while_it_renders():
    import asyncio
    import threading

    app = st.Studio()
    owner = threading.current_thread()
    progress_threads = set()
    show = app.renderer._show_progress

    def spy(done, total):
        progress_threads.add(threading.current_thread())
        show(done, total)

    app.renderer._show_progress = spy

    async def scrub_while_rendering(app):
        job = app.start_render(".gif", size=(96, 72))
        assert app.render_button.disabled and app.cancel_button.layout.display is None
        edits = []
        while not job.finished.is_set():
            frame = (app.frame.value + 7) % app.frame.max
            app.frame.value = frame  # a widget change processed during the render
            pose = app.animation.pose(frame / app.animation.fps)
            np.testing.assert_allclose(app.body.points, posed(app.mesh, pose))
            edits.append(app.render_progress.value)
            await asyncio.sleep(0.02)
        return job, edits

    try:
        job, edits = run_in_loop(app, scrub_while_rendering)
        frames = 180
        assert job.error is None and job.path == app.last_render and job.path.exists()
        in_between = [p for p in edits if 0 < p < frames]
        assert len(set(in_between)) >= 5, edits  # edits were shown while the progress advanced
        assert edits == sorted(edits)
        assert app.render_progress.value == app.render_progress.max == frames
        assert progress_threads == {owner}  # the widgets are updated in the kernel's loop
        assert len(gif_durations(job.path)) == frames
        for index in (0, 90, 179):  # real pictures: white background, a dark airplane
            gray = np.asarray(iio.imread(job.path, index=index))[..., :3].mean(axis=-1)
            assert np.mean(gray > 230) > 0.5 and np.mean(gray < 160) > 0.001, index
        live = app.viewer.pixels().mean(axis=-1)
        assert np.mean(live > 230) > 0.5 and np.mean(live < 160) > 0.001
        assert 'href="data:image/gif;base64,' in app.render_link.value
        assert not app.render_button.disabled and app.cancel_button.layout.display == "none"
        assert app.status.value.startswith('<span class="kfanim-info">rendered loop-the-loop.gif')
    finally:
        app.viewer.close()


def test_cancel_stops_the_render_promptly_and_offers_no_file():
    import asyncio

    app = st.Studio()

    async def cancel_after_three_frames(app):
        job = app.start_render(".gif", size=(96, 72))
        while app.render_progress.value < 3:
            await asyncio.sleep(0.005)
        app.cancel_button.click()
        at_cancel = app.render_progress.value
        while not job.finished.is_set():
            await asyncio.sleep(0.005)
        return job, at_cancel

    try:
        app.render_link.value = "an older link"
        job, at_cancel = run_in_loop(app, cancel_after_three_frames)
        assert isinstance(job.error, st.render.RenderCancelled) and job.path is None
        job.thread.join(5)
        assert not job.thread.is_alive()
        assert job.frames_done <= at_cancel + 2 < 180  # stopped within a frame or two
        assert list(Path(app._scratch.name).iterdir()) == []  # no file, no partial file
        assert app.render_link.value == "" and app.last_render is None
        assert app.status.value == (
            '<span class="kfanim-info">render cancelled: no file was written</span>'
        )
        assert not app.render_button.disabled and app.cancel_button.layout.display == "none"
        job = app.start_render(".gif", size=(32, 24))  # and the next render works
        assert job.wait(60) and job.path.exists() and app.last_render == job.path
    finally:
        app.viewer.close()


def test_a_second_render_while_one_runs_is_refused():
    app = st.Studio(animation=short_animation(fps=8.0, duration=1.0))
    try:
        job = app.start_render(".gif", size=(32, 24))
        with pytest.raises(kf.KeyframeError, match="a render is running already"):
            app.start_render(".gif", size=(32, 24))
        assert job.wait(60) and job.error is None
    finally:
        app.viewer.close()


@pytest.mark.parametrize(("fps", "duration"), [(30.0, 6.0), (24.0, 2.0), (25.0, 1.0)])
def test_gif_frame_delays_average_one_over_fps(fps, duration):
    """GIF delays are whole centiseconds: alternated, they average 1/fps (30 fps: 3, 3, 4 cs).
    Over any 3 frames the time is within 1 cs of 3/fps; over the whole file it is exact."""
    animation = (
        kf.default_animation() if fps == 30.0 else short_animation(fps=fps, duration=duration)
    )
    app = st.Studio(animation=animation)
    try:
        job = app.start_render(".gif", size=(48, 36))
        assert job.wait(120) and job.error is None, job.error
        durations = np.array(gif_durations(job.path), dtype=float)  # ms, as Pillow reads them
        frames = round(duration * fps)
        assert len(durations) == frames
        assert set(durations) <= {10 * np.floor(100 / fps), 10 * np.ceil(100 / fps)}
        window = np.convolve(durations, np.ones(3), mode="valid")
        assert np.all(np.abs(window - 3000.0 / fps) <= 10.0), window
        assert durations.sum() == pytest.approx(1000.0 * frames / fps, abs=1e-9)
    finally:
        app.viewer.close()


# -- the helpers the studio shows --------------------------------------------------------------
def test_helpers():
    animation = kf.default_animation()
    expected = np.unique(np.concatenate([t.times for t in animation.tracks.values()]))
    np.testing.assert_array_equal(st.key_times(animation), expected)
    assert st.component_labels(animation["position"]) == ["x", "y", "z"]
    assert st.component_labels(animation["scale"]) == ["s"]
    assert st.component_labels(animation["throttle"]) == ["throttle"]
    assert st.component_labels(animation["orientation"]) == ["about y", "about x", "about z"]
    angles = np.array([0.1, -2.0, 3.0])
    orientation = animation["orientation"]
    np.testing.assert_allclose(st.to_display(orientation, angles), np.degrees(angles))
    np.testing.assert_allclose(
        st.from_display(orientation, st.to_display(orientation, angles)), angles
    )
    np.testing.assert_array_equal(st.to_display(animation["position"], angles), angles)
    assert st.snap_time(0.51, 10) == pytest.approx(0.5)
    assert st.snap_time(-0.2, 30) == 0.0
    assert list(st.ghost_times(6.0, 0.0)) == []
    assert len(st.ghost_times(6.0, 0.01, limit=16)) == 16
    assert list(st.ghost_times(2.0, 0.5)) == [0, 0.5, 1.0, 1.5, 2.0]


def test_follow_puts_the_camera_on_the_object_and_back(studio):
    overview = studio.viewer.plotter.camera.position
    studio.follow.value = True
    studio.frame.value = 75
    position = studio.animation.pose(2.5)[:3, 3]
    np.testing.assert_allclose(studio.viewer.plotter.camera.focal_point, position, atol=1e-9)
    studio.follow.value = False
    np.testing.assert_allclose(studio.viewer.plotter.camera.position, overview, atol=1e-9)


def test_widget_callbacks_on_another_thread_edit_the_scene_in_its_own():
    """JupyterLab 4.6 runs widget callbacks on a kernel subshell thread, cells on the main one.

    OpenGL belongs to the thread that made the viewer: a callback on another thread hands its
    scene edits (points, camera, render) to that thread's event loop, a burst costs one render,
    and the picture is a real scene showing the pose at the slider's frame.
    """
    import asyncio
    import threading

    from kfanim.widgets.application import keypress_explorer

    async def main():
        owner = threading.current_thread()
        studio, explorer = st.Studio(), keypress_explorer()
        try:
            apps = (studio, explorer)
            renders, edits = [], set()  # (app index, thread) of every render; edit threads
            for index, app in enumerate(apps):
                render_window, set_points = app.viewer._render_window, app.viewer.set_points

                def spy(index=index, render_window=render_window):
                    renders.append((index, threading.current_thread()))
                    render_window()

                def edit(poly, points, set_points=set_points):
                    edits.add(threading.current_thread())
                    set_points(poly, points)

                app.viewer._render_window, app.viewer.set_points = spy, edit

            def scrub(frames):
                for frame in frames:
                    studio.frame.value = frame
                    explorer.frame.value = frame
                studio.ghost_every.value = 1.0  # ghosts: a scene edit of another callback
                explorer.on_key({"type": "keydown", "key": "w"})

            worker = threading.Thread(target=scrub, args=((20, 40, 80),))
            worker.start()
            worker.join()
            assert renders == [] and edits == set()  # the other thread touched no scene
            await asyncio.sleep(0.1)
            assert {thread for _, thread in renders} == {owner} and edits == {owner}
            assert [index for index, _ in renders].count(0) == 2  # one for the burst, one ghosts
            assert [index for index, _ in renders].count(1) == 2  # one for the burst, one key
            shown = [
                (studio, studio.body, studio.mesh, np.eye(3)),
                (explorer, explorer.render_model, explorer.original, explorer.nudge),
            ]
            for app, body, mesh, nudge in shown:
                pose = app.animation.pose(80 / app.animation.fps)
                R, t = pose[:3, :3] @ nudge, pose[:3, 3]
                np.testing.assert_allclose(body.points, mesh.vertices @ R.T + t, atol=1e-9)
                picture = app.viewer.pixels()
                assert picture.mean() > 200 and picture.std() > 5  # white with a scene, no garbage
            ghosts = st.ghost_times(studio.animation.duration, 1.0, studio.MAX_GHOSTS)
            assert studio.ghosts.n_points == studio.mesh.vertices.shape[0] * ghosts.size > 0
            assert studio.last_error is None and explorer.last_error is None
        finally:
            studio.viewer.close()
            explorer.viewer.close()

    asyncio.run(main())


def test_the_latency_benchmark_runs():
    from benchmarks import bench_studio
    from benchmarks._harness import Latency

    rows = bench_studio.run(quick=True)
    assert [row.name for row in rows][0] == "studio: time slider -> 3D view + timeline"
    assert all(isinstance(row, Latency) and row.target_ms == 50.0 for row in rows)
    assert all(row.median_ms > 0 for row in rows)  # timed, not judged: speed is make bench's


# -- the Play button and the frame slider are linked in the page --------------------------------
@pytest.mark.parametrize("make", [st.Studio, kf.widgets.application.keypress_explorer])
def test_plays_value_from_the_page_is_not_copied_back_into_the_slider(make):
    """The page's link moves the slider with Play (and Play with the slider) and both models
    send their value. A Play value the kernel copied into the slider went back to the page as
    the kernel's change, after the page had moved on: an older frame set the slider back. Only
    a Play value set in Python moves the slider in the kernel."""
    from test_widgets_edges import RecordingComm

    app = make()
    try:
        app.frame.comm, app.play.comm = slider, _ = RecordingComm(), RecordingComm()
        app.play.set_state({"value": 12})  # the page: the link sends Play's value first ...
        assert [m for m in slider.sent if m.get("method") == "update"] == []
        app.frame.set_state({"value": 12})  # ... then the slider's
        assert [m for m in slider.sent if m.get("method") == "update"] == []
        assert app.frame.value == 12 and app.time == pytest.approx(12 / app.animation.fps)
        app.play.value = 20  # Python's Play value: the kernel moves the slider, and says so
        assert app.frame.value == 20 and slider.shown() == 20
        assert app.time == pytest.approx(20 / app.animation.fps)
        assert app.last_error is None
    finally:
        app.viewer.close()
