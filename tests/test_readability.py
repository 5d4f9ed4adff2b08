"""Readable on a projector: every explorer and every static lesson figure, built with defaults.

Measured, not guessed: a matplotlib text of p points on a figure of d dpi is p * d / 72 pixels
tall (at least 11 px); texts' window extents after a draw (none overlap); legend boxes against
the data lines' points on the screen (no line runs under a legend); the width of a control's
description in the widgets' 13 px font against its label width (no truncated label); and the
numbers of the readouts (no long float reprs, no "+ -").
"""

from __future__ import annotations

import functools
import html
import re

import ipywidgets
import numpy as np
import pytest
from matplotlib.font_manager import FontProperties
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.text import Text
from matplotlib.textpath import TextToPath

from kfanim import figures, widgets

MIN_PX = 11.0
WIDGET_FONT_PX = 13.0  # --jp-widgets-font-size in JupyterLab (ipywidgets 8)
EXPLORERS = sorted(n for n in widgets.__all__ if n.endswith(("_explorer", "_inline")))

# The lessons' own arguments (notebooks 01-04), so the figures are the ones students see.
STATIC = {
    "inbetween_figure": lambda: figures.inbetween_figure(
        (0, 1, 2, 3, 4, 5), (0.0, 1.5, 3.5, 5.5, 7.0, 8.0), fps=10, label="position x (m)"
    ),
    "linear_figure": lambda: figures.linear_figure(
        [0.0, 1.0, 2.5, 3.0, 4.0],
        [0.5, 2.0, 1.0, 2.4, 1.6],
        [[0.0, 0.0], [2.0, 1.6], [3.6, 0.4], [3.2, 2.4], [5.0, 2.0]],
        t=1.6,
    ),
    "hermite_basis_figure": figures.hermite_basis_figure,
    "tangent_length_figure": figures.tangent_length_figure,
    "catmull_rom_figure": lambda: figures.catmull_rom_figure(
        np.arange(6.0), [0.0, 1.8, 0.9, 2.6, 0.6, 1.4]
    ),
    "tangent_rules_figure": lambda: figures.tangent_rules_figure(
        [0.0, 1.0, 2.6, 3.0, 4.0, 5.0], [0.0, 1.8, 0.9, 2.6, 0.6, 1.4]
    ),
    "continuity_figure": lambda: figures.continuity_figure(
        np.arange(6.0), [0.0, 1.8, 0.9, 2.6, 0.6, 1.4]
    ),
    "runge_figure": lambda: figures.runge_figure(counts=(5, 9, 13)),
    "de_casteljau_figure": lambda: figures.de_casteljau_figure(
        [[0.0, 0.0], [0.8, 2.2], [2.8, 2.8], [4.0, 0.3], [5.4, 1.8]], u=0.4
    ),
    "catmull_rom_paths_figure": lambda: figures.catmull_rom_paths_figure(
        [[-8.7, -5.0], [0.0, 0.0], [1.0, 0.0], [9.7, -5.0]]
    ),
}


def test_every_static_figure_and_explorer_is_covered():
    assert sorted(STATIC) == sorted(figures.__all__)
    assert len(EXPLORERS) >= 16


@functools.cache
def explorer(name: str):
    return getattr(widgets, name)()


# -- measuring ---------------------------------------------------------------------------------
def texts(figure) -> list[Text]:
    return [t for t in figure.findobj(Text) if t.get_text().strip()]


def size_px(text: Text) -> float:
    return text.get_fontsize() * text.figure.dpi / 72.0


def drawn_texts(figure) -> list[Text]:
    """The non-empty texts a draw puts on the canvas: tick labels only of the ticks the axes
    draw (inside the view limits, labels switched on), other texts when visible."""
    ticks, drawn = set(), []
    for ax in figure.axes:
        for axis in ax._axis_map.values():
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                ticks.update({id(tick.label1), id(tick.label2)})
            if not axis.get_visible() or not ax.get_visible():
                continue
            for tick in axis._update_ticks():
                drawn += [label for label in (tick.label1, tick.label2) if label.get_visible()]
    drawn = [t for t in drawn if t.get_text().strip()]
    return drawn + [t for t in texts(figure) if id(t) not in ticks and t.get_visible()]


def overlapping(figure) -> list[tuple[str, str]]:
    """Pairs of drawn texts whose window extents overlap (by more than half a pixel)."""
    renderer = figure.canvas.get_renderer()
    figure.draw(renderer)
    boxes = [(t, t.get_window_extent(renderer)) for t in drawn_texts(figure)]
    pairs = []
    for i, (a, box_a) in enumerate(boxes):
        for b, box_b in boxes[i + 1 :]:
            width = min(box_a.x1, box_b.x1) - max(box_a.x0, box_b.x0)
            height = min(box_a.y1, box_b.y1) - max(box_a.y0, box_b.y0)
            if width > 0.5 and height > 0.5:
                pairs.append((a.get_text(), b.get_text()))
    return pairs


