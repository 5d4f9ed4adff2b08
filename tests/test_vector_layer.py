"""kfanim.vector_layer: a figure's moving artists sent as drawing commands, drawn by the page.

The page draws the commands with its canvas 2D API; here they are drawn again with Agg
(``vector_layer.replay``) and compared with Agg's own drawing of the artists: a command that
loses a colour, a width, a dash, a clip box, a marker or a piece of a path shows up as
different pixels. Every explorer that blits is driven through a simulated page (the ``Page`` of
test_canvas), which checks that the explorers really send layers and that what the page ends up
showing is the figure the kernel has.
"""

from __future__ import annotations

import ipywidgets
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("anywidget")

import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from browser.conftest import pixel_mismatch  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402
from test_canvas import Page  # noqa: E402

from kfanim import plot, vector_layer  # noqa: E402
from kfanim import widgets as kw  # noqa: E402


def agg_and_replay(figure, artists):
    """(pixels Agg draws for ``artists`` over the background, pixels of the replayed layer)."""
    for artist in artists:
        artist.set_animated(True)
    canvas = figure.canvas
    canvas.draw()
    renderer = canvas.get_renderer()
    background = canvas.copy_from_bbox(figure.bbox)
    for artist in artists:
        if artist.get_visible():
            artist.draw(renderer)
    direct = np.array(renderer.buffer_rgba())
    layer = vector_layer.record(artists, renderer)
    canvas.restore_region(background)
    vector_layer.replay(layer, renderer)
    return direct, np.array(renderer.buffer_rgba()), layer


