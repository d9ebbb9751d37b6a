"""The perturbations the controllers do not know of: the actuators' errors against Drake's own
rotations and hand-computed forces, the added forces at the plant's input against their
formulas, and the validation of the group."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RotationMatrix

from ppc_drake.models.perturbation import Perturbation, misalignment_matrix, received_force
from ppc_drake.scenario import ScenarioError, load_scenario
from ppc_drake.simulation.batch import batch_key
from ppc_drake.simulation.closed_loop import build_closed_loop
from ppc_drake.systems.actuator_errors import ActuatorErrors


def test_each_side_delivers_its_share_and_a_failed_one_nothing():
    scale = [0.5, 1.0, 1.0, 0.0]  # x- at half, y+ failed
    f = received_force([-2.0, 3.0], scale, np.eye(2))
    np.testing.assert_array_equal(f, [-1.0, 0.0])
    np.testing.assert_array_equal(received_force([2.0, -3.0], scale, np.eye(2)), [2.0, -3.0])


def test_the_misalignment_is_drakes_rotation_about_the_vector():
    angles = np.array([0.02, -0.03, 0.05])
    theta = np.linalg.norm(angles)
    drake = RotationMatrix(AngleAxis(theta, angles / theta)).matrix()
    np.testing.assert_allclose(misalignment_matrix(angles, 3), drake, atol=1e-15)
    np.testing.assert_array_equal(misalignment_matrix([0.0, 0.0, 0.0], 3), np.eye(3))
    # On the table the angle turns the force about the vertical: +x towards +y.
    np.testing.assert_allclose(
        misalignment_matrix([0.1], 2) @ [1.0, 0.0], [np.cos(0.1), np.sin(0.1)], atol=1e-15
    )


@pytest.mark.parametrize("force", [[1.0, -2.0, 3.0], [-1.0, 2.0, -3.0], [0.0, -0.5, 0.5]])
def test_the_actuator_errors_system_is_the_numpy_model(force):
    p = Perturbation(side_scale=[0.5, 1.0, 0.0, 1.0, 0.8, 0.9], misalignment_rad=[0.01, 0, 0.03])
    system = ActuatorErrors(p, 3)
    context = system.CreateDefaultContext()
    system.GetInputPort("force").FixValue(context, np.array(force))
    expected = received_force(force, p.side_scale, misalignment_matrix(p.misalignment_rad, 3))
    np.testing.assert_allclose(
        system.GetOutputPort("received_force").Eval(context), expected, atol=1e-15
    )


def test_the_plant_receives_the_bias_the_sinusoid_and_the_step():
    scenario = load_scenario(
        "paper-orbit",
        assignments=[
            "orbit.disturbance_std_n=0.0",
            "perturbation={bias_n: [0.1, 0.0, -0.2], sine_amplitude_n: [0.0, 0.3, 0.0], "
            "sine_frequency_hz: [0.0, 0.01, 0.0], sine_phase_rad: [0.0, 0.5, 0.0], "
            "step_n: [0.0, 0.0, 0.05], step_time_s: 40.0}",
        ],
    )
    loop = build_closed_loop(scenario, "pid")
    plant = loop.systems["plant"]
    context = loop.diagram.CreateDefaultContext()
    for t in (0.0, 12.5, 39.9, 40.0, 77.0):
        context.SetTime(t)
        got = plant.GetInputPort("disturbance_force").Eval(plant.GetMyContextFromRoot(context))
        expected = [0.1, 0.3 * np.sin(2 * np.pi * 0.01 * t + 0.5), -0.2 + (0.05 if t >= 40 else 0)]
        np.testing.assert_allclose(got, expected, atol=1e-15)


def test_a_step_at_time_zero_acts_from_the_start():
    scenario = load_scenario(
        "paper-orbit",
        assignments=[
            "orbit.disturbance_std_n=0.0",
            "perturbation={step_n: [0.1, 0.0, 0.0], step_time_s: 0.0}",
        ],
    )
    loop = build_closed_loop(scenario, "pid")
    plant, context = loop.systems["plant"], loop.diagram.CreateDefaultContext()
    for t in (0.0, 5.0, 999.0):
        context.SetTime(t)
        got = plant.GetInputPort("disturbance_force").Eval(plant.GetMyContextFromRoot(context))
        np.testing.assert_array_equal(got, [0.1, 0.0, 0.0])


def test_a_perturbed_run_never_flies_in_a_batch():
    plain = load_scenario("paper-orbit")
    perturbed = load_scenario("paper-orbit", assignments=["perturbation={bias_n: [0, 0, 0]}"])
    assert batch_key(plain, "ppc") is not None and batch_key(perturbed, "ppc") is None


@pytest.mark.parametrize(
    "group, field",
    [
        ("{bias_n: [1.0, 2.0]}", "perturbation.bias_n"),
        ("{sine_amplitude_n: [1.0, 0.0, 0.0]}", "perturbation.sine_frequency_hz"),
        ("{side_scale: [1, 1, 1, 1, 1, 2.5]}", "perturbation.side_scale"),
        ("{side_scale: [1, 1, 1, 1]}", "perturbation.side_scale"),
        ("{misalignment_rad: [0.6, 0.0, 0.0]}", "perturbation.misalignment_rad"),
        ("{step_n: [0, 0, 1], step_time_s: -1.0}", "perturbation.step_time_s"),
    ],
)
def test_a_bad_perturbation_is_refused_naming_its_field(group, field):
    with pytest.raises(ScenarioError, match=field):
        load_scenario("paper-orbit", assignments=[f"perturbation={group}"])
