"""Camera sensor and Kalman velocity estimate, against independent truths.

Truths: the configured noise std (many frames; standard errors of a sample std and mean of
iid Gaussians); the frame timing t_k = kT, delivered at kT + latency, on a ramp p = p0 + v t
written out here; Drake's own DiscreteTimeSteadyStateKalmanFilter gain for the Riccati solution;
and for the filter a plant whose acceleration is known white noise (constant over each period),
so the model is exact and the sample covariance of the estimation error must match the
predicted steady-state covariance within the standard error worked out from that covariance.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.analysis import Simulator
from pydrake.systems.estimators import DiscreteTimeSteadyStateKalmanFilter
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Gain,
    LinearSystem,
    LogVectorOutput,
    RandomSource,
    ZeroOrderHold,
)

from ppc_drake.models.sensing import (
    double_integrator_model,
    latency_split,
    steady_state_gain,
    steady_state_predicted_covariance,
)
from ppc_drake.scenario.schema import Camera
from ppc_drake.systems.camera_sensor import CameraSensor
from ppc_drake.systems.velocity_estimator import VelocityEstimator

PERIOD = 0.1


def double_integrator(n_axes):
    """x = [p (n), v (n)], x' = [v, a]: input acceleration (n), output the state (2n)."""
    A = np.block([[np.zeros((n_axes, n_axes)), np.eye(n_axes)], [np.zeros((n_axes, 2 * n_axes))]])
    B = np.vstack([np.zeros((n_axes, n_axes)), np.eye(n_axes)])
    return LinearSystem(A, B, np.eye(2 * n_axes), np.zeros((2 * n_axes, n_axes)))


@pytest.mark.parametrize("noise_std, seed", [(1e-3, 0), (1e-2, 7)])
def test_camera_noise_has_the_configured_std(noise_std, seed):
    """6000 frames x 3 axes of a still target at the origin. For N iid Gaussian samples the
    sample std has relative standard error 1/sqrt(2N) = 0.53% and the mean sigma/sqrt(N):
    tolerances of 4 standard errors. Frames are independent: lag-1 correlation within 4/sqrt(N)."""
    n_axes, frames = 3, 6000
    builder = DiagramBuilder()
    target = builder.AddSystem(ConstantVectorSource(np.zeros(2 * n_axes)))
    camera = builder.AddSystem(
        CameraSensor(Camera(noise_std_m=noise_std, period_s=PERIOD, latency_s=0.0), n_axes)
    )
    builder.Connect(target.get_output_port(), camera.GetInputPort("state"))
    log = LogVectorOutput(camera.GetOutputPort("measured_position"), builder, PERIOD)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(seed))
    simulator.AdvanceTo(frames * PERIOD)
    y = log.FindLog(simulator.get_context()).data()[:, 1:].ravel()  # drop t = 0 (no frame yet)
    n = y.size
    std = y.std(ddof=1)
    print(
        f"noise std {noise_std:g} m: sample std {std:.5g} m ({std / noise_std - 1:+.2%}), N = {n}"
    )
    assert abs(std / noise_std - 1) <= 4 / np.sqrt(2 * n)
    assert abs(y.mean()) <= 4 * noise_std / np.sqrt(n)
    series = log.FindLog(simulator.get_context()).data()[:, 1:]
    lag1 = np.mean([np.corrcoef(s[:-1], s[1:])[0, 1] for s in series])
    assert abs(lag1) <= 4 / np.sqrt(n)