def differing(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that disagree, allowing a round marker stamped half a pixel away
    (``pixel_mismatch`` of the browser tests, with a tighter slack: both sides are Agg here)."""
    return pixel_mismatch(a, b, slack=24)


def test_the_artists_explorers_move_are_recorded_exactly():
    figure, ax = plt.subplots(figsize=(4, 3), dpi=80)
    ax.set_xlim(-0.5, 6.5)
    ax.set_ylim(-1.5, 1.5)
    x = np.linspace(0, 6, 360)
    artists = [
        *ax.plot(x, np.sin(x), lw=2.5),
        *ax.plot([1, 2, 3], [0.2, 0.5, -0.3], "o", color="red", markersize=8),
        *ax.plot([1, 2], [0, 1], "--", color="k", alpha=0.5),
        *ax.plot([2], [0.5], "o", mfc="none", mec="black", markersize=12),
        *ax.plot([0, 5], [1.4, 1.4], "s-", ms=5, color="green"),
        ax.quiver([1, 3], [0, 0], [1, 0.5], [0.5, 1], angles="xy", scale_units="xy", scale=1),
        ax.scatter([2, 5], [0.1, -0.5], s=60, c="purple"),
        ax.axvline(2.5, color="gray", lw=1),
        ax.axvspan(4, 5, color="orange", alpha=0.3),
        ax.add_patch(Rectangle((0.2, -1.2), 1, 0.5, facecolor="C1", edgecolor="k")),
        ax.add_patch(Polygon([[3, -1], [4, -0.5], [5, -1.2]], closed=True, alpha=0.4)),
        *ax.plot(x, np.where(x > 3, np.nan, np.cos(x)), color="C3"),  # NaN: two pieces
        *ax.plot(x, 10 * np.sin(x), color="C4"),  # mostly outside: clipped to the axes
    ]
    direct, replayed, layer = agg_and_replay(figure, artists)
    assert {c["k"] for c in layer.commands} == {"path", "markers"}
    assert len(layer.codes) == len(layer.floats)
    assert differing(direct, replayed) < 1e-4
    plt.close(figure)


def test_a_moving_text_is_recorded_with_its_font_place_and_colour():
    figure, ax = plt.subplots(figsize=(3, 2), dpi=80)
    text = ax.text(0.2, 0.5, "P = 1.25", fontsize=12, color="red", rotation=30)
    layer = vector_layer.record([text], figure.canvas.get_renderer())
    (command,) = layer.commands
    assert command["k"] == "text" and command["s"] == "P = 1.25"
    assert command["fill"] == "rgba(255,0,0,1)"
    assert command["angle"] == pytest.approx(30.0)
    assert f"{12 * 80 / 72:.2f}px" in command["font"]
    x, y = ax.transData.transform((0.2, 0.5))
    assert command["x"] == pytest.approx(x, abs=15)  # the baseline's start, near the anchor
    assert command["y"] == pytest.approx(figure.bbox.height - y, abs=15)
    plt.close(figure)


@pytest.mark.parametrize(
    "make",
    [
        lambda ax: ax.text(0.5, 0.5, r"$m_0$"),  # mathtext
        lambda ax: ax.imshow(np.eye(3)),
        lambda ax: ax.add_patch(Rectangle((0, 0), 0.5, 0.5, hatch="//")),
    ],
    ids=["mathtext", "image", "hatch"],
)
def test_what_the_page_cannot_draw_is_refused_and_the_frame_drawn_with_agg(make):
    figure = plot.new_figure((3.0, 2.0), dpi=80)
    ax = figure.add_subplot()
    artist = make(ax)
    with pytest.raises(vector_layer.Unsupported):
        vector_layer.record([artist], figure.canvas.get_renderer())
    blitter = plot.Blitter(figure, [artist])
    page = Page(figure.canvas)
    blitter.full_redraw()
    blitter.update()
    page.draw()
    page.draw()
    assert page.layers == 0  # every frame was Agg's picture, with an empty layer
    np.testing.assert_array_equal(page.pixels, np.asarray(figure.canvas.buffer_rgba()))


STYLES = st.fixed_dictionaries(
    {
        "linestyle": st.sampled_from(["-", "--", ":", "-.", "none"]),
        "marker": st.sampled_from(["", "o", "s", "^", "x", "+", "D", "."]),
        "linewidth": st.floats(0.0, 6.0),
        "alpha": st.floats(0.1, 1.0),
        "color": st.sampled_from(["C0", "C3", "k", "#12ab34"]),
        "markersize": st.floats(1.0, 14.0),
    }
)
# Points on and far off the canvas, and gaps (NaN). Not beyond 1e6: Agg itself can take
# minutes to dash a line to a point 1e30 away (the recording cuts lines at the canvas' edge).
VALUES = st.one_of(st.floats(-1e6, 1e6), st.just(float("nan")))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(VALUES, VALUES), max_size=30), STYLES)
def test_any_line_data_and_style_is_recorded_as_agg_draws_it(points, style):
    figure, ax = plt.subplots(figsize=(3, 2), dpi=80)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-2, 2)
    xy = np.array(points, dtype=float).reshape(-1, 2)
    (line,) = ax.plot(xy[:, 0], xy[:, 1], **style)
    direct, replayed, layer = agg_and_replay(figure, [line])
    assert np.isfinite(layer.floats).all()
    # Agg and the recording take the same geometry; antialiasing of dashes restarted at a
    # NaN gap may differ by a few edge pixels.
    assert differing(direct, replayed) < 0.002
    plt.close(figure)


# Collections: line segments, filled polygons and quiver arrows, in one style for every item
# (one command per item, the style worked out once) or, with several colours, in matplotlib's
# own per-item loop; offsets on and off the canvas and not finite (an item matplotlib skips).
OFFSET = st.one_of(st.floats(-3.0, 3.0), st.just(float("nan")))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    kind=st.sampled_from(["segments", "polygons", "quiver"]),
    count=st.integers(1, 8),
    seed=st.integers(0, 2**16),
    colours=st.sampled_from([1, 3]),
    alpha=st.sampled_from([1.0, 0.5]),
    width=st.sampled_from([0.0, 1.0, 2.5]),
    dashed=st.booleans(),
    offsets=st.lists(st.tuples(OFFSET, OFFSET), max_size=3),
)
def test_any_collection_is_recorded_as_agg_draws_it(
    kind, count, seed, colours, alpha, width, dashed, offsets
):
    from matplotlib.collections import LineCollection, PolyCollection

    figure, ax = plt.subplots(figsize=(3, 2), dpi=80)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-2, 2)
    rng = np.random.default_rng(seed)
    palette = ["C0", "C3", "#12ab34"][:colours]
    style = {"alpha": alpha, "linewidths": width, "linestyles": "--" if dashed else "-"}
    if kind == "segments":
        lines = rng.uniform(-2.5, 2.5, (count, 2, 2))
        lines[: count // 2, 1, 0] = lines[: count // 2, 0, 0]  # some vertical: snapped
        artist = ax.add_collection(LineCollection(lines, colors=palette, **style))
    elif kind == "polygons":
        shapes = rng.uniform(-1.5, 1.5, (count, 1, 2)) + rng.uniform(-0.4, 0.4, (count, 4, 2))
        artist = ax.add_collection(
            PolyCollection(shapes, facecolors=palette, edgecolors="k", **style)
        )  # fmt: skip
    else:
        x, y, u, v = rng.uniform(-1.5, 1.5, (4, count))
        artist = ax.quiver(x, y, u, v, color=palette, angles="xy", scale_units="xy", scale=1)
        artist.set_alpha(alpha)
    if offsets and kind != "quiver":
        artist.set_offsets(np.array(offsets, dtype=float))
        artist.set_offset_transform(ax.transData)
    if dashed and width == 0.0 and kind != "quiver":
        # matplotlib's own loop cannot scale dashes to a zero width (Agg's C++ loop draws no
        # stroke): refused, so the frame is drawn with Agg
        figure.canvas.draw()
        with pytest.raises(vector_layer.Unsupported, match="dash"):
            vector_layer.record([artist], figure.canvas.get_renderer())
        plt.close(figure)
        return
    direct, replayed, layer = agg_and_replay(figure, [artist])
    assert np.isfinite(layer.floats).all()
    assert differing(direct, replayed) < 2e-3
    plt.close(figure)


@pytest.mark.parametrize("width", [1.0, 2.0])
def test_rectilinear_segments_are_snapped_to_pixels_as_agg_snaps_them(width):
    """Vertical and horizontal segments (the lessons' cursors and guide lines) at fractional
    places: Agg snaps them to the pixel grid, and so does the recording, pixel for pixel."""
    from matplotlib.collections import LineCollection

    figure, ax = plt.subplots(figsize=(3, 2), dpi=80)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-2, 2)
    places = np.linspace(-1.7, 1.7, 8) + 0.013
    segments = [[(x, -1.5), (x, 1.5)] for x in places] + [[(-1.5, y), (1.5, y)] for y in places]
    artist = ax.add_collection(LineCollection(segments, colors="k", linewidths=width))
    direct, replayed, layer = agg_and_replay(figure, [artist])
    assert len(layer.commands) == len(segments)
    assert differing(direct, replayed) == 0.0
    plt.close(figure)


def test_a_collection_in_one_style_works_its_style_out_once(monkeypatch):
    """One style for every item: one command per item and one style worked out, not one
    per item; several colours: matplotlib's loop, one style per item."""
    from matplotlib.collections import LineCollection

    figure, ax = plt.subplots(figsize=(3, 2), dpi=80)
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 1)
    one = ax.add_collection(LineCollection([[(i, 0.1), (i + 0.5, 0.9)] for i in range(8)]))
    many = ax.add_collection(
        LineCollection([[(i, 0.9), (i + 0.5, 0.1)] for i in range(8)], colors=["C0", "C1"])
    )  # fmt: skip
    calls = []
    style = vector_layer.RecordingRenderer._style
    monkeypatch.setattr(
        vector_layer.RecordingRenderer, "_style",
        lambda self, gc, face: calls.append(1) or style(self, gc, face),
    )  # fmt: skip
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    layer = vector_layer.record([one], renderer)
    assert (len(layer.commands), len(calls)) == (8, 1)
    calls.clear()
    layer = vector_layer.record([many], renderer)
    assert (len(layer.commands), len(calls)) == (8, 8)
    assert {c["stroke"] for c in layer.commands} == {
        vector_layer._css(matplotlib.colors.to_rgba(c)) for c in ("C0", "C1")
    }
    plt.close(figure)


def test_a_layer_frame_sends_no_pixels_and_far_fewer_bytes():
    figure = plot.new_figure((6.0, 4.0), dpi=80)
    ax = figure.add_subplot()
    ax.set_xlim(0, 1)
    ax.set_ylim(-1, 1)
    x = np.linspace(0, 1, 360)
    (line,) = ax.plot(x, np.sin(6 * x), lw=2)
    blitter = plot.Blitter(figure, [line])
    page = Page(figure.canvas)
    blitter.full_redraw()
    page.draw()
    sizes = []
    for phase in np.linspace(0, 3, 10):
        line.set_ydata(np.sin(6 * x + phase))
        before = figure.canvas.bytes_sent
        blitter.update()
        sizes.append(figure.canvas.bytes_sent - before)
        message, _ = page.queue[-1]
        assert message["rows"] == 0 and message["layer"]
        page.draw()
    assert max(sizes) < 8_000  # 360 points as float32 and their codes, and one command
    np.testing.assert_array_equal(page.pixels, np.asarray(figure.canvas.buffer_rgba()))


# -- every explorer that blits: it sends layers, and the page shows the kernel's figure ---------
EXPLORERS = {
    "avars": lambda: kw.avars_explorer(),
    "linear": lambda: kw.linear_explorer(),
    "hermite": lambda: kw.hermite_explorer(),
    "catmull-rom": lambda: kw.catmull_rom_explorer(),
    "bezier": lambda: kw.bezier_explorer(),
    "bspline": lambda: kw.bspline_explorer(),
    "polynomial": lambda: kw.polynomial_explorer(),
    "local-global": lambda: kw.local_global_explorer(),
    "timing": lambda: kw.timing_explorer(),
    "euler-filter": lambda: kw.euler_filter_explorer(),
}


@pytest.mark.parametrize("name", sorted(EXPLORERS))
def test_every_explorer_sends_its_moving_artists_as_layers(name):
    explorer = EXPLORERS[name]()
    canvas = explorer.figure.canvas
    page = Page(canvas)
    page.draw()
    sliders = [
        w
        for w in explorer.controls.values()
        if isinstance(w, ipywidgets.FloatSlider | ipywidgets.IntSlider) and w.max > w.min
    ]
    assert sliders, name
    for slider in sliders:
        for fraction in (0.3, 0.6, 0.45):
            slider.value = type(slider.value)(slider.min + fraction * (slider.max - slider.min))
            page.draw()
    page.draw()
    assert page.layers > 0, f"{name}: no frame carried a layer (every update drawn with Agg)"
    shown, kernel = page.pixels, np.asarray(canvas.buffer_rgba())
    assert differing(shown, kernel) < 1e-3, name
