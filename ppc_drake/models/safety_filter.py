"""A control-barrier-function safety filter on the corridor's two faces (docs/mpc-cbf.md).

Per axis, the faces are h+ = e_h - e >= 0 and h- = e_h + e >= 0, of relative degree two in the
force. Asking each to satisfy h'' + 2 w h' + w^2 h >= 0 (the barrier may close no faster than a
critically damped second-order system of rate w) gives, with e'' = f/m + d - y_r'' and the
unknown acceleration d taken as at most `margin` in size, one interval for f/m per axis:

    q_lo = y_r'' - e_h'' - 2 w (e_h' + e') - w^2 (e_h + e) + margin <= f/m
        <= y_r'' + e_h'' + 2 w (e_h' - e') + w^2 (e_h - e) - margin = q_hi

The mass is known only to lie in [m_lo, m_hi] (a campaign disperses it), so f must keep f/m in
that interval for every such m: max(m_lo q_lo, m_hi q_lo) <= f <= min(m_lo q_hi, m_hi q_hi).

The filter returns the force closest to the nominal one (least squares) inside that interval and
the actuator's limits: a QP of one variable per axis, whose solution is the nominal force clipped
to the intersection (a test checks it against Drake's QP solver). When the intersection is
empty the sample is infeasible: the filter then pushes as hard as the actuator allows towards
the face it is losing, and counts the sample.
"""

import dataclasses as dc

import numpy as np


@dc.dataclass
class SafetyFilter:
    """The scenario's `cbf` group: the barrier's rate and margin, and the masses it allows."""

    # w (1/s): the faces close no faster than h'' + 2 w h' + w^2 h = 0 allows; None: the rule of
    # barrier_rate_1_s (from the actuator, the corridor, the path and the mass range).
    rate_1_s: float | None = None
    # The unknown acceleration reserved (m/s^2); None: the disturbance's standard deviation per
    # unit of the lightest mass (plant.disturbance_std_n / m_lo).
    margin_m_s2: float | None = None
    # [m_lo, m_hi] (kg): the masses the barrier must hold for (a campaign's dispersion; the
    # default is paper-orbit's); None: the PID's nominal mass (pid.nominal_mass_kg) as if known.
    mass_range_kg: list[float] | None = dc.field(default_factory=lambda: [200.0, 300.0])


@dc.dataclass(frozen=True)
class FilteredForce:
    """The filtered force (n, N) and, per axis, whether the barrier changed it (beyond the
    actuator's limits: a force only clipped to them is not counted), whether the barrier
    and the limits could not both hold, and whether the nominal force was beyond the limits
    (the filter clips it, so the actuator never sees that saturation)."""

    force_n: np.ndarray
    active: np.ndarray
    infeasible: np.ndarray
    saturated: np.ndarray


def barrier_interval(e, e_dot, y_r_ddot, e_h, e_h_dot, e_h_ddot, *, rate, margin, masses):
    """(low, high) per axis: the forces (N) that keep both faces' barrier condition for every
    mass in masses = (m_lo, m_hi) (kg)."""
    w, (m_lo, m_hi) = rate, masses
    q_hi = y_r_ddot + e_h_ddot + 2.0 * w * (e_h_dot - e_dot) + w * w * (e_h - e) - margin
    q_lo = y_r_ddot - e_h_ddot - 2.0 * w * (e_h_dot + e_dot) - w * w * (e_h + e) + margin
    # f/m is monotone in m for a fixed f: the interval's ends are decided at the range's ends.
    return np.maximum(m_lo * q_lo, m_hi * q_lo), np.minimum(m_lo * q_hi, m_hi * q_hi)


