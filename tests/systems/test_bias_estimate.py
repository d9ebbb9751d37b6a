"""ppc-ff-bias's bias estimates (the camera's augmented Kalman filter and the true-state filter)
against a plant that is exactly their model: a constant unknown force, a known command, white
acceleration and camera noise. The truth is the error covariance of the filter's closed-loop
error dynamics, solved here from the Lyapunov recursion, not the filter's own Riccati."""

import numpy as np
import pytest
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Gain,
    LinearSystem,
    LogVectorOutput,
    RandomSource,
)

from ppc_drake.models.sensing import (
    biased_double_integrator_model,
    predicted_covariance,
    predictor_gain,
    random_walk_gain,
)
from ppc_drake.scenario.schema import BiasEstimate, Camera
from ppc_drake.systems.bias_filter import TrueStateBiasFilter
from ppc_drake.systems.camera_sensor import CameraSensor
from ppc_drake.systems.velocity_estimator import VelocityEstimator

T, MASS, N = 0.1, 300.0, 2
COMMAND_N = np.array([0.01, 0.02])  # known to the filter at t = 0, then a held ramp:
RAMP_N_S = np.array([0.02, -0.02])  # a command read one sample early or late is off by R T / m
UNKNOWN_N = np.array([0.03, -0.01])  # the bias it must find: UNKNOWN_N / MASS
ACCEL_STD, NOISE_STD = 2e-5, 1e-3
ASSUMED = BiasEstimate(acceleration_std_m_s2=ACCEL_STD, walk_m_s2_per_sqrt_s=1e-6)
DURATION, BURN_IN = 6000.0, 1500.0


def _lyapunov(F, W, iterations=200000):
    """Sigma = F Sigma F' + W, by iteration (F stable)."""
    S = W.copy()
    for _ in range(iterations):
        S_next = F @ S @ F.T + W
        if np.max(np.abs(S_next - S)) <= 1e-15 * np.max(np.abs(S_next)):
            return S_next
        S = S_next
    raise AssertionError("Lyapunov recursion did not converge")


def _fly(make_estimator, seed=3):
    """A double integrator per axis, x'' = (command + unknown)/m + a, integrated in continuous
    time like the product's plants, with its estimator; the command and the white a are held
    over each period (a controller's discrete state, a RandomSource). Returns (times, bias
    estimates) from the logger."""
    builder = DiagramBuilder()
    A1 = np.array([[0.0, 1.0], [0.0, 0.0]])
    B1 = np.array([[0.0], [1.0]])
    plant = builder.AddSystem(
        LinearSystem(
            np.kron(A1, np.eye(N)), np.kron(B1, np.eye(N)), np.eye(2 * N), np.zeros((2 * N, N))
        )
    )
    # The command held over each period, as a controller's discrete state: u+ = u + R T.
    rate = builder.AddSystem(ConstantVectorSource(RAMP_N_S))
    command = builder.AddSystem(
        LinearSystem(np.eye(N), T * np.eye(N), np.eye(N), np.zeros((N, N)), T)
    )
    builder.Connect(rate.get_output_port(), command.get_input_port())
    unknown = builder.AddSystem(ConstantVectorSource(UNKNOWN_N))
    white = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, N, T))
    white_force = builder.AddSystem(Gain(MASS * ACCEL_STD, N))
    force = builder.AddSystem(Adder(3, N))
    builder.Connect(white.get_output_port(), white_force.get_input_port())
    builder.Connect(command.get_output_port(), force.get_input_port(0))
    builder.Connect(unknown.get_output_port(), force.get_input_port(1))
    builder.Connect(white_force.get_output_port(), force.get_input_port(2))
    acceleration = builder.AddSystem(Gain(1.0 / MASS, N))
    builder.Connect(force.get_output_port(), acceleration.get_input_port())
    builder.Connect(acceleration.get_output_port(), plant.get_input_port())
    bias_port = make_estimator(builder, plant, command)
    logger = LogVectorOutput(bias_port, builder, T)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.SetRandomContext(context, RandomGenerator(seed))
    command.GetMyMutableContextFromRoot(context).SetDiscreteState(COMMAND_N)
    simulator.AdvanceTo(DURATION)
    log = logger.FindLog(simulator.get_context())
    return log.sample_times(), log.data().T


CAMERA = Camera(noise_std_m=NOISE_STD, period_s=T, acceleration_std_m_s2=ACCEL_STD)


