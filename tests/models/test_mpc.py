"""The MPC's numpy model: its Riccati solution against Drake's, and the tightening rule."""

import numpy as np
import pytest
from pydrake.math import DiscreteAlgebraicRiccatiEquation

from ppc_drake.models.mpc import Mpc, corridor_margin_m, riccati, sampled_double_integrator
from ppc_drake.models.sensing import steady_state_predicted_covariance
from ppc_drake.scenario import load_scenario


@pytest.mark.parametrize("weights", [(1.0, 0.0, 10.0), (5.0, 2.0, 0.1), (1e-3, 1.0, 100.0)])
def test_the_riccati_recursion_solves_drakes_riccati_equation(weights):
    A, B = sampled_double_integrator(0.1)
    Q, R = np.diag(weights[:2]), np.array([[weights[2]]])
    np.testing.assert_allclose(
        riccati(A, B, Q, R), DiscreteAlgebraicRiccatiEquation(A, B, Q, R), rtol=1e-9
    )


def test_without_a_camera_the_margin_is_three_sigmas_of_one_periods_disturbance():
    scenario = load_scenario("paper-orbit")  # no camera: the true state
    sigma_w = 0.5 * scenario.orbit.disturbance_std_n / 300.0 * scenario.control_period_s**2
    assert corridor_margin_m(Mpc(), scenario, 300.0) == pytest.approx(3.0 * sigma_w, rel=1e-12)
    assert corridor_margin_m(Mpc(margin_sigmas=0.0), scenario, 300.0) == 0.0


def test_with_a_camera_the_margin_adds_its_estimates_steady_error():
    scenario = load_scenario("orbit-pwm")  # a 1 cm camera
    c = scenario.camera
    P = steady_state_predicted_covariance(
        c.noise_std_m, c.acceleration_std_m_s2, c.period_s, prediction_periods=c.prediction_periods
    )
    sigma_w = 0.5 * scenario.orbit.disturbance_std_n / 300.0 * scenario.control_period_s**2
    margin = corridor_margin_m(Mpc(), scenario, 300.0)
    assert margin == pytest.approx(3.0 * np.sqrt(sigma_w**2 + P[0, 0]), rel=1e-12)
    # Narrower than the camera's raw noise: the filter averages frames.
    assert margin < 3.0 * c.noise_std_m
