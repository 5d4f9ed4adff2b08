"""The small inline figures of lessons 01-05: one or two controls, checked against oracles."""

from __future__ import annotations

import numpy as np
import pytest

import kfanim as kf
from kfanim import widgets


def test_inbetweens_are_one_frame_every_1_over_fps_seconds():
    e = widgets.inbetweens_inline(fps=4)
    frames = e.artists["frames"].get_xdata()
    np.testing.assert_allclose(frames, np.arange(0, 5.0 + 1e-9, 0.25))
    e.controls["fps"].value = 24
    assert len(e.artists["frames"].get_xdata()) == 5 * 24 + 1
    assert "6 key frames given, 115 frames in between" in e.readout.value
    np.testing.assert_allclose(
        e.artists["frames"].get_ydata(), kf.CatmullRom(e.curve.times, e.curve.values)(e.frames())
    )


def test_hermite_basis_dots_are_the_closed_form_weights_at_u():
    e = widgets.hermite_basis_inline(u=0.3)
    for u in (0.0, 0.25, 0.7, 1.0):
        e.controls["u"].value = u
        dots = e.artists["dots"].get_offsets()
        closed = [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, u**3 - u**2, -2 * u**3 + 3 * u**2]
        np.testing.assert_allclose(dots[:, 1], closed, atol=1e-12)
        np.testing.assert_allclose(dots[:, 0], u)


def test_tension_scales_every_tangent_by_one_minus_tau():
    e = widgets.tension_inline(tension=0.0)
    reference = kf.CatmullRom(e.times, e.values)
    np.testing.assert_allclose(e.curve.outgoing_tangents, reference.tangents, atol=1e-12)
    e.controls["tension"].value = 0.5
    np.testing.assert_allclose(e.curve.outgoing_tangents, 0.5 * reference.tangents, atol=1e-12)
    e.controls["tension"].value = 1.0
    np.testing.assert_allclose(e.curve.outgoing_tangents, 0.0, atol=1e-12)
    assert "flat at the keys" in e.readout.value


def test_de_casteljau_levels_end_on_the_bernstein_point():
    e = widgets.de_casteljau_inline(u=0.4)
    n = len(e.points) - 1
    for u in (0.0, 0.4, 0.85):
        e.controls["u"].value = u
        point = np.array([e.artists["point"].get_xdata()[0], e.artists["point"].get_ydata()[0]])
        from math import comb

        bernstein = sum(comb(n, i) * (1 - u) ** (n - i) * u**i * e.points[i] for i in range(n + 1))
        np.testing.assert_allclose(point, bernstein, atol=1e-12)
        first = e.artists["levels"][0]
        assert len(first.get_xdata()) == n  # one point fewer than the control polygon


def test_easing_spacing_dots_are_the_object_at_equal_time_steps():
    e = widgets.easing_inline("ease-in-out")
    x = e.artists["spacing"].get_xdata()
    u = np.linspace(0, 1, 9)
    np.testing.assert_allclose(x, 3 * u**2 - 2 * u**3)
    e.controls["easing"].value = "linear"
    np.testing.assert_allclose(e.artists["spacing"].get_xdata(), u)


def test_bad_arguments_are_refused_with_their_names():
    with pytest.raises(ValueError, match="fps"):
        widgets.inbetweens_inline(fps=0)
    with pytest.raises(ValueError, match="u"):
        widgets.hermite_basis_inline(u=1.5)
    with pytest.raises(ValueError, match="points must be 2D"):
        widgets.de_casteljau_inline(points=[[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match="easing must be one of"):
        widgets.easing_inline("bounce")


def test_what_lesson_02_says_of_the_weights_beside_its_inline_figure():
    """At u = 0 only H0 is not zero, at u = 1 only H3; H0 + H3 = 1; H1 >= 0 and H2 <= 0."""
    u = np.linspace(0.0, 1.0, 1001)
    basis = kf.hermite_basis(u)
    np.testing.assert_allclose(kf.hermite_basis(0.0), [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(kf.hermite_basis(1.0), [0, 0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(basis[:, 0] + basis[:, 3], 1.0, atol=1e-12)
    assert basis[:, 1].min() >= 0.0 and basis[:, 2].max() <= 0.0
