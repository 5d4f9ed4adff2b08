"""Catmull-Rom through a path of points without key times: ``kf.CatmullRom(points, alpha=α)``.

The knots are ``t_{i+1} = t_i + |P_{i+1} - P_i|^α`` (0 uniform, 1/2 centripetal, 1 chordal).
Oracles: the ``splines`` package (``splines.CatmullRom(vertices, alpha=α)``, its ``grid`` and
its curve with natural and closed ends), and for lesson 03's path a segment-intersection test
on a dense sampling (the uniform curve loops, the centripetal one does not: Yuksel, Schaefer and
Keyser 2011).
"""

from __future__ import annotations

import numpy as np
import pytest
import splines
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import kfanim as kf

# lesson 03's path: a hairpin, two long strokes joined by a short step at the top (a sharp turn)
LESSON_PATH = np.array([[-8.7, -5.0], [0.0, 0.0], [1.0, 0.0], [9.7, -5.0]])


@st.composite
def paths(draw):
    n = draw(st.integers(3, 8))
    dim = draw(st.sampled_from([2, 3]))
    steps = []
    for _ in range(n - 1):  # consecutive points at least 0.05 apart
        direction = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=dim, max_size=dim)))
        length = draw(st.floats(0.05, 5.0))
        norm = np.linalg.norm(direction)
        steps.append(length * (direction / norm if norm > 0.1 else np.eye(dim)[0]))
    start = np.array(draw(st.lists(st.floats(-5.0, 5.0), min_size=dim, max_size=dim)))
    return start + np.vstack([np.zeros(dim), np.cumsum(steps, axis=0)])


alphas = st.one_of(st.sampled_from([0.0, 0.5, 1.0]), st.floats(0.0, 1.0))


def inside_segments(knots, fractions):
    knots = np.asarray(knots, dtype=float)
    return (knots[:-1, None] + fractions * np.diff(knots)[:, None]).ravel()


@given(paths(), alphas)
def test_path_knots_are_the_splines_packages_grid(points, alpha):
    grid = splines.CatmullRom(points, alpha=alpha).grid
    assert_allclose(kf.path_knots(points, alpha), grid, rtol=1e-12, atol=1e-12)


@given(paths(), alphas)
def test_path_curve_is_the_splines_packages_catmull_rom(points, alpha):
    ours = kf.CatmullRom(points, alpha=alpha, ends="natural")
    oracle = splines.CatmullRom(points, alpha=alpha, endconditions="natural")
    assert ours.alpha == alpha and ours.tangent_rule == "quadratic"
    # inside every segment, by each curve's own knots (equal up to rounding, checked above):
    # at a knot itself the second derivative jumps, and rounding may pick either side
    fractions = np.linspace(0.005, 0.995, 40)
    t_ours, t_oracle = (inside_segments(knots, fractions) for knots in (ours.times, oracle.grid))
    steps = np.diff(ours.times).min()
    size = 1.0 + np.abs(points).max()
    for order in range(3):
        assert_allclose(ours.derivative(t_ours, order), oracle.evaluate(t_oracle, order),
                        atol=1e-9 * size / steps ** (order + 1))  # fmt: skip
    assert_allclose(ours(ours.times), points, atol=1e-12 * size)


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_closed_path_is_the_splines_packages_closed_catmull_rom(alpha):
    loop = np.vstack([LESSON_PATH, LESSON_PATH[:1]])
    ours = kf.CatmullRom(loop, alpha=alpha, ends="closed")
    oracle = splines.CatmullRom(LESSON_PATH, alpha=alpha, endconditions="closed")
    assert_allclose(ours.times, oracle.grid, rtol=1e-14)
    fractions = np.linspace(0.005, 0.995, 60)
    t_ours, t_oracle = (inside_segments(knots, fractions) for knots in (ours.times, oracle.grid))
    for order in range(3):
        assert_allclose(ours.derivative(t_ours, order), oracle.evaluate(t_oracle, order),
                        atol=1e-9)  # fmt: skip


