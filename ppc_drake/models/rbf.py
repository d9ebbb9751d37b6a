"""Gaussian radial-basis-function networks: node placement, the basis energy S'S, and the rule
that places each network's input box from the scenario's plan and corridor."""

import math

import numpy as np

_PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37)


def halton_centres(num_nodes, dim):
    """Deterministic, evenly spread RBF centres in the unit cube [0, 1]^dim, shape (num_nodes, dim).

    The paper gives only the node counts. A Halton sequence fills the input box evenly for any
    node count (a full grid would need num_nodes = k^dim) and needs no random seed.
    """
    if not 1 <= dim <= len(_PRIMES):
        raise ValueError(f"RBF input dimension {dim} is outside 1..{len(_PRIMES)}")
    centres = np.empty((num_nodes, dim))
    for j, base in enumerate(_PRIMES[:dim]):
        for i in range(num_nodes):
            k, f, x = i + 1, 1.0, 0.0
            while k > 0:
                f /= base
                x += f * (k % base)
                k //= base
            centres[i, j] = x
    return centres


class GaussianRbf:
    """A Gaussian RBF basis s_i(X) = exp(-|X~ - v_i|^2 / (2 eta^2)) on inputs normalised to a box.

    X~ = (X - low) / (high - low), so each input's expected range maps to [0, 1] and one width eta
    (in those normalised units) fits inputs of very different scales (metres, m/s, lam, theta).
    """

    def __init__(self, num_nodes, low, high, *, width):
        self.low = np.asarray(low, dtype=float)
        self.span = np.asarray(high, dtype=float) - self.low
        self.centres = halton_centres(num_nodes, self.low.size)
        self.width = float(width)
        # With X^ = X~ / eta and v^ = v / eta, |X~ - v|^2 / eta^2 = |X^|^2 - 2 X^.v^ + |v^|^2:
        # one matrix product per call instead of an (n_axes, nodes, dim) array, because the
        # energy is evaluated twice at every controller sample.
        self._inv_scale = 1.0 / (self.span * self.width)
        self._centres_t = 2.0 * self.centres.T / self.width
        self._centre_norms = (self.centres**2).sum(axis=1) / self.width**2

    def energy(self, X):
        """S(X)'S(X) = sum_i s_i^2 for each row of X, shape (n_axes, dim) -> (n_axes,)."""
        Xs = (np.asarray(X, dtype=float) - self.low) * self._inv_scale
        d2 = (Xs * Xs).sum(axis=1)[:, None] - Xs @ self._centres_t + self._centre_norms
        return np.exp(-d2).sum(axis=1)

    def expansion_terms(self):
        """(low, 1 / (span eta), 2 v' / eta, |v|^2 / eta^2): the terms energy() expands the
        distances into, for a compiled twin of it (models/ppc_law_compiled.py); the network's
        own arrays, to be read only."""
        return self.low, self._inv_scale, self._centres_t, self._centre_norms


def transformation_gain(reach):
    """lam = dz1/de at |e| = reach e_h: (1 + reach^2) / (1 - reach^2)^2 (dimensionless)."""
    return (1.0 + reach**2) / (1.0 - reach**2) ** 2


def _span(values, margin):
    """[min - margin, max + margin] of values, widened by 1e-9 of the span; a zero span is opened
    to +-(1e-6 + 1 % of |value|) first."""
    low, high = float(np.min(values)) - margin, float(np.max(values)) + margin
    if high - low <= 0.0:
        pad = 1e-6 + 0.01 * abs(low)
        low, high = low - pad, high + pad
    # The run's samples lie on the same grid, but a time computed another way lands a rounding
    # error beyond an extreme: 1e-9 of the span keeps them inside.
    pad = 1e-9 * (high - low)
    return low - pad, high + pad


def _balance(drive, sigma, cubic):
    """The theta > 0 where sigma theta + cubic theta^3 = drive (inf if neither term acts)."""
    if cubic > 0:  # the left side increases: one real positive root
        roots = np.roots([cubic, 0.0, sigma, -drive])
        return float(max(r.real for r in roots if abs(r.imag) <= 1e-9 * abs(r)))
    return drive / sigma if sigma > 0 else math.inf


def plan_boxes(y_r, y_r_dot, e_h, *, corridor_time_s, ppc, reach):
    """The input boxes of both networks, from the plan and the corridor (docs/rbf-design.md).

    y_r, y_r_dot: the planned path on the control grid, (samples, axes), m and m/s; e_h: the
    corridor there, (samples,), m; corridor_time_s: its time constant T. reach: the boxes
    cover the law up to |e| = reach e_h. Returns {rbf1_low, rbf1_high, rbf2_low, rbf2_high}.

    - x1: the corridor around the path, y_r -+ e_h; y_r, y_r': their planned ranges.
    - x2: y_r' widened by e_h(0)/T, the speed at which the corridor closes its first width.
    - lam: from 1 (e = 0) to its value at |e| = reach e_h.
    - theta1_hat: from 0 to where its law balances its largest drive there, (r1/2)(z1 lam)^2
      (S1'S1 <= l1), against sigma1 theta + (b1/r1) theta^3, at the widest corridor e_h(0).
    """
    e_h = np.asarray(e_h, dtype=float)
    x1 = _span(np.concatenate([(y_r - e_h[:, None]).ravel(), (y_r + e_h[:, None]).ravel()]), 0.0)
    ref, speed = _span(y_r, 0.0), _span(y_r_dot, 0.0)
    x2 = _span(y_r_dot, float(e_h.max()) / corridor_time_s)
    lam = transformation_gain(reach)
    z1 = float(e_h.max()) * reach / (1.0 - reach**2)
    theta1_max = _balance(ppc.r1 / 2.0 * (z1 * lam) ** 2, ppc.sigma1, ppc.b1 / ppc.r1)
    # Without decay (sigma1 = b1 = 0) the estimate has no bound: the box then spans 10x its start.
    theta1_max = (
        max(theta1_max, ppc.theta_hat0[0])
        if math.isfinite(theta1_max)
        else 10.0 * max(1.0, ppc.theta_hat0[0])
    )
    return {
        "rbf1_low": [x1[0], ref[0], speed[0]],
        "rbf1_high": [x1[1], ref[1], speed[1]],
        "rbf2_low": [x1[0], x2[0], ref[0], speed[0], 1.0, 0.0],
        "rbf2_high": [x1[1], x2[1], ref[1], speed[1], lam, theta1_max],
    }
