"""The paper-6 air-bearing scenario and the orbit with real thrusters, as closed loops."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LinearSystem, LogVectorOutput, ZeroOrderHold

from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.scenario import load_scenario
from ppc_drake.scenario.schema import TablePlant
from ppc_drake.simulation.simulator import simulate
from ppc_drake.models.constants import STANDARD_GRAVITY_M_S2
from ppc_drake.scenario.schema import Camera
from ppc_drake.systems.table_plant import AirBearingTablePlant
from ppc_drake.systems.velocity_estimator import VelocityEstimator
from ppc_drake.models.actuators import STANDARD_GRAVITY_M_S2 as G0


def test_table_plant_matches_the_closed_form_with_slope_and_drag():
    """m v' = F - c v - m g sin(slope): v = (F_net / c)(1 - exp(-c t / m)), x its integral."""
    config = TablePlant(mass_kg=300.0, slope_rad=[2e-5, -1e-5], drag_n_s_m=0.2)
    plant = AirBearingTablePlant(config)
    context = plant.CreateDefaultContext()
    force = np.array([0.03, -0.01])
    plant.GetInputPort("thrust_force").FixValue(context, force)
    plant.GetInputPort("disturbance_force").FixValue(context, np.zeros(2))
    simulator = Simulator(plant, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    t = 900.0  # about 0.6 of the drag time constant m / c = 1500 s
    simulator.AdvanceTo(t)
    m, c = config.mass_kg, config.drag_n_s_m
    net = force - m * STANDARD_GRAVITY_M_S2 * np.sin(config.slope_rad)
    tau = m / c
    v = net / c * (1 - np.exp(-t / tau))
    x = net / c * (t - tau * (1 - np.exp(-t / tau)))
    # Accuracy 1e-10 on an exponential: relative 1e-7 is generous and still 1e4 below a 1e-3 sign slip.
    assert_allclose(context.get_continuous_state_vector().CopyToVector(), np.concatenate([x, v]),
                    rtol=1e-7)


def test_known_command_removes_the_estimator_lag():
    """Under a constant known force the model with the command tracks without bias; the pure
    double integrator lags (its velocity error settles at a steady offset)."""
    period, n = 0.1, 1
    errors = {}
    for mass in (None, 300.0):
        builder = DiagramBuilder()
        force = builder.AddSystem(ConstantVectorSource([0.3]))  # 1e-3 m/s^2 on 300 kg
        plant = builder.AddSystem(LinearSystem(
            np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0 / 300.0]]), np.eye(2),
            np.zeros((2, 1))))
        builder.Connect(force.get_output_port(), plant.get_input_port())
        position = builder.AddSystem(ZeroOrderHold(period, 1))
        estimator = builder.AddSystem(VelocityEstimator(Camera(noise_std_m=1e-3, acceleration_std_m_s2=1e-5, period_s=period,
                                                       prediction_periods=1, model_mass_kg=mass), n))
        selector = builder.AddSystem(LinearSystem(np.zeros((0, 0)), np.zeros((0, 2)),
                                                  np.zeros((0, 0)), np.array([[1.0, 0.0]])))
        builder.Connect(plant.get_output_port(), selector.get_input_port())
        builder.Connect(selector.get_output_port(), position.get_input_port())
        builder.Connect(position.get_output_port(), estimator.GetInputPort("measured_position"))
        if mass is not None:
            builder.Connect(force.get_output_port(), estimator.GetInputPort("force_command"))
        truth = LogVectorOutput(plant.get_output_port(), builder, period)
        estimate = LogVectorOutput(estimator.GetOutputPort("estimated_state"), builder, period)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        simulator.AdvanceTo(300.0)
        root = simulator.get_context()
        errors[mass] = (estimate.FindLog(root).data() - truth.FindLog(root).data())[:, -100:]
    # Without the command: a velocity lag of order accel / (filter bandwidth), here > 1e-4 m/s.
    assert np.abs(errors[None][1]).mean() > 1e-4
    # With it: no bias beyond the noise-free filter's timing residue (1e-6 m/s).
    assert np.abs(errors[300.0][1]).mean() < 1e-6


@pytest.mark.parametrize("seed", [0, 1])
def test_air_bearing_ppc_keeps_the_corridor_and_reaches_millimetres(seed):
    """Paper 6: inside e_h throughout, and after 1000 s at most 5 mm on both axes (SPEC 6)."""
    scenario = load_scenario("air-bearing", assignments=[f"random_seed={seed}"])
    result = simulate(scenario, "ppc")
    metrics = run_metrics(result, scenario)
    assert result.breach is None and not result.stopped_early, result.status_message
    assert max(metrics["steady_max_abs_error_m"]) <= 0.005
    assert metrics["max_bound_ratio"] < 1.0
    # The servo fans never exceed their limit: the applied force is what the plant received.
    applied = result.series["applied_force"]
    assert np.abs(applied).max() <= scenario.servo_fans.thrust_limit_n + 1e-12


def test_orbit_pwm_runs_the_thrusters_and_reports_propellant():
    """Real thrusters, camera noise and the estimator in the loop for 300 s: the applied force
    only takes the thruster levels, and the propellant is the delivered impulse / (Isp g0)."""
    scenario = load_scenario("orbit-pwm", assignments=["duration_s=300"])
    result = simulate(scenario, "ppc")
    metrics = run_metrics(result, scenario)
    assert result.breach is None and not result.stopped_early, result.status_message
    levels = np.unique(np.round(np.abs(result.series["applied_force"]), 12))
    assert set(levels) <= {0.0, 0.01}  # two 5 mN thrusters per direction, on or off
    delivered = metrics["delivered_impulse_n_s"]
    assert delivered > 0
    assert metrics["propellant_kg"] == pytest.approx(
        delivered / (scenario.thrusters.specific_impulse_s * G0), rel=1e-12)
    # The controller saw the estimate, not the truth: they differ by about the camera noise.
    estimate_error = result.series["estimated_state"][:, :3] - result.series["state"][:, :3]
    assert 1e-4 < np.abs(estimate_error).mean() < scenario.camera.noise_std_m
