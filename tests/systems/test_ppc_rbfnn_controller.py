"""The controller's two readings of the adaptive laws: drives held from the last sample, or
evaluated from the live state (ppc.adaptive_drive)."""

import dataclasses as dc

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.ppc_law import PpcRbfnnLaw
from ppc_drake.models.prescribed_performance import prescribed_bound, prescribed_bound_rate
from ppc_drake.scenario.schema import Bound, PpcRbfnn
from ppc_drake.systems.ppc_rbfnn_controller import PpcRbfnnController

N = 3
BOUND = Bound(a=3.0, T=50.0, b=0.5)
STATE = np.array([0.4, -0.9, 1.3, 0.05, -0.2, 0.1])  # x1 (3), x2 (3)
REFERENCE = np.array([0.1, -0.5, 0.8, 0.02, 0.03, -0.04, 0.0, 0.0, 0.0])  # y_r, y_r', y_r''
THETA = np.array([0.3, 0.2, 0.1, 0.05, 0.15, 0.25])
BOXED = PpcRbfnn(
    rbf1_low=[-2.0, -2.0, -0.1],
    rbf1_high=[2.0, 2.0, 0.1],
    rbf2_low=[-2.0, -0.5, -2.0, -0.1, 1.0, 0.0],
    rbf2_high=[2.0, 0.5, 2.0, 0.1, 5.0, 1.0],
)


def _derivatives(config, t):
    """theta_hat' of the controller Diagram at time t with fixed inputs (and its context)."""
    controller = PpcRbfnnController(ppc_config=config, bound_config=BOUND, n_axes=N, period_s=0.1)
    context = controller.CreateDefaultContext()
    context.SetTime(t)
    controller.GetInputPort("state").FixValue(context, STATE)
    controller.GetInputPort("reference").FixValue(context, REFERENCE)
    adaptive = controller.GetSubsystemByName("adaptive_law")
    controller.GetMutableSubsystemContext(adaptive, context).SetContinuousState(THETA)
    return controller.EvalTimeDerivatives(context).CopyToVector()


def _expected(config, t):
    """drive(live inputs at t) - sigma theta - (b/r) theta^3, from the numpy law (tested on
    its own)."""
    law = PpcRbfnnLaw(config)
    s = law.evaluate(
        x1=STATE[:N],
        x2=STATE[N:],
        y_r=REFERENCE[:N],
        y_r_dot=REFERENCE[N : 2 * N],
        e_h=prescribed_bound(t, BOUND),
        e_h_dot=prescribed_bound_rate(t, BOUND),
        theta1_hat=THETA[:N],
        theta2_hat=THETA[N:],
    )
    drive = np.concatenate([s.theta1_drive, s.theta2_drive])
    sigma = np.repeat([config.sigma1, config.sigma2], N)
    cubic = np.repeat([config.b1 / config.r1, config.b2 / config.r2], N)
    return drive - sigma * THETA - cubic * THETA**3


@pytest.mark.parametrize("t", [0.0, 7.3, 40.0])
def test_continuous_drive_is_the_law_at_the_live_inputs(t):
    config = dc.replace(BOXED, adaptive_drive="continuous")
    assert_allclose(_derivatives(config, t), _expected(config, t), rtol=1e-12)


def test_held_drive_uses_the_held_sample_not_the_live_inputs():
    """Held: the drive is a discrete state (0 before any sample is taken), so theta_hat' is the
    decay alone until the sampler runs; the live inputs do not enter."""
    config = BOXED
    sigma = np.repeat([config.sigma1, config.sigma2], N)
    cubic = np.repeat([config.b1 / config.r1, config.b2 / config.r2], N)
    assert_allclose(_derivatives(config, 7.3), -sigma * THETA - cubic * THETA**3, rtol=1e-12)
    live = _expected(dc.replace(config, adaptive_drive="continuous"), 7.3)
    assert np.max(np.abs(live - (-sigma * THETA - cubic * THETA**3))) > 1e-3
