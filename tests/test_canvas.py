"""kfanim.canvas: the widget every live picture goes through (figures and 3D scenes).

A simulated browser applies the frames the kernel sends exactly as data/frame_canvas.js does
(decode, paste at x, y, acknowledge), so these tests check what a page would show: after any
sequence of pictures, views and acknowledgements, the page ends with the newest picture, never
more frames are on their way than allowed, and input events become matplotlib events.
"""

from __future__ import annotations

import io
import shutil
import subprocess
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("anywidget")

from kfanim import canvas as kc  # noqa: E402
from kfanim import plot  # noqa: E402


class Page:
    """One browser view of a FrameCanvas: draws frames in order, acknowledges on demand.

    A frame with a layer (a figure's moving artists as drawing commands) is drawn as the page
    does: its picture goes into the background, and the layer is drawn over a copy of it (here
    with Agg, ``kfanim.vector_layer.replay``; the page uses its canvas 2D API)."""

    def __init__(self, widget: kc.FrameCanvas) -> None:
        self.widget = widget
        self.pixels: np.ndarray | None = None
        self.background: np.ndarray | None = None
        self.layers = 0  # frames drawn that carried a non-empty layer
        self.queue: list[tuple[dict, bytes]] = []
        self.done = 0
        self.drawn = 0
        widget.send = self._receive
        widget._on_frame_message(widget, {"type": "ready"}, [])

    def _receive(self, message, buffers=None):
        if message["type"] == "frame":
            self.queue.append((message, [bytes(b) for b in buffers]))
        elif message["type"] == "done":
            self.done += 1

    def draw(self, count: int | None = None, ack: bool = True) -> None:
        """Draw the first ``count`` frames waiting (all by default), then acknowledge."""
        count = len(self.queue) if count is None else count
        for message, data in self.queue[:count]:
            size = (message["height"], message["width"])
            layered = "layer" in message
            if self.pixels is None or self.pixels.shape[:2] != size:
                self.pixels = np.zeros((*size, 4), np.uint8)
            if layered and (self.background is None or self.background.shape[:2] != size):
                self.background = np.zeros((*size, 4), np.uint8)
            target = self.background if layered else self.pixels
            if message["rows"]:
                picture = decode(message, data[0])
                y, x = message["y"], message["x"]
                h, w = picture.shape[:2]
                target[y : y + h, x : x + w, : picture.shape[2]] = picture
            if layered:
                self.pixels = self.draw_layer(message, data[1:])
            self.drawn = message["seq"]
        del self.queue[:count]
        if ack and count:
            self.widget._on_frame_message(self.widget, {"type": "ack", "seq": self.drawn}, [])

    def draw_layer(self, message: dict, buffers: list[bytes]) -> np.ndarray:
        from matplotlib.backends.backend_agg import RendererAgg

        from kfanim import vector_layer

        height, width = self.background.shape[:2]
        renderer = RendererAgg(width, height, 72.0)
        np.asarray(renderer.buffer_rgba())[...] = self.background
        layer = vector_layer.Layer()
        layer.commands = message["layer"]
        floats, codes = buffers
        if layer.commands:
            self.layers += 1
            xy = np.frombuffer(floats, np.float32).reshape(-1, 2)
            layer.add_vertices(xy, np.frombuffer(codes, np.uint8))
        vector_layer.replay(layer, renderer)
        return np.array(renderer.buffer_rgba())


def decode(message: dict, data: bytes) -> np.ndarray:
    if message["mime"] == kc.RGBA:
        flat = np.frombuffer(zlib.decompress(data), np.uint8)
        return flat.reshape(message["rows"], -1, 4)
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(data)))


def picture(seed: int, shape=(40, 60)) -> np.ndarray:
    rng = np.random.default_rng(seed)
    pixels = np.full((*shape, 4), 255, np.uint8)
    y, x = rng.integers(0, shape[0] - 5), rng.integers(0, shape[1] - 5)
    pixels[y : y + 5, x : x + 5, :3] = rng.integers(0, 255, 3, dtype=np.uint8)
    return pixels


# -- frames ---------------------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.one_of(
            st.tuples(st.just("push"), st.integers(0, 10_000)),
            st.tuples(st.just("draw"), st.integers(0, 5)),
        ),
        min_size=1,
        max_size=40,
    )
)
def test_the_page_ends_with_the_newest_picture_and_never_more_frames_than_allowed(steps):
    widget = kc.FrameCanvas(60, 40)
    page = Page(widget)
    newest = None
    for kind, value in steps:
        if kind == "push":
            newest = picture(value)
            widget.push(newest.copy())
        else:
            page.draw(min(value, len(page.queue)))
        assert widget._seq - widget._acked <= kc.MAX_IN_FLIGHT
    for _ in range(kc.MAX_IN_FLIGHT + 2):  # the browser catches up
        page.draw()
    if newest is not None:
        np.testing.assert_array_equal(page.pixels, newest)


