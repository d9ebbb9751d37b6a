"""Bounded perturbations the controllers do not know of (docs/falsify.md): forces beside the
random disturbance, and errors of the actuators. `ppc-drake falsify` searches over them.

The forces, per axis: a constant bias, a sinusoid A sin(2 pi f t + phi) and a step of size s at
t_s. The actuators' errors: each side of each axis delivers scale x the force asked of it (1:
as asked; 0.5: one of the paper's two thrusters on that side failed; 0: both), and the
delivered vector is turned by small angles (the thrusters' misalignment). The plant receives
R(angles) g(f), where g scales f_j by the scale of the side its sign selects.
"""

import dataclasses as dc

import numpy as np


@dc.dataclass
class Perturbation:
    """The scenario's `perturbation` group (each list one entry per axis, None: none)."""

    bias_n: list[float] | None = None  # N
    sine_amplitude_n: list[float] | None = None  # N
    sine_frequency_hz: list[float] | None = None  # Hz (with sine_amplitude_n)
    sine_phase_rad: list[float] | None = None  # rad (with sine_amplitude_n; None: 0)
    step_n: list[float] | None = None  # N, from step_time_s on
    step_time_s: float = 0.0
    # [x-, x+, y-, y+, (z-, z+)]: the share of the asked force each side delivers.
    side_scale: list[float] | None = None
    # The delivered force turned by these angles (rad): a rotation vector [rx, ry, rz] in orbit,
    # the angle about the vertical [rz] on the table.
    misalignment_rad: list[float] | None = None

    def has_forces(self):
        """Whether any force is added to the plant's random disturbance."""
        return any(v is not None for v in (self.bias_n, self.sine_amplitude_n, self.step_n))

    def has_actuator_errors(self):
        """Whether the force the plant receives differs from the one delivered."""
        return self.side_scale is not None or self.misalignment_rad is not None


def misalignment_matrix(angles_rad, n_axes):
    """The rotation (n, n) by a rotation vector (3 axes: Rodrigues) or an angle (2 axes)."""
    angles = np.asarray(angles_rad, dtype=float)
    if n_axes == 2:
        c, s = np.cos(angles[0]), np.sin(angles[0])
        return np.array([[c, -s], [s, c]])
    theta = np.linalg.norm(angles)
    if theta == 0.0:
        return np.eye(3)
    k = angles / theta
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(theta) * K + (1.0 - np.cos(theta)) * K @ K


def received_force(force_n, side_scale, rotation):
    """The force the plant receives (n,) in N: each axis's force scaled by its side's share
    (side_scale (2n,): [x-, x+, ...], None: 1), then turned by rotation (n, n)."""
    f = np.asarray(force_n, dtype=float)
    if side_scale is not None:
        scale = np.asarray(side_scale, dtype=float).reshape(-1, 2)
        f = np.where(f >= 0.0, scale[:, 1], scale[:, 0]) * f
    return rotation @ f
