"""Position and velocity from the noisy camera positions: a steady-state discrete Kalman
filter (docs/model.md §7.2)."""

import numpy as np
from pydrake.systems.estimators import DiscreteTimeSteadyStateKalmanFilter
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LinearSystem, Multiplexer

from ppc_drake.models.sensing import (
    biased_double_integrator_model,
    double_integrator_model,
    predictor_gain,
)


def _per_axis_to_stacked(M, n_axes):
    """A per-axis matrix (k x k, k x 1 or 1 x k, k = 2 or 3 states) in the stacked layout
    [positions (n), velocities (n)(, biases (n))]."""
    return np.kron(M, np.eye(n_axes))


class VelocityEstimator(Diagram):
    """Kalman estimate of [positions, velocities] (2n: m, m/s) from `measured_position` (n, m).

    Ports:
        in  `measured_position` (n, m); with a model mass (camera.model_mass_kg, or
            model_mass_kg, which a bias estimate needs) also `force_command` (n, N)
        out `estimated_state` [position (n, m), velocity (n, m/s)], the plant's `state` layout;
            with a bias estimate also `bias_acceleration` (n, m/s^2)
    State: the estimate (discrete, at the camera period): [p, v], or [p, v, b] with a bias.
    Assumptions and limitations: a white-noise-acceleration double integrator per axis; the
        unmodelled thrust (without a model mass), disturbance and CW coupling are process noise.

    Per axis a double integrator driven by white acceleration (acceleration_std_m_s2: a tuning
    choice that covers the unmodelled thrust and disturbance), measured with noise_std_m, at
    the camera period.
    The gain is Drake's DiscreteTimeSteadyStateKalmanFilter (with a bias estimate, models/
    sensing.predictor_gain: see __init__); the filter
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
    estimate starts at 0; the simulator sets it to initial_estimate(...).
    """

    def __init__(self, camera_config, n_axes, *, bias_estimate=None, model_mass_kg=None):
        """camera_config.model_mass_kg (or model_mass_kg, which overrides it): if given, a second
        input `force_command` (n, N) enters the model as the known acceleration force / mass;
        otherwise thrust is process noise. bias_estimate (a scenario BiasEstimate, ppc-ff-bias):
        the model gains a bias acceleration per axis (models/sensing.
        biased_double_integrator_model), a third output `bias_acceleration` (n, m/s^2) holds its
        estimate, and the white acceleration is bias_estimate's; it needs a mass."""
        super().__init__()
        c = camera_config
        noise_std_m, period_s, prediction_periods = c.noise_std_m, c.period_s, c.prediction_periods
        model_mass_kg = model_mass_kg if model_mass_kg is not None else c.model_mass_kg
        if (
            noise_std_m <= 0
            or c.acceleration_std_m_s2 < 0
            or period_s <= 0
            or prediction_periods < 0
        ):
            raise ValueError(
                "estimator: need noise_std_m > 0, acceleration_std_m_s2 >= 0, "
                "period_s > 0, prediction_periods >= 0"
            )
        if bias_estimate is None:
            A1, C1, Q1 = double_integrator_model(c.acceleration_std_m_s2, period_s)
            B1 = np.array([[period_s**2 / 2.0], [period_s]])
        elif model_mass_kg is None:
            raise ValueError("estimator: a bias estimate needs the force command and its mass")
        else:
            A1, C1, Q1, B1 = biased_double_integrator_model(
                bias_estimate.acceleration_std_m_s2, bias_estimate.walk_m_s2_per_sqrt_s, period_s
            )
        self._size = len(A1) * n_axes
        A = _per_axis_to_stacked(A1, n_axes)
        C = _per_axis_to_stacked(C1, n_axes)
        W = _per_axis_to_stacked(Q1, n_axes)
        if bias_estimate is None:
            L = DiscreteTimeSteadyStateKalmanFilter(A, C, W, noise_std_m**2 * np.eye(n_axes))
        else:
            # Not Drake's filter here: its Riccati solver aborts the process (a C++ assertion,
            # no exception) when rounding leaves this rank-deficient Q a hair indefinite, as a
            # small walk does. The axes are independent: one axis's gain, stacked.
            L = _per_axis_to_stacked(predictor_gain(A1, C1, Q1, noise_std_m**2), n_axes)
        ahead = np.linalg.matrix_power(A, prediction_periods)
        inputs, feedthrough = L, np.zeros((self._size, n_axes))
        if model_mass_kg is not None:
            # x+ = A x + Bu u: the command held over the period, as an acceleration u / m.
            Bu = _per_axis_to_stacked(B1, n_axes) / model_mass_kg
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
        if bias_estimate is None:
            builder.ExportOutput(kalman.get_output_port(), "estimated_state")
        else:
            parts = builder.AddNamedSystem("outputs", Demultiplexer([2 * n_axes, n_axes]))
            builder.Connect(kalman.get_output_port(), parts.get_input_port())
            builder.ExportOutput(parts.get_output_port(0), "estimated_state")
            builder.ExportOutput(parts.get_output_port(1), "bias_acceleration")
        builder.BuildInto(self)
        self.set_name("velocity_estimator")

    def initial_estimate(self, position_m, velocity_m_s):
        """The filter's state for an estimate that starts at the given state (and no bias)."""
        x = np.zeros(self._size)
        x[: 2 * len(position_m)] = np.concatenate([position_m, velocity_m_s])
        return x
