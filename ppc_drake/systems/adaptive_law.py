"""The adaptive laws with held drives (ppc.adaptive_drive = held, docs/model.md §4.2)."""

from pydrake.symbolic import MakeVectorVariable
from pydrake.systems.primitives import SymbolicVectorSystem

from ppc_drake.models.ppc_law import adaptive_law_leakage


def held_adaptive_law(ppc_config, n_axes):
    """theta_i_hat' = drive_i - sigma_i theta_i_hat - (b_i/r_i) theta_i_hat^3, as a C++ system.

    Ports:
        in  `u0` the drives [theta1, theta2] (2n, 1/s), held by the sampler over each period
        out `y0` theta_hat [theta1_hat, theta2_hat] (2n)
    State: theta_hat (continuous).
    Assumptions and limitations: the drives are those of the latest sample, not of the live
        state (that reading is ContinuousAdaptiveLaw).

    A SymbolicVectorSystem (a Drake primitive, so a function rather than a class): Drake
    evaluates these stiff derivatives (b1/r1 = 100) without Python on the integrator's inner loop.
    """
    theta = MakeVectorVariable(2 * n_axes, "theta_hat")
    drive = MakeVectorVariable(2 * n_axes, "drive")
    sigma, cubic = adaptive_law_leakage(ppc_config, n_axes)
    dynamics = [
        drive[i] - sigma[i] * theta[i] - cubic[i] * theta[i] ** 3 for i in range(2 * n_axes)
    ]
    return SymbolicVectorSystem(state=theta, input=drive, dynamics=dynamics, output=theta)
