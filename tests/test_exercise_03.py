"""Lesson 03's exercise: ``kf.widgets.check_catmull_rom_tangent`` passes the right tangent and
names each typical mistake (oracle for the right answer: ``kf.catmull_rom_tangents``)."""

from __future__ import annotations

import numpy as np
import pytest

import kfanim as kf
from kfanim import widgets


def right(t_prev, t, t_next, p_prev, p, p_next):
    """Independent of the solution: the library's quadratic rule on the three keys."""
    values = np.array([p_prev, p, p_next], dtype=float)
    return kf.catmull_rom_tangents([t_prev, t, t_next], values)[1]


def slide(t_prev, t, t_next, p_prev, p, p_next):
    return (p_next - p_prev) / (t_next - t_prev)


def swapped(t_prev, t, t_next, p_prev, p, p_next):
    h_prev, h_next = t - t_prev, t_next - t
    v_prev, v_next = (p - p_prev) / h_prev, (p_next - p) / h_next
    return (h_prev * v_prev + h_next * v_next) / (h_prev + h_next)  # each by its own step


def mean(t_prev, t, t_next, p_prev, p, p_next):
    return ((p - p_prev) / (t - t_prev) + (p_next - p) / (t_next - t)) / 2


def undivided(t_prev, t, t_next, p_prev, p, p_next):
    h_prev, h_next = t - t_prev, t_next - t
    return h_next * (p - p_prev) / h_prev + h_prev * (p_next - p) / h_next


def per_u(t_prev, t, t_next, p_prev, p, p_next):
    return (t_next - t) * right(t_prev, t, t_next, p_prev, p, p_next)


def per_u_before(t_prev, t, t_next, p_prev, p, p_next):
    return (t - t_prev) * right(t_prev, t, t_next, p_prev, p, p_next)


def test_the_right_tangent_and_the_worked_solution_pass():
    result = widgets.check_catmull_rom_tangent(right)
    assert result.passed, result
    assert len(result.messages) == 3
    solution = widgets.solution("catmull_rom_tangent")
    assert widgets.check_catmull_rom_tangent(solution.function).passed
    assert "def catmull_rom_tangent(t_prev, t, t_next, p_prev, p, p_next)" in solution.code


@pytest.mark.parametrize(
    ("fn", "named"),
    [
        (slide, "the slide's finite-difference formula"),
        (swapped, "the chord weights swapped"),
        (mean, "the plain mean"),
        (undivided, "forgot to divide by h_{i-1} + h_i"),
        (per_u, "a per-u tangent dP/du of the segment after the key"),
        (per_u_before, "a per-u tangent dP/du of the segment before the key"),
    ],
)
def test_each_typical_mistake_is_named(fn, named):
    result = widgets.check_catmull_rom_tangent(fn)
    assert not result.passed
    assert any(named in text for text in result.failures()), result


def test_swapping_the_weights_is_exactly_the_slides_formula():
    """Why the checker names both in one message: h_{i-1} v_{i-1} + h_i v_i = P_{i+1} - P_{i-1}."""
    rng = np.random.default_rng(3)
    for _ in range(5):
        times = np.sort(rng.uniform(0.0, 5.0, 3))
        points = rng.normal(size=3)
        assert swapped(*times, *points) == pytest.approx(slide(*times, *points))
        assert swapped(*times, *points) != pytest.approx(right(*times, *points))


def test_an_unknown_mistake_shows_the_expected_number_and_a_tip():
    result = widgets.check_catmull_rom_tangent(lambda *args: 0.0 * args[3] + 1.0)
    assert not result.passed
    assert any("the tangent is" in text and "yours is" in text for text in result.failures())
    assert any(kind == "hint" for kind, _ in result.lines)


def test_not_done_errors_none_and_wrong_shapes_are_reported_never_raised():
    def todo(*args):
        raise NotImplementedError

    assert "NotImplementedError" in widgets.check_catmull_rom_tangent(todo).failures()[0]
    assert not widgets.check_catmull_rom_tangent(todo).done
    failing = widgets.check_catmull_rom_tangent(lambda *args: 1 / 0)
    assert "ZeroDivisionError" in failing.failures()[0]
    assert "returns None" in widgets.check_catmull_rom_tangent(lambda *a: None).failures()[0]
    scalar_only = widgets.check_catmull_rom_tangent(lambda *a: float(np.sum(right(*a))))
    assert "returns shape ()" in scalar_only.failures()[0]
