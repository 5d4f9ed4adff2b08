"""The widget that shows what the kernel renders, at frame rate (view layer).

Every live picture of the lessons goes through one widget, ``FrameCanvas``: matplotlib figures
(``FigureWidget``, the canvas of every 2D explorer) and pyvista scenes (``kfanim.scene.Viewer``).
It is an anywidget: a ``<canvas>`` in the page and a small script (``data/frame_canvas.js``).

Why not ipympl and ``ipywidgets.Image``: both set each new picture as the source of one
``<img>``. A frame that arrives while the previous one is still loading cancels it, so during a
drag most frames were never shown (measured in Chromium: of 92 frames sent in a 3 s key drag, 39
were drawn, 13 pictures per second); and a native ``<img>`` starts a browser drag on mousedown,
which swallowed the 3D views' drag-to-turn. Here:

- **Frames.** ``push(pixels)`` hands over the newest picture (an ``(h, w, 3 or 4)`` uint8 array,
  copied, so it may be a live buffer that changes later). For figures, only the pixels that
  differ from what the browser already has are sent: their bounding box, as zlib-compressed
  RGBA (lossless). 3D scenes get whole JPEG frames (a crop of a lossy picture would leave
  artefacts around it).
- **Layers.** A figure's frame also carries a *layer*: its moving artists as drawing commands
  (``kfanim.vector_layer``), which the page draws over the picture with its canvas 2D API. A
  ``kfanim.plot.Blitter`` update sends only the layer (``FigureWidget.show_layer``): no Agg
  drawing, no pixels compared, compressed or inflated. Measured in JupyterLab in Chromium on 2
  cores, key drags went from 13-20 to 24-41 pictures per second and slider steps from 46-64 ms
  to 30-45 ms (``python -m benchmarks --only browser``).
- **Flow.** At most ``MAX_IN_FLIGHT`` frames are on their way; the browser
  acknowledges what it has drawn, and a picture pushed meanwhile waits (a newer one replaces
  it), so a slow browser sees fewer, newer frames and never a backlog. The browser decodes
  each frame off its main thread and draws every frame it gets, in order.
- **Input.** Pointer events (captured on press, so a drag past the edge keeps its events),
  double clicks, the wheel and keys (when ``capture_wheel`` / ``capture_keys``) reach the
  callbacks given to ``on_event`` as dicts: ``{"type": "down" | "move" | "up" | "leave" |
  "dblclick" | "wheel" | "keydown" | "keyup", "x", "y" (pixels from the top left), "button",
  "buttons", "dy", "key", "shift", "ctrl", "alt", "meta"}``. At most two input events are on their
  way: while the kernel handles them, the browser keeps only the newest pointer position.

Protocol (custom messages): kernel -> browser ``{"type": "frame", "seq", "x", "y", "rows",
"width", "height", "mime", "ack"}`` with the encoded picture as buffer (empty when ``rows`` is
0: the picture is unchanged) and, for figures, ``"layer"`` (the commands) with two more buffers
(the layer's float32 vertices and uint8 path codes), and ``{"type": "done", "count"}``
for each input event taken (``count`` of them, default 1; see ``_queue_event``); browser ->
kernel ``{"type": "ready"}`` (a new view: send it a full frame), the input events, each with
``"ack"``: the newest frame drawn, and ``{"type": "ack", "seq"}`` alone only for a frame that
asked for it (``"ack": true``: from ``ACK_AT`` frames on their way, half the window, so the
answer is back before the window is full; while input events come, which carry the
acknowledgements, only when the window is full).
"""

from __future__ import annotations

import asyncio
import io
import logging
import threading
import time
import zlib
from collections.abc import Callable
from pathlib import Path

import anywidget
import numpy as np
import traitlets
from matplotlib.backend_bases import KeyEvent, MouseButton, MouseEvent
from matplotlib.backends.backend_agg import FigureCanvasAgg

from .vector_layer import Layer

__all__ = ["FrameCanvas", "FigureWidget", "clean_event", "encode", "RGBA"]

MAX_IN_FLIGHT = 4  # frames sent and not yet drawn by the browser
ACK_AT = MAX_IN_FLIGHT // 2  # frames on their way from which a frame asks to be acknowledged
INPUT_ACKS_S = 0.25  # seconds after an input event during which input events carry the acks
ACK_TIMEOUT = 2.0  # seconds: a view that stopped acknowledging (tab closed) no longer blocks
RGBA = "application/x-rgba+zlib"  # raw RGBA rows, zlib-compressed
MIMES = (RGBA, "image/png", "image/jpeg")
INPUT_TYPES = frozenset({"down", "move", "up", "leave", "dblclick", "wheel", "keydown", "keyup"})


