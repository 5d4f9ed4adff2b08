"""Bad input to kfanim.curves: every ValueError names the argument, the value and what is
expected (issue 2, section 5)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from kfanim.curves import (
    Bezier,
    BSpline,
    CatmullRom,
    Hermite,
    KochanekBartels,
    Linear,
    Polynomial,
    bernstein,
    de_casteljau,
    hermite_basis,
    hermite_basis_derivative,
)

KEY_CURVES = [
    Linear,
    CatmullRom,
    KochanekBartels,
    Polynomial,
    lambda times, values: Hermite(times, values, np.zeros(np.shape(values))),
]


def raises(message: str):
    """pytest.raises(ValueError) matching the literal message text."""
    return pytest.raises(ValueError, match=re.escape(message))


# --- times ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("make", KEY_CURVES)
def test_repeated_times(make):
    with raises("times must be strictly increasing; times[2] = 1.0 is not > times[1] = 1.0"):
        make([0.0, 1.0, 1.0, 2.0], [0.0, 1.0, 2.0, 3.0])


@pytest.mark.parametrize("make", KEY_CURVES)
def test_decreasing_times(make):
    with raises("times must be strictly increasing; times[2] = 1.0 is not > times[1] = 2.0"):
        make([0.0, 2.0, 1.0], [0.0, 1.0, 2.0])


@pytest.mark.parametrize("make", KEY_CURVES)
def test_non_finite_times(make):
    with raises("times must be finite; times[1] = inf"):
        make([0.0, np.inf, 2.0], [0.0, 1.0, 2.0])
    with raises("times must be finite; times[0] = nan"):
        make([np.nan, 1.0, 2.0], [0.0, 1.0, 2.0])


def test_times_must_be_one_dimensional():
    with raises("times must be one-dimensional; got shape (1, 2)"):
        Linear([[0.0, 1.0]], [0.0, 1.0])


def test_times_must_be_numeric():
    with raises("times must be numeric; got ['a', 'b']"):
        CatmullRom(["a", "b"], [0.0, 1.0])


# --- values and their shapes ----------------------------------------------------------------------
@pytest.mark.parametrize("make", KEY_CURVES)
def test_nan_and_infinite_values(make):
    with raises("values must be finite; values[1, 0] = nan"):
        make([0.0, 1.0, 2.0], [0.0, np.nan, 1.0])
    with raises("values must be finite; values[2, 1] = -inf"):
        make([0.0, 1.0, 2.0], [[0.0, 0.0], [1.0, 1.0], [2.0, -np.inf]])


@pytest.mark.parametrize("make", KEY_CURVES)
def test_mismatched_lengths(make):
    with raises("values must have one row per key (3); got 2 (shape (2,))"):
        make([0.0, 1.0, 2.0], [0.0, 1.0])
    with raises("values must have one row per key (2); got 3 (shape (3, 2))"):
        make([0.0, 1.0], np.zeros((3, 2)))


def test_values_with_too_many_axes():
    with raises("values must have shape (n,) or (n, d); got shape (2, 2, 2)"):
        Linear([0.0, 1.0], np.zeros((2, 2, 2)))


def test_hermite_tangents_must_match_values():
    with raises("tangents must have the same shape as values (3,); got shape (2,)"):
        Hermite([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], [0.0, 1.0])
    with raises("tangents must have the same shape as values (3, 2); got shape (3, 3)"):
        Hermite([0.0, 1.0, 2.0], np.zeros((3, 2)), np.zeros((3, 3)))
    with raises("tangents must be finite; tangents[1, 0] = inf"):
        Hermite([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], [0.0, np.inf, 1.0])


# --- too few keys ---------------------------------------------------------------------------------
@pytest.mark.parametrize("make", [Linear, CatmullRom, KochanekBartels])
def test_local_curves_need_two_keys(make):
    with raises("times needs at least 2 keys; got 1"):
        make([0.0], [1.0])


def test_hermite_needs_two_keys():
    with raises("times needs at least 2 keys; got 1"):
        Hermite([0.0], [1.0], [0.0])


def test_polynomial_needs_one_key():
    with raises("times needs at least 1 key; got 0"):
        Polynomial([], [])


def test_bezier_and_bspline_need_two_points():
    with raises("points needs at least 2 points; got 1"):
        Bezier([[1.0, 2.0]])
    with raises("points needs at least 2 points; got 1"):
        BSpline([1.0], degree=1)
    with raises("points must be finite; points[1, 1] = nan"):
        Bezier([[0.0, 0.0], [1.0, np.nan]])


# --- Kochanek-Bartels parameters ------------------------------------------------------------------
def test_kochanek_bartels_parameters():
    with raises("tension must be a scalar or have one entry per key (3,); got shape (2,)"):
        KochanekBartels([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], tension=[0.0, 1.0])
    with raises("bias must be finite; bias[0] = nan"):
        KochanekBartels([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], bias=np.nan)
    with raises("continuity must be finite; continuity[2] = inf"):
        KochanekBartels([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], continuity=[0.0, 0.0, np.inf])


# --- B-spline degree and knots --------------------------------------------------------------------
def test_bspline_degree_too_high_for_its_points():
    with raises("degree must be < len(points) = 3 (at most 2); got degree = 3"):
        BSpline([0.0, 1.0, 2.0], degree=3)


@pytest.mark.parametrize("degree", [0, -2, 1.5, True])
def test_bspline_degree_must_be_a_positive_integer(degree):
    with raises(f"degree must be an integer >= 1; got degree = {degree!r}"):
        BSpline([0.0, 1.0, 2.0, 3.0], degree=degree)


def test_bspline_knots_wrong_length():
    message = (
        "knots must be a 1-D array of len(points) + degree + 1 = 4 + 2 + 1 = 7 numbers; "
        "got shape (6,)"
    )
    with raises(message):
        BSpline([0.0, 1.0, 2.0, 3.0], degree=2, knots=[0, 0, 0, 1, 1, 1])


def test_bspline_knots_decreasing():
    with raises("knots must be non-decreasing; knots[4] = 0.5 is < knots[3] = 0.6"):
        BSpline([0.0, 1.0, 2.0, 3.0], degree=2, knots=[0, 0, 0, 0.6, 0.5, 1, 1])


def test_bspline_knots_non_finite():
    with raises("knots must be finite; knots[3] = nan"):
        BSpline([0.0, 1.0, 2.0, 3.0], degree=2, knots=[0, 0, 0, np.nan, 1, 1, 1])
    with raises("knots must be finite; knots[6] = inf"):
        BSpline([0.0, 1.0, 2.0, 3.0], degree=2, knots=[0, 0, 0, 0.5, 1, 1, np.inf])


def test_bspline_knots_repeated_too_often():
    message = (
        "knots must not repeat a value more than degree + 1 = 2 times; "
        "knots[1] = 0.5 appears 3 times"
    )
    with raises(message):
        BSpline([0.0, 1.0, 2.0, 3.0], degree=1, knots=[0, 0.5, 0.5, 0.5, 1, 1])


def test_bspline_knots_empty_domain():
    message = (
        "knots must give a non-empty domain knots[degree] < knots[len(points)]; "
        "got knots[2] = 1.0, knots[3] = 1.0"
    )
    with raises(message):
        BSpline([0.0, 1.0, 2.0], degree=2, knots=[0, 0, 1, 1, 2, 2])


# --- parameters outside [0, 1] --------------------------------------------------------------------
@pytest.mark.parametrize(
    "curve",
    [Bezier([0.0, 1.0, 0.0]), BSpline([0.0, 1.0, 0.0], degree=2)],
    ids=["Bezier", "BSpline"],
)
def test_u_outside_the_unit_interval(curve):
    with raises("u must lie in [0, 1]; got u = 1.5"):
        curve(1.5)
    with raises("u must lie in [0, 1]; got u = -0.1"):
        curve([0.5, -0.1])
    with raises("u must lie in [0, 1]; got u = 2.0"):
        curve.derivative(np.array([[0.5, 2.0]]), 1)
    with raises("u must be finite; got u = nan"):
        curve(np.nan)
    with raises("u must be finite; u[1] = inf"):
        curve([0.0, np.inf])


def test_bspline_user_knots_domain_in_message():
    curve = BSpline([0.0, 1.0, 2.0], degree=1, knots=[0, 1, 2, 3, 4])
    assert curve(2.5) == pytest.approx(1.5)
    with raises("u must lie in [1, 3]; got u = 0.5"):
        curve(0.5)


def test_de_casteljau_u_outside():
    with raises("u must lie in [0, 1]; got u = 1.2"):
        de_casteljau([0.0, 1.0], 1.2)
    with raises("u must be finite; got u = nan"):
        de_casteljau([0.0, 1.0], np.nan)


def test_bezier_method_choice():
    with raises("method must be one of 'auto', 'power', 'casteljau'; got 'fast'"):
        Bezier([0.0, 1.0], method="fast")


# --- evaluation arguments -------------------------------------------------------------------------
def test_time_parameter_must_be_finite():
    curve = CatmullRom([0.0, 1.0, 2.0], [0.0, 1.0, 0.0])
    with raises("t must be finite; got t = nan"):
        curve(np.nan)
    with raises("t must be finite; t[1] = -inf"):
        curve([0.5, -np.inf])
    with raises("t must be finite; got t = inf"):
        curve.segment(np.inf)
    with raises("t must be numeric; got 'soon'"):
        curve("soon")


@pytest.mark.parametrize("order", [-1, 1.5, "2", None])
def test_derivative_order(order):
    curve = Linear([0.0, 1.0], [0.0, 1.0])
    with raises(f"order must be an integer >= 0; got order = {order!r}"):
        curve.derivative(0.5, order=order)


def test_basis_arguments():
    with raises("i must be an integer with 0 <= i <= n = 3; got i = 4"):
        bernstein(3, 4, 0.5)
    with raises("n must be an integer >= 0; got n = -1"):
        bernstein(-1, 0, 0.5)
    with raises("u must be finite; u[1] = nan"):
        hermite_basis([0.0, np.nan])
    with raises("order must be an integer >= 0; got order = -1"):
        hermite_basis_derivative(0.5, -1)


# --- what a student might type instead of real numbers ----------------------------------------
NOT_REAL_NUMBERS = [
    (None, "must be numeric; got None"),
    ("1.5", "must be numeric; got '1.5'"),
    (["0", "1", "2"], "must be numeric; got ['0', '1', '2']"),
    ([0.0, None, 2.0], "must be numeric; got [0.0, None, 2.0]"),
    ([True, False, True], "must be real numbers, not True/False; got [True, False, True]"),
    (np.array([0, 1j, 2]), "must be real numbers, not complex numbers; got array([0.+0.j, 0.+1.j"),
    ([[0.0, 1.0], [2.0]], "must be a regular array of numbers (rows of equal length)"),
]


@pytest.mark.parametrize(("value", "problem"), NOT_REAL_NUMBERS)
def test_values_times_and_t_must_be_real_numbers(value, problem):
    """numpy would turn all of these into floats (or drop the imaginary part) without a word."""
    times, values = [0.0, 1.0, 2.0], [0.0, 1.0, 0.0]
    with raises(f"values {problem}"):
        CatmullRom(times, value)
    with raises(f"times {problem}"):
        Linear(value, values)
    with raises(f"t {problem}"):
        Linear(times, values)(value)
    with raises(f"u {problem}"):
        Bezier(values)(value)
    with raises(f"tension {problem}"):
        KochanekBartels(times, values, tension=value)


def test_values_need_at_least_one_number_per_key():
    with raises("values must have at least one number per row; got shape (3, 0)"):
        Linear([0.0, 1.0, 2.0], np.zeros((3, 0)))
    with raises("points must have at least one number per row; got shape (4, 0)"):
        BSpline(np.zeros((4, 0)), degree=2)


@pytest.mark.parametrize(
    "curve",
    [Bezier([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [4.0, 0.0]]),
     Bezier(np.arange(24.0).reshape(12, 2) ** 0.5),  # de Casteljau evaluation
     BSpline([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [4.0, 0.0]], degree=2)],
    ids=["Bezier", "Bezier-casteljau", "BSpline"],
)  # fmt: skip
def test_rounding_just_past_the_ends_of_u_counts_as_the_end(curve):
    """u = 1 + 1e-15 comes from arithmetic like (t - t0) / (t1 - t0): it is u = 1, not an error."""
    for end, past in ((1.0, 1.0 + 1e-15), (0.0, -1e-17)):
        np.testing.assert_array_equal(curve(past), curve(end))
        np.testing.assert_array_equal(curve.derivative([0.5, past]), curve.derivative([0.5, end]))
    levels = de_casteljau([0.0, 1.0, 3.0], 1.0 + 1e-15)
    np.testing.assert_array_equal(levels[-1], [3.0])
    with raises("u must lie in [0, 1]; got u = 1.000001"):
        curve(1.000001)
