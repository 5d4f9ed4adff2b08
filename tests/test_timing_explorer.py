"""Lesson 05's timing explorer: one path, three timings, keys dragged with the mouse."""

from __future__ import annotations

import numpy as np
import pytest
from test_widgets_curves import drag

from kfanim import widgets


def share_of(explorer, name: str, t: float) -> float:
    """The share of the path's length that object ``name`` has covered at ``t``."""
    point = explorer.positions(t)[name][0]
    arc = explorer.motion.arc
    w = np.linspace(arc.t0, arc.t1, 20001)
    nearest = w[np.argmin(np.linalg.norm(explorer.path(w) - point, axis=1))]
    return float(arc.length_at(nearest) / arc.length)


def test_the_three_objects_cover_what_their_timings_say():
    e = widgets.timing_explorer(t=1.0)
    t0, t1 = e.times[0], e.times[-1]
    for t in (0.5, 1.5, 2.5, 3.5):
        e.controls["t"].value = t
        assert share_of(e, "your timing", t) == pytest.approx(float(e.curve(t)), abs=2e-3)
        assert share_of(e, "constant speed", t) == pytest.approx((t - t0) / (t1 - t0), abs=2e-3)
    speeds = e.speeds(np.linspace(t0, t1, 50))
    assert np.ptp(speeds["constant speed"]) == 0.0
    assert np.ptp(speeds["path parameter"]) > 0.5  # the path's own parameter: uneven speed


def test_spacing_dots_are_one_per_frame_and_follow_the_chosen_motion():
    e = widgets.timing_explorer()
    dots = e.artists["spacing"]
    frames = int(round((e.times[-1] - e.times[0]) * widgets.SPACING_FPS)) + 1
    assert len(dots.get_xdata()) == frames
    e.controls["spacing"].value = "constant speed"
    xy = np.column_stack([dots.get_xdata(), dots.get_ydata()])
    gaps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    assert np.ptp(gaps) / gaps.mean() < 0.05  # equal steps along the path: nearly equal chords
    e.controls["spacing"].value = "your timing"
    xy = np.column_stack([dots.get_xdata(), dots.get_ydata()])
    gaps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    assert gaps[:4].mean() < 0.5 * gaps.mean()  # slow in: the first frames close together


def test_dragging_a_key_of_the_timing_curve_moves_it_under_the_pointer():
    e = widgets.timing_explorer()
    ax = e.axes["curve"]
    start = (float(e.times[2]), float(e.values[2]))
    drag(e, ax, start, (2.3, 0.5), steps=4)
    assert e.last_error is None
    assert (e.times[2], e.values[2]) == pytest.approx((2.3, 0.5), abs=0.02)
    assert e.key == 2 and e.controls["time"].value == pytest.approx(e.times[2])
    assert float(e.motion.distance(2.3)) == pytest.approx(0.5, abs=0.02)


def test_the_end_keys_move_up_and_down_only():
    e = widgets.timing_explorer()
    ax = e.axes["curve"]
    last = e.times.size - 1
    drag(e, ax, (float(e.times[last]), float(e.values[last])), (3.5, 0.9), steps=4)
    assert e.times[last] == 4.0 and e.values[last] == pytest.approx(0.9, abs=0.02)
    e.controls["key"].value = 0
    times = e.times.copy()
    e.controls["time"].value = 0.5  # a slider cannot move it in time either
    np.testing.assert_array_equal(e.times, times)
    assert "first and the last key fix when the motion starts" in e.last_error
    assert e.controls["time"].value == 0.0  # the slider shows the state again


def test_a_key_past_its_neighbour_is_refused_and_nothing_changes():
    e = widgets.timing_explorer()
    e.controls["key"].value = 1
    before = (e.times.copy(), e.values.copy())
    e.controls["time"].value = 2.5
    np.testing.assert_array_equal(e.times, before[0])
    assert "must stay between key 0" in e.last_error


def test_catmull_rom_tangents_move_the_object_backwards_and_the_readout_says_so():
    e = widgets.timing_explorer()
    assert "backwards" not in e.readout.value
    e.controls["rule"].value = "quadratic"
    t = np.linspace(e.times[0], e.times[-1], 801)
    backwards = t[e.motion.speed(t) < 0]
    assert backwards.size
    e.controls["t"].value = round(float(backwards[backwards.size // 2]), 2)
    assert "moving backwards" in e.readout.value
    e.controls["rule"].value = "monotone"
    assert e.motion.speed(t).min() >= 0.0
    assert "backwards" not in e.readout.value


def test_bad_arguments_are_refused_with_their_names():
    with pytest.raises(ValueError, match="points"):
        widgets.timing_explorer(points=[[0.0, 0.0]])
    with pytest.raises(ValueError, match="rule"):
        widgets.timing_explorer(rule="smooth")
    with pytest.raises(ValueError, match="t must lie"):
        widgets.timing_explorer(t=9.0)
    with pytest.raises(ValueError, match="times"):
        widgets.timing_explorer(times=(0.0, 2.0, 1.0, 3.0, 4.0))


# -- the exercise -------------------------------------------------------------------------------
def _stub(*args):
    raise NotImplementedError


def _table_mistakes():
    def no_zero(p):
        return np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))

    def steps(p):
        return np.concatenate([[0.0], np.linalg.norm(np.diff(p, axis=0), axis=1)])

    def squared(p):
        return np.concatenate([[0.0], np.cumsum(np.sum(np.diff(p, axis=0) ** 2, axis=1))])

    def wrong_axis(p):
        return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=0))])

    def changes_input(p):
        p[0] = 99.0
        return np.zeros(len(p))

    return [
        (no_zero, "the first length is missing"),
        (steps, "not added up"),
        (squared, "squared distances"),
        (wrong_axis, "wrong axis"),
        (changes_input, "changed the points"),
    ]


def test_the_arc_length_check_passes_the_solution_and_names_each_mistake():
    assert widgets.check_arc_length_table(widgets.solution("arc_length_table").function)
    stub = widgets.check_arc_length_table(_stub)
    assert not stub and not stub.done and "NotImplementedError" in repr(stub)
    for fn, message in _table_mistakes():
        result = widgets.check_arc_length_table(fn)
        assert not result.passed, fn.__name__
        assert any(message in line for line in result.failures()), (fn.__name__, result)


def test_the_parameter_check_passes_the_solution_and_names_each_mistake():
    assert widgets.check_parameter_at_length(widgets.solution("parameter_at_length").function)
    assert not widgets.check_parameter_at_length(_stub).done
    mistakes = [
        (lambda w, lengths, s: np.interp(s, w, lengths), "length at parameter"),
        (lambda w, lengths, s: np.searchsorted(lengths, s), "index of a table row"),
        (lambda w, lengths, s: float(np.interp(np.ravel(s)[0], lengths, w)), "array of"),
    ]
    for fn, message in mistakes:
        result = widgets.check_parameter_at_length(fn)
        assert not result.passed
        assert any(message in line for line in result.failures()), result


def test_the_lessons_prediction_raising_key_2_speeds_up_before_it_and_slows_after():
    """05's "Predict, then move": key 2 dragged up towards key 3 (monotone tangents)."""
    e = widgets.timing_explorer()
    before = e.speeds(np.array([1.5, 2.5]))["your timing"]
    e.controls["key"].value = 2
    e.controls["value"].value = 0.6  # 0.3 -> 0.6, below key 3's 0.95
    after = e.speeds(np.array([1.5, 2.5]))["your timing"]
    assert after[0] > before[0] and after[1] < before[1]
    assert np.all(e.speeds(np.linspace(0.0, 4.0, 401))["your timing"] >= 0.0)