def encode(pixels: np.ndarray, mime: str = RGBA, quality: int = 90) -> bytes:
    """``pixels`` (h, w, 3 or 4 uint8) as JPEG, PNG or zlib-compressed RGBA (``RGBA``).

    For figures, compressed raw RGBA is lossless like PNG, as small, and about three times as
    fast to make (1.7 ms against 5.5 ms for a 540 x 350 crop of a lesson plot); the browser
    inflates it with its own ``DecompressionStream``.
    """
    if mime == RGBA:
        if pixels.shape[-1] == 3:
            alpha = np.full((*pixels.shape[:2], 1), 255, np.uint8)
            pixels = np.concatenate([pixels, alpha], axis=-1)
        return zlib.compress(np.ascontiguousarray(pixels).tobytes(), 1)
    from PIL import Image

    with io.BytesIO() as buffer:
        if mime == "image/jpeg":
            image = Image.fromarray(np.ascontiguousarray(pixels[..., :3]))
            # Chroma at full resolution (4:4:4): the thin red, green and blue axes and rings
            # keep their colour to the edge, and the page's ImageDecoder gives the same pixels
            # as libjpeg (within 1; with 4:2:0 its chroma upsampling differs by up to 87 at
            # coloured edges). About 30 % more bytes: 39 KB for 07's three views.
            image.save(buffer, format="jpeg", quality=int(quality), subsampling=0)
        else:
            Image.fromarray(np.ascontiguousarray(pixels)).save(
                buffer, format="png", compress_level=1
            )
        return buffer.getvalue()


def _number(value, default: float | None) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        return default
    try:
        number = float(value)
    except ValueError:
        return default
    return number if np.isfinite(number) else default


def clean_event(content: dict) -> dict | None:
    """An input event from a page with every field of the expected type, or None.

    Pointer events without a finite position are dropped; other fields get defaults (button 0,
    buttons 0, dy 0, key "", modifiers False), so callbacks never see a malformed event.
    """
    kind = content.get("type")
    event: dict = {"type": kind}
    if kind not in ("keydown", "keyup"):
        x, y = _number(content.get("x"), None), _number(content.get("y"), None)
        if x is None or y is None:
            return None
        event.update(x=x, y=y)
    for name in ("button", "buttons"):
        value = _number(content.get(name), 0.0)
        event[name] = int(value) if abs(value) < 2**31 else 0
    event["dy"] = _number(content.get("dy"), 0.0)
    key = content.get("key")
    event["key"] = key if isinstance(key, str) else ""
    for name in ("shift", "ctrl", "alt", "meta", "repeat"):
        event[name] = content.get(name) is True
    return event


def _changed(pixels: np.ndarray, shown: np.ndarray) -> np.ndarray:
    """(h, w) bool: where two pictures differ (four channels compared as one uint32)."""
    if pixels.shape[-1] == 4 and pixels.flags.c_contiguous and shown.flags.c_contiguous:
        return pixels.view(np.uint32)[..., 0] != shown.view(np.uint32)[..., 0]
    return np.any(pixels != shown, axis=-1)