def test_alpha_zero_is_uniform_and_one_is_chordal():
    assert_allclose(kf.path_knots(LESSON_PATH, 0.0), np.arange(4.0))
    chords = np.hypot(*np.diff(LESSON_PATH, axis=0).T)
    assert_allclose(np.diff(kf.path_knots(LESSON_PATH, 1.0)), chords, rtol=1e-14)
    assert_allclose(np.diff(kf.path_knots(LESSON_PATH, 0.5)), np.sqrt(chords), rtol=1e-14)


def test_knots_of_tiny_and_huge_paths_neither_underflow_nor_overflow():
    for size in (1e-200, 1e200):
        knots = kf.path_knots(LESSON_PATH * size, 1.0)
        assert_allclose(knots / size, kf.path_knots(LESSON_PATH, 1.0), rtol=1e-13)


# ------------------------------------------------------------------------------------------
# lesson 03's claim: uniform loops at the sharp turn, centripetal and chordal do not
# ------------------------------------------------------------------------------------------
def crossings(polyline: np.ndarray) -> int:
    """Pairs of non-neighbouring pieces of a polyline that properly cross each other."""
    a, b = polyline[:-1], polyline[1:]

    def side(p, q, r):  # sign of the turn p -> q -> r, for every pair of pieces
        return np.sign(
            (q[:, None, 0] - p[:, None, 0]) * (r[None, :, 1] - p[:, None, 1])
            - (q[:, None, 1] - p[:, None, 1]) * (r[None, :, 0] - p[:, None, 0])
        )

    cross = (side(a, b, a) * side(a, b, b) < 0) & (side(a, b, a).T * side(a, b, b).T < 0)
    return int(np.triu(cross, k=2).sum())


def test_the_crossing_test_itself_finds_the_loop_of_a_cycloid_and_none_in_a_circle():
    s = np.linspace(-2.0, 2.0, 400)  # a prolate cycloid: one loop, around s = 0
    assert crossings(np.column_stack([s - 1.5 * np.sin(s), -1.5 * np.cos(s)])) == 1
    s = np.linspace(0.0, 2 * np.pi, 400)[:-1]
    assert crossings(np.column_stack([np.cos(s), np.sin(s)])) == 0


def test_on_the_lessons_path_only_the_uniform_curve_loops():
    found = {}
    for alpha in (0.0, 0.5, 1.0):
        curve = kf.CatmullRom(LESSON_PATH, alpha=alpha)
        found[alpha] = crossings(curve(np.linspace(*curve.domain, 1000)))
    assert found[0.0] >= 1, found
    assert found[0.5] == 0 and found[1.0] == 0, found


# ------------------------------------------------------------------------------------------
# refused input
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: kf.path_knots([[0, 0], [1, 1], [1, 1], [2, 0]], 0.5),
            r"points must not repeat: points\[1\] and points\[2\] are the same point",
        ),
        (lambda: kf.CatmullRom([[0, 0], [0, 0], [1, 0]], alpha=0.0), "points must not repeat"),
        (lambda: kf.path_knots([[0, 0], [1, 1]], 1.5), r"alpha must be a number in \[0, 1\]"),
        (lambda: kf.path_knots([[0, 0], [1, 1]], -0.1), "alpha must be a number in"),
        (lambda: kf.path_knots([[0, 0], [1, 1]], np.nan), "alpha must be a number in"),
        (lambda: kf.path_knots([[0, 0], [1, 1]], [0.5]), "alpha must be a number in"),
        (lambda: kf.path_knots([[0, 0]], 0.5), "points needs at least 2 points"),
        (lambda: kf.path_knots([[0, 0], [1e308, 0], [-1e308, 0]], 0.5), "too far apart"),
        (lambda: kf.CatmullRom([0, 1, 2], [0, 1, 0], alpha=0.5), "values must be omitted"),
        (lambda: kf.CatmullRom([[0, 0], [1, 1]]), "values is missing"),
    ],
)
def test_bad_paths_are_refused_with_a_clear_message(call, message):
    with pytest.raises(ValueError, match=message):
        call()
