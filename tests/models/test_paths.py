"""The minimum-jerk transfer path (models/paths.py), against Drake's PiecewisePolynomial and
dense sampling."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.paths import path_at, peak_acceleration_m_s2
from ppc_drake.systems.transfer_path_reference import path_polynomial
from tests.cases import MIXED_PATH, TOWING_PATH


@pytest.mark.parametrize("path", [TOWING_PATH, MIXED_PATH], ids=["towing", "mixed"])
def test_path_at_matches_drake_polynomial(path):
    """y_r, y_r', y_r'' of path_at against the PiecewisePolynomial and its derivatives, at
    2001 times over [0, T_end] (knots included, where both give the waypoint at rest). Values
    up to 45 m and quintics in the segment's own time: round-off ~1e-13, so 1e-9 absolute."""
    poly = path_polynomial(path)
    d1, d2 = poly.derivative(1), poly.derivative(2)
    times = np.unique(np.concatenate([np.linspace(0.0, path.times_s[-1], 2001), path.times_s]))
    for t in times:
        y, yd, ydd = path_at(path, t)
        assert_allclose(y, poly.value(t).ravel(), rtol=0, atol=1e-9)
        assert_allclose(yd, d1.value(t).ravel(), rtol=0, atol=1e-9)
        assert_allclose(ydd, d2.value(t).ravel(), rtol=0, atol=1e-9)
    for t, waypoint in zip(path.times_s, path.waypoints_m):  # rest-to-rest through each
        y, yd, ydd = path_at(path, t)
        assert_allclose(y, waypoint, rtol=0, atol=1e-12)
        assert_allclose(np.r_[yd, ydd], 0.0, atol=0)


@pytest.mark.parametrize("path", [TOWING_PATH, MIXED_PATH], ids=["towing", "mixed"])
def test_peak_acceleration_is_the_sampled_maximum(path):
    """max |y_r''| per axis sampled at 400001 instants (y_r'' of the polynomial, which equals
    path_at's above). Near the peak |s''| falls off as 1/2 |s''''| du^2 with
    |s''''| / s'' = 36 at u* = (3 - sqrt 3) / 6; a sample step is at most du = 1.2e-5 of a
    segment (190 s / 4e5 on a 40 s one), so a sample lies within 6e-6 of u*: the sampled
    maximum is within 7e-10 relative (1e-8 asserted) and never above the peak (1e-12 of
    round-off)."""
    times = np.linspace(0.0, path.times_s[-1], 400001)
    sampled = np.abs(path_polynomial(path).derivative(2).vector_values(times)).max(axis=1)
    peak = peak_acceleration_m_s2(path)
    assert np.all(sampled <= peak * (1.0 + 1e-12))
    assert_allclose(sampled, peak, rtol=1e-8)