def test_a_frame_holds_only_the_changed_pixels_and_an_unchanged_picture_sends_nothing():
    widget = kc.FrameCanvas(60, 40)
    page = Page(widget)
    first = np.full((40, 60, 4), 255, np.uint8)
    widget.push(first.copy())
    page.draw()
    second = first.copy()
    second[10:13, 20:24, :3] = 0
    widget.push(second.copy())
    message, _ = page.queue[-1]
    assert (message["x"], message["y"], message["rows"]) == (20, 10, 3)
    page.draw()
    widget.push(second.copy())
    assert page.queue == []  # nothing changed: no frame
    np.testing.assert_array_equal(page.pixels, second)


def test_a_new_view_gets_a_full_frame_and_a_silent_view_stops_blocking(monkeypatch):
    widget = kc.FrameCanvas(60, 40)
    widget.push(picture(1))  # no view yet: nothing is encoded
    assert widget.frames_sent == 0
    page = Page(widget)
    message, _ = page.queue[0]
    assert (message["x"], message["y"], message["rows"]) == (0, 0, 40)
    for seed in range(2, 2 + 3 * kc.MAX_IN_FLIGHT):  # this view never acknowledges
        widget.push(picture(seed))
    assert widget.frames_sent == kc.MAX_IN_FLIGHT
    assert page.queue[-1][0]["ack"] is True  # the last one asks for an acknowledgement
    clock = iter([1e9])
    monkeypatch.setattr(kc.time, "monotonic", lambda: next(clock, 1e9))
    widget.push(picture(99))  # ACK_TIMEOUT later: sent anyway
    assert widget.frames_sent == kc.MAX_IN_FLIGHT + 1
    second = Page(widget)  # another view (a second output of the same widget)
    assert second.queue[0][0]["rows"] == 40


def _answer_asked(page, widget) -> None:
    """What frame_canvas.js does: draw every frame, acknowledge only the ones that ask."""
    while page.queue:
        message, _ = page.queue[0]
        page.draw(1, ack=False)
        if message["ack"]:
            widget._on_frame_message(widget, {"type": "ack", "seq": message["seq"]}, [])


def test_a_stream_nothing_drives_asks_at_half_the_window_and_never_stalls():
    # A slider's frames (no input events on this canvas). The page draws each frame at once;
    # its answer reaches the kernel two frames later (a round trip through a busy page and
    # kernel). Asking only when the window is full, frames would then wait and be replaced.
    widget = kc.FrameCanvas(60, 40)
    page = Page(widget)
    travelling: list[list[int]] = [[], []]  # answers on their way, arriving 2 pushes later
    asked = []
    for seed in range(1, 40):
        widget.push(picture(seed))
        for seq in travelling.pop(0):
            widget._on_frame_message(widget, {"type": "ack", "seq": seq}, [])
        asked += [m["ack"] for m, _ in page.queue]
        travelling.append([m["seq"] for m, _ in page.queue if m["ack"]])
        page.draw(ack=False)
    assert widget.frames_sent == 39  # every picture was sent
    assert any(asked) and kc.ACK_AT == kc.MAX_IN_FLIGHT // 2


def test_while_input_events_carry_acks_only_a_full_window_asks(monkeypatch):
    widget = kc.FrameCanvas(60, 40)
    page = Page(widget)
    clock = [100.0]
    monkeypatch.setattr(kc.time, "monotonic", lambda: clock[0])
    widget._on_frame_message(widget, {"type": "move", "x": 1, "y": 1, "ack": 0}, [])
    for seed in range(1, kc.MAX_IN_FLIGHT + 1):
        widget.push(picture(seed))
    asks = [m["ack"] for m, _ in page.queue]
    assert asks == [False] * (kc.MAX_IN_FLIGHT - 1) + [True]
    _answer_asked(page, widget)
    clock[0] += kc.INPUT_ACKS_S + 0.01  # the pointer stopped: frames ask at half the window
    for seed in range(10, 10 + kc.MAX_IN_FLIGHT):
        widget.push(picture(seed))
    assert [m["ack"] for m, _ in page.queue][kc.ACK_AT - 1] is True


