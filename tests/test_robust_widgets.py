"""Every edit is a transaction: random control sequences on the Studio and on every explorer.

A step sets a control from a script (valid, boundary, NaN, inf, huge, None, wrong type),
presses a button, adds, deletes or moves a key, uploads a file or presses "Bundled default".
After each step: nothing but traitlets' own ``TraitError`` (the widget library refusing an
assignment) escapes; a refused step leaves the state exactly as it was, with a message that
names the step; the controls show the state; and "Bundled default" always recovers.
"""

from __future__ import annotations

import json
import math

import ipywidgets
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from matplotlib.backend_bases import MouseEvent
from traitlets import TraitError
from widget_helpers import upload

import kfanim as kf
from kfanim import studio as studio_module
from kfanim import widgets
from kfanim.widgets._base import EditRefused, same_state

FEW = settings(max_examples=6, deadline=None, suppress_health_check=list(HealthCheck))

WEIRD = [
    math.nan,
    math.inf,
    -math.inf,
    1e308,
    -1e308,
    1e300,
    -1.0,
    0.0,
    1e-12,
    None,
    "x",
    [1.0],
    True,
]

EXPLORERS = sorted(n for n in widgets.__all__ if n.endswith(("_explorer", "_inline")))


# -- helpers -----------------------------------------------------------------------------------
def default_dict() -> dict:
    return json.loads(json.dumps(kf.default_animation().to_dict()))


def animation_files() -> dict[str, bytes]:
    """Good and broken animation files, by name."""
    short = kf.Animation(
        [
            kf.Track("position", [0.0, 1.0], [[0, 0, 0], [1, 0.5, 0]], interpolation="linear"),
            kf.Track("orientation", [0.0, 1.0], [[0, 0, 0], [0, 1.0, 0]]),
        ],
        fps=8.0,
        name="short",
    )
    files = {"short.json": json.dumps(short.to_dict()).encode()}
    files["default.json"] = json.dumps(default_dict()).encode()
    text = json.dumps(default_dict())
    files["truncated.json"] = text[: len(text) // 2].encode()
    files["binary.json"] = bytes(range(256))
    late = default_dict()
    late["tracks"][0]["times"][-1] = 1e308
    files["late-key.json"] = json.dumps(late).encode()
    huge = default_dict()
    huge["tracks"][0]["values"][1] = [1e300, 0.0, 0.0]
    files["huge-value.json"] = json.dumps(huge).encode()
    many = default_dict()
    many["fps"] = 1e9
    files["many-frames.json"] = json.dumps(many).encode()
    empty = default_dict()
    empty["tracks"] = []
    files["no-tracks.json"] = json.dumps(empty).encode()
    for field in ("name",):
        surrogate = default_dict()
        surrogate[field] = "loop \ud800"
        files["surrogate.json"] = json.dumps(surrogate).encode()  # \ud800 escaped: valid JSON
    track = default_dict()
    track["tracks"][1]["name"] = "spin\udfff"
    files["surrogate-track.json"] = json.dumps(track).encode()
    files["name-\ud800.json"] = json.dumps(short.to_dict()).encode()
    return files


FILES = animation_files()
MESHES = {
    "tetra.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    "bad.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    "huge.obj": b"v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n",
    "notes.txt": b"hello",
}


def assign(widget, value) -> bool:
    """Set ``widget.value`` from a script; False when traitlets refuses (TraitError)."""
    try:
        widget.value = value
    except TraitError:
        return False
    return True


def mouse(figure, kind: str, x: float, y: float) -> None:
    """A synthesized mouse event at figure fraction (x, y)."""
    width, height = figure.canvas.get_width_height()
    event = MouseEvent(kind, figure.canvas, x * width, y * height, button=1)
    figure.canvas.callbacks.process(kind, event)


# -- the Studio --------------------------------------------------------------------------------
def studio_shows_its_state(app: studio_module.Studio) -> None:
    """The controls show the state (what a refused edit must leave behind, too)."""
    animation = app.animation
    assert app.frame.max == app.last_frame == studio_module.last_frame(animation)
    assert app.frame.value == min(app.last_frame, round(app.time * animation.fps))
    assert 0.0 <= app.time <= animation.duration
    assert app.track_chooser.value == app.track_name
    assert app.interpolation_chooser.value == app.track.interpolation
    if app.selected is None:
        assert app.key_time.disabled
    else:
        name, index = app.selected
        track = animation.tracks[name]
        assert app.key_time.value == pytest.approx(round(float(track.times[index]), 6))
        shown = studio_module.to_display(track, track.values[index])
        for k in range(track.dimension):
            assert app.key_fields[k].value == pytest.approx(round(float(shown[k]), 6))
    studio_module.check_animation(animation)


def studio_steps():
    """One step on the Studio, as (label, function of the studio)."""
    numbers = st.one_of(
        st.sampled_from(WEIRD), st.floats(-10.0, 10.0), st.integers(-5, 500), st.floats()
    )
    fields = st.sampled_from(["frame", "play", "key_time", "key0", "key1", "key2", "ghost_every"])
    set_field = st.tuples(st.just("set"), fields, numbers)
    choose = st.tuples(
        st.just("choose"),
        st.sampled_from(["track_chooser", "interpolation_chooser"]),
        st.one_of(
            st.none(),
            st.sampled_from(
                ["position", "orientation", "throttle", "linear", "hermite", "slerp", "bspline"]
            ),
        ),
    )
    select = st.tuples(
        st.just("select"),
        st.sampled_from(["position", "orientation", "scale", "throttle", "nope", None]),
        st.one_of(st.integers(-2, 8), st.none(), st.just(1.5)),
    )
    press = st.tuples(
        st.just("press"), st.sampled_from(["add", "delete", "default", "path", "follow"]), st.none()
    )
    files = st.tuples(st.just("upload"), st.sampled_from(sorted(FILES)), st.none())
    meshes = st.tuples(st.just("mesh"), st.sampled_from(sorted(MESHES)), st.none())
    drag = st.tuples(
        st.just("drag"),
        st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0)),
        st.tuples(st.floats(-0.2, 1.2), st.floats(-0.2, 1.2)),
    )
    api = st.tuples(
        st.just("api"),
        st.sampled_from(["set_time", "move_key", "set_interpolation", "set_ghosts"]),
        numbers,
    )
    return st.one_of(set_field, choose, select, press, files, meshes, drag, api)


