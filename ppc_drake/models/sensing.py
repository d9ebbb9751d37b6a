"""The camera's timing and the Kalman estimator's model, in numpy (docs/model.md §7)."""

import math

import numpy as np

# A latency within this fraction of a whole number of periods counts as that number.
_PERIOD_ROUNDING = 1e-9


def latency_split(latency_s, period_s):
    """(whole periods m, remainder r in s) with latency = m period + r, 0 <= r < period."""
    m = math.floor(latency_s / period_s + _PERIOD_ROUNDING)
    r = latency_s - m * period_s
    return m, (0.0 if r < _PERIOD_ROUNDING * period_s else r)


def double_integrator_model(acceleration_std_m_s2, period_s):
    """Per axis (A, C, Q): x = [p, v], x+ = A x + G a, y = C x, Q = E[G a a' G'] (2x2, 1x2, 2x2).

    Discrete white-noise acceleration: a is constant over each period, N(0, q) with
    q = acceleration_std_m_s2^2, G = [T^2/2, T] (Bar-Shalom, Li, Kirubarajan, "Estimation with
    Applications to Tracking and Navigation", 2001, sec. 6.3.3).
    """
    T = period_s
    A = np.array([[1.0, T], [0.0, 1.0]])
    G = np.array([[T**2 / 2.0], [T]])
    return A, np.array([[1.0, 0.0]]), acceleration_std_m_s2**2 * (G @ G.T)


def biased_double_integrator_model(acceleration_std_m_s2, walk_m_s2_per_sqrt_s, period_s):
    """Per axis (A, C, Q, B): x = [p, v, b] with b an unknown acceleration (the bias), x+ = A x +
    B u + noise, y = C x (3x3, 1x3, 3x3, 3x1; u a known acceleration held over the period).

    p and v as in double_integrator_model, driven by u + b + a; b is a random walk whose change
    over one period is N(0, walk^2 T) (its std over one second: walk_m_s2_per_sqrt_s).
    """
    T = period_s
    A = np.array([[1.0, T, T**2 / 2.0], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
    G = np.array([[T**2 / 2.0], [T], [0.0]])
    Q = acceleration_std_m_s2**2 * (G @ G.T)
    Q[2, 2] = walk_m_s2_per_sqrt_s**2 * T
    return A, np.array([[1.0, 0.0, 0.0]]), Q, G


def predicted_covariance(A, C, Q, r, *, tolerance=1e-14, max_iterations=100000):
    """The steady-state one-step-prediction covariance P of a Kalman filter for x+ = A x + w
    (E[w w'] = Q), y = C x + noise (variance r, scalar): the discrete Riccati recursion
    P <- A P A' - A P C' (C P C' + r)^-1 C P A' + Q iterated from P = Q to a relative change
    below tolerance."""
    P = Q.copy()
    for _ in range(max_iterations):
        S = C @ P @ C.T + r
        P_next = A @ P @ A.T - (A @ P @ C.T) @ np.linalg.solve(S, C @ P @ A.T) + Q
        P_next = (P_next + P_next.T) / 2.0
        done = np.max(np.abs(P_next - P)) <= tolerance * np.max(np.abs(P_next))
        P = P_next
        if done:
            return P
    raise RuntimeError("predicted_covariance: Riccati recursion did not converge")


def steady_state_predicted_covariance(
    noise_std_m, acceleration_std_m_s2, period_s, *, prediction_periods=0
):
    """Per axis, the steady-state covariance of x - x_hat (2x2: m^2, m^2/s, m^2/s^2).

    x_hat is the one-step prediction from the measurements before the sample (what the filter's
    output holds), then propagated prediction_periods more (predicted_covariance, r =
    noise_std_m^2).
    """
    A, C, Q = double_integrator_model(acceleration_std_m_s2, period_s)
    P = predicted_covariance(A, C, Q, noise_std_m**2)
    for _ in range(prediction_periods):
        P = A @ P @ A.T + Q
    return P


def predictor_gain(A, C, Q, r):
    """The steady predictor-form Kalman gain L = A P C' (C P C' + r)^-1 of x+ = A x + w,
    y = C x + noise (predicted_covariance's P; shape (len(A), 1))."""
    P = predicted_covariance(A, C, Q, r)
    return A @ P @ C.T / (C @ P @ C.T + r)


def steady_state_gain(noise_std_m, acceleration_std_m_s2, period_s):
    """Per axis, the predictor-form gain L = A P C' (C P C' + r)^-1 (2x1: 1, 1/s)."""
    A, C, Q = double_integrator_model(acceleration_std_m_s2, period_s)
    return predictor_gain(A, C, Q, noise_std_m**2)


def random_walk_gain(walk_m_s2_per_sqrt_s, acceleration_std_m_s2, period_s):
    """The steady Kalman gain K (dimensionless) of a bias b measured once per period as
    y = b + a: b+ = b + N(0, walk^2 T), a ~ N(0, acceleration_std^2); b_hat+ = b_hat +
    K (y - b_hat), with P = (q + sqrt(q^2 + 4 q r)) / 2 the scalar Riccati root, K = P/(P + r)."""
    q, r = walk_m_s2_per_sqrt_s**2 * period_s, acceleration_std_m_s2**2
    if r == 0.0:
        return 1.0
    P = (q + np.sqrt(q**2 + 4.0 * q * r)) / 2.0
    return float(P / (P + r))