@pytest.mark.parametrize("seq", [None, "3", True, 10**9, -5, 2.5])
def test_odd_acknowledgements_are_ignored_or_clamped(seq):
    widget = kc.FrameCanvas(60, 40)
    page = Page(widget)
    widget.push(picture(1))
    widget._on_frame_message(widget, {"type": "ack", "seq": seq}, [])
    assert 0 <= widget._acked <= widget._seq
    widget._on_frame_message(widget, "not a dict", [])
    page.draw()


def test_jpeg_frames_for_scenes_are_close_to_the_picture():
    widget = kc.FrameCanvas(64, 48, mime="image/jpeg", quality=95)
    page = Page(widget)
    rgb = np.zeros((48, 64, 3), np.uint8)
    rgb[:, :32] = 200
    widget.push(rgb)
    page.draw()
    assert np.abs(page.pixels[..., :3].astype(int) - rgb).mean() < 3
    with pytest.raises(ValueError, match="mime must be one of"):
        kc.FrameCanvas(10, 10, mime="image/gif")


# -- figures --------------------------------------------------------------------------------
def test_a_figure_widget_shows_every_draw_and_blit_exactly():
    fig = plot.new_figure((3.0, 2.0), dpi=80)
    assert isinstance(fig.canvas, kc.FigureWidget)
    ax = fig.add_subplot()
    ax.set_ylim(-1, 7)
    (line,) = ax.plot([0, 1], [0, 0], linewidth=3)
    fig.canvas.draw()
    page = Page(fig.canvas)  # the view appears after the first draw
    for y in range(7):
        line.set_ydata([y, 6 - y])
        fig.canvas.draw()
        if y % 3 == 0:
            page.draw()
    page.draw()
    page.draw()
    np.testing.assert_array_equal(page.pixels, np.asarray(fig.canvas.get_renderer().buffer_rgba()))


def test_pointer_events_become_matplotlib_events_with_y_from_below():
    fig = plot.new_figure((3.0, 2.0), dpi=80)
    fig.add_subplot()
    fig.canvas.draw()
    page = Page(fig.canvas)
    seen = []
    for name in ("button_press_event", "motion_notify_event", "button_release_event",
                 "scroll_event", "key_press_event", "figure_leave_event"):  # fmt: skip
        fig.canvas.mpl_connect(name, lambda e: seen.append((e.name, getattr(e, "x", None),
                                                            getattr(e, "y", None))))  # fmt: skip
    height = fig.bbox.height
    events = [
        {"type": "down", "x": 10, "y": 20, "button": 0},
        {"type": "move", "x": 15, "y": 25, "buttons": 1},
        {"type": "up", "x": 15, "y": 25, "button": 0},
        {"type": "wheel", "x": 1, "y": 2, "dy": 100},
        {"type": "keydown", "key": "a"},
        {"type": "leave", "x": -3, "y": 5},
    ]
    for event in events:
        fig.canvas._on_frame_message(fig.canvas, event, [])
    assert page.done == len(events)  # the browser may send the next one after each
    assert seen == [
        ("button_press_event", 10, height - 20),
        ("motion_notify_event", 15, height - 25),
        ("button_release_event", 15, height - 25),
        ("scroll_event", 1, height - 2),
        ("key_press_event", 0, 0),
        ("figure_leave_event", -3, height - 5),
    ]


@settings(max_examples=80, deadline=None)
@given(
    st.dictionaries(
        st.sampled_from(["type", "x", "y", "button", "buttons", "dy", "key", "ack"]),
        st.one_of(
            st.none(),
            st.booleans(),
            st.integers(),
            st.floats(),
            st.text(max_size=5),
            st.sampled_from(sorted(kc.INPUT_TYPES)),
        ),  # fmt: skip
    )
)
def test_any_message_from_a_page_is_handled_without_raising(content):
    page = Page(FIGURE.canvas)
    FIGURE.canvas._on_frame_message(FIGURE.canvas, content, [])
    if content.get("type") in kc.INPUT_TYPES:
        assert page.done == 1
    event = kc.clean_event(content)
    if event is not None:  # what a callback gets: every field of its type, positions finite
        assert all(np.isfinite(event[k]) for k in ("dy", *(("x", "y") if "x" in event else ())))
        assert isinstance(event["key"], str) and isinstance(event["button"], int)


FIGURE = plot.new_figure((2.0, 1.5), dpi=80)
FIGURE.add_subplot()


def test_the_browser_script_is_valid_javascript():
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed")
    source = kc.FrameCanvas._esm
    source = source.read_text() if hasattr(source, "read_text") else str(source)
    result = subprocess.run([node, "--input-type=module", "--check"], input=source,
                            capture_output=True, text=True, timeout=60)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "export default" in source and "setPointerCapture" in source