def run_studio_step(app, step) -> str:
    """Do one step; returns "refused by traitlets", "refused" or "done"."""
    kind, what, value = step
    if kind == "set":
        widget = {
            "frame": app.frame,
            "play": app.play,
            "key_time": app.key_time,
            "ghost_every": app.ghost_every,
        }.get(what) or app.key_fields[int(what[-1])]
        return "done" if assign(widget, value) else "refused by traitlets"
    if kind == "choose":
        return "done" if assign(getattr(app, what), value) else "refused by traitlets"
    if kind == "select":
        try:
            app.select_key(what, value)
        except EditRefused:
            return "refused"
        return "done"
    if kind == "press":
        if what in ("path", "follow"):
            widget = app.show_path if what == "path" else app.follow
            widget.value = not widget.value
        else:
            {"add": app.add_button, "delete": app.delete_button, "default": app.default_button}[
                what
            ].click()
        return "done"
    if kind == "upload":
        upload(app.animation_upload, FILES[what], what)
        return "done"
    if kind == "mesh":
        upload(app.mesh_upload, MESHES[what], what)
        return "done"
    if kind == "drag":
        (x0, y0), (x1, y1) = what, value
        mouse(app.figure, "button_press_event", x0, y0)
        mouse(app.figure, "motion_notify_event", x1, y1)
        mouse(app.figure, "button_release_event", x1, y1)
        return "done"
    try:
        if what == "move_key":
            app.move_key(time=value)
        else:
            getattr(app, what)(value)
    except EditRefused:
        return "refused"
    return "done"