def _camera_filter(builder, plant, command):
    """The product's camera (frames taken at k T, held) and its filter with a bias state."""
    camera = builder.AddSystem(CameraSensor(CAMERA, N))
    estimator = builder.AddSystem(
        VelocityEstimator(CAMERA, N, bias_estimate=ASSUMED, model_mass_kg=MASS)
    )
    builder.Connect(plant.get_output_port(), camera.GetInputPort("state"))
    builder.Connect(
        camera.GetOutputPort("measured_position"), estimator.GetInputPort("measured_position")
    )
    builder.Connect(command.get_output_port(), estimator.GetInputPort("force_command"))
    return estimator.GetOutputPort("bias_acceleration")


def _true_state_filter(builder, plant, command):
    bias = builder.AddSystem(TrueStateBiasFilter(ASSUMED, N, T, MASS))
    builder.Connect(plant.get_output_port(), bias.GetInputPort("state"))
    builder.Connect(command.get_output_port(), bias.GetInputPort("force_command"))
    return bias.GetOutputPort("bias_acceleration")


def _check_against(t, b_hat, variance, tau_samples):
    """The error b_hat - b after the burn-in: zero mean and the predicted variance."""
    error = b_hat[t >= BURN_IN] - UNKNOWN_N / MASS
    n_eff = len(error) / (2.0 * tau_samples)  # samples per correlation time, conservatively
    sigma = np.sqrt(variance)
    assert np.all(np.abs(error.mean(axis=0)) < 4.0 * sigma / np.sqrt(n_eff))
    assert np.all(np.abs(error.var(axis=0) / variance - 1.0) < 0.2)
    # A command read one sample off would bias the estimate by R T / m; one ignored, by u / m.
    assert np.all(4.0 * sigma / np.sqrt(n_eff) < 0.25 * np.abs(RAMP_N_S) * T / MASS)


def test_camera_filter_finds_a_constant_force_within_its_covariance():
    """The augmented filter's bias error has the variance of its error dynamics e+ = (A - L C)
    e + G a - L n, and stays within the filter's own predicted covariance (which also counts
    the random walk the truth does not have)."""
    A, C, Q, G = biased_double_integrator_model(ACCEL_STD, ASSUMED.walk_m_s2_per_sqrt_s, T)
    L = predictor_gain(A, C, Q, NOISE_STD**2)
    F = A - L @ C
    true_noise = ACCEL_STD**2 * (G @ G.T) + NOISE_STD**2 * (L @ L.T)
    variance = _lyapunov(F, true_noise)[2, 2]
    own = predicted_covariance(A, C, Q, NOISE_STD**2)[2, 2]
    tau = 1.0 / (1.0 - np.max(np.abs(np.linalg.eigvals(F))))
    t, b_hat = _fly(_camera_filter)
    _check_against(t, b_hat, variance, tau)
    error = b_hat[t >= BURN_IN] - UNKNOWN_N / MASS
    assert np.all(np.sqrt(np.mean(error**2, axis=0)) <= np.sqrt(own))


def test_true_state_filter_finds_a_constant_force():
    """On the true velocity: e+ = (1 - K) e - K a, variance K^2 s^2 / (1 - (1 - K)^2)."""
    K = random_walk_gain(ASSUMED.walk_m_s2_per_sqrt_s, ACCEL_STD, T)
    variance = K**2 * ACCEL_STD**2 / (1.0 - (1.0 - K) ** 2)
    t, b_hat = _fly(_true_state_filter)
    _check_against(t, b_hat, variance, 1.0 / K)


@pytest.mark.parametrize("walk", [1e-7, 1e-5, 1e-3])
def test_random_walk_gain_is_the_scalar_riccati_solution(walk):
    """The closed form against the general Riccati recursion for b+ = b + w, y = b + a."""
    q, r = walk**2 * T, ACCEL_STD**2
    P = predicted_covariance(np.eye(1), np.eye(1), np.array([[q]]), r)[0, 0]
    assert random_walk_gain(walk, ACCEL_STD, T) == pytest.approx(P / (P + r), rel=1e-9)


def test_augmented_gain_agrees_with_drakes_kalman_filter():
    """predictor_gain (ours, used for the augmented model) against Drake's steady-state filter
    on a walk large enough for Drake's solver."""
    from pydrake.systems.estimators import DiscreteTimeSteadyStateKalmanFilter

    A, C, Q, _ = biased_double_integrator_model(1e-4, 2e-5, T)
    ours = predictor_gain(A, C, Q, NOISE_STD**2)
    drake = DiscreteTimeSteadyStateKalmanFilter(A, C, Q, NOISE_STD**2 * np.eye(1))
    np.testing.assert_allclose(ours, drake, rtol=1e-8)


def test_a_bias_estimate_without_a_mass_is_refused():
    with pytest.raises(ValueError, match="needs the force command"):
        VelocityEstimator(Camera(), N, bias_estimate=ASSUMED)