@pytest.mark.parametrize("latency", [0.0, 0.03, 0.1, 0.25])
def test_camera_latency_delays_the_frames(latency):
    """Noise-free camera on p = 0.2 + 0.5 t (m): at time t the output is p(k T) with k the
    latest frame delivered, k T + latency <= t, and 0 before the first delivery."""
    n_axes, p0, v = 2, np.array([0.2, -0.1]), np.array([0.5, 0.3])
    builder = DiagramBuilder()
    target = builder.AddSystem(ConstantVectorSource(v))
    plant = builder.AddSystem(double_integrator(n_axes))
    zero = builder.AddSystem(Gain(0.0, n_axes))
    builder.Connect(target.get_output_port(), zero.get_input_port())
    builder.Connect(zero.get_output_port(), plant.get_input_port())
    camera = builder.AddSystem(
        CameraSensor(Camera(noise_std_m=0.0, period_s=PERIOD, latency_s=latency), n_axes)
    )
    builder.Connect(plant.get_output_port(), camera.GetInputPort("state"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()).SetContinuousState(
        np.concatenate([p0, v])
    )
    simulator.Initialize()
    # Times chosen away from the frame and delivery instants.
    for t in np.arange(0.013, 1.2, 0.0371):
        simulator.AdvanceTo(t)
        measured = camera.GetOutputPort("measured_position").Eval(
            camera.GetMyContextFromRoot(simulator.get_context())
        )
        k = np.floor((t - latency) / PERIOD + 1e-9)
        expected = p0 + v * k * PERIOD if k >= 0 else np.zeros(n_axes)
        assert_allclose(measured, expected, atol=1e-12, err_msg=f"t = {t:.4f} s")


def test_latency_split():
    assert latency_split(0.25, 0.1) == (2, pytest.approx(0.05))
    assert latency_split(0.3, 0.1) == (3, 0.0)  # 0.3 / 0.1 = 2.9999999999999996 in floats
    assert latency_split(0.0, 0.1) == (0, 0.0)


@pytest.mark.parametrize("noise_std, accel_std", [(1e-3, 1e-3), (1e-2, 2e-4)])
def test_riccati_solution_matches_drake_gain(noise_std, accel_std):
    """The numpy Riccati recursion's gain equals Drake's DiscreteTimeSteadyStateKalmanFilter,
    and P satisfies the Riccati equation to 1e-12 relative."""
    A, C, Q = double_integrator_model(accel_std, PERIOD)
    P = steady_state_predicted_covariance(noise_std, accel_std, PERIOD)
    r = noise_std**2
    residual = A @ P @ A.T - A @ P @ C.T @ C @ P @ A.T / (C @ P @ C.T + r) + Q - P
    assert np.max(np.abs(residual)) <= 1e-12 * np.max(np.abs(P))
    drake_gain = DiscreteTimeSteadyStateKalmanFilter(A, C, Q, r * np.eye(1))
    assert_allclose(steady_state_gain(noise_std, accel_std, PERIOD), drake_gain, rtol=1e-9)


def error_autocovariances(noise_std, accel_std, prediction_periods, lags):
    """Cov(eps_{k+h}, eps_k), h = 0..lags-1, of the per-axis error eps_k = x - A^d x_hat_k.

    e_{k+1} = F e_k + w_k - L v_k with F = A - L C is the one-step prediction error, and
    eps_k = A^d e_k + sum_{i<d} A^(d-1-i) w_{k+i}. Augmented state s_k = [e_k, w_k..w_{k+d-1}]:
    s_{k+1} = M s_k + (new noise), eps_k = H s_k, stationary Cov(s) = diag(P, Q, .., Q)
    (e_k is independent of the later w's), so Cov(eps_{k+h}, eps_k) = H M^h Cov(s) H'.
    """
    A, C, Q = double_integrator_model(accel_std, PERIOD)
    P = steady_state_predicted_covariance(noise_std, accel_std, PERIOD)
    F = A - steady_state_gain(noise_std, accel_std, PERIOD) @ C
    d, size = prediction_periods, 2 * (prediction_periods + 1)
    M = np.zeros((size, size))
    M[0:2, 0:2] = F
    if d:
        M[0:2, 2:4] = np.eye(2)  # e_{k+1} takes w_k
        M[2 : size - 2, 4:size] = np.eye(size - 4)  # the later w's shift down
    H = np.hstack(
        [np.linalg.matrix_power(A, d)] + [np.linalg.matrix_power(A, d - 1 - i) for i in range(d)]
    )
    cov = np.zeros((size, size))
    cov[0:2, 0:2] = P
    for i in range(d):
        cov[2 + 2 * i : 4 + 2 * i, 2 + 2 * i : 4 + 2 * i] = Q
    result, Mh = [], np.eye(size)
    for _ in range(lags):
        result.append(H @ Mh @ cov @ H.T)
        Mh = M @ Mh
    return result


def sample_covariance_standard_error(autocovariances, n_samples):
    """Standard error of each entry of (1/N) sum_k e_k e_k' for a stationary zero-mean Gaussian
    sequence: var = (1/N) sum over all lags h of C_ii(h) C_jj(h) + C_ij(h) C_ji(h), and
    C(-h) = C(h)' gives the same term as h (Isserlis' theorem; N much longer than the
    correlation time)."""
    var = 0.0
    for h, Ch in enumerate(autocovariances):
        term = np.outer(np.diag(Ch), np.diag(Ch)) + Ch * Ch.T
        var = var + (term if h == 0 else 2.0 * term)
    return np.sqrt(var / n_samples)


@pytest.mark.parametrize(
    "noise_std, accel_std, latency_periods, prediction_periods, seed",
    [
        (1e-3, 2e-3, 0, 0, 0),  # table camera, 1 mm
        (1e-3, 2e-3, 0, 0, 1),
        (1e-2, 2e-4, 0, 0, 3),  # TOF camera, 1 cm
        (1e-3, 2e-3, 1, 1, 2),  # one period of latency, compensated
    ],
)
def test_kalman_error_matches_predicted_covariance(
    noise_std, accel_std, latency_periods, prediction_periods, seed
):
    """Double integrator driven by white acceleration a_k ~ N(0, accel_std^2) held over each
    period (exactly the filter's model), camera noise noise_std, 3 axes, 6000 periods.

    Timing: the filter's output logged at kT (just before the period-k events) is its estimate
    of the state at (k - 1)T (with a one-period camera latency, once predicted one period); the
    true state at (k - 1)T is logged alongside from a ZeroOrderHold. The error sequence is
    then stationary with covariance steady_state_predicted_covariance(.., d) and the
    autocovariance of error_autocovariances. The sample covariance over 3 x 5800 samples is
    compared entry by entry with 4 standard errors computed from that autocovariance: a chance
    failure rate of about 6e-5 per entry. A one-period misalignment would add v^2 T^2 ~ P_vv
    T^2 and a wrong gain would move P: both are many standard errors."""
    n_axes, periods, burn_in = 3, 6000, 200
    builder = DiagramBuilder()
    acceleration = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, n_axes, PERIOD))
    scale = builder.AddSystem(Gain(accel_std, n_axes))
    plant = builder.AddSystem(double_integrator(n_axes))
    builder.Connect(acceleration.get_output_port(), scale.get_input_port())
    builder.Connect(scale.get_output_port(), plant.get_input_port())
    camera = builder.AddSystem(
        CameraSensor(
            Camera(noise_std_m=noise_std, period_s=PERIOD, latency_s=latency_periods * PERIOD),
            n_axes,
        )
    )
    estimator = builder.AddSystem(
        VelocityEstimator(
            Camera(
                noise_std_m=noise_std,
                acceleration_std_m_s2=accel_std,
                period_s=PERIOD,
                prediction_periods=prediction_periods,
            ),
            n_axes,
        )
    )
    builder.Connect(plant.get_output_port(), camera.GetInputPort("state"))
    builder.Connect(
        camera.GetOutputPort("measured_position"), estimator.GetInputPort("measured_position")
    )
    truth = builder.AddSystem(ZeroOrderHold(PERIOD, 2 * n_axes))
    builder.Connect(plant.get_output_port(), truth.get_input_port())
    estimate_log = LogVectorOutput(estimator.GetOutputPort("estimated_state"), builder, PERIOD)
    truth_log = LogVectorOutput(truth.get_output_port(), builder, PERIOD)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(seed))
    simulator.get_mutable_context().SetAccuracy(1e-10)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    simulator.AdvanceTo(periods * PERIOD)
    root = simulator.get_context()
    error = (truth_log.FindLog(root).data() - estimate_log.FindLog(root).data())[:, burn_in:]
    # Per axis samples of the [p, v] error, pooled over the independent axes.
    samples = np.concatenate([error[[i, n_axes + i]].T for i in range(n_axes)])
    S = samples.T @ samples / len(samples)  # the model's error is zero-mean
    P = steady_state_predicted_covariance(
        noise_std, accel_std, PERIOD, prediction_periods=prediction_periods
    )
    autocov = error_autocovariances(noise_std, accel_std, prediction_periods, lags=3000)
    assert_allclose(autocov[0], P, rtol=1e-12)
    se = sample_covariance_standard_error(autocov, len(samples))
    print(
        f"latency {latency_periods}, prediction {prediction_periods}: "
        f"(sample - predicted)/se = {np.round((S - P) / se, 2).tolist()}, "
        f"sample/predicted = {np.round(S / P, 4).tolist()}"
    )
    assert np.all(np.abs(S - P) <= 4 * se)