def check_studio_step(app, step, before, messages_before) -> str:
    outcome = run_studio_step(app, step)
    after = app.state_snapshot()
    shown_error = app._messages != messages_before and app.last_error is not None
    if outcome in ("refused", "refused by traitlets") or shown_error:
        if outcome != "refused by traitlets":
            assert app.last_error, step
        assert same_state(before, after), (step, app.last_error)
        outcome = outcome if outcome != "done" else "refused"
    elif not same_state(before, after):  # a change went through: no stale warning
        assert app.last_error is None, (step, app.last_error)
    assert app.animation_upload.idle and app.mesh_upload.idle
    studio_shows_its_state(app)
    return outcome


def scrubbing_works(app) -> None:
    """Scrubbing to other frames works (and, being a change, clears any older warning)."""
    first = 1 if app.frame.value != 1 else 2
    for frame in (first, 0, app.last_frame // 2, app.last_frame):
        app.frame.value = frame
        assert app.last_error is None, app.last_error
        assert app.time == pytest.approx(min(frame / app.animation.fps, app.animation.duration))


@pytest.fixture(scope="module")
def shared_studio():
    app = studio_module.Studio()
    yield app
    app.viewer.close()


OUTCOMES: dict[str, int] = {}


@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
@given(steps=st.lists(studio_steps(), min_size=1, max_size=12))
def test_random_studio_sessions_are_transactions(shared_studio, steps):
    app = shared_studio
    for step in steps:
        outcome = check_studio_step(app, step, app.state_snapshot(), app._messages)
        OUTCOMES[f"studio {outcome}"] = OUTCOMES.get(f"studio {outcome}", 0) + 1
    app.default_button.click()
    assert app.last_error is None, app.last_error
    assert app.animation == kf.default_animation() and app.selected is None
    studio_shows_its_state(app)
    scrubbing_works(app)


# -- the explorers -----------------------------------------------------------------------------
_BUILT: dict[str, object] = {}


def explorer(name: str):
    """One explorer per factory for the module (built on first use)."""
    if name not in _BUILT:
        _BUILT[name] = getattr(widgets, name)()
    return _BUILT[name]


@pytest.fixture(scope="module", autouse=True)
def close_explorers():
    yield
    for built in _BUILT.values():
        viewer = getattr(built, "viewer", None)
        if viewer is not None:
            viewer.close()
    _BUILT.clear()


def controls_of(ex) -> dict:
    controls = dict(getattr(ex, "controls", {}))
    if isinstance(ex, widgets.KeyPressExplorer):
        controls = {"frame": ex.frame, "play": ex.play}
    return controls


def explorer_steps(ex):
    controls = controls_of(ex)
    names = sorted(controls)
    values = st.one_of(st.sampled_from(WEIRD), st.floats(-400.0, 400.0), st.integers(-3, 40))

    def value_for(name):
        widget = controls[name]
        if isinstance(widget, ipywidgets.Button):
            return st.just("click")
        choices = list(getattr(widget, "options", ()))
        if choices:
            options = [c[1] if isinstance(c, tuple) else c for c in choices]
            return st.one_of(st.sampled_from(options), st.none(), values)
        if isinstance(widget, ipywidgets.FloatSlider | ipywidgets.IntSlider):
            return st.one_of(
                st.sampled_from([widget.min, widget.max]),
                st.floats(float(widget.min), float(widget.max)),
                values,
            )
        return values

    set_control = st.sampled_from(names).flatmap(lambda n: st.tuples(st.just(n), value_for(n)))
    drag = st.tuples(
        st.just("<drag>"),
        st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(-0.1, 1.1), st.floats()),
    )
    key = st.tuples(st.just("<key>"), st.sampled_from([*widgets.KEY_BINDINGS, "z", "", "Enter"]))
    options = [set_control]
    if getattr(ex, "figure", None) is not None and hasattr(ex, "_on_press"):
        options.append(drag)
    if isinstance(ex, widgets.KeyPressExplorer):
        options.append(key)
    return st.one_of(*options)


def run_explorer_step(ex, step) -> str:
    name, value = step
    if name == "<drag>":
        x0, y0, x1, y1 = value
        y1 = y1 if math.isfinite(y1) else 0.5
        mouse(ex.figure, "button_press_event", x0, y0)
        mouse(ex.figure, "motion_notify_event", x1, min(max(y1, -1.0), 2.0))
        mouse(ex.figure, "button_release_event", x1, 0.5)
        return "done"
    if name == "<key>":
        ex.on_key({"type": "keydown", "key": value})
        return "done"
    widget = controls_of(ex)[name]
    if value == "click":
        widget.click()
        return "done"
    return "done" if assign(widget, value) else "refused by traitlets"


