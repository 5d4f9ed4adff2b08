"""Easing curves and arc-length re-parametrisation (kfanim.timing), against closed forms."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, interpolate

import kfanim as kf
from kfanim.keyframes import Track
from kfanim.timing import EASINGS, ArcLength, ease, ease_in, ease_in_out, ease_out, retime

U = np.linspace(0.0, 1.0, 1001)

# (name, E'(0), E'(1)): the end slopes each easing is built for
END_SLOPES = [
    ("linear", 1.0, 1.0),
    ("ease-in", 0.0, 1.0),
    ("ease-out", 1.0, 0.0),
    ("ease-in-out", 0.0, 0.0),
    ("sine-in", 0.0, np.pi / 2),
    ("sine-out", np.pi / 2, 0.0),
    ("sine-in-out", 0.0, 0.0),
]


@pytest.mark.parametrize("name", list(EASINGS))
def test_easings_map_the_unit_interval_onto_itself_monotonically(name):
    easing = EASINGS[name]
    values = easing(U)
    assert easing(0.0) == 0.0
    assert easing(1.0) == pytest.approx(1.0, abs=1e-15)
    assert values.min() >= 0.0 and values.max() <= 1.0 + 1e-15
    assert np.all(np.diff(values) >= 0.0)
    assert np.all(easing.derivative(U) >= -1e-15)


@pytest.mark.parametrize("name", list(EASINGS))
def test_easing_derivatives_against_finite_differences(name):
    easing = EASINGS[name]
    u = np.linspace(0.01, 0.99, 49)
    h = 1e-6
    numeric = (easing(u + h) - easing(u - h)) / (2 * h)
    np.testing.assert_allclose(easing.derivative(u), numeric, atol=1e-7)


@pytest.mark.parametrize(("name", "start", "end"), END_SLOPES)
def test_easing_end_slopes(name, start, end):
    easing = EASINGS[name]
    assert easing.derivative(0.0) == pytest.approx(start, abs=1e-12)
    assert easing.derivative(1.0) == pytest.approx(end, abs=1e-12)
    # one-sided differences agree with the derivative at the ends
    h = 1e-7
    assert (easing(h) - easing(0.0)) / h == pytest.approx(start, abs=1e-5)
    assert (easing(1.0) - easing(1.0 - h)) / h == pytest.approx(end, abs=1e-5)


def test_cubic_easings_are_hermite_segments():
    # E(u) = E(0) H0 + E'(0) H1 + E'(1) H2 + E(1) H3 with the slide's basis
    basis = kf.hermite_basis(U)
    for easing, (m0, m1) in ((ease_in, (0, 1)), (ease_out, (1, 0)), (ease_in_out, (0, 0))):
        np.testing.assert_allclose(easing(U), basis @ [0.0, m0, m1, 1.0], atol=1e-15)
    np.testing.assert_allclose(ease_out(U), 1.0 - ease_in(1.0 - U), atol=1e-15)


def test_easing_symmetry_and_errors():
    np.testing.assert_allclose(ease_in_out(U) + ease_in_out(1.0 - U), 1.0, atol=1e-15)
    np.testing.assert_allclose(
        EASINGS["sine-out"](U), 1.0 - EASINGS["sine-in"](1.0 - U), atol=1e-15
    )
    with pytest.raises(ValueError, match=r"u must lie in \[0, 1\]; got u = 1.5"):
        ease_in(1.5)
    with pytest.raises(ValueError, match=r"easing must be one of 'linear', 'ease-in'"):
        ease(0.5, "bounce")
    assert ease(0.5) == 0.5
    assert "3u^2 - 2u^3" in repr(ease_in_out)


def test_retime_eases_between_two_times_and_holds_outside():
    t = np.array([0.0, 1.0, 1.5, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(
        retime(t, 1.0, 3.0), [1.0, 1.0, 1.0 + 2 * ease_in_out(0.25), 2.0, 3.0, 3.0]
    )
    with pytest.raises(ValueError, match=r"end must be > start"):
        retime(t, 2.0, 2.0)


# --------------------------------------------------------------------------------------------
# arc length
# --------------------------------------------------------------------------------------------
class QuadraticCircle:
    """P(t) = (r cos t^2, r sin t^2): a circle arc at non-uniform speed |P'| = 2 r t."""

    domain = (0.5, 2.0)
    radius = 1.5

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        return self.radius * np.stack([np.cos(t**2), np.sin(t**2)], axis=-1)

    def derivative(self, t, order=1):
        t = np.asarray(t, dtype=float)
        return 2 * self.radius * t[..., None] * np.stack([-np.sin(t**2), np.cos(t**2)], axis=-1)


