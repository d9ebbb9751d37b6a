"""Linear MPC with the corridor and the thrust limits as constraints (docs/mpc-cbf.md): its
configuration, model and weights in numpy; the program is systems/corridor_mpc.py.

Each axis is taken as a double integrator of the controller's mass m, sampled with the control
period T and a zero-order hold, in error coordinates: x = [e, e'] (m, m/s), x[k+1] = A x[k] +
B a[k], with a = f/m - y_r'' the commanded acceleration beyond the planned path's. Over a
horizon of N samples the program minimises

    sum_{k<N} (x[k]' Q x[k] + R a[k]^2 + c |f[k]|) + x[N]' P x[N] + rho sum_k s[k]

subject to the model, |e[k]| <= e_h(t_k) - margin + s[k] (k = 1..N, s >= 0: a soft corridor, so
that an infeasible sample never ends the run; its use is counted) and -F- <= f[k] <= F+ (the
actuator's limits, if it has any). P solves the discrete Riccati equation of (A, B, Q, R), so
with no constraint active the first move is the infinite-horizon LQR's: the test of the
program.
"""

import dataclasses as dc

import numpy as np

from ppc_drake.models.sensing import predicted_covariance, steady_state_predicted_covariance


@dc.dataclass
class Mpc:
    """The scenario's `mpc` group: horizon, weights (per unit mass, like the PID's gains), the
    mass the model assumes and the corridor's tightening."""

    horizon_steps: int = 30  # N: 3 s at the 0.1 s period, about one closed-loop time constant
    position_weight: float = 1.0  # Q[0, 0], 1/m^2
    velocity_weight: float = 0.0  # Q[1, 1], s^2/m^2
    effort_weight: float = 10.0  # R, s^4/m^2 (with Q these give the LQR example's K)
    # c: an L1 (fuel) term on the force, in 1/N; 0 leaves the program an LQR with constraints.
    fuel_weight: float = 0.0
    slack_weight: float = 1.0e6  # rho, 1/m: an exact penalty, far above the corridor's price
    # The mass the model assumes (kg); None: the PID's nominal mass (pid.nominal_mass_kg).
    mass_kg: float | None = None
    # The corridor is tightened by margin_sigmas x the standard deviation of the position the
    # controller does not know: its estimate's error and one period of unmodelled disturbance.
    margin_sigmas: float = 3.0


def corridor_margin_m(mpc, scenario, mass_kg):
    """The tightening of the corridor (m): margin_sigmas x sqrt(estimate variance + one period
    of the disturbance's position effect (sigma_d / m) T^2 / 2, squared)."""
    plant, T = scenario.plant(), scenario.control_period_s
    variance = (0.5 * plant.disturbance_std_n / mass_kg * T**2) ** 2
    camera = scenario.camera
    if camera is not None:
        P = steady_state_predicted_covariance(
            camera.noise_std_m,
            camera.acceleration_std_m_s2,
            camera.period_s,
            prediction_periods=camera.prediction_periods,
        )
        variance += P[0, 0]
    return mpc.margin_sigmas * float(np.sqrt(variance))


@dc.dataclass(frozen=True)
class MpcMove:
    """One sample's solution: the force to hold (n, N), whether it was solved, whether that took
    the QP solver (else the LQR's plan, or the plan under the thrust limits alone, was feasible,
    so optimal), per axis whether the corridor's slack was used, the solve's wall time (s), and
    which axes the solver decided and the limited plans' active bounds."""

    force_n: np.ndarray
    solved: bool
    slack_used: np.ndarray
    solve_time_s: float
    qp: bool = True
    qp_axes: np.ndarray | None = None  # (n,) bool: the axes the QP solver decided
    active: np.ndarray | None = None  # (n, 2, N) bool: CorridorMpc.move's, for the next sample


def sampled_double_integrator(period_s):
    """(A, B) of x = [p, v] driven by an acceleration held over the period."""
    T = period_s
    return np.array([[1.0, T], [0.0, 1.0]]), np.array([[0.5 * T**2], [T]])


def riccati(A, B, Q, R):
    """P of the control Riccati equation P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA.

    It is the filter's equation (models/sensing.predicted_covariance) for the dual pair
    (A', B'), so the same recursion solves it.
    """
    return predicted_covariance(A.T, B.T, Q, R)


def terminal_weight(mpc, period_s):
    """(P, K): the Riccati solution of the sampled double integrator with the MPC's weights and
    the LQR gain K = (R + B'PB)^-1 B'PA (1 x 2: 1/s^2, 1/s) its first move equals unconstrained."""
    A, B = sampled_double_integrator(period_s)
    Q = np.diag([mpc.position_weight, mpc.velocity_weight])
    R = np.array([[mpc.effort_weight]])
    P = riccati(A, B, Q, R)
    K = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
    return P, K


