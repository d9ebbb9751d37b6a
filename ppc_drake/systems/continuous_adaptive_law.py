"""The adaptive laws with continuous drives.

ppc.adaptive_drive = continuous, docs/model.md §4.2.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem

from ppc_drake.models.ppc_law import PpcRbfnnLaw, adaptive_law_leakage, adaptive_law_rate
from ppc_drake.models.prescribed_performance import prescribed_bound, prescribed_bound_rate


class ContinuousAdaptiveLaw(LeafSystem):
    """The adaptive laws with their drives evaluated from the live inputs (ppc.adaptive_drive =
    continuous): theta_hat' = drive(x(t), y_r(t), e_h(t), theta_hat) - sigma theta_hat -
    (b/r) theta_hat^3, the paper's continuous-time reading; the force stays a zero-order hold.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
        out `theta_hat` [theta1_hat, theta2_hat] (2n)
    State: theta_hat (continuous).
    Assumptions and limitations: every derivative evaluation calls the numpy law in Python, so
        this reading runs a few times slower than the held one; outside the corridor the drives
        are undefined, so trial states there are evaluated at the error clipped to the bound
        (see DoCalcTimeDerivatives).
    """

    def __init__(self, ppc_config, bound_config, n_axes, *, variant="ppc"):
        super().__init__()
        self._law = PpcRbfnnLaw(ppc_config, variant)
        self._bound = bound_config
        self._n = n_axes
        self._sigma, self._cubic = adaptive_law_leakage(ppc_config, n_axes)
        self._state_port = self.DeclareVectorInputPort("state", 2 * n_axes)
        self._reference_port = self.DeclareVectorInputPort("reference", 3 * n_axes)
        self._theta_index = self.DeclareContinuousState(2 * n_axes)
        self.DeclareStateOutputPort("theta_hat", self._theta_index)

    def DoCalcTimeDerivatives(self, context, derivatives):
        n, t, bound = self._n, context.get_time(), self._bound
        x = self._state_port.Eval(context)
        ref = self._reference_port.Eval(context)
        theta = context.get_continuous_state_vector().CopyToVector()
        e_h = prescribed_bound(t, bound)
        # An implicit integrator's trial states (Newton iterates, Jacobian differences) can lie
        # outside the corridor, where the law is NaN; NaN trials make radau3 recurse until the
        # stack overflows (a segfault, seen on paper-orbit-literal). The drives of such trials
        # are taken at the error clipped to just inside; accepted steps never stay outside,
        # because the corridor monitor stops a PPC run at the crossing.
        x1 = ref[:n] + np.clip(x[:n] - ref[:n], -(1 - 1e-9) * e_h, (1 - 1e-9) * e_h)
        sample = self._law.evaluate(
            x1=x1,
            x2=x[n:],
            y_r=ref[:n],
            y_r_dot=ref[n : 2 * n],
            e_h=e_h,
            e_h_dot=prescribed_bound_rate(t, bound),
            theta1_hat=theta[:n],
            theta2_hat=theta[n:],
            y_r_ddot=ref[2 * n :],
        )
        drive = np.concatenate([sample.theta1_drive, sample.theta2_drive])
        derivatives.get_mutable_vector().SetFromVector(
            adaptive_law_rate(theta, drive, self._sigma, self._cubic)
        )
