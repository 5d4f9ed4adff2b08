"""Moving artists as drawing commands for the browser's own canvas (view layer).

During a drag, an explorer changes a few artists (the curve, the keys, the tangent handles)
over a background that stays the same. Rasterizing them with Agg, finding the changed pixels,
compressing and sending them, and inflating them in the page cost more than the update itself,
on both cores of a small machine. Here the artists are *recorded* instead: ``record`` draws them
into a ``RecordingRenderer``, a matplotlib renderer that keeps each path, marker set and text as
a command (pixel coordinates, y down, colours as CSS) with its vertices in one float32 array.
``kfanim.canvas.FigureWidget`` sends the commands with the frame, the page keeps the background
picture and draws the commands over it with the canvas 2D API (``data/frame_canvas.js``).

A collection whose items share one style (quiver arrows, line segments) is recorded item by
item with its style worked out once (``python -m benchmarks --only explorers``: the local /
global explorer's update 11.1-12.0 -> 9.6-9.9 ms). What cannot be expressed that way (images,
hatches, clip paths, sketch styles, mathtext, a dashed collection of zero width) raises
``Unsupported``; the caller then draws that frame with Agg, exactly as before. ``replay``
draws recorded commands with Agg again: the tests compare it with Agg's own drawing, which
checks that nothing of a drawn artist is lost on the way.
"""

from __future__ import annotations

import numpy as np
from matplotlib.backend_bases import GraphicsContextBase, RendererBase
from matplotlib.path import Path
from matplotlib.transforms import IdentityTransform

__all__ = ["Layer", "RecordingRenderer", "Unsupported", "record", "replay"]

MOVETO, LINETO, CURVE3, CURVE4, CLOSEPOLY, STOP = (
    Path.MOVETO, Path.LINETO, Path.CURVE3, Path.CURVE4, Path.CLOSEPOLY, Path.STOP,
)  # fmt: skip
LIMIT = 1e7  # pixels: where far vertices are brought to (float32 holds them to ~1 pixel)
SNAP_MAX_VERTICES = 1024  # Agg snaps only short rectilinear paths (path_converters.h)
_CAPS = {"butt": "butt", "round": "round", "projecting": "square"}


class Unsupported(Exception):
    """An artist needs something the page's canvas commands do not express."""


class Layer:
    """Recorded drawing commands: ``commands`` (JSON-ready dicts), ``floats`` (float32 x, y
    pairs, pixels from the top left) and ``codes`` (uint8 matplotlib path codes, one per
    vertex). A command's ``"v"`` is ``[first vertex, vertex count]`` into both arrays."""

    def __init__(self) -> None:
        self.commands: list[dict] = []
        self._floats: list[np.ndarray] = []
        self._codes: list[np.ndarray] = []
        self._count = 0

    def add_vertices(self, xy: np.ndarray, codes: np.ndarray) -> list[int]:
        start = self._count
        self._floats.append(np.asarray(xy, np.float32).reshape(-1, 2))
        self._codes.append(np.asarray(codes, np.uint8).ravel())
        self._count += len(codes)
        return [start, len(codes)]

    @property
    def floats(self) -> np.ndarray:
        return np.concatenate(self._floats) if self._floats else np.empty((0, 2), np.float32)

    @property
    def codes(self) -> np.ndarray:
        return np.concatenate(self._codes) if self._codes else np.empty(0, np.uint8)

    def buffers(self) -> list[bytes]:
        """The two arrays as bytes, in the order the page reads them."""
        return [self.floats.tobytes(), self.codes.tobytes()]


def _css(rgba) -> str:
    r, g, b, a = (float(c) for c in rgba)
    return f"rgba({round(255 * r)},{round(255 * g)},{round(255 * b)},{a:.4g})"


def _should_snap(codes: np.ndarray, xy: np.ndarray) -> bool:
    """Agg's automatic snapping: only short paths of horizontal and vertical lines."""
    if len(codes) > SNAP_MAX_VERTICES or len(codes) < 2:
        return False
    first = xy[1] - xy[0]  # a sampled curve is seldom rectilinear from its first step
    if codes[1] == LINETO and abs(first[0]) >= 1e-4 and abs(first[1]) >= 1e-4:
        return False
    if np.any((codes == CURVE3) | (codes == CURVE4)):
        return False
    steps = np.diff(xy, axis=0)[codes[1:] == LINETO]
    if steps.size == 0:
        return False
    return bool(np.all((np.abs(steps[:, 0]) < 1e-4) | (np.abs(steps[:, 1]) < 1e-4)))


