"""Position and velocity from the noisy camera positions: a steady-state discrete Kalman
filter (docs/model.md §7.2)."""

import numpy as np
from pydrake.systems.estimators import DiscreteTimeSteadyStateKalmanFilter
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LinearSystem, Multiplexer

from ppc_drake.models.sensing import double_integrator_model


def _per_axis_to_stacked(M, n_axes):
    """A per-axis 2x2 (or 2x1, 1x2) matrix in the layout [positions (n), velocities (n)]."""
    return np.kron(M, np.eye(n_axes))


class VelocityEstimator(Diagram):
    """Kalman estimate of [positions, velocities] (2n: m, m/s) from `measured_position` (n, m).

    Ports:
        in  `measured_position` (n, m); with camera.model_mass_kg also `force_command` (n, N)
        out `estimated_state` [position (n, m), velocity (n, m/s)], the plant's `state` layout
    State: the estimate (discrete, at the camera period).
    Assumptions and limitations: a white-noise-acceleration double integrator per axis; the
        unmodelled thrust (without a model mass), disturbance and CW coupling are process noise.

    Per axis a double integrator driven by white acceleration (acceleration_std_m_s2: a tuning
    choice that covers the unmodelled thrust and disturbance), measured with noise_std_m, at
    the camera period.
    The gain is Drake's DiscreteTimeSteadyStateKalmanFilter; the filter
    x_hat+ = (A - L C) x_hat + L y is a discrete LinearSystem (C++). Not Drake's
    LuenbergerObserver: on a discrete-time model it segfaults in pydrake 1.51 as soon as the
    Diagram also has continuous state (the plant), reproduced with Drake primitives only.
    It updates at t = k period (from 0) with the measurement held just before (Drake's
    simultaneous events read pre-update values), so over [kT, (k+1)T) it holds the one-step
    prediction of the state one period after the latest frame it used was taken; a camera
    latency of m whole periods makes that m periods older. prediction_periods applies A^d to
    compensate; the error covariance is then models/sensing.steady_state_predicted_covariance
    (..., d). A controller sampling at the same instants reads the value held before them, so
    prediction_periods = m + 1 gives it the estimate of the state at its own sample. The
    estimate starts at 0.
    """

    def __init__(self, camera_config, n_axes):
        """camera_config.model_mass_kg: if given, a second input `force_command` (n, N) enters the
        model as the known acceleration force / model_mass_kg; otherwise thrust is process noise."""
        super().__init__()
        c = camera_config
        noise_std_m, acceleration_std_m_s2, period_s = (
            c.noise_std_m,
            c.acceleration_std_m_s2,
            c.period_s,
        )
        prediction_periods, model_mass_kg = c.prediction_periods, c.model_mass_kg
        if noise_std_m <= 0 or acceleration_std_m_s2 < 0 or period_s <= 0 or prediction_periods < 0:
            raise ValueError(
                "estimator: need noise_std_m > 0, acceleration_std_m_s2 >= 0, "
                "period_s > 0, prediction_periods >= 0"
            )
        A1, C1, Q1 = double_integrator_model(acceleration_std_m_s2, period_s)
        A = _per_axis_to_stacked(A1, n_axes)
        C = _per_axis_to_stacked(C1, n_axes)
        W = _per_axis_to_stacked(Q1, n_axes)
        V = noise_std_m**2 * np.eye(n_axes)
        L = DiscreteTimeSteadyStateKalmanFilter(A, C, W, V)
        ahead = np.linalg.matrix_power(A, prediction_periods)
        inputs, feedthrough = L, np.zeros((2 * n_axes, n_axes))
        if model_mass_kg is not None:
            # x+ = A x + Bu u: the command held over the period, as an acceleration u / m.
            Bu = (
                _per_axis_to_stacked(np.array([[period_s**2 / 2.0], [period_s]]), n_axes)
                / model_mass_kg
            )
            inputs = np.hstack([L, Bu])
            # The prediction ahead assumes the latest command is held: sum_j A^j Bu.
            ahead_u = (
                sum(np.linalg.matrix_power(A, j) for j in range(prediction_periods)) @ Bu
                if prediction_periods
                else np.zeros_like(Bu)
            )
            feedthrough = np.hstack([feedthrough, ahead_u])
        builder = DiagramBuilder()
        kalman = builder.AddNamedSystem(
            "kalman_filter", LinearSystem(A - L @ C, inputs, ahead, feedthrough, period_s)
        )
        if model_mass_kg is None:
            builder.ExportInput(kalman.get_input_port(), "measured_position")
        else:
            split = builder.AddNamedSystem("inputs", Multiplexer([n_axes, n_axes]))
            builder.Connect(split.get_output_port(), kalman.get_input_port())
            builder.ExportInput(split.get_input_port(0), "measured_position")
            builder.ExportInput(split.get_input_port(1), "force_command")
        builder.ExportOutput(kalman.get_output_port(), "estimated_state")
        builder.BuildInto(self)
        self.set_name("velocity_estimator")
