"""Changes from the page are handled after the message that brought them, coalesced.

In a kernel (a running event loop), a control of a 3D explorer moved in the browser and a
pointer event on a canvas are handed to the loop (``Explorer.later``,
``FrameCanvas._queue_event``): the kernel answers the message at once, so the page sends the
next value while this one is drawn, and a burst costs one update with the newest. The 2D
figures' sliders are handled inside the message (measured faster there). These tests run the
explorers inside an event loop, feed them page messages as ipywidgets and the canvas script
deliver them, and check
that the end state is exactly what handling every message at once would give, that nothing is
handled twice or lost, and that changes from code are still applied at once.
"""

from __future__ import annotations

import asyncio

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("anywidget")

from kfanim import widgets as kw  # noqa: E402
from kfanim.widgets._base import from_page  # noqa: E402


def _from_page(widget, value) -> None:
    """What ipywidgets does with a value the page sent: set it under the property lock."""
    widget.set_state({"value": value})


async def _turn() -> None:
    """Let the event loop run what was handed to it."""
    for _ in range(3):
        await asyncio.sleep(0)


def test_from_page_tells_a_page_change_from_a_change_made_in_code():
    explorer = kw.hermite_explorer()
    slider = explorer.controls["value"]
    seen = []
    slider.observe(lambda change: seen.append(from_page(change)), names="value")
    slider.value = slider.value + slider.step
    _from_page(slider, slider.value + slider.step)
    assert seen == [False, True]


def test_a_figure_explorer_applies_a_page_value_at_once():
    """2D figures update inside the message (measured faster there than after it)."""

    async def main():
        explorer = kw.hermite_explorer()
        slider, key = explorer.controls["value"], explorer.key
        value = float(explorer.values[key]) + slider.step
        _from_page(slider, value)
        assert explorer.values[key] == pytest.approx(value)

    asyncio.run(main())


def test_a_refused_page_change_is_rolled_back_on_the_loop_with_its_message():
    async def main():
        explorer = kw.catmull_rom_explorer()
        key = explorer.key
        times = explorer.times.copy()
        slider = explorer.controls["time"]
        past = float(times[key + 1]) + 0.5  # past the next key: refused
        slider.max = max(slider.max, past)
        _from_page(slider, past)
        await _turn()
        np.testing.assert_array_equal(explorer.times, times)
        assert slider.value == pytest.approx(times[key])  # the slider shows the state again
        assert explorer.last_error and "time" in explorer.last_error

    asyncio.run(main())


def test_a_scene_explorer_renders_once_for_a_burst_of_page_changes():
    async def main():
        explorer = kw.matrix_lerp_explorer()
        slider = explorer.controls["u"]
        updates = explorer.updates
        for value in (0.1, 0.2, 0.3, 0.45):
            _from_page(slider, value)
        assert explorer.updates == updates
        await _turn()
        assert explorer.updates == updates + 1
        shown = explorer.meshes[next(iter(explorer.meshes))].points.copy()
        slider.value = 0.3  # from code: at once
        slider.value = 0.45  # back: the same picture as the burst left
        assert explorer.updates == updates + 3
        np.testing.assert_allclose(explorer.meshes[next(iter(explorer.meshes))].points, shown)

    asyncio.run(main())


# Any interleaving of page values, code values and turns of the loop ends in the state that
# handling every change at once gives (the explorer reads its controls, not the steps).
STEPS = st.lists(
    st.tuples(st.sampled_from(["page", "code", "turn"]), st.integers(-6, 6)),
    min_size=1,
    max_size=25,
)


@settings(max_examples=20, deadline=None)
@given(steps=STEPS)
def test_page_changes_end_where_changes_at_once_end(steps):
    async def run(deferred: bool):
        explorer = kw.hermite_explorer()
        if not deferred:
            explorer._loop = None  # every change at once
        slider, key = explorer.controls["value"], explorer.key
        start = float(slider.value)
        for kind, k in steps:
            value = float(np.clip(start + k * slider.step, slider.min, slider.max))
            if kind == "page":
                _from_page(slider, value)
            elif kind == "code":
                slider.value = value
            else:
                await _turn()
        await _turn()
        return float(explorer.values[key]), float(slider.value), explorer.last_error

    assert asyncio.run(run(True)) == asyncio.run(run(False))


# -- the canvas: pointer events ---------------------------------------------------------------
def _canvas_with_page():
    from kfanim import canvas as kc

    widget = kc.FrameCanvas(width=8, height=6)
    sent, handled = [], []
    widget.send = lambda message, buffers=None: sent.append(message)
    widget.on_event(handled.append)
    return widget, sent, handled


def _event(widget, kind, x=1.0, y=2.0):
    widget._on_frame_message(widget, {"type": kind, "x": x, "y": y, "buttons": 1, "ack": 0}, [])


def _dones(sent) -> int:
    return sum(m.get("count", 1) for m in sent if m["type"] == "done")


def test_pointer_moves_waiting_for_the_loop_are_coalesced_in_order():
    async def main():
        widget, sent, handled = _canvas_with_page()
        _event(widget, "down", 0.0, 0.0)
        for x in range(1, 6):
            _event(widget, "move", float(x), 0.0)
        _event(widget, "up", 5.0, 0.0)
        assert handled == []  # all after the messages
        await _turn()
        kinds = [(e["type"], e["x"]) for e in handled]
        assert kinds == [("down", 0.0), ("move", 5.0), ("up", 5.0)]  # newest move only
        assert _dones(sent) == 7  # every event is answered, coalesced ones included

    asyncio.run(main())


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(["down", "move", "up", "turn"]), max_size=30))
def test_every_canvas_event_is_answered_once_and_none_handled_twice(kinds):
    """The page counts its events in flight by the "done" replies: each event gets exactly
    one, and the events handled are those sent, in order, with runs of moves coalesced."""

    async def main():
        widget, sent, handled = _canvas_with_page()
        given_events = []
        for n, kind in enumerate(kinds):
            if kind == "turn":
                await _turn()
                continue
            _event(widget, kind, float(n))
            given_events.append((kind, float(n)))
        await _turn()
        assert _dones(sent) == len(given_events)
        got = [(e["type"], e["x"]) for e in handled]
        # what arrives is a subsequence ending every run of moves with its newest
        iterator = iter(given_events)
        assert all(event in iterator for event in got)
        non_moves = [e for e in given_events if e[0] != "move"]
        assert [e for e in got if e[0] != "move"] == non_moves
        if given_events and given_events[-1][0] == "move":
            assert got[-1] == given_events[-1]

    asyncio.run(main())
