"""The corridor e_h(t) and the error transformation (z1, lam, Psi) of paper 3 (docs/model.md §3).

Truths: values worked out by hand (in the comments), finite differences of the functions
themselves (which do not use the package's lam / Psi formulas), and symmetry.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.prescribed_performance import (
    error_transform,
    prescribed_bound,
    prescribed_bound_rate,
)
from ppc_drake.scenario.schema import Bound

BOUNDS = [(30.0, 100.0, 0.5), (0.5, 300.0, 0.05), (1.0, 2.0, 0.5)]  # (a, T, b): both scenarios


@pytest.mark.parametrize("a, T, b", BOUNDS)
def test_bound_hand_values(a, T, b):
    """e_h(0) = a + b, e_h(T) = a/e + b, e_h(50 T) = b (+ a e^-50 ~ 2e-22 a). Round-off only:
    rtol 1e-14."""
    assert_allclose(prescribed_bound(0.0, Bound(a=a, T=T, b=b)), a + b, rtol=1e-14)
    assert_allclose(prescribed_bound(T, Bound(a=a, T=T, b=b)), a / math.e + b, rtol=1e-14)
    assert_allclose(prescribed_bound(50.0 * T, Bound(a=a, T=T, b=b)), b, rtol=1e-14)
    # Rate: e_h'(0) = -a/T, e_h'(T) = -a/(e T).
    assert_allclose(prescribed_bound_rate(0.0, Bound(a=a, T=T, b=b)), -a / T, rtol=1e-14)
    assert_allclose(prescribed_bound_rate(T, Bound(a=a, T=T, b=b)), -a / (math.e * T), rtol=1e-14)


@pytest.mark.parametrize("a, T, b", BOUNDS)
@pytest.mark.parametrize("frac", [0.0, 0.3, 1.0, 2.5])
def test_bound_rate_is_derivative_of_bound(a, T, b, frac):
    """Central difference with h = 1e-4 T: truncation ~ (h/T)^2 / 6 ~ 2e-9 relative, round-off
    ~ 1e-16 (a+b) / h; rtol 1e-7 covers both with margin."""
    t, h = frac * T, 1e-4 * T
    fd = (
        prescribed_bound(t + h, Bound(a=a, T=T, b=b))
        - prescribed_bound(t - h, Bound(a=a, T=T, b=b))
    ) / (2.0 * h)
    assert_allclose(prescribed_bound_rate(t, Bound(a=a, T=T, b=b)), fd, rtol=1e-7)


# Hand-computed points (e, e_h, e_h', z1, lam, psi), with D = e_h^2 - e^2,
# z1 = e_h^2 e / D, lam = e_h^2 (e_h^2 + e^2) / D^2, psi = -2 e_h e^3 e_h' / D^2:
HAND_POINTS = [
    # e = 0.5, e_h = 1, e_h' = -0.3: D = 0.75, D^2 = 0.5625.
    #   z1 = 0.5 / 0.75 = 2/3;  lam = 1.25 / 0.5625 = 20/9;
    #   psi = -2 * 1 * 0.125 * (-0.3) / 0.5625 = 0.075 / 0.5625 = 2/15.
    (0.5, 1.0, -0.3, 2.0 / 3.0, 20.0 / 9.0, 2.0 / 15.0),
    # e = -1, e_h = 2, e_h' = -0.5: D = 3, D^2 = 9.
    #   z1 = 4 * (-1) / 3 = -4/3;  lam = 4 * 5 / 9 = 20/9;
    #   psi = -2 * 2 * (-1) * (-0.5) / 9 = -2/9.
    (-1.0, 2.0, -0.5, -4.0 / 3.0, 20.0 / 9.0, -2.0 / 9.0),
    # e = 0.3, e_h = 0.5, e_h' = -0.1: D = 0.16, D^2 = 0.0256.
    #   z1 = 0.25 * 0.3 / 0.16 = 15/32;  lam = 0.25 * 0.34 / 0.0256 = 425/128;
    #   psi = -2 * 0.5 * 0.027 * (-0.1) / 0.0256 = 0.0027 / 0.0256 = 27/256.
    (0.3, 0.5, -0.1, 15.0 / 32.0, 425.0 / 128.0, 27.0 / 256.0),
    # e = 0 (on the reference): z1 = 0, lam = e_h^4 / e_h^4 = 1, psi = 0.
    (0.0, 0.7, -0.2, 0.0, 1.0, 0.0),
]


@pytest.mark.parametrize("e, e_h, e_h_dot, z1_ref, lam_ref, psi_ref", HAND_POINTS)
def test_error_transform_hand_values(e, e_h, e_h_dot, z1_ref, lam_ref, psi_ref):
    """Exact rationals computed by hand; a handful of floating operations: rtol 1e-13."""
    z1, lam, psi = error_transform(e, e_h, e_h_dot)
    assert_allclose(z1, z1_ref, rtol=1e-13, atol=1e-15)
    assert_allclose(lam, lam_ref, rtol=1e-13)
    assert_allclose(psi, psi_ref, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("e", [0.9, 1.0, 1.5, -1.0, -0.9 - 1e-12, 40.0])
def test_error_transform_is_nan_outside_corridor(e):
    """|e| >= e_h has no transformation: all three outputs are NaN (e_h = 0.9), including on the
    boundary itself, and also with e_h' = 0 (where psi would otherwise be 0 / 0 or 0)."""
    for e_h_dot in (-0.1, 0.0):
        z1, lam, psi = error_transform(e, 0.9, e_h_dot)
        assert np.isnan(z1) and np.isnan(lam) and np.isnan(psi), (e, e_h_dot, z1, lam, psi)