def outside(figure) -> list[str]:
    """Drawn texts that stick out of the figure (cut off at the canvas edge)."""
    renderer = figure.canvas.get_renderer()
    figure.draw(renderer)
    width, height = figure.bbox.width, figure.bbox.height
    cut = []
    for text in drawn_texts(figure):
        box = text.get_window_extent(renderer)
        if box.x0 < -0.5 or box.y0 < -0.5 or box.x1 > width + 0.5 or box.y1 > height + 0.5:
            cut.append(text.get_text())
    return cut


def legends(figure) -> list[Legend]:
    found = [ax.get_legend() for ax in figure.axes if ax.get_legend() is not None]
    return found + list(figure.legends)


def data_lines(figure) -> list[Line2D]:
    """Lines drawn in data coordinates (curves, keys; not cursors that span the axes)."""
    return [
        line
        for ax in figure.axes
        for line in ax.lines
        if line.get_visible() and line.get_transform() == ax.transData and len(line.get_xdata())
    ]


def covered_lines(figure, covers=None) -> list[str]:
    """Data lines that run under a legend, or under the ``covers`` (text artists), on the
    screen: their points and the segments between them."""
    renderer = figure.canvas.get_renderer()
    figure.draw(renderer)
    under = []
    for cover in legends(figure) if covers is None else covers:
        box = cover.get_window_extent(renderer)
        for line in data_lines(figure):
            if covers is not None and line.axes is not cover.axes:
                continue
            xy = np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)
            xy = xy[np.isfinite(xy).all(axis=1)]
            if len(xy) == 0:
                continue
            screen = line.get_transform().transform(xy)
            if len(screen) > 1 and line.get_linestyle() not in ("None", "none", ""):
                steps = np.linspace(0.0, 1.0, 12)[:, None, None]
                screen = (screen[:-1] * (1 - steps) + screen[1:] * steps).reshape(-1, 2)
            inside = (
                (screen[:, 0] > box.x0)
                & (screen[:, 0] < box.x1)
                & (screen[:, 1] > box.y0)
                & (screen[:, 1] < box.y1)
            )
            if inside.any():
                under.append(line.get_label())
    return under


_FONT = FontProperties(family="DejaVu Sans", size=WIDGET_FONT_PX)


def text_width_px(text: str) -> float:
    """The width of ``text`` in the widgets' 13 px font (DejaVu Sans, wider than most UI fonts)."""
    width, _, _ = TextToPath().get_text_width_height_descent(text, _FONT, ismath=False)
    return float(width)


def all_widgets(root) -> list:
    seen, todo = [], [root]
    while todo:
        item = todo.pop()
        seen.append(item)
        todo.extend(getattr(item, "children", ()) or ())
    return seen


def px(value) -> float | None:
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)px\s*", str(value or ""))
    return float(match.group(1)) if match else None


def truncated_labels(root) -> list[str]:
    bad = []
    for item in all_widgets(root):
        description = getattr(item, "description", "")
        style = getattr(item, "style", None)
        width = px(getattr(style, "description_width", None))
        if description and width is not None and not isinstance(item, ipywidgets.Button):
            if text_width_px(description) > width:
                bad.append(f"{description!r}: {text_width_px(description):.0f} px > {width:.0f}")
        if isinstance(item, ipywidgets.Button) and description:
            width = px(item.layout.width)
            if width is not None and text_width_px(description) + 24 > width:
                bad.append(f"button {description!r} in {width:.0f} px")
        if isinstance(item, ipywidgets.ToggleButtons):
            width = px(item.style.button_width)
            for label in item._options_labels:
                if width is not None and text_width_px(label) + 16 > width:
                    bad.append(f"toggle {label!r} in {width:.0f} px")
    return bad


RAW_FLOAT = re.compile(r"\d\.\d{5,}")
PLUS_MINUS = re.compile(r"[+\-\u2212]\s*[\-\u2212]\s*\d")


def readouts(root) -> list[str]:
    out = []
    for item in all_widgets(root):
        if isinstance(item, ipywidgets.HTML | ipywidgets.HTMLMath | ipywidgets.Label):
            text = html.unescape(re.sub(r"<[^>]+>", " ", item.value or ""))
            out.append(re.sub(r"\s+", " ", text))
    return out


def unreadable_numbers(root) -> list[str]:
    return [t for t in readouts(root) if RAW_FLOAT.search(t) or PLUS_MINUS.search(t)]