def filter_force(nominal, low, high, force_limits=None):
    """The force closest to `nominal` (n, N) within [low, high] and the limits [F-, F+] (n, 2).

    Clipping to the barrier's interval and then to the limits is the projection onto their
    intersection when they meet; when they do not, it is the limit nearest the barrier's
    interval (push as hard as possible towards the face being lost), and when the interval is
    empty (the faces ask for opposite pushes) its midpoint, clipped.
    """
    nominal = np.asarray(nominal, dtype=float)
    empty = low > high
    force = np.where(empty, 0.5 * (low + high), np.clip(nominal, low, np.maximum(low, high)))
    infeasible, saturated = empty, nominal
    if force_limits is not None:
        infeasible = empty | (low > force_limits[:, 1]) | (high < -force_limits[:, 0])
        force = np.clip(force, -force_limits[:, 0], force_limits[:, 1])
        saturated = np.clip(nominal, -force_limits[:, 0], force_limits[:, 1])
    # Active: the barrier changed the force, beyond what the actuator's limits alone would.
    return FilteredForce(force, force != saturated, infeasible, saturated != nominal)


def least_rate_1_s(bound, masses, margin, path_acceleration):
    """w0 (1/s): the slowest barrier that, on the path at rest with the corridor settled, lets
    through the force that holds the heaviest mass on it: w0^2 b = margin + (m_hi/m_lo - 1)
    max|y_r''| (b the final half-width, path_acceleration that max in m/s^2)."""
    m_lo, m_hi = masses
    return float(np.sqrt((margin + (m_hi / m_lo - 1.0) * path_acceleration) / bound.b))


def barrier_rate_1_s(config, bound, force_limits, masses, margin, path_acceleration):
    """w (1/s): as configured, or by rule. With thrust limits, w^2 b = half the weakest side's
    acceleration F/m_hi, so that near the face the barrier never asks the actuator for more than
    half of what it has; with ideal actuators, twice the least rate's excess, w^2 b = margin +
    2 (m_hi/m_lo - 1) max|y_r''|, and at least 0.1 1/s. Never below the least rate: a slower
    barrier would refuse the heaviest mass the force that tracks the path."""
    if config.rate_1_s is not None:
        return config.rate_1_s
    least = least_rate_1_s(bound, masses, margin, path_acceleration)
    m_lo, m_hi = masses
    if force_limits is None:
        excess = margin + 2.0 * (m_hi / m_lo - 1.0) * path_acceleration
        return max(0.1, float(np.sqrt(excess / bound.b)), least)
    return max(float(np.sqrt(0.5 * np.min(force_limits) / m_hi / bound.b)), least)


class CorridorBarrier:
    """The filter for one scenario: the corridor, the mass range, the actuator's limits."""

    def __init__(
        self, config, *, bound, masses_kg, force_limits_n, disturbance_std_n, path_acceleration
    ):
        """masses_kg (m_lo, m_hi), disturbance_std_n (N), path_acceleration max|y_r''| (m/s^2)."""
        self._bound, self._masses, self._limits = bound, tuple(masses_kg), force_limits_n
        m_lo = self._masses[0]
        self.margin_m_s2 = (
            config.margin_m_s2 if config.margin_m_s2 is not None else disturbance_std_n / m_lo
        )
        self.least_rate_1_s = least_rate_1_s(
            bound, self._masses, self.margin_m_s2, path_acceleration
        )
        self.rate_1_s = barrier_rate_1_s(
            config, bound, force_limits_n, self._masses, self.margin_m_s2, path_acceleration
        )

    def account(self):
        """What the barrier rests on, for metrics.json: its rates (1/s), margin (m/s^2) and
        mass range (kg)."""
        return {
            "rate_1_s": self.rate_1_s,
            "least_rate_1_s": self.least_rate_1_s,
            "margin_m_s2": self.margin_m_s2,
            "mass_range_kg": list(self._masses),
        }

    def apply(self, t, nominal, e, e_dot, y_r_ddot):
        """FilteredForce for the nominal force (n, N) at t (s), error e (m), e_dot (m/s) and
        the path's acceleration y_r_ddot (m/s^2)."""
        a, T, b = self._bound.a, self._bound.T, self._bound.b
        decay = a * np.exp(-t / T)
        low, high = barrier_interval(
            e,
            e_dot,
            y_r_ddot,
            decay + b,
            -decay / T,
            decay / T**2,
            rate=self.rate_1_s,
            margin=self.margin_m_s2,
            masses=self._masses,
        )
        return filter_force(nominal, low, high, self._limits)
