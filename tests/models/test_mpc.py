"""The MPC's numpy model: its Riccati solution against Drake's, and the tightening rule."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.math import DiscreteAlgebraicRiccatiEquation

from ppc_drake.models.mpc import Mpc, corridor_margin_m, riccati, sampled_double_integrator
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


def test_with_a_camera_its_estimate_error_widens_the_margin():
    scenario = load_scenario("orbit-pwm")  # a 1 cm camera
    margin = corridor_margin_m(Mpc(), scenario, 300.0)
    blind = corridor_margin_m(Mpc(), dc.replace(scenario, camera=None), 300.0)
    # Wider than without the camera, narrower than its raw noise: the filter averages frames.
    assert 100 * blind < margin < 3.0 * scenario.camera.noise_std_m
