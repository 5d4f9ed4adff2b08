"""The static figures of lesson 04 (global methods: polynomial, Bézier, B-spline), drawn with
``kfanim.plot``'s colours and style; offered as ``kf.plot.<name>`` too.

Besides the figures, two small computations that only the lesson's pictures need (the curves
themselves do not): ``cox_de_boor_basis``, the B-spline basis by the Cox-de Boor recursion
written out degree by degree, and ``de_boor_steps``, every intermediate point of de Boor's
algorithm (as ``kfanim.de_casteljau`` gives every level of de Casteljau's). Both are checked
against ``scipy.interpolate.BSpline`` in the tests.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from ._validate import as_float_array, check_integer, check_parameter
from .figures import _curves, _mark_keys, _static_figure
from .plot import COLORS, LEVEL_COLORS, TEXT_PX, basis_color, lesson_style, style_axes
from .plot import points as font_points

__all__ = [
    "cox_de_boor_basis",
    "de_boor_steps",
    "bspline_basis_figure",
    "de_boor_figure",
    "hermite_bezier_figure",
    "end_conditions_figure",
    "overshoot_figure",
]

#: The lesson's B-spline knots: 7 control points, degree 3, clamped and uniform.
LESSON_KNOTS = (0.0, 0.0, 0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0)


# -- the computations -------------------------------------------------------------------------
def _check_knot_vector(knots: ArrayLike) -> np.ndarray:
    xi = as_float_array("knots", knots)
    if xi.ndim != 1 or xi.size < 2:
        raise ValueError(f"knots must be a 1-D array of at least 2 numbers; got shape {xi.shape}")
    if not np.isfinite(xi).all():
        raise ValueError("knots must be finite")
    if (np.diff(xi) < 0).any():
        i = int(np.argmax(np.diff(xi) < 0)) + 1
        raise ValueError(
            f"knots must be non-decreasing; knots[{i}] = {xi[i]!r} is < knots[{i - 1}] = "
            f"{xi[i - 1]!r}"
        )
    if not xi[0] < xi[-1]:
        raise ValueError(f"knots must not all be equal; got {xi[0]!r} everywhere")
    return xi


def cox_de_boor_basis(knots: ArrayLike, degree: int, u: ArrayLike) -> np.ndarray:
    """Every B-spline basis function ``N_{j,degree}`` of the knot vector ``knots`` at ``u``.

    The Cox-de Boor recursion, degree by degree::

        N_{j,0}(u) = 1 if xi_j <= u < xi_{j+1}, else 0
        N_{j,p}(u) = (u - xi_j) / (xi_{j+p} - xi_j) N_{j,p-1}(u)
                     + (xi_{j+p+1} - u) / (xi_{j+p+1} - xi_{j+1}) N_{j+1,p-1}(u)

    with a term whose denominator is zero (a repeated knot) taken as zero. The last non-empty
    knot interval is closed on the right, so at the last knot the functions still sum to 1
    (as ``kfanim.BSpline.basis``). Returns shape ``(m, len(knots) - degree - 1)`` for ``u`` of
    shape ``(m,)`` (``(len(knots) - degree - 1,)`` for a scalar ``u``); ``u`` must lie in
    ``[knots[0], knots[-1]]``.
    """
    xi = _check_knot_vector(knots)
    degree = check_integer("degree", degree, 0, xi.size - 2)
    query = as_float_array("u", u)
    if query.ndim > 1:
        raise ValueError(f"u must be a scalar or one-dimensional; got shape {query.shape}")
    flat = check_parameter("u", np.atleast_1d(query), float(xi[0]), float(xi[-1]))
    last = int(np.nonzero(xi[1:] > xi[:-1])[0][-1])  # the last non-empty interval
    inside = (xi[None, :-1] <= flat[:, None]) & (flat[:, None] < xi[None, 1:])
    inside[:, last] |= flat == xi[last + 1]
    table = inside.astype(float)  # degree 0: (m, len(knots) - 1)
    for p in range(1, degree + 1):
        j = np.arange(xi.size - p - 1)
        left_gap, right_gap = xi[j + p] - xi[j], xi[j + p + 1] - xi[j + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            left = np.where(left_gap > 0, (flat[:, None] - xi[j]) / left_gap, 0.0)
            right = np.where(right_gap > 0, (xi[j + p + 1] - flat[:, None]) / right_gap, 0.0)
        table = left * table[:, :-1] + right * table[:, 1:]
    return table[0] if query.ndim == 0 else table


def de_boor_steps(spline, u: float) -> tuple[int, list[np.ndarray]]:
    """De Boor's algorithm at one ``u``, every step kept: ``(span, levels)``.

    ``span`` is the knot span k with ``xi_k <= u < xi_{k+1}`` (the last non-empty one at the
    end of the domain). ``levels[0]`` holds the ``p + 1`` control points ``P_{k-p} .. P_k``
    that are not zero at u; level r holds the ``p + 1 - r`` points

        d^r_i = (1 - a) d^{r-1}_{i-1} + a d^{r-1}_i,  a = (u - xi_i) / (xi_{i+p+1-r} - xi_i),

    for i = k - p + r .. k, and the last level one point: the curve point ``spline(u)``. Like
    de Casteljau's levels, but every step has its own ratio a, read off the knots.
    ``spline`` is a ``kfanim.BSpline``; levels have shape ``(count,)`` or ``(count, d)`` as
    its points.
    """
    curves = _curves()
    if not isinstance(spline, curves.BSpline):
        raise ValueError(f"spline must be a kfanim.BSpline; got {type(spline).__name__}")
    start, end = spline.domain
    query = as_float_array("u", u)
    if query.ndim != 0:
        raise ValueError(f"u must be one number; got shape {query.shape}")
    value = float(check_parameter("u", query, start, end))
    xi, p = np.asarray(spline.knots, dtype=float), spline.degree
    points = np.asarray(spline.points, dtype=float)
    scalar = points.ndim == 1
    points = points.reshape(points.shape[0], -1)
    count = points.shape[0]
    span = int(np.clip(np.searchsorted(xi, value, "right") - 1, p, count - 1))
    while xi[span + 1] <= xi[span]:  # u at the end of the domain: the last non-empty span
        span -= 1
    level = points[span - p : span + 1].copy()
    levels = [level]
    for r in range(1, p + 1):
        i = np.arange(span - p + r, span + 1)
        alpha = ((value - xi[i]) / (xi[i + p + 1 - r] - xi[i]))[:, None]
        level = (1.0 - alpha) * level[:-1] + alpha * level[1:]
        levels.append(level)
    return span, [lvl[:, 0] for lvl in levels] if scalar else levels


# -- the figures ------------------------------------------------------------------------------
def _support(values: np.ndarray) -> np.ndarray:
    """``values`` with its zeros hidden (NaN): a function drawn only where it is not zero, so
    a box of degree 0 shows no vertical jump."""
    return np.where(values != 0.0, values, np.nan)


def bspline_basis_figure(
    knots: ArrayLike = LESSON_KNOTS, degrees: Sequence[int] = (0, 1, 2, 3), highlight: int = 3
) -> Figure:
    """The B-spline basis built up degree by degree (Cox-de Boor), one panel per degree.

    Every ``N_{j,p}`` of ``knots`` is drawn thin; ``N_{highlight,p}`` thick, with (for p >= 1)
    its two weighted terms from the degree below dashed: they add up to it. Knots are the
    dashed vertical lines.
    """
    xi = _check_knot_vector(knots)
    degrees = [check_integer("degrees", p, 0, xi.size - 2) for p in degrees]
    if not degrees:
        raise ValueError("degrees must name at least one degree")
    u = np.linspace(xi[0], xi[-1], 401)
    with lesson_style():
        fig = _static_figure((7.2, 1.55 + 1.45 * len(degrees)))
        axes = np.atleast_1d(fig.subplots(len(degrees), 1, sharex=True))
        for ax, p in zip(axes, degrees, strict=True):
            table = cox_de_boor_basis(xi, p, u)
            count = table.shape[1]
            j = min(highlight, count - 1)
            drawn = [k for k in range(count) if table[:, k].any()]
            for rank, k in enumerate(drawn):
                ax.plot(
                    u, _support(table[:, k]), color=basis_color(rank, len(drawn)), linewidth=1.2
                )
            ax.plot(u, _support(table[:, j]), color=COLORS["key"], linewidth=2.8,
                    label=f"$N_{{{j},{p}}}$")  # fmt: skip
            if p >= 1:
                lower = cox_de_boor_basis(xi, p - 1, u)
                gaps = (xi[j + p] - xi[j], xi[j + p + 1] - xi[j + 1])
                left = (u - xi[j]) / gaps[0] * lower[:, j] if gaps[0] > 0 else 0 * u
                right = (xi[j + p + 1] - u) / gaps[1] * lower[:, j + 1] if gaps[1] > 0 else 0 * u
                ax.plot(u, _support(left), "--", color=COLORS["curve"], linewidth=1.5,
                        label=f"from $N_{{{j},{p - 1}}}$")  # fmt: skip
                ax.plot(u, _support(right), "--", color=COLORS["segment"], linewidth=1.5,
                        label=f"from $N_{{{j + 1},{p - 1}}}$")  # fmt: skip
            for knot in np.unique(xi):
                ax.axvline(knot, color="#999999", linewidth=0.7, linestyle=":")
            ax.set_ylim(-0.05, 1.12)
            style_axes(ax, f"degree p = {p}", None, f"$N_{{j,{p}}}$")
            ax.legend(
                fontsize=font_points(TEXT_PX["legend"], fig),
                loc="center left",
                bbox_to_anchor=(1.01, 0.5),
                frameon=False,
            )
        style_axes(axes[-1], None, "parameter u (knots $\\xi_j$ dotted)")
        axes[-1].set_xticks(np.unique(xi))
    return fig


def de_boor_figure(points: ArrayLike, u: float = 0.4, degree: int = 3) -> Figure:
    """De Boor's algorithm at one u on the B-spline of ``points`` (default knots): the
    ``degree + 1`` points that count at u, each step in its own colour, then the curve point."""
    curves = _curves()
    spline = curves.BSpline(points, degree=degree)
    if np.asarray(spline.points).ndim != 2 or np.asarray(spline.points).shape[1] != 2:
        raise ValueError(f"points must be 2D points, shape (n, 2); got {spline.points.shape}")
    span, levels = de_boor_steps(spline, u)
    grid = np.linspace(0.0, 1.0, 400)
    xy = spline(grid)
    xi = np.asarray(spline.knots)
    piece = (grid >= xi[span]) & (grid <= xi[span + 1])
    control = np.asarray(spline.points)
    with lesson_style():
        fig = _static_figure((7.0, 3.6))
        ax = fig.subplots()
        ax.plot(xy[:, 0], xy[:, 1], color=COLORS["curve"], label="B-spline curve")
        ax.plot(xy[piece, 0], xy[piece, 1], color=COLORS["shade"], linewidth=7, zorder=1,
                label=f"its piece on [$\\xi_{{{span}}}$, $\\xi_{{{span + 1}}}$]")  # fmt: skip
        ax.plot(control[:, 0], control[:, 1], ":", color=COLORS["polygon"], linewidth=1,
                label="control polygon")  # fmt: skip
        for r, level in enumerate(levels[:-1]):
            color = LEVEL_COLORS[r % len(LEVEL_COLORS)]
            label = f"$P_{{{span - degree}}}..P_{{{span}}}$" if r == 0 else f"step {r}"
            ax.plot(level[:, 0], level[:, 1], "o-", color=color, markersize=4, linewidth=1,
                    label=label)  # fmt: skip
        point = levels[-1][0]
        ax.plot([point[0]], [point[1]], "o", color=COLORS["key"], markersize=7, zorder=6,
                label=f"P(u = {u:g})")  # fmt: skip
        style_axes(ax, f"de Boor at u = {u:g} (degree {degree})", "x", "y")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(
            fontsize=font_points(TEXT_PX["legend"], fig),
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
        )
    return fig


def _plane_points(curve, segment: int) -> tuple[np.ndarray, np.ndarray]:
    """The segment's 4 Bezier points in the plane it is drawn in, and the segment's times:
    (t, P) for a value over time (the t's at thirds, so the Bezier curve is the graph), the
    points themselves for a 2D curve."""
    curves = _curves()
    handles = np.asarray(curves.bezier_control_points(curve, segment), dtype=float)
    t0, t1 = float(curve.times[segment]), float(curve.times[segment + 1])
    if handles.ndim == 1:
        return np.column_stack([t0 + (t1 - t0) * np.arange(4) / 3.0, handles]), np.array([t0, t1])
    if handles.shape[1] != 2:
        raise ValueError(
            f"curve must have values of shape (n,) or (n, 2); got {curve.values.shape}"
        )
    return handles, np.array([t0, t1])


def hermite_bezier_figure(curve, segment: int = 1, u: float = 0.4) -> Figure:
    """A Hermite segment is a cubic Bezier curve: its 4 Bezier points (a curve editor's
    handles) and de Casteljau's construction on them at ``u``, over the whole curve.

    ``curve`` is a local cubic key-frame curve (``Hermite``, ``CatmullRom``, ``CubicSpline``,
    ...) with values of shape (n,) (drawn as P over t) or (n, 2) (drawn in the plane).
    """
    curves = _curves()
    bezier, (t0, t1) = _plane_points(curve, segment)
    u = float(check_parameter("u", u))
    levels = curves.de_casteljau(bezier, u)
    grid = np.linspace(curve.times[0], curve.times[-1], 400)
    piece = np.linspace(t0, t1, 120)
    one_d = np.asarray(curve.values).ndim == 1

    def plane(t):
        values = np.asarray(curve(t))
        return np.column_stack([t, values]) if one_d else values

    whole, part, keys = plane(grid), plane(piece), plane(np.asarray(curve.times))
    with lesson_style():
        fig = _static_figure((7.2, 3.6))
        ax = fig.subplots()
        ax.plot(whole[:, 0], whole[:, 1], color=COLORS["curve"], linewidth=1.0, alpha=0.5,
                label="the curve")  # fmt: skip
        ax.plot(part[:, 0], part[:, 1], color=COLORS["curve"], linewidth=2.6,
                label=f"segment {segment}")  # fmt: skip
        for a, b in ((0, 1), (3, 2)):  # the handles, as a curve editor draws them
            ax.plot(bezier[[a, b], 0], bezier[[a, b], 1], "-", color=COLORS["handle"],
                    linewidth=2.0, label="handles" if a == 0 else None)  # fmt: skip
        ax.plot(bezier[1:3, 0], bezier[1:3, 1], ":", color=COLORS["polygon"], linewidth=1)
        ax.plot(bezier[1:3, 0], bezier[1:3, 1], "s", color=COLORS["handle"], markersize=6,
                label="inner Bezier points")  # fmt: skip
        for r, level in enumerate(levels[1:-1], start=1):
            color = LEVEL_COLORS[r % len(LEVEL_COLORS)]
            ax.plot(level[:, 0], level[:, 1], "o-", color=color, markersize=4, linewidth=1,
                    label=f"de Casteljau level {r}")  # fmt: skip
        _mark_keys(ax, keys[:, 0], keys[:, 1], label="keys")
        point = levels[-1][0]
        ax.plot([point[0]], [point[1]], "o", color=COLORS["segment"], markersize=8, zorder=6,
                label=f"P at u = {u:g}")  # fmt: skip
        xlabel, ylabel = ("time t", "P(t)") if one_d else ("x", "y")
        style_axes(ax, "A Hermite segment is a Bezier curve", xlabel, ylabel)
        if not one_d:
            ax.set_aspect("equal", adjustable="datalim")
        ax.legend(
            fontsize=font_points(TEXT_PX["legend"], fig),
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
        )
    return fig


END_STYLES = {"one-sided": "-", "natural": "--", "clamped": "-.", "closed": ":"}


def end_conditions_figure(
    times: ArrayLike, values: ArrayLike, end_tangents: ArrayLike = (0.0, 0.0)
) -> Figure:
    """Catmull-Rom through the same keys with each end condition: one-sided (the chord
    slope), natural (P'' = 0), clamped (``end_tangents``) and closed (a loop). Only the end
    segments differ (closed needs equal first and last values)."""
    curves = _curves()
    times = np.asarray(times, dtype=float)
    grid = np.linspace(times[0], times[-1], 400)
    with lesson_style():
        fig = _static_figure((7.2, 3.2))
        ax = fig.subplots()
        for k, (ends, style) in enumerate(END_STYLES.items()):
            given = {"end_tangents": end_tangents} if ends == "clamped" else {}
            curve = curves.CatmullRom(times, values, ends=ends, **given)
            first, last = (float(m) for m in np.ravel(end_tangents)[[0, -1]])
            label = f"{ends}: $m_0$ = {first:g}, $m_n$ = {last:g}" if given else ends
            ax.plot(grid, curve(grid), style, color=basis_color(k, len(END_STYLES)),
                    linewidth=2.0, label=label)  # fmt: skip
        _mark_keys(ax, times, np.asarray(values, dtype=float), label="keys")
        style_axes(ax, "Catmull-Rom with four end conditions", "time t", "P(t)")
        ax.legend(
            fontsize=font_points(TEXT_PX["legend"], fig),
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
        )
    return fig


def overshoot_figure(times: ArrayLike, values: ArrayLike, label: str = "height y (m)") -> Figure:
    """Overshoot and monotone tangents: Catmull-Rom (default tangents) against PCHIP
    (``tangents="monotone"``) through the same keys; where Catmull-Rom leaves the range of
    its two keys is shaded, its lowest point marked."""
    curves = _curves()
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    grid = np.linspace(times[0], times[-1], 1201)
    catmull = curves.CatmullRom(times, values)(grid)
    monotone = curves.CatmullRom(times, values, tangents="monotone")(grid)
    lowest = int(np.argmin(catmull))
    with lesson_style():
        fig = _static_figure((7.2, 3.2))
        ax = fig.subplots()
        ax.axhline(float(values.min()), color=COLORS["old"], linewidth=1.0)
        ax.fill_between(grid, catmull, values.min(), where=catmull < values.min(),
                        color=COLORS["shade"], alpha=0.8, label="below the lowest key")  # fmt: skip
        ax.plot(grid, catmull, color=COLORS["curve"], label="Catmull-Rom")
        ax.plot(grid, monotone, "--", color=COLORS["tangent"], linewidth=2.0,
                label='tangents="monotone"')  # fmt: skip
        _mark_keys(ax, times, values, label="keys")
        ax.plot([grid[lowest]], [catmull[lowest]], "v", color=COLORS["segment"], markersize=8,
                label=f"lowest: {catmull[lowest]:.3f} at t = {grid[lowest]:.2f}")  # fmt: skip
        style_axes(ax, "Overshoot, and monotone tangents that stop it", "time t (s)", label)
        ax.legend(
            fontsize=font_points(TEXT_PX["legend"], fig),
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
        )
    return fig