class FrameCanvas(anywidget.AnyWidget):
    """A canvas in the page that shows pushed pictures and reports pointer and key events.

    Parameters
    ----------
    width, height : int
        Size in pixels (CSS pixels; a pushed picture is drawn one pixel per pixel).
    mime : RGBA, "image/png" or "image/jpeg"
        How frames are encoded: compressed RGBA for figures (exact and fast), JPEG for 3D
        scenes (smaller), PNG where neither suits.
    quality : int
        JPEG quality.
    """

    _esm = Path(__file__).parent / "data" / "frame_canvas.js"
    width = traitlets.Int(640).tag(sync=True)
    height = traitlets.Int(480).tag(sync=True)
    cursor = traitlets.Unicode("default").tag(sync=True)
    capture_wheel = traitlets.Bool(False).tag(sync=True)
    capture_keys = traitlets.Bool(False).tag(sync=True)
    fallback = traitlets.Bytes(b"").tag(sync=True)  # PNG shown by a view without a kernel

    def __init__(self, width: int = 640, height: int = 480, mime: str = RGBA,
                 quality: int = 90, **kwargs) -> None:  # fmt: skip
        if mime not in MIMES:
            raise ValueError(f"mime must be one of {', '.join(MIMES)}, not {mime!r}")
        super().__init__(width=int(width), height=int(height), **kwargs)
        self.mime, self.quality = mime, int(quality)
        self._frame_lock = threading.RLock()
        # In a kernel, frames are sent from the event loop, after the message being handled
        # (measured in JupyterLab: a frame sent while the kernel is inside a comm handler
        # reached the page ~30 ms later than one sent from a loop callback, 3-4 ms).
        try:
            self._loop: asyncio.AbstractEventLoop | None = asyncio.get_running_loop()
        except RuntimeError:  # no running loop (a script, the tests): send at once
            self._loop = None
        self._flush_scheduled = False
        self._frame: np.ndarray | None = None  # the newest picture pushed
        self._shown: np.ndarray | None = None  # what the browser has (None: send a full frame)
        self._dirty = False
        self._raster_dirty = False  # _frame differs from what the page was sent
        self._layer = None  # what the page draws over the picture (kfanim.vector_layer.Layer)
        self._seq = 0  # frames sent
        self._acked = 0  # the newest frame a view has drawn
        self._sent_at = 0.0
        self._input_at = -INPUT_ACKS_S  # when the last input event (with its ack) came
        self._view_count = 0
        self._event_callbacks: list[Callable[[dict], None]] = []
        self._events: list[dict] = []  # input events waiting for the event loop
        self._draining = False
        self._owed_done = 0  # "done" replies held back for coalesced moves
        self.frames_sent = 0
        self.bytes_sent = 0
        self.on_msg(self._on_frame_message)

    # -- frames ---------------------------------------------------------------------------
    @property
    def has_view(self) -> bool:
        """True once a browser view has appeared (frames are only encoded for one)."""
        return self._view_count > 0

    def push(self, pixels: np.ndarray | None, layer=None) -> None:
        """Show ``pixels`` (h, w, 3|4 uint8), now or as soon as the browser is ready for it.

        ``layer`` (a ``kfanim.vector_layer.Layer``) is drawn by the page over the picture; with
        ``pixels=None`` the picture stays as it is and only the layer changes.
        """
        # A copy (about 0.2 ms a megabyte): a frame sent later, when an acknowledgement arrives
        # (possibly on another thread), must not read a buffer that is being drawn into.
        snapshot = None if pixels is None else np.array(pixels, copy=True)
        with self._frame_lock:
            if snapshot is not None:
                self._frame = snapshot
                self._raster_dirty = True
            if layer is not None:
                self._layer = layer
            if self._frame is None:
                return
            self._dirty = True
            if self._loop is None or self._loop.is_closed():
                self._send_if_ready()
            elif not self._flush_scheduled:
                self._flush_scheduled = True
                self._loop.call_soon_threadsafe(self._flush)

    def _flush(self) -> None:
        """The event loop's turn: send the newest picture if the page is ready for it."""
        with self._frame_lock:
            self._flush_scheduled = False
            self._send_if_ready()

    def flush(self) -> None:
        """Send the newest picture now if the page is ready for it, not at the event loop's
        next turn: for a caller that goes on working in the loop's thread (a 3D explorer
        renders its scene after updating its plot), so the picture does not wait for it."""
        with self._frame_lock:
            self._send_if_ready()

    def _send_if_ready(self) -> None:
        if not self._dirty or self._frame is None or self._view_count == 0:
            return
        waiting = self._seq - self._acked
        if waiting >= MAX_IN_FLIGHT and time.monotonic() - self._sent_at < ACK_TIMEOUT:
            return
        self._send_frame()

    def _send_frame(self) -> None:
        pixels = np.asarray(self._frame)
        height, width = pixels.shape[:2]
        shown = self._shown
        layer = self._layer
        # JPEG is lossy: a crop would leave the old picture's artefacts around it for good,
        # so scenes always get whole frames (a turning camera changes most pixels anyway).
        if shown is None or shown.shape != pixels.shape or self.mime == "image/jpeg":
            x0, y0, x1, y1 = 0, 0, width, height
            shown = self._shown = pixels.copy()
        elif not self._raster_dirty:  # only the layer changed
            x0 = y0 = x1 = y1 = 0
        else:
            changed = _changed(pixels, shown)
            rows = np.flatnonzero(changed.any(axis=1))
            if rows.size == 0:
                x0 = y0 = x1 = y1 = 0
            else:
                cols = np.flatnonzero(changed[rows[0] : rows[-1] + 1].any(axis=0))
                y0, y1, x0, x1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
                shown[y0:y1, x0:x1] = pixels[y0:y1, x0:x1]
        self._raster_dirty = False
        if y1 == y0 and layer is None:
            self._dirty = False
            return
        data = encode(shown[y0:y1, x0:x1], self.mime, self.quality) if y1 > y0 else b""
        self._seq += 1
        self._sent_at = time.monotonic()
        self._dirty = False
        self.frames_sent += 1
        # While the page sends input events, they carry the acknowledgements: a frame asks for
        # one of its own only when no more may be sent without. Frames that nothing on this
        # canvas drives (a slider's, another canvas') ask once half the window is used: the
        # answer travels back while the other half is sent, so the stream does not stall.
        driven = time.monotonic() - self._input_at < INPUT_ACKS_S
        ack = self._seq - self._acked >= (MAX_IN_FLIGHT if driven else ACK_AT)
        message = {"type": "frame", "seq": self._seq, "x": int(x0), "y": int(y0), "ack": ack,
                   "rows": int(y1 - y0),
                   "width": int(width), "height": int(height), "mime": self.mime}  # fmt: skip
        buffers = [data]
        if layer is not None:
            message["layer"] = layer.commands
            buffers += layer.buffers()
        self.bytes_sent += sum(len(b) for b in buffers)
        self.send(message, buffers)

    def _new_view(self) -> None:
        """A view appeared: send it the newest picture (a full frame)."""
        self._dirty = self._frame is not None
        self._send_if_ready()

    def _acknowledge(self, seq) -> None:
        """A view has drawn frame ``seq`` (and all before it)."""
        if isinstance(seq, int) and not isinstance(seq, bool):
            with self._frame_lock:
                self._acked = max(self._acked, min(seq, self._seq))
                self._send_if_ready()

    # -- messages -------------------------------------------------------------------------
    def on_event(self, callback: Callable[[dict], None]) -> None:
        """Call ``callback(event)`` for every input event from the browser (see the module)."""
        self._event_callbacks.append(callback)

    def _on_frame_message(self, _widget, content, buffers) -> None:
        if not isinstance(content, dict):
            return
        kind = content.get("type")
        if kind == "ready":
            with self._frame_lock:
                self._view_count += 1
                self._shown = None  # the new view has nothing yet: a full frame
                self._acked = self._seq
                self._new_view()
        elif kind == "ack":
            self._acknowledge(content.get("seq"))
        elif kind in INPUT_TYPES:
            self._input_at = time.monotonic()
            self._acknowledge(content.get("ack"))
            event = None
            try:
                event = clean_event(content)
            finally:
                if event is None or not self._queue_event(event):
                    try:
                        if event is not None:
                            self._dispatch(event)
                    finally:
                        self.send({"type": "done"})

    # In a kernel, input events are handled on the event loop, after the message that brought
    # them: the browser hears "done" at once and sends the next event while this one is drawn.
    # Pointer moves that arrive meanwhile are coalesced (only the newest position is handled;
    # a drag reads positions, not steps), and their "done" waits until the newest is taken, so
    # the browser still has at most two events on their way. Events that arrive on another
    # thread (an ipykernel subshell) are handled on the loop of the thread that made the canvas.
    def _queue_event(self, event: dict) -> bool:
        """Queue ``event`` for the event loop; False when there is none (handle it now)."""
        if self._loop is None or self._loop.is_closed():
            return False
        with self._frame_lock:
            queue = self._events
            if queue and queue[-1]["type"] == "move" and event["type"] == "move":
                queue[-1] = event  # the newest position replaces one not handled yet
                self._owed_done += 1
                return True
            queue.append(event)
            schedule = not self._draining
            self._draining = True
        self.send({"type": "done"})
        if schedule:
            self._loop.call_soon_threadsafe(self._drain_events)
        return True

    def _drain_events(self) -> None:
        while True:
            with self._frame_lock:
                if not self._events:
                    self._draining = False
                    return
                event = self._events.pop(0)
                owed, self._owed_done = self._owed_done, 0
            if owed:
                self.send({"type": "done", "count": owed})
            try:
                self._dispatch(event)
            except Exception:  # noqa: BLE001 - one bad callback must not stop the queue
                logging.getLogger(__name__).exception("kfanim canvas: an input callback failed")

    def _dispatch(self, event: dict) -> None:
        for callback in list(self._event_callbacks):
            callback(event)


