"""The adaptive laws with held drives (ppc.adaptive_drive = held, docs/model.md §4.2)."""

from pydrake.symbolic import MakeVectorVariable
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import SymbolicVectorSystem

from ppc_drake.models.ppc_law import adaptive_law_leakage, adaptive_law_rate


def held_adaptive_law(ppc_config, n_axes, runs=1):
    """theta_i_hat' = drive_i - sigma_i theta_i_hat - (b_i/r_i) theta_i_hat^3.

    Ports:
        in  the drives [theta1, theta2] (2n, 1/s), held by the sampler over each period
        out theta_hat [theta1_hat, theta2_hat] (2n)
    State: theta_hat (continuous).
    Assumptions and limitations: the drives are those of the latest sample, not of the live
        state (that reading is ContinuousAdaptiveLaw).

    One run's: a SymbolicVectorSystem, so that Drake evaluates these stiff derivatives
    (b1/r1 = 100) without Python on the integrator's inner loop. Many runs' (simulation/batch.py):
    a numpy system, because Drake evaluates a symbolic equation in about 0.5 us, so that a
    batch's hundreds cost several times one numpy call.
    """
    sigma, cubic = adaptive_law_leakage(ppc_config, n_axes)
    if runs > 1:
        return _NumpyAdaptiveLaw(sigma, cubic)
    theta = MakeVectorVariable(2 * n_axes, "theta_hat")
    drive = MakeVectorVariable(2 * n_axes, "drive")
    # Element by element with Python floats: numpy's ufuncs over symbolic objects raise spurious
    # floating-point warnings.
    dynamics = [
        adaptive_law_rate(theta[i], drive[i], float(sigma[i]), float(cubic[i]))
        for i in range(2 * n_axes)
    ]
    return SymbolicVectorSystem(state=theta, input=drive, dynamics=dynamics, output=theta)


class _NumpyAdaptiveLaw(LeafSystem):
    """held_adaptive_law's equations in one numpy call per derivative evaluation."""

    def __init__(self, sigma, cubic):
        super().__init__()
        self._sigma, self._cubic = sigma, cubic
        self._drive = self.DeclareVectorInputPort("drive", sigma.size)
        self.DeclareStateOutputPort("theta_hat", self.DeclareContinuousState(sigma.size))

    def DoCalcTimeDerivatives(self, context, derivatives):
        theta = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(
            adaptive_law_rate(theta, self._drive.Eval(context), self._sigma, self._cubic)
        )
