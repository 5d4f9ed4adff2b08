"""The exercise of lesson 04: one level of de Casteljau's construction, and its checker.

The checker must pass the worked solution and other right answers, report a stub as not done
yet, and fail each typical mistake with the message that names it. Oracle for the right answer:
``kf.de_casteljau`` (level 1) and ``kf.Bezier`` (the curve point after every level).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import kfanim as kf
from kfanim import widgets


def stub(points, u):
    raise NotImplementedError


def right_loop(points, u):
    """A loop that is right for points of any dimension (a list of rows)."""
    return [(1 - u) * points[k] + u * points[k + 1] for k in range(len(points) - 1)]


def swapped(points, u):
    return u * points[:-1] + (1 - u) * points[1:]


def same_count(points, u):
    return np.concatenate([(1 - u) * points[:-1] + u * points[1:], points[-1:]])


def one_more(points, u):
    return np.concatenate([points[:1], (1 - u) * points[:-1] + u * points[1:], points[-1:]])


def numbers_only(points, u):
    out = np.zeros(len(points) - 1)
    for k in range(len(points) - 1):
        out[k] = (1 - u) * points[k] + u * points[k + 1]
    return out


def first_coordinate_only(points, u):
    level = (1 - u) * points[:-1] + u * points[1:]
    return level if level.ndim == 1 else level[:, 0]


def in_place(points, u):
    points[:-1] = (1 - u) * points[:-1] + u * points[1:]
    return points[:-1].copy()


def returns_none(points, u):
    (1 - u) * points[:-1] + u * points[1:]


def off_by_a_bit(points, u):
    return (1 - u) * points[:-1] + u * points[1:] + 0.01


def test_the_worked_solution_passes_and_is_the_oracle():
    solution = widgets.solution("de_casteljau_level")
    assert "def de_casteljau_level" in solution.code
    result = widgets.check_de_casteljau_level(solution.function)
    assert result.passed, result
    assert any("kf.Bezier(points)" in message for message in result.messages)


def test_a_loop_over_rows_passes_too():
    assert widgets.check_de_casteljau_level(right_loop).passed


def test_the_stub_is_not_done_yet():
    result = widgets.check_de_casteljau_level(stub)
    assert not result.passed and not result.done
    assert "not done yet" in repr(result)
    assert "NotImplementedError" in result.failures()[0]


MISTAKES = [
    (swapped, "u and 1 - u are swapped"),
    (swapped, "right only at u = 1/2"),
    (same_count, "returns 5 points for 5 given"),
    (one_more, "returns 6 points for 5 given"),
    (numbers_only, "works for numbers but not for points"),
    (first_coordinate_only, "works for numbers but not for points"),
    (in_place, "changed the points it was given (in place)"),
    (returns_none, "returns None"),
    (off_by_a_bit, "point 0 is"),
]


@pytest.mark.parametrize(
    ("candidate", "message"), MISTAKES, ids=lambda x: getattr(x, "__name__", x)
)
def test_each_mistake_fails_with_the_message_that_names_it(candidate, message):
    result = widgets.check_de_casteljau_level(candidate)
    assert not result.passed
    assert result.done  # a mistake is wrong, not "not done yet"
    assert any(message in text for text in result.failures()), result


def test_numbers_only_passes_the_numbers_and_fails_on_2d_points():
    result = widgets.check_de_casteljau_level(numbers_only)
    kinds = [kind for kind, _ in result.lines]
    assert kinds == ["ok", "fail"]
    assert "2D" in result.failures()[0]


def test_the_swap_is_invisible_at_one_half_only():
    """Why the checker never tests u = 1/2: there the swapped formula is right."""
    points = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]])
    assert_allclose(swapped(points, 0.5), kf.de_casteljau(points, 0.5)[1])
    assert not np.allclose(swapped(points, 0.3), kf.de_casteljau(points, 0.3)[1])


@given(
    st.integers(0, 2**32 - 1),
    st.integers(2, 8),
    st.integers(1, 3),
    st.floats(0.0, 1.0),
)
def test_the_solution_is_one_level_of_kf_de_casteljau(seed, count, dim, u):
    points = np.random.default_rng(seed).normal(size=(count, dim))
    level = widgets.solution("de_casteljau_level").function
    assert_allclose(level(points, u), kf.de_casteljau(points, u)[1], atol=1e-12)
    current = points
    while len(current) > 1:
        current = level(current, u)
    assert_allclose(current[0], kf.Bezier(points)(u), atol=1e-9)