def lqr_plan(K, period_s, x0, horizon_steps):
    """The LQR's plan from x0 (n, 2): (positions e[1..N], accelerations a[0..N-1]), each (N, n).

    Without a constraint active it is the program's optimum (the terminal weight makes the
    finite horizon the infinite one's); when it keeps every constraint it is therefore the
    program's solution too (convex: the unconstrained optimum, feasible, is the constrained one).
    """
    A, B = sampled_double_integrator(period_s)
    closed = A - B @ K
    x, positions, accelerations = np.asarray(x0, dtype=float).T, [], []
    for _ in range(horizon_steps):
        accelerations.append(-(K @ x)[0])
        x = closed @ x
        positions.append(x[0])
    return np.array(positions), np.array(accelerations)


@dc.dataclass(frozen=True)
class CondensedHorizon:
    """The horizon with the states eliminated: [e[k], e'[k]] (k = 1..N, stacked) = free x0 +
    response a (a = a[0..N-1], m/s^2), and the cost a' hessian a / 2 + (gradient x0)' a + const
    of the program without its corridor rows (models/mpc.py's objective, fuel term excluded)."""

    free: np.ndarray  # (2N, 2)
    response: np.ndarray  # (2N, N)
    hessian: np.ndarray  # (N, N)
    gradient: np.ndarray  # (N, 2)


def condensed_horizon(mpc, period_s):
    """The CondensedHorizon of the sampled double integrator with the MPC's weights."""
    N = mpc.horizon_steps
    A, B = sampled_double_integrator(period_s)
    P, _ = terminal_weight(mpc, period_s)
    powers = [np.linalg.matrix_power(A, k) for k in range(N + 1)]
    free = np.vstack(powers[1:])
    response = np.zeros((2 * N, N))
    for k in range(1, N + 1):
        for j in range(k):
            response[2 * k - 2 : 2 * k, j] = (powers[k - 1 - j] @ B)[:, 0]
    W = np.kron(np.eye(N), np.diag([mpc.position_weight, mpc.velocity_weight]))
    W[-2:, -2:] = P
    hessian = 2.0 * (response.T @ W @ response + mpc.effort_weight * np.eye(N))
    return CondensedHorizon(free, response, hessian, 2.0 * response.T @ W @ free)


def box_qp(hessian, linear, low, high, upper, lower, *, max_iterations=8):
    """argmin a' hessian a / 2 + linear' a over low <= a <= high, by primal-dual active sets
    (Hintermueller, Ito and Kunisch 2002), from the guess `upper`, `lower` (bool, which bounds
    hold with equality); (a, upper, lower), or None if no active set passed the KKT check within
    max_iterations.

    What it returns is the optimum whatever the iteration's path: it is accepted only when the
    KKT conditions of the convex program hold (a within its bounds, the multipliers of the
    bounds that hold of the right sign), to 1e-10 of each variable's range and of the
    gradient's scale. Bounds that are not finite, or a range that is empty, get None.
    """
    width = high - low
    if not (np.all(np.isfinite(width)) and np.all(width >= 0.0)):
        return None
    span = float(np.max(width))
    scale = float(np.max(np.abs(linear))) + float(np.max(np.abs(hessian))) * span
    tol_a, tol_m = 1e-10 * width, 1e-10 * scale
    # The active-set update's weight between the multipliers and the bounds' violations (any
    # positive one is the method's): the multipliers' scale per unit of a.
    weight = scale / span if span > 0.0 else 1.0
    for _ in range(max_iterations):
        free = ~(upper | lower)
        a = np.where(upper, high, low)
        if free.any():
            rhs = -(linear[free] + hessian[np.ix_(free, ~free)] @ a[~free])
            a[free] = np.linalg.solve(hessian[np.ix_(free, free)], rhs)
        multiplier = -(hessian @ a + linear)  # of a <= high where > 0, of a >= low where < 0
        multiplier[free] = 0.0
        if (
            np.all(a[free] <= high[free] + tol_a[free])
            and np.all(a[free] >= low[free] - tol_a[free])
            and np.all(multiplier[upper] >= -tol_m)
            and np.all(multiplier[lower] <= tol_m)
        ):
            return np.clip(a, low, high), upper, lower
        to_upper = multiplier + (a - high) * weight > 0.0
        to_lower = multiplier + (a - low) * weight < 0.0
        upper, lower = to_upper, to_lower & ~to_upper
    return None
