"""The Kalman estimator with the known force command: it removes the lag of the pure double
integrator under a constant force."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    LinearSystem,
    LogVectorOutput,
    ZeroOrderHold,
)

from ppc_drake.scenario.schema import Camera
from ppc_drake.systems.velocity_estimator import VelocityEstimator


def test_known_command_removes_the_estimator_lag():
    """Under a constant known force the model with the command tracks without bias; the pure
    double integrator lags (its velocity error settles at a steady offset)."""
    period, n = 0.1, 1
    errors = {}
    for mass in (None, 300.0):
        builder = DiagramBuilder()
        force = builder.AddSystem(ConstantVectorSource([0.3]))  # 1e-3 m/s^2 on 300 kg
        plant = builder.AddSystem(
            LinearSystem(
                np.array([[0.0, 1.0], [0.0, 0.0]]),
                np.array([[0.0], [1.0 / 300.0]]),
                np.eye(2),
                np.zeros((2, 1)),
            )
        )
        builder.Connect(force.get_output_port(), plant.get_input_port())
        position = builder.AddSystem(ZeroOrderHold(period, 1))
        estimator = builder.AddSystem(
            VelocityEstimator(
                Camera(
                    noise_std_m=1e-3,
                    acceleration_std_m_s2=1e-5,
                    period_s=period,
                    prediction_periods=1,
                    model_mass_kg=mass,
                ),
                n,
            )
        )
        selector = builder.AddSystem(
            LinearSystem(
                np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((0, 0)), np.array([[1.0, 0.0]])
            )
        )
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
