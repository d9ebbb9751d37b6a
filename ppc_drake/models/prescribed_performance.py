"""The prescribed performance function (the safety corridor) and the error transformation
(paper 3, docs/model.md §3)."""

import math

import numpy as np


def prescribed_bound(t, bound):
    """Corridor half-width e_h(t) = a exp(-t/T) + b, in metres (t in s, scalar or array), for
    bound = the scenario's corridor (a in m, T in s, b in m)."""
    a, T, b = bound.a, bound.T, bound.b
    return a * (math.exp(-t / T) if np.isscalar(t) else np.exp(-np.asarray(t) / T)) + b


def prescribed_bound_rate(t, bound):
    """Time derivative e_h'(t) of the corridor half-width, in m/s (t in s, scalar or array)."""
    a, T = bound.a, bound.T
    return -(a / T) * (math.exp(-t / T) if np.isscalar(t) else np.exp(-np.asarray(t) / T))


def error_transform(e, e_h, e_h_dot):
    """Transformed error z1, its gain lam = dz1/de and drift Psi, for -e_h < e < e_h (m, m, m/s).

    z1 = e_h^2 e / D with D = e_h^2 - e^2 grows without bound at the corridor, so a finite
    controller that keeps z1 finite keeps the error inside it. lam and Psi are the exact partial
    derivatives, so that z1' = Psi + lam e' (the identity the stability proof rests on).
    Outside the corridor (D <= 0) the transformation is undefined and NaN is returned.
    """
    e = np.asarray(e, dtype=float)
    e_h2, e2 = e_h * e_h, e * e
    D = e_h2 - e2
    outside = D <= 0.0
    if outside.any():
        D = np.where(outside, np.nan, D)
    inv_D2 = 1.0 / (D * D)
    z1 = e_h2 * e / D
    lam = e_h2 * (e_h2 + e2) * inv_D2
    psi = -2.0 * e_h * e2 * e * e_h_dot * inv_D2
    return z1, lam, psi
