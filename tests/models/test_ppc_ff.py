"""ppc-ff's feed-forward terms (models/ppc_law.py) against the paper's law."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.ppc_law import PpcRbfnnLaw
from ppc_drake.scenario import load_scenario


def _laws():
    config = load_scenario("paper-orbit").resolved_ppc()
    paper, ff = PpcRbfnnLaw(config), PpcRbfnnLaw(config, "ppc-ff")
    for law in (paper, ff):  # a known basis energy, so that x2's shift below changes nothing else
        law.net1.energy = lambda X: np.full(len(X), 2.5)
        law.net2.energy = lambda X: np.full(len(X), 40.0)
    return config, paper, ff


def test_ppc_ff_is_the_paper_law_on_the_velocity_error_plus_the_path_acceleration():
    """alpha1_ff = y_r' + alpha1, so z2_ff(x2) = z2(x2 - y_r');
    u_ff = u(x2 - y_r') + y_r''/phi_low_2."""
    config, paper, ff = _laws()
    x1, x2 = np.array([0.3, -1.2, 0.05]), np.array([0.4, -0.1, 0.02])
    y_r, y_r_dot, y_r_ddot = (
        np.array([0.1, -1.0, 0.0]),
        np.array([0.5, 0.2, -0.3]),
        np.array([0.02, -0.04, 0.01]),
    )
    e_h, e_h_dot, th1, th2 = 2.0, -0.1, np.full(3, 0.07), np.full(3, 0.03)
    args = dict(
        x1=x1, y_r=y_r, y_r_dot=y_r_dot, e_h=e_h, e_h_dot=e_h_dot, theta1_hat=th1, theta2_hat=th2
    )
    with_ff = ff.evaluate(x2=x2, y_r_ddot=y_r_ddot, **args)
    shifted = paper.evaluate(x2=x2 - y_r_dot, **args)
    assert_allclose(with_ff.z2, shifted.z2, rtol=1e-14)
    assert_allclose(with_ff.force_n, shifted.force_n + y_r_ddot / config.phi_low_2, rtol=1e-13)
    assert_allclose(with_ff.theta2_drive, shifted.theta2_drive, rtol=1e-13)
    assert_allclose(with_ff.theta1_drive, shifted.theta1_drive, rtol=1e-14)
    # The feed-forward is not small here: 300 kg x 0.04 m/s^2 = 12 N on y.
    assert abs(with_ff.force_n[1] - shifted.force_n[1]) == pytest.approx(12.0)


def test_ppc_ff_without_path_motion_is_the_paper_law():
    _, paper, ff = _laws()
    args = dict(
        x1=np.array([0.3, -0.2, 0.1]),
        x2=np.array([0.1, 0.0, -0.1]),
        y_r=np.zeros(3),
        y_r_dot=np.zeros(3),
        e_h=1.0,
        e_h_dot=-0.05,
        theta1_hat=np.full(3, 0.1),
        theta2_hat=np.full(3, 0.1),
    )
    assert_allclose(
        ff.evaluate(**args, y_r_ddot=np.zeros(3)).force_n, paper.evaluate(**args).force_n, rtol=0
    )


def test_ppc_ff_bias_is_ppc_ff_minus_the_bias_through_the_feedforward_mass():
    """u_bias = u_ff - m_ff b_hat, and the transformation and the drives are ppc-ff's."""
    config = load_scenario("towing").resolved_ppc()  # m_ff 657 kg, not the bound 1 / phi_low_2
    ff, biased = PpcRbfnnLaw(config, "ppc-ff"), PpcRbfnnLaw(config, "ppc-ff-bias")
    args = dict(
        x1=np.array([0.3, -1.2, 0.05]),
        x2=np.array([0.04, -0.01, 0.02]),
        y_r=np.array([0.1, -1.0, 0.0]),
        y_r_dot=np.array([0.05, 0.02, -0.03]),
        y_r_ddot=np.array([2e-4, -4e-4, 1e-4]),
        e_h=0.8,
        e_h_dot=-1e-3,
        theta1_hat=np.full(3, 0.07),
        theta2_hat=np.full(3, 0.03),
    )
    b_hat = np.array([3e-5, -1e-4, 0.0])
    a, b = ff.evaluate(**args), biased.evaluate(**args, bias_acceleration=b_hat)
    assert config.feedforward_mass_kg == 657.0
    assert_allclose(b.force_n, a.force_n - 657.0 * b_hat, rtol=1e-13)
    for name in ("z1", "z2", "theta1_drive", "theta2_drive"):
        assert_allclose(getattr(b, name), getattr(a, name), rtol=0)