@pytest.mark.parametrize("name", EXPLORERS)
def test_random_control_sequences_on_every_explorer_are_transactions(name):
    ex = explorer(name)

    @FEW
    @given(steps=st.lists(explorer_steps(ex), min_size=1, max_size=10))
    def sessions(steps):
        for step in steps:
            before, messages = ex.state_snapshot(), ex._messages
            outcome = run_explorer_step(ex, step)
            after = ex.state_snapshot()
            if outcome == "refused by traitlets" or (
                ex._messages != messages and ex.last_error is not None
            ):
                assert same_state(before, after), (step, ex.last_error)
                if outcome == "done":
                    outcome = "refused"
                    assert ex.last_error.strip(), step
            key = f"explorers {outcome}"
            OUTCOMES[key] = OUTCOMES.get(key, 0) + 1
        assert ex.snapshot_png()[:4] == b"\x89PNG"

    sessions()


# -- regressions: one per defect of the issue ----------------------------------------------------
@pytest.fixture
def app():
    studio = studio_module.Studio()
    yield studio
    studio.viewer.close()


def test_regression_key_time_1e308_is_refused_and_scrubbing_still_works(app):
    app.select_key("position", 2)
    before = app.state_snapshot()
    app.key_time.value = 1e308  # used to raise OverflowError in last_frame after the swap
    assert "move key 3 of position" in app.last_error
    assert f"{studio_module.MAX_KEY_TIME:g} s" in app.last_error
    assert same_state(before, app.state_snapshot())
    assert app.key_time.value == pytest.approx(app.animation["position"].times[2])
    scrubbing_works(app)


def test_regression_key_times_are_bounded_by_the_documented_maximum(app):
    app.select_key("position", 4)
    app.move_key(time=studio_module.MAX_KEY_TIME / 100)  # far, but within the bound: fine
    assert app.last_error is None and app.frame.max == app.last_frame
    with pytest.raises(EditRefused, match=f"latest key time, {studio_module.MAX_KEY_TIME:g} s"):
        app.move_key(time=studio_module.MAX_KEY_TIME + 1)
    assert "MAX_KEY_TIME" in studio_module.check_animation.__doc__


def test_regression_an_invalid_key_value_keeps_animation_and_fields(app):
    app.select_key("position", 1)
    before = app.state_snapshot()
    for bad in (math.nan, math.inf, 1e300):
        app.key_fields[0].value = bad
        assert app.last_error and app.last_error.startswith(("x = ", "move key 2 of position"))
        assert same_state(before, app.state_snapshot())
        studio_shows_its_state(app)


def test_regression_a_lone_surrogate_name_is_refused_and_the_studio_keeps_working(app):
    before = app.state_snapshot()
    app.frame.value = 30
    before = app.state_snapshot()
    upload(app.animation_upload, FILES["surrogate.json"], "surrogate.json")
    assert "UTF-8" in app.last_error and "surrogate.json" in app.last_error
    assert same_state(before, app.state_snapshot()) and app.frame.value == 30
    app.frame.value = 40  # every redraw used to fail from here on
    assert app.last_error is None
    upload(app.animation_upload, FILES["name-\ud800.json"], "name-\ud800.json")  # file name
    assert app.last_error is None and app.animation.name == "short"
    assert "\\ud800" in app.status.value  # shown, escaped, never a codec error
    app.status.value.encode("utf-8")
    app.default_button.click()
    assert app.last_error is None and app.animation == kf.default_animation()


def test_regression_a_refused_upload_leaves_the_frame_slider_in_step(app):
    app.frame.value = 100
    for name in ("late-key.json", "many-frames.json", "huge-value.json", "no-tracks.json"):
        upload(app.animation_upload, FILES[name], name)
        assert app.last_error and "load an animation file" in app.last_error, name
        assert app.frame.value == 100 and app.frame.max == app.last_frame == 180
        assert app.animation == kf.default_animation()
    scrubbing_works(app)