# -- the helpers measure what they claim -------------------------------------------------------
def test_the_measures_catch_what_they_look_for():
    from kfanim import plot

    fig = plot.new_figure((5.0, 3.5), dpi=80)
    ax = fig.add_subplot()
    a = ax.text(0.5, 0.5, "overlapping text", fontsize=7)
    ax.text(0.5, 0.5, "overlapping text", fontsize=12)
    ax.text(0.99, 0.5, "cut at the edge", transform=fig.transFigure)
    assert size_px(a) == pytest.approx(7 * 80 / 72)
    assert ("overlapping text", "overlapping text") in overlapping(fig)
    assert outside(fig) == ["cut at the edge"]
    ax.plot([0.0, 1.0], [0.95, 0.95], label="a line under the legend")
    ax.set(xlim=(0, 1), ylim=(0, 1))
    ax.legend(loc="upper right")
    assert covered_lines(fig) == ["a line under the legend"]
    assert text_width_px("number of keys") > text_width_px("keys") > 20
    slider = ipywidgets.FloatSlider(
        description="number of keys", style={"description_width": "60px"}
    )
    assert truncated_labels(ipywidgets.VBox([slider]))
    assert unreadable_numbers(ipywidgets.HTML("t = 3.9104970414201183"))
    assert unreadable_numbers(ipywidgets.HTML("P = 1.0 + -0.233 u"))
    assert not unreadable_numbers(ipywidgets.HTML("P = 1.0 &minus; 0.233 u, t = 3.91"))


def figure_of(name):
    figure = getattr(explorer(name), "figure", None)
    if figure is None:
        pytest.skip(f"{name} has no matplotlib figure (a 3D view only)")
    return figure


# -- the explorers ------------------------------------------------------------------------------
@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_text_is_at_least_11_px(name):
    figure = figure_of(name)
    small = [(t.get_text(), round(size_px(t), 1)) for t in texts(figure) if size_px(t) < MIN_PX]
    assert not small, small


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_texts_do_not_overlap_or_stick_out(name):
    figure, e = figure_of(name), explorer(name)
    assert not overlapping(figure)
    assert not outside(figure)
    shown = e.captions() if hasattr(e, "captions") else []
    for text, value in shown:  # the static picture draws the captions too
        text.set_text(value)
        text.set_visible(True)
    try:
        assert not overlapping(figure)
    finally:
        for text, _ in shown:
            text.set_visible(False)


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_legends_do_not_cover_the_curves(name):
    assert not covered_lines(figure_of(name))


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_captions_in_the_static_picture_do_not_cover_the_curves(name):
    """The static picture (README, nbviewer) draws the readouts into the axes: the axes make
    room for them above the data (lesson 03's caption used to hide the top of the curve)."""
    figure, e = figure_of(name), explorer(name)
    shown = e.captions() if hasattr(e, "captions") else []
    if not shown:
        pytest.skip(f"{name} draws no captions")
    from kfanim.widgets._figure import _room_for_captions

    for text, value in shown:
        text.set_text(value)
        text.set_visible(True)
    limits = _room_for_captions([text for text, _ in shown], figure)
    try:
        assert not covered_lines(figure, [text for text, _ in shown])
    finally:
        for text, _ in shown:
            text.set_visible(False)
        for ax, ylim in limits:
            ax.set_ylim(ylim)


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_control_labels_fit(name):
    assert not truncated_labels(explorer(name).view)


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_readouts_print_numbers_for_reading(name):
    e = explorer(name)
    assert readouts(e.view)
    assert not unreadable_numbers(e.view)
    assert not [text for text in readouts(e.view) if "$" in text]  # no raw LaTeX in HTML


# -- the static lesson figures ----------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(STATIC))
def test_static_figure_is_readable(name):
    figure = STATIC[name]()
    small = [(t.get_text(), round(size_px(t), 1)) for t in texts(figure) if size_px(t) < MIN_PX]
    assert not small, small
    assert not overlapping(figure)
    assert not outside(figure)
    assert not covered_lines(figure)


# -- the Studio (projected in class) ------------------------------------------------------------
@pytest.mark.parametrize("track", ["position", "orientation", "throttle"])
def test_the_studio_figure_is_readable_for_every_track_shown(track):
    from kfanim.studio import Studio

    studio = Studio()
    studio.choose_track(track)  # the graph editor re-labels itself for the track
    figure = studio.figure
    small = [(t.get_text(), round(size_px(t), 1)) for t in texts(figure) if size_px(t) < MIN_PX]
    assert not small, small
    assert not overlapping(figure)
    assert not outside(figure)
    studio.viewer.close()