class PositionsOnly(QuadraticCircle):
    derivative = None  # forces the chord-sum table


def test_circle_arc_length_and_constant_speed():
    curve = QuadraticCircle()
    arc = ArcLength(curve)
    assert arc.method == "gauss"
    closed = curve.radius * (2.0**2 - 0.5**2)  # r * (angle swept)
    assert arc.length == pytest.approx(closed, rel=1e-12)
    times = arc.constant_speed_times(60)
    # equal angle steps: t^2 equally spaced
    np.testing.assert_allclose(times**2, np.linspace(0.25, 4.0, 60), atol=1e-10)
    steps = np.linalg.norm(np.diff(curve(times), axis=0), axis=1)
    assert np.ptp(steps) / steps.mean() < 1e-9


def test_chord_table_without_derivative():
    arc = ArcLength(PositionsOnly(), samples=4096)
    assert arc.method == "chords"
    assert arc.length == pytest.approx(1.5 * 3.75, rel=1e-6)
    times = arc.constant_speed_times(30)
    np.testing.assert_allclose(times**2, np.linspace(0.25, 4.0, 30), atol=1e-5)


def test_straight_line_with_non_uniform_speed():
    # keys on a line, spaced unevenly in time: the path is the segment, the speed varies
    direction = np.array([1.0, 2.0, 2.0]) / 3.0
    times = np.array([0.0, 0.3, 1.5, 2.0, 4.0])
    distances = np.array([0.0, 1.0, 1.5, 4.0, 6.0])
    track = Track("position", times, distances[:, None] * direction, "linear")
    arc = ArcLength(track)
    assert (arc.t0, arc.t1) == (0.0, 4.0)
    assert arc.length == pytest.approx(6.0, rel=1e-12)
    steady = arc.constant_speed_times(101)
    along = track(steady) @ direction
    np.testing.assert_allclose(along, np.linspace(0.0, 6.0, 101), atol=1e-9)
    np.testing.assert_allclose(arc.time_at(distances), times, atol=1e-12)


def test_bezier_line_length_is_the_distance_of_its_ends():
    points = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [3.0, 3.0, 3.0], [4.0, 4.0, 4.0]])
    arc = ArcLength(kf.Bezier(points))
    assert (arc.t0, arc.t1) == (0.0, 1.0)
    assert arc.length == pytest.approx(np.sqrt(48.0), rel=1e-12)
    u = arc.constant_speed_times(21)
    steps = np.linalg.norm(np.diff(kf.Bezier(points)(u), axis=0), axis=1)
    np.testing.assert_allclose(steps, np.sqrt(48.0) / 20, rtol=1e-9)


def test_helix_sampled_by_a_catmull_rom_curve():
    radius, pitch, turns = 2.0, 0.5, 2.0
    theta = np.linspace(0.0, 2 * np.pi * turns, 401)
    helix = np.column_stack([radius * np.cos(theta), radius * np.sin(theta), pitch * theta])
    curve = kf.CatmullRom(theta, helix)
    closed = np.hypot(radius, pitch) * theta[-1]
    assert ArcLength(curve).length == pytest.approx(closed, rel=1e-4)

    # and the same curve through scipy's 7-point Gauss quadrature of |P'| on every segment
    def speed(t):
        return np.linalg.norm(curve.derivative(t), axis=-1)

    quad = sum(integrate.fixed_quad(speed, a, b, n=7)[0] for a, b in itertools.pairwise(theta))
    assert ArcLength(curve, samples=1024).length == pytest.approx(quad, rel=1e-12)


def test_length_at_and_time_at_are_inverse():
    curve = kf.CatmullRom([0.0, 1.0, 2.5, 3.0], [[0, 0], [1, 2], [3, 1], [4, 4]])
    arc = ArcLength(curve)
    t = np.linspace(0.0, 3.0, 37)
    s = arc.length_at(t)
    assert s[0] == 0.0 and s[-1] == pytest.approx(arc.length, rel=1e-12)
    assert np.all(np.diff(s) > 0)
    np.testing.assert_allclose(arc.time_at(s), t, atol=1e-10)
    assert isinstance(arc.time_at(1.0), float) and arc.length_at(1.0).shape == ()
    # against scipy's cumulative Simpson of the same speed
    dense = np.linspace(0.0, 3.0, 30001)
    speed = np.linalg.norm(curve.derivative(dense), axis=1)
    reference = interpolate.interp1d(
        dense, integrate.cumulative_simpson(speed, x=dense, initial=0.0)
    )(t)
    np.testing.assert_allclose(s, reference, atol=1e-6)