def test_regression_a_failure_after_the_swap_restores_everything(app, monkeypatch):
    app.frame.value = 20
    app.select_key("position", 1)
    before = app.state_snapshot()
    camera = app.viewer.plotter.camera_position

    def broken():
        raise RuntimeError("the scene could not be framed")

    monkeypatch.setattr(app, "_frame_camera", broken)
    upload(app.animation_upload, FILES["short.json"], "short.json")
    assert "RuntimeError: the scene could not be framed" in app.last_error
    assert same_state(before, app.state_snapshot())
    assert app.viewer.plotter.camera_position == camera
    monkeypatch.undo()
    studio_shows_its_state(app)
    scrubbing_works(app)


def test_regression_bundled_default_recovers_from_any_state(app):
    class Broken(kf.Animation):
        def pose(self, t):
            raise OverflowError("a pose that cannot be computed")

    # a state no edit can make (every redraw fails): the default still recovers
    app.animation = Broken(kf.default_animation().tracks, fps=30.0, name="broken")
    app.selected = ("nope", 7)
    app.frame.value = 3
    assert "OverflowError" in app.last_error
    app.default_button.click()
    assert app.last_error is None, app.last_error
    assert app.animation == kf.default_animation() and app.selected is None
    studio_shows_its_state(app)
    scrubbing_works(app)


def test_regression_the_message_describes_the_last_action(app):
    app.ghost_every.value = math.nan
    assert app.last_error == "ghosts every (s) = nan: must be a finite number; got nan"
    app.ghost_every.value = 0.5  # a later success: the warning goes
    assert app.last_error is None and "a ghost every 0.5 s" in app.status.value
    app.frame.value = 30  # time 1.0 s: the position track has a key there
    keys = len(app.animation["position"])
    app.add_button.click()
    assert len(app.animation["position"]) == keys
    assert "added" not in app.status.value and "has a key at 1.00 s already" in app.status.value
    app.frame.value = 35
    app.add_button.click()
    assert len(app.animation["position"]) == keys + 1 and "added a key" in app.status.value


@pytest.mark.parametrize("chooser", ["track_chooser", "interpolation_chooser"])
def test_regression_a_dropdown_set_to_none_gives_the_widgets_message(app, chooser):
    before = app.state_snapshot()
    getattr(app, chooser).value = None
    assert "= None: choose one of" in app.last_error
    assert "KeyError" not in app.last_error and "TypeError" not in app.last_error
    assert same_state(before, app.state_snapshot())
    studio_shows_its_state(app)


@pytest.mark.parametrize(
    ("factory", "control", "value", "message"),
    [
        ("matrix_lerp_explorer", "keys", None, "keys R1 \u2192 R2 = None: choose one of"),
        ("euler_interpolation_explorer", "keys", None, "keys = None: choose one of"),
        ("angles_explorer", "convention", None, "convention = None: choose one of"),
        ("gimbal_explorer", "angle1", math.nan, "= nan: must be a finite number"),
        ("hermite_explorer", "value", math.nan, "value P = nan: must be a finite number"),
        ("catmull_rom_explorer", "key", None, "key = None: choose one of"),
    ],
)
def test_regression_explorer_controls_refuse_none_and_nan_with_a_message(
    factory, control, value, message
):
    ex = explorer(factory)
    before = ex.state_snapshot()
    ex.controls[control].value = value
    assert message in ex.last_error
    assert "KeyError" not in ex.last_error and "TypeError" not in ex.last_error
    assert same_state(before, ex.state_snapshot())  # the control shows the state again
    ex.controls[control].value = before["controls"][control][0]
    assert ex.last_error is not None  # nothing changed: the warning stays


def test_outcomes_were_all_seen():
    """The fuzz above tried refused and accepted steps (printed with -s)."""
    print("fuzz outcomes:", dict(sorted(OUTCOMES.items())))
    if OUTCOMES:
        assert OUTCOMES.get("studio done", 0) > 0 and OUTCOMES.get("studio refused", 0) > 0
        assert OUTCOMES.get("explorers done", 0) > 0
        assert OUTCOMES.get("explorers refused", 0) > 0