def _snapped(xy: np.ndarray, width: float) -> np.ndarray:
    """Vertices moved onto pixel centres (odd line widths) or pixel edges (even ones)."""
    return np.floor(xy + 0.5) + (0.5 if round(width) % 2 else 0.0)


class RecordingRenderer(RendererBase):
    """A renderer that records instead of drawing; text is measured by ``agg`` (the figure's
    own renderer), so the layout is the one Agg would draw."""

    def __init__(self, agg, layer: Layer | None = None) -> None:
        super().__init__()
        self._agg = agg
        self.width, self.height = agg.get_canvas_width_height()
        self.dpi = agg.dpi
        self.layer = layer if layer is not None else Layer()

    # -- what artists ask a renderer -------------------------------------------------------
    def get_canvas_width_height(self):
        return self.width, self.height

    def points_to_pixels(self, points):
        return points * self.dpi / 72.0

    def flipy(self) -> bool:
        return False

    def new_gc(self):
        return GraphicsContextBase()

    def get_text_width_height_descent(self, s, prop, ismath):
        return self._agg.get_text_width_height_descent(s, prop, ismath)

    def option_image_nocomposite(self) -> bool:
        return True

    # -- helpers ---------------------------------------------------------------------------
    def _pixels(self, path: Path, transform, clip: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Vertices in pixels from the top left (NaNs split the path) and their codes.

        With ``clip`` (a line, not a filled shape), the path is cut at the canvas' edge plus
        a pixel, as Agg cuts it before dashing: a dash pattern then starts where Agg's does,
        and a line to a point 1e30 away stays a line of a few hundred pixels."""
        box = (-1.0, -1.0, self.width + 1.0, self.height + 1.0) if clip else None
        cleaned = path.cleaned(transform=transform, remove_nans=True, clip=box, curves=True)
        codes = np.asarray(cleaned.codes)
        keep = codes != STOP
        xy = np.array(cleaned.vertices[keep], dtype=float)
        codes = codes[keep]
        xy[:, 1] = self.height - xy[:, 1]
        # A filled shape cannot be cut like a line: its far corners are only brought within
        # float32's range (what it covers on the canvas changes only for shapes that big).
        np.clip(xy, -LIMIT, LIMIT, out=xy)
        return xy, codes

    def _style(self, gc, face) -> dict:
        if gc.get_hatch() is not None or gc.get_sketch_params() is not None:
            raise Unsupported("hatch or sketch")
        if gc.get_clip_path()[0] is not None:
            raise Unsupported("clip path")
        style: dict = {}
        width = float(self.points_to_pixels(gc.get_linewidth()))
        rgb = gc.get_rgb()
        if width > 0 and rgb[3] > 0:
            style.update(stroke=_css(rgb), lw=width, cap=_CAPS.get(gc.get_capstyle(), "butt"))
            style["join"] = gc.get_joinstyle() or "miter"
            offset, dashes = gc.get_dashes()
            if dashes is not None and len(dashes):
                pattern = [float(self.points_to_pixels(d)) for d in dashes]
                style["dash"] = [float(self.points_to_pixels(offset or 0.0)), pattern]
        if face is not None:
            alpha = gc.get_alpha() if len(face) == 3 or gc.get_forced_alpha() else face[3]
            if alpha > 0:
                style["fill"] = _css((*face[:3], alpha))
        box = gc.get_clip_rectangle()
        if box is not None:
            x0, y0, x1, y1 = (float(v) for v in box.extents)
            style["clip"] = [x0, self.height - y1, x1 - x0, y1 - y0]
        return style

    # -- drawing ---------------------------------------------------------------------------
    def _add_path(self, path, transform, style: dict, filled: bool, snap: bool) -> None:
        """One ``path`` command in ``style`` (a line is cut at the canvas' edge, a filled shape
        is not; a stroke is snapped as Agg snaps it unless ``snap`` is False)."""
        xy, codes = self._pixels(path, transform, clip=not filled)
        if not len(codes):
            return
        if snap and "stroke" in style and _should_snap(codes, xy):
            xy = _snapped(xy, style["lw"])
        self.layer.commands.append({"k": "path", "v": self.layer.add_vertices(xy, codes), **style})

    def draw_path(self, gc, path, transform, rgbFace=None):
        style = self._style(gc, rgbFace)
        if "stroke" in style or "fill" in style:
            self._add_path(path, transform, style, rgbFace is not None, gc.get_snap() is not False)

    def draw_path_collection(
        self, gc, master_transform, paths, all_transforms, offsets, offset_trans, facecolors,
        edgecolors, linewidths, linestyles, antialiaseds, urls, offset_position, **kwargs,
    ):  # fmt: skip
        """A collection whose items share one style (quiver arrows, line segments): one
        ``path`` command per item, as matplotlib's own loop records them, with the style
        worked out once. Collections whose items differ in style take matplotlib's loop."""
        hatchcolors = kwargs.get("hatchcolors")  # matplotlib 3.11 and later
        hatchcolors = [] if hatchcolors is None else hatchcolors
        per_item = (facecolors, edgecolors, linewidths, linestyles, antialiaseds, hatchcolors)
        try:
            if any(len(values) > 1 for values in per_item) or not len(paths):
                return super().draw_path_collection(
                    gc, master_transform, paths, all_transforms, offsets, offset_trans,
                    facecolors, edgecolors, linewidths, linestyles, antialiaseds, urls,
                    offset_position, **kwargs,
                )  # fmt: skip
            # The one style by matplotlib's own rules (transparent edges and faces dropped, no
            # edge colour no stroke): its generator, for one item at the origin.
            extra = {"hatchcolors": hatchcolors} if "hatchcolors" in kwargs else {}
            first = next(
                self._iter_collection(
                    gc, [None], np.zeros((1, 2)), IdentityTransform(), facecolors, edgecolors,
                    linewidths, linestyles, antialiaseds, list(urls)[:1], offset_position,
                    **extra,
                ),
                None,
            )  # fmt: skip
        except ValueError as exc:  # e.g. dashes of a zero line width, which Agg draws as none
            raise Unsupported(f"collection style: {exc}") from exc
        if first is None:
            return
        gc0, face = first[3], first[4]
        style = self._style(gc0, face)
        if "stroke" not in style and "fill" not in style:
            return
        snap = gc0.get_snap() is not False
        raw = list(self._iter_collection_raw_paths(master_transform, paths, all_transforms))
        places = offset_trans.transform(offsets) if len(offsets) else np.zeros((1, 2))
        for i in range(max(len(raw), len(offsets))):
            path, transform = raw[i % len(raw)]
            xo, yo = places[i % len(places)]
            if not (np.isfinite(xo) and np.isfinite(yo)):
                continue
            if xo != 0 or yo != 0:
                transform = transform.frozen().translate(xo, yo)
            self._add_path(path, transform, style, face is not None, snap)

    def draw_markers(self, gc, marker_path, marker_trans, path, trans, rgbFace=None):
        style = self._style(gc, rgbFace)
        if "stroke" not in style and "fill" not in style:
            return
        shape, shape_codes = self._pixels(marker_path, marker_trans)
        shape[:, 1] -= self.height  # an offset from the marker's place: y down
        at, at_codes = self._pixels(path, trans)
        at = at[(at_codes != CLOSEPOLY)]
        if not len(shape_codes) or not len(at):
            return
        # As Agg does: every marker is stamped at whole pixels, and a rectilinear one (a
        # square, a plus) has its outline snapped to them too.
        at = np.floor(at + 0.5)
        if gc.get_snap() is not False and _should_snap(shape_codes, shape):
            shape = _snapped(shape, style.get("lw", 0.0))
        command = {"k": "markers", "v": self.layer.add_vertices(shape, shape_codes), **style}
        command["at"] = self.layer.add_vertices(at, np.full(len(at), MOVETO))
        self.layer.commands.append(command)

    def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if ismath:
            raise Unsupported("mathtext")
        if not s:
            return
        rgb = gc.get_rgb()
        size = float(self.points_to_pixels(prop.get_size_in_points()))
        family = ", ".join([*prop.get_family(), "sans-serif"])
        weight = prop.get_weight()
        if not isinstance(weight, int):
            weight = {"normal": 400, "bold": 700}.get(weight, 400)
        font = f"{prop.get_style()} {weight} {size:.2f}px {family}"
        command = {"k": "text", "s": s, "x": float(x), "y": float(self.height - y)}
        command.update(angle=float(angle), font=font, fill=_css(rgb))
        box = gc.get_clip_rectangle()
        if box is not None:
            x0, y0, x1, y1 = (float(v) for v in box.extents)
            command["clip"] = [x0, self.height - y1, x1 - x0, y1 - y0]
        self.layer.commands.append(command)

    def draw_image(self, gc, x, y, im, transform=None):
        raise Unsupported("image")

    def draw_gouraud_triangles(self, gc, triangles_array, colors_array, transform):
        raise Unsupported("gouraud triangles")

    def draw_tex(self, gc, x, y, s, prop, angle, *, mtext=None):
        raise Unsupported("TeX")

    def start_rasterizing(self):
        raise Unsupported("rasterized artist")

    def start_filter(self):
        raise Unsupported("agg filter")


def record(artists, agg) -> Layer:
    """Draw the visible ``artists`` (in the order given) into a new ``Layer``; ``agg`` is the
    figure's Agg renderer (for text metrics and the canvas size). Raises ``Unsupported``."""
    renderer = RecordingRenderer(agg)
    for artist in artists:
        if artist.get_visible():
            artist.draw(renderer)
    return renderer.layer


def replay(layer: Layer, agg) -> None:
    """Draw ``layer``'s commands into the Agg renderer ``agg``, as the page draws them on its
    canvas. For tests: Agg's drawing of the recorded commands should match Agg's drawing of
    the artists."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.transforms import Affine2D, Bbox

    height = agg.get_canvas_width_height()[1]
    floats, codes = layer.floats.astype(float), layer.codes
    flip = Affine2D().scale(1.0, -1.0).translate(0.0, height)

    def path(span):
        start, count = span
        return Path(floats[start : start + count], codes[start : start + count])

    def rgba(css: str | None):
        if css is None:
            return None
        parts = css[css.index("(") + 1 : -1].split(",")
        return tuple(float(p) / 255 for p in parts[:3]) + (float(parts[3]),)

    for command in layer.commands:
        gc = agg.new_gc()
        stroke = rgba(command.get("stroke"))
        gc.set_linewidth(command.get("lw", 0.0) * 72.0 / agg.dpi if stroke else 0.0)
        gc.set_foreground(stroke if stroke else (0, 0, 0, 0), isRGBA=True)
        gc.set_snap(False)
        if "dash" in command:
            offset, pattern = command["dash"]
            gc.set_dashes(offset * 72.0 / agg.dpi, [d * 72.0 / agg.dpi for d in pattern])
        cap = command.get("cap", "butt")
        gc.set_capstyle("projecting" if cap == "square" else cap)
        gc.set_joinstyle(command.get("join", "miter"))
        if "clip" in command:
            x, y, w, h = command["clip"]
            gc.set_clip_rectangle(Bbox.from_bounds(x, height - y - h, w, h))
        face = rgba(command.get("fill"))
        if command["k"] == "text":
            style, weight, size, family = command["font"].split(" ", 3)
            prop = FontProperties(
                family=[f.strip() for f in family.split(",")][:-1] or None,
                style=style,
                weight=int(weight),
                size=float(size.removesuffix("px")) * 72.0 / agg.dpi,
            )
            gc.set_foreground(face, isRGBA=True)
            y = height - command["y"]
            agg.draw_text(gc, command["x"], y, command["s"], prop, command["angle"])
        elif command["k"] == "path":
            agg.draw_path(gc, path(command["v"]), flip, face)
        else:  # each marker as its own path, as the page draws them (no snapping by Agg)
            shape = path(command["v"])
            for x, y in path(command["at"]).vertices:
                moved = Path(shape.vertices + [x, y], shape.codes)
                agg.draw_path(gc, moved, flip, face)
        gc.restore()