@given(st.lists(st.floats(-5, 5), min_size=4, max_size=4), st.integers(2, 40))
def test_constant_speed_times_cut_the_path_into_equal_lengths(coords, n):
    """Each step between successive times covers length / (n - 1) of the path. Oracle: the
    length of a polyline through 20001 points of the curve (chord error ~1e-9), which also
    measures paths that stop and turn back (a cusp, where the speed has a kink)."""
    points = np.array([[0.0, 0.0], [1.0, coords[0]], [coords[1], coords[2]], [3.0, coords[3]]])
    curve = kf.Bezier(points)
    arc = ArcLength(curve)
    times = arc.constant_speed_times(n)
    assert times[0] == 0.0 and times[-1] == 1.0
    assert np.all(np.diff(times) >= 0)
    dense = np.linspace(0.0, 1.0, 20_001)
    polyline = np.linalg.norm(np.diff(curve(dense), axis=0), axis=1)
    covered = np.interp(times, dense, np.concatenate([[0.0], np.cumsum(polyline)]))
    np.testing.assert_allclose(covered[-1], arc.length, rtol=1e-7)
    np.testing.assert_allclose(np.diff(covered), arc.length / (n - 1), atol=1e-7 * arc.length)


def test_arc_length_argument_errors():
    curve = kf.Linear([0.0, 1.0], [[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match=r"samples must be an integer >= 2; got samples = 1"):
        ArcLength(curve, samples=1)
    with pytest.raises(ValueError, match=r"t1 must be > t0"):
        ArcLength(curve, 1.0, 1.0)
    arc = ArcLength(curve)
    with pytest.raises(ValueError, match=r"s must lie in \[0, length = 1\]; got s = 2.0"):
        arc.time_at(2.0)
    with pytest.raises(ValueError, match=r"n must be an integer >= 2"):
        arc.constant_speed_times(1)
    assert "length 1" in repr(arc)


def test_timing_arguments_that_are_not_numbers_or_curves():
    with pytest.raises(ValueError, match=r"easing must be one of 'linear', .*; got \['linear'\]"):
        ease(0.5, ["linear"])
    with pytest.raises(ValueError, match=r"^start must be numeric; got '0'$"):
        retime(0.5, "0", 1.0)
    with pytest.raises(ValueError, match=r"^end must be numeric; got None$"):
        retime(0.5, 0.0, None)
    with pytest.raises(ValueError, match=r"^start must be one number; got shape \(1,\)$"):
        retime(0.5, np.array([0.0]), 1.0)
    with pytest.raises(ValueError, match=r"^curve must be a curve, called as curve\(t\)"):
        ArcLength([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"^t0 must be numeric; got '0'$"):
        ArcLength(kf.Linear([0.0, 1.0], [0.0, 1.0]), "0", 1.0)
    with pytest.raises(
        ValueError,
        match=r"^t0 and t1 must lie in the curve's domain \[0.0, 1.0\]; got t0 = 0.0, t1 = 2.0$",
    ):
        ArcLength(kf.Bezier([[0.0, 0.0], [1.0, 1.0]]), 0.0, 2.0)


def test_easings_take_any_shape_and_rounding_at_the_ends():
    grid = np.array([[0.0, 0.25], [0.5, 1.0]])
    np.testing.assert_allclose(ease_in_out(grid), 3 * grid**2 - 2 * grid**3, atol=1e-15)
    assert ease_in_out.derivative(grid).shape == (2, 2)
    assert ease_in(1.0 + 1e-15) == 1.0 and ease_out(-1e-17) == 0.0
    t = np.array([[0.0, 1.5], [2.0, 9.0]])
    np.testing.assert_allclose(retime(t, 1.0, 3.0), [[1.0, 1.0 + 2 * ease_in_out(0.25)],
                                                     [2.0, 3.0]])  # fmt: skip


def test_a_curve_that_stands_still_has_evenly_spaced_constant_speed_times():
    arc = ArcLength(kf.Linear([0.0, 2.0], [[1.0, 1.0], [1.0, 1.0]]))
    assert arc.length == 0.0
    np.testing.assert_array_equal(arc.constant_speed_times(5), np.linspace(0.0, 2.0, 5))


# -- PathTiming: where and when ----------------------------------------------------------------
def _path():
    from kfanim import curves

    points = [[0.0, 0.0], [1.0, 2.0], [4.0, 2.4], [5.0, 0.6], [8.0, 0.2]]
    return curves.CatmullRom(np.arange(5.0), points)


def _path_length(path, w0: float, w1: float) -> float:
    """The arc length between path parameters, by scipy's adaptive quadrature (the oracle)."""
    from scipy.integrate import quad

    breaks = [w for w in range(5) if w0 < w < w1]
    speed = lambda w: float(np.linalg.norm(path.derivative(w)))  # noqa: E731
    return quad(speed, w0, w1, points=breaks or None, limit=200, epsabs=1e-11)[0]


def test_path_timing_covers_the_share_of_the_length_its_distance_curve_says():
    from kfanim import curves
    from kfanim.timing import PathTiming

    path = _path()
    distance = curves.CatmullRom([0.0, 1.0, 2.5, 4.0], [0.0, 0.2, 0.7, 1.0], tangents="monotone")
    motion = PathTiming(path, distance)
    assert motion.length == pytest.approx(_path_length(path, 0.0, 4.0), rel=1e-9)
    for t in (0.0, 0.4, 1.7, 2.5, 3.9, 4.0):
        w = float(motion.parameter(t))
        covered = _path_length(path, 0.0, w)
        assert covered == pytest.approx(motion.length * float(distance(t)), abs=1e-7)
        np.testing.assert_allclose(motion.position(t), path(w))


def test_path_timing_speed_is_the_length_times_the_distance_slope():
    """|d position / dt| by central differences equals L f'(t), away from the keys."""
    from kfanim import curves
    from kfanim.timing import PathTiming

    path = _path()
    distance = curves.CatmullRom([0.0, 1.0, 2.0, 4.0], [0.0, 0.1, 0.6, 1.0], tangents="monotone")
    motion = PathTiming(path, distance)
    t = np.array([0.3, 0.77, 1.5, 2.2, 3.1, 3.8])
    step = 1e-5
    numeric = np.linalg.norm(motion.position(t + step) - motion.position(t - step), axis=1)
    np.testing.assert_allclose(numeric / (2 * step), motion.speed(t), rtol=1e-5)
    np.testing.assert_allclose(motion.speed(t), motion.length * distance.derivative(t))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=7))
def test_monotone_timing_never_moves_back_and_catmull_rom_can(shares):
    """The share covered only grows (never moves back) when the keys do and the tangents are
    monotone; the same keys with Catmull-Rom tangents may overshoot."""
    from kfanim import curves
    from kfanim.timing import PathTiming

    shares = np.sort(np.asarray(shares))
    times = np.arange(shares.size, dtype=float)
    motion = PathTiming(_path(), curves.CatmullRom(times, shares, tangents="monotone"))
    t = np.linspace(0.0, times[-1], 400)
    assert np.all(motion.speed(t) >= 0.0)
    assert np.all(np.diff(motion.covered(t)) >= -1e-9)


def test_catmull_rom_timing_of_the_lesson_moves_back_near_the_end():
    from kfanim import curves
    from kfanim.timing import PathTiming

    times, shares = (0.0, 1.0, 2.0, 3.0, 4.0), (0.0, 0.05, 0.3, 0.95, 1.0)
    t = np.linspace(0.0, 4.0, 801)
    quadratic = PathTiming(_path(), curves.CatmullRom(times, shares))
    monotone = PathTiming(_path(), curves.CatmullRom(times, shares, tangents="monotone"))
    assert quadratic.speed(t).min() < 0.0  # the object goes back along the path
    assert curves.CatmullRom(times, shares)(t).max() > 1.0  # and past the end of it
    assert monotone.speed(t).min() >= 0.0


def test_path_timing_refuses_what_it_cannot_use():
    from kfanim import curves
    from kfanim.timing import PathTiming

    path, distance = _path(), curves.Linear([0.0, 1.0], [0.0, 1.0])
    with pytest.raises(ValueError, match="distance must be a curve"):
        PathTiming(path, lambda t: t)
    still = curves.Linear([0.0, 1.0], [[1.0, 1.0], [1.0, 1.0]])
    with pytest.raises(ValueError, match="length 0"):
        PathTiming(still, distance)
    with pytest.raises(ValueError, match="ArcLength of this path"):
        PathTiming(path, distance, arc=ArcLength(still))
    with pytest.raises(ValueError, match="finite"):
        PathTiming(path, distance).position(float("nan"))