def test_error_transform_vectorised_with_nan_only_where_outside():
    """An array of errors: entries inside match the scalar call exactly, entries outside are
    NaN. Same arithmetic element-wise: tolerance 0 (rtol 1e-15 for safety)."""
    e = np.array([-1.2, -0.5, 0.0, 0.3, 0.99, 1.0, 2.0])
    z1, lam, psi = error_transform(e, 1.0, -0.2)
    inside = np.abs(e) < 1.0
    assert np.array_equal(np.isnan(z1), ~inside)
    assert np.array_equal(np.isnan(lam), ~inside)
    assert np.array_equal(np.isnan(psi), ~inside)
    for k in np.flatnonzero(inside):
        ref = error_transform(float(e[k]), 1.0, -0.2)
        assert_allclose([z1[k], lam[k], psi[k]], ref, rtol=1e-15)


@pytest.mark.parametrize("e", [0.01, 0.2, 0.45, 0.6, 0.79])
def test_error_transform_symmetry(e):
    """z1 and psi are odd in e, lam even (e_h = 0.8, e_h' = -0.05). Bitwise-symmetric
    arithmetic up to the sign: rtol 1e-15."""
    zp, lp, pp = error_transform(e, 0.8, -0.05)
    zm, lm, pm = error_transform(-e, 0.8, -0.05)
    assert_allclose(zm, -zp, rtol=1e-15)
    assert_allclose(lm, lp, rtol=1e-15)
    assert_allclose(pm, -pp, rtol=1e-15)


@pytest.mark.parametrize("e, e_h", [(0.1, 1.0), (0.5, 1.0), (-0.7, 0.8), (0.05, 0.06)])
def test_lam_and_psi_are_partial_derivatives_of_z1(e, e_h):
    """lam = dz1/de and psi / e_h' = dz1/de_h, by central differences of z1 alone, step
    h = 1e-6 (e_h - |e|): truncation ~ h^2 z1''' / 6 relative ~ 1e-12 / (e_h - |e|)^2 scale,
    round-off ~ 1e-16 z1 / h ~ 1e-10; rtol 1e-6 is safe and still catches a wrong formula
    (e.g. the paper's misprint e_h^2 / D differs by tens of %)."""
    e_h_dot = -0.25
    h = 1e-6 * (e_h - abs(e))
    z = lambda ee, hh: error_transform(ee, hh, e_h_dot)[0]  # noqa: E731
    _, lam, psi = error_transform(e, e_h, e_h_dot)
    dz_de = (z(e + h, e_h) - z(e - h, e_h)) / (2.0 * h)
    dz_deh = (z(e, e_h + h) - z(e, e_h - h)) / (2.0 * h)
    assert_allclose(lam, dz_de, rtol=1e-6)
    assert_allclose(psi, dz_deh * e_h_dot, rtol=1e-6)


@pytest.mark.parametrize("t", [0.1, 0.7, 1.3, 2.0, 3.5, 6.0])
def test_z1_rate_identity_along_trajectory(t):
    """z1' = Psi + lam e' (the identity the stability proof needs), along e(t) = 0.3 sin t and
    e_h(t) = prescribed_bound(t, Bound(a=1, T=2, b=0.5)) (>= 0.5 > 0.3, so always inside). z1(t) is
    differenced at h = 1e-5 s: truncation ~ h^2 ~ 1e-10 relative to O(1) rates, round-off
    ~ 1e-16 / h ~ 1e-11; atol 1e-7 on rates of order 0.1-1."""
    a, T, b = 1.0, 2.0, 0.5
    e_of = lambda s: 0.3 * math.sin(s)  # noqa: E731
    h = 1e-5

    def z1_of(s):
        return error_transform(
            e_of(s),
            prescribed_bound(s, Bound(a=a, T=T, b=b)),
            prescribed_bound_rate(s, Bound(a=a, T=T, b=b)),
        )[0]

    dz1_fd = (z1_of(t + h) - z1_of(t - h)) / (2.0 * h)
    _, lam, psi = error_transform(
        e_of(t),
        prescribed_bound(t, Bound(a=a, T=T, b=b)),
        prescribed_bound_rate(t, Bound(a=a, T=T, b=b)),
    )
    e_dot = 0.3 * math.cos(t)
    assert_allclose(psi + lam * e_dot, dz1_fd, rtol=1e-7, atol=1e-7)
    # Psi is well above the tolerance at every t chosen, so dropping it would fail the test.
    assert abs(psi) > 50 * 1e-7