_BUTTONS = {0: MouseButton.LEFT, 1: MouseButton.MIDDLE, 2: MouseButton.RIGHT}


class FigureWidget(FrameCanvas, FigureCanvasAgg):
    """A matplotlib canvas (Agg) that is also a FrameCanvas: every draw and blit is pushed to
    the page, and pointer and key events become matplotlib events (``mpl_connect`` works).

    ``draw()`` renders the whole figure; ``blit(bbox)`` shows what was drawn since (the frame
    sent holds only the pixels that changed, whatever the bbox).
    """

    def __init__(self, figure, **kwargs) -> None:
        width, height = (int(v) for v in figure.bbox.size)  # as Agg sizes its buffer
        FrameCanvas.__init__(self, width=width, height=height, mime=RGBA, **kwargs)
        FigureCanvasAgg.__init__(self, figure)
        self._layer = Layer()  # every frame of a figure carries a layer (often empty)
        self._next_layer = None  # (background, layer) recorded by a Blitter during a draw
        self._background_shown = None  # the background array the page has as its picture
        self._stale = None  # after show_layer: draws the moving artists into the Agg buffer
        self.on_event(self._to_matplotlib)

    # -- what matplotlib calls -------------------------------------------------------------
    def draw(self) -> None:
        FigureCanvasAgg.draw(self)
        self._push_buffer()

    def blit(self, bbox=None) -> None:
        self._push_buffer()

    def draw_idle(self, *args, **kwargs) -> None:
        self.draw()

    def _push_buffer(self) -> None:
        self._stale = None
        pixels = np.asarray(self.get_renderer().buffer_rgba())
        height, width = pixels.shape[:2]  # the buffer's size: bbox.size may be fractional
        if (width, height) != (self.width, self.height):
            self.width, self.height = width, height
        layered, self._next_layer = self._next_layer, None
        if not self.has_view:
            return
        if layered is not None:  # a Blitter's full draw: its background, its artists as layer
            self._background_shown = layered[0]
            self.push(*layered)
        else:
            self._background_shown = None
            self.push(pixels, Layer())

    def show_layer(self, background: np.ndarray, layer: Layer, repaint: Callable[[], None]):
        """Show ``background`` (the same array object while it stays the same) with ``layer``
        drawn over it by the page. The Agg buffer is not drawn into; ``repaint()`` brings it up
        to date, and ``buffer_rgba()`` calls it first."""
        self._stale = repaint
        if background is self._background_shown:
            self.push(None, layer)
        else:
            self._background_shown = background
            self.push(background, layer)

    def buffer_rgba(self):
        """The Agg buffer, with what the page shows (moving artists drawn only as a layer are
        drawn into it first)."""
        repaint, self._stale = self._stale, None
        if repaint is not None:
            repaint()
        return FigureCanvasAgg.buffer_rgba(self)

    def _new_view(self) -> None:
        if self._frame is None:  # drawn before any view existed: hand over the Agg buffer
            if getattr(self, "_lastKey", None) is None:  # never rendered yet
                FigureCanvasAgg.draw(self)
            self._frame = np.array(self.get_renderer().buffer_rgba(), copy=True)
        super()._new_view()

    # -- browser events -> matplotlib events -----------------------------------------------
    def _to_matplotlib(self, event: dict) -> None:
        kind = event["type"]
        if kind in ("keydown", "keyup"):
            name = "key_press_event" if kind == "keydown" else "key_release_event"
            self.callbacks.process(name, KeyEvent(name, self, event["key"]))
            return
        x = event["x"]
        y = self.figure.bbox.height - event["y"]  # matplotlib counts from below
        button = _BUTTONS.get(event.get("button"))
        if kind == "down":
            name = "button_press_event"
            mouse = MouseEvent(name, self, x, y, button)
        elif kind == "dblclick":
            name = "button_press_event"
            mouse = MouseEvent(name, self, x, y, MouseButton.LEFT, dblclick=True)
        elif kind == "up":
            name = "button_release_event"
            mouse = MouseEvent(name, self, x, y, button)
        elif kind == "move":
            name = "motion_notify_event"
            mouse = MouseEvent(name, self, x, y)
        elif kind == "leave":
            name = "figure_leave_event"
            mouse = MouseEvent(name, self, x, y)
        elif kind == "wheel":
            step = -1 if event["dy"] > 0 else 1
            name = "scroll_event"
            mouse = MouseEvent(name, self, x, y, button="up" if step > 0 else "down", step=step)
        else:
            return
        self.callbacks.process(name, mouse)
