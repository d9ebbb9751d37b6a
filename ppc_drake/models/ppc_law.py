"""The PPC-RBFNN control law (paper 3, docs/model.md §4) in plain numpy.

Vectorised over the axes.
"""

from dataclasses import dataclass

import numpy as np

from ppc_drake.models.prescribed_performance import error_transform
from ppc_drake.models.rbf import GaussianRbf

_TWO_POW_M34 = 2.0**-0.75


def sig_half(z):
    """sign(z) |z|^(1/2): the paper's (z^2)^(3/4) / z, written so that it is finite at z = 0."""
    return np.copysign(np.sqrt(np.abs(z)), z)


@dataclass
class PpcSample:
    """What the law computes at one controller sample, each entry shape (n_axes,)."""

    force_n: np.ndarray  # u, the force command held until the next sample (N)
    theta1_drive: np.ndarray  # r1/(2 l1) (z1 lam)^2 S1'S1: the driving term of theta1_hat'
    theta2_drive: np.ndarray  # r2/(2 l2) z2^2 S2'S2: the driving term of theta2_hat'
    z1: np.ndarray  # transformed error e_h^2 e / (e_h^2 - e^2) (m)
    z2: np.ndarray  # velocity error against the virtual control, x2 - alpha1 (m/s)


# The law and its variants: the PPC family of controllers. ppc-ff-cbf is ppc-ff's law with a
# safety filter on its force (docs/mpc-cbf.md).
PPC_FAMILY = ("ppc", "ppc-only", "rbfnn-only", "ppc-ff", "ppc-ff-bias", "ppc-ff-cbf")
# The variants with the path's feed-forward (docs/ppc-ff.md).
FEEDFORWARD = ("ppc-ff", "ppc-ff-bias", "ppc-ff-cbf")


def adaptive_law_leakage(config, n_axes):
    """(sigma, b/r) per adaptive-law state [theta1_hat (n), theta2_hat (n)], in 1/s: the laws are
    theta_hat' = drive - sigma theta_hat - (b/r) theta_hat^3 (docs/model.md §4.2)."""
    return (
        np.repeat([config.sigma1, config.sigma2], n_axes),
        np.repeat([config.b1 / config.r1, config.b2 / config.r2], n_axes),
    )


def adaptive_law_rate(theta_hat, drive, sigma, cubic):
    """theta_hat' = drive - sigma theta_hat - cubic theta_hat^3 (1/s), elementwise: for numpy
    arrays, or for symbolic ones (the C++ system of systems/adaptive_law.py)."""
    return drive - sigma * theta_hat - cubic * theta_hat**3


def feedforward_mass_kg(config):
    """m_ff (kg): the mass the feed-forward variants push the path's and the bias's
    accelerations through."""
    return config.feedforward_mass_kg or 1.0 / config.phi_low_2


class PpcRbfnnLaw:
    """The control law u(x, y_r, e_h, theta_hat) and the driving terms of the adaptive laws.

    variant "ppc" is the paper's law. Its ablations (paper 5, docs/model.md §4.4):
    - "ppc-only": the error transformation without the networks: theta_hat taken as 0, drives 0,
      so the estimates stay at 0 (no adaptation);
    - "rbfnn-only": the RBFNN backstepping law without the transformation: z1 = e, lam = 1,
      Psi = 0, so nothing in the law knows the corridor.
    Beyond the paper, "ppc-ff" adds what is known of the path (docs/ppc-ff.md): the reference
    velocity to the first virtual control, alpha1 = y_r' + alpha1(paper), and the reference
    acceleration to the force, u = u(paper) + y_r'' m_ff, with m_ff = config.feedforward_mass_kg
    or, if None, the mass bound 1 / phi_low_2. "ppc-ff-bias" is ppc-ff that also cancels an
    estimated bias acceleration b_hat through the same mass: u = u(ppc-ff) - b_hat m_ff.
    """

    def __init__(self, config, variant="ppc"):
        if variant not in PPC_FAMILY:
            raise ValueError(f"variant must be one of {PPC_FAMILY}, got {variant!r}")
        self.config = config
        self.variant = variant
        self.net1 = GaussianRbf(
            config.l1, config.rbf1_low, config.rbf1_high, width=config.rbf_width
        )
        self.net2 = GaussianRbf(
            config.l2, config.rbf2_low, config.rbf2_high, width=config.rbf_width
        )

    def evaluate(
        self,
        *,
        x1,
        x2,
        y_r,
        y_r_dot,
        e_h,
        e_h_dot,
        theta1_hat,
        theta2_hat,
        y_r_ddot=None,
        bias_acceleration=None,
    ):
        """The law at one sample, arrays over axes: x1, y_r, e_h in m; x2, y_r', e_h' in m/s;
        y_r'' and the bias estimate in m/s^2 (used by the feed-forward variants only; no
        estimate: none cancelled, for callers that read only the drives or derivatives);
        theta_hat the estimates of |W|^2 (their unit follows from the gains'). Returns a
        PpcSample (force in N)."""
        c = self.config
        if self.variant == "rbfnn-only":
            z1, lam, psi = x1 - y_r, np.ones_like(x1), np.zeros_like(x1)
        else:
            z1, lam, psi = error_transform(x1 - y_r, e_h, e_h_dot)
        if self.variant == "ppc-only":
            theta1_hat, theta2_hat = np.zeros_like(x1), np.zeros_like(x1)
        s1 = self.net1.energy(np.array([x1, y_r, y_r_dot]).T)
        a1t = (
            c.K11 * _TWO_POW_M34 * sig_half(z1)
            + (c.K12 / 4.0) * z1**3
            + z1 * lam**2 * theta1_hat * s1 / (2.0 * c.l1)
            + psi
        )
        alpha1 = -z1 * a1t**2 / (c.phi_low_1 * lam * np.sqrt(z1**2 * a1t**2 + c.eps1**2))
        if self.variant in FEEDFORWARD:
            alpha1 = alpha1 + y_r_dot
        z2 = x2 - alpha1
        s2 = self.net2.energy(np.array([x1, x2, y_r, y_r_dot, lam, theta1_hat]).T)
        a2t = (
            c.K21 * _TWO_POW_M34 * sig_half(z2)
            + (c.K22 / 4.0) * z2**3
            + z2 * theta2_hat * s2 / (2.0 * c.l2)
        )
        u = -z2 * a2t**2 / (c.phi_low_2 * np.sqrt(z2**2 * a2t**2 + c.eps2**2))
        if self.variant in FEEDFORWARD:
            u = u + y_r_ddot * feedforward_mass_kg(c)
        if self.variant == "ppc-ff-bias" and bias_acceleration is not None:
            u = u - bias_acceleration * feedforward_mass_kg(c)
        if self.variant == "ppc-only":  # no adaptation: zero, not 0 x a NaN outside the corridor
            drive1, drive2 = np.zeros_like(x1), np.zeros_like(x1)
        else:
            drive1 = c.r1 / (2.0 * c.l1) * (z1 * lam) ** 2 * s1
            drive2 = c.r2 / (2.0 * c.l2) * z2**2 * s2
        return PpcSample(
            force_n=u,
            theta1_drive=drive1,
            theta2_drive=drive2,
            z1=z1,
            z2=z2,
        )
