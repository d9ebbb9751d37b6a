"""A control-barrier-function safety filter on the corridor's two faces (docs/mpc-cbf.md).

Per axis, the faces are h+ = e_h - e >= 0 and h- = e_h + e >= 0, of relative degree two in the
force. Asking each to satisfy h'' + 2 w h' + w^2 h >= 0 (the barrier may close no faster than a
critically damped second-order system of rate w) gives, with e'' = f/m + d - y_r'' and the
unknown acceleration d taken as at most `margin` in size, one interval per axis:

    m (y_r'' - e_h'' - 2 w (e_h' + e') - w^2 (e_h + e) + margin) <= f
        <= m (y_r'' + e_h'' + 2 w (e_h' - e') + w^2 (e_h - e) - margin)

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
    """The scenario's `cbf` group: the barrier's rate and margin, and the mass it assumes."""

    # w (1/s): the faces close no faster than h'' + 2 w h' + w^2 h = 0 allows; None: the rule of
    # barrier_rate_1_s (from the actuator and the corridor).
    rate_1_s: float | None = None
    # The unknown acceleration reserved (m/s^2); None: the disturbance's standard deviation per
    # unit of the assumed mass (plant.disturbance_std_n / m).
    margin_m_s2: float | None = None
    # The mass the barrier assumes (kg); None: the PID's nominal mass (pid.nominal_mass_kg).
    mass_kg: float | None = None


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


def barrier_interval(e, e_dot, y_r_ddot, e_h, e_h_dot, e_h_ddot, *, rate, margin, mass):
    """(low, high) per axis: the forces (N) that keep both faces' barrier condition."""
    w = rate
    high = mass * (y_r_ddot + e_h_ddot + 2.0 * w * (e_h_dot - e_dot) + w * w * (e_h - e) - margin)
    low = mass * (y_r_ddot - e_h_ddot - 2.0 * w * (e_h_dot + e_dot) - w * w * (e_h + e) + margin)
    return low, high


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


def barrier_rate_1_s(config, bound, force_limits, mass):
    """w (1/s): as configured, or by the rule w^2 b = half the weakest side's acceleration
    F/m (b the corridor's final half-width), so that near the face the barrier never asks the
    actuator for more than half of what it has; 0.1 1/s for ideal actuators."""
    if config.rate_1_s is not None:
        return config.rate_1_s
    if force_limits is None:
        return 0.1
    return float(np.sqrt(0.5 * np.min(force_limits) / mass / bound.b))


class CorridorBarrier:
    """The filter for one scenario: the corridor, the assumed mass, the actuator's limits."""

    def __init__(self, config, *, bound, mass_kg, force_limits_n, disturbance_std_n):
        self._bound, self._mass, self._limits = bound, mass_kg, force_limits_n
        self.rate_1_s = barrier_rate_1_s(config, bound, force_limits_n, mass_kg)
        self.margin_m_s2 = (
            config.margin_m_s2 if config.margin_m_s2 is not None else disturbance_std_n / mass_kg
        )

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
            mass=self._mass,
        )
        return filter_force(nominal, low, high, self._limits)
