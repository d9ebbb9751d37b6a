"""The MPC's numpy model: its Riccati solution against Drake's, the tightening rule, the
condensed horizon against the model stepped by hand and the box QP against enumeration; the MPC
the closed loop builds: its mass and its margin against the docs' rules, computed anew."""

import itertools

import numpy as np
import pytest
from pydrake.math import DiscreteAlgebraicRiccatiEquation
from pydrake.solvers import ClarabelSolver, MathematicalProgram

from ppc_drake.models.mpc import (
    Mpc,
    box_qp,
    condensed_horizon,
    corridor_margin_m,
    riccati,
    sampled_double_integrator,
    terminal_weight,
)
from ppc_drake.models.sensing import steady_state_predicted_covariance
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.closed_loop import build_closed_loop, mpc_program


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


def test_with_a_camera_the_margin_adds_its_estimates_steady_error():
    scenario = load_scenario("orbit-pwm")  # a 1 cm camera
    c = scenario.camera
    P = steady_state_predicted_covariance(
        c.noise_std_m, c.acceleration_std_m_s2, c.period_s, prediction_periods=c.prediction_periods
    )
    sigma_w = 0.5 * scenario.orbit.disturbance_std_n / 300.0 * scenario.control_period_s**2
    margin = corridor_margin_m(Mpc(), scenario, 300.0)
    assert margin == pytest.approx(3.0 * np.sqrt(sigma_w**2 + P[0, 0]), rel=1e-12)
    # Narrower than the camera's raw noise: the filter averages frames.
    assert margin < 3.0 * c.noise_std_m


# The MPC the closed loop builds, against the docs (docs/mpc-cbf.md, "The model both use" and
# "The tightening rule"): it assumes pid.nominal_mass_kg unless mpc.mass_kg names another, and
# tightens the corridor by margin_sigmas x sqrt(sigma_est^2 + sigma_w^2), sigma_w = (sigma_d/m)
# T^2/2, sigma_est^2 the position variance of the camera filter's steady-state estimate error.
# The nominal mass is set to 250 kg, so that it is neither the plant's 300 kg nor the default.
NOMINAL = ("pid.nominal_mass_kg=250",)


@pytest.fixture(scope="module")
def orbit_pwm_loop():
    scenario = load_scenario("orbit-pwm", assignments=NOMINAL)
    assert scenario.orbit.mass_kg == 300.0 and scenario.mpc.mass_kg is None
    return scenario, build_closed_loop(scenario, "mpc")


def _estimate_error_covariance(camera):
    """The steady covariance of the camera filter's output error, from Drake's Riccati solver:
    per axis x+ = A x + G w, y = C x + v (w ~ N(0, acceleration_std^2) held over the period,
    v ~ N(0, noise_std^2)), the predictor's covariance P = A P A' - A P C' (C P C' + V)^-1
    C P A' + W (the dual of the control equation: DARE(A', C', W, V)), then propagated
    prediction_periods ahead: A^d P A^d' + sum_{j<d} A^j W A^j'. Returns it and the gain."""
    Tc = camera.period_s
    A = np.array([[1.0, Tc], [0.0, 1.0]])
    G = np.array([[Tc**2 / 2.0], [Tc]])
    C = np.array([[1.0, 0.0]])
    W = camera.acceleration_std_m_s2**2 * (G @ G.T)
    V = np.array([[camera.noise_std_m**2]])
    P = DiscreteAlgebraicRiccatiEquation(A.T, C.T, W, V)
    gain = A @ P @ C.T / (C @ P @ C.T + V)
    ahead = P
    for _ in range(camera.prediction_periods):
        ahead = A @ ahead @ A.T + W
    return ahead, gain, A, C


def _expected_margin(scenario, mass):
    T = scenario.control_period_s
    sigma_w = 0.5 * scenario.plant().disturbance_std_n / mass * T**2
    variance = sigma_w**2
    if scenario.camera is not None:
        variance += _estimate_error_covariance(scenario.camera)[0][0, 0]
    return scenario.mpc.margin_sigmas * np.sqrt(variance)


def _tightening(program, scenario, t, e, e_dot):
    """The margin the program's corridor rows hold: one sample solved by the QP on every axis,
    then e_h(t_k) (closed form) minus the rows' upper bounds, per axis (n, N)."""
    N = scenario.mpc.horizon_steps
    T, b = scenario.control_period_s, scenario.bound
    move = program.move(t, e, e_dot, np.zeros((N, len(e))))
    assert move.solved and move.qp
    e_h = b.a * np.exp(-(t + T * np.arange(1, N + 1)) / b.T) + b.b
    return np.array([e_h - axis._corridor.evaluator().upper_bound()[:N] for axis in program._axes])


def test_the_closed_loops_camera_filter_is_the_model_of_the_margin(orbit_pwm_loop):
    """The margin's covariance is that of the filter the loop flies: its state matrix
    A - L C, per axis stacked over the three axes, with L the gain of _estimate_error_covariance."""
    scenario, loop = orbit_pwm_loop
    _, gain, A, C = _estimate_error_covariance(scenario.camera)
    kalman = loop.systems["estimator"].GetSubsystemByName("kalman_filter")
    np.testing.assert_allclose(kalman.A(), np.kron(A - gain @ C, np.eye(3)), rtol=1e-9, atol=1e-12)


def test_the_closed_loops_mpc_assumes_the_pids_nominal_mass(orbit_pwm_loop):
    """From zero error the LQR plan is a = 0, so the move is f = m y_r'' (inside the 10 mN and
    the corridor: the plan's move, m exactly)."""
    scenario, loop = orbit_pwm_loop
    program = loop.systems["controller"]._program
    path_ddot = np.tile([1e-5, -2e-5, 3e-5], (scenario.mpc.horizon_steps, 1))
    move = program.move(100.0, np.zeros(3), np.zeros(3), path_ddot)
    assert move.solved
    np.testing.assert_allclose(move.force_n, 250.0 * path_ddot[0], rtol=1e-15)


def test_the_closed_loops_mpc_tightens_the_corridor_by_the_documented_rule(orbit_pwm_loop):
    """1 mm inside e_h(0) = 1.1 m at t = 0, so inside the tightened corridor neither the LQR
    plan (it asks for more than 10 mN) nor the plan under the thrust limits (the error leaves
    the tightened corridor in a sample): every axis is solved, and its corridor rows are e_h -
    margin with the rule's margin (the camera's 1 cm noise makes it 2.7 mm; the disturbance's
    share is 2e-9 m)."""
    scenario, loop = orbit_pwm_loop
    program = loop.systems["controller"]._program
    margin = _tightening(program, scenario, 0.0, np.full(3, 1.099), np.zeros(3))
    expected = _expected_margin(scenario, 250.0)
    assert 2e-3 < expected < 3e-3
    np.testing.assert_allclose(margin, expected, rtol=1e-9)


def test_a_configured_mpc_mass_replaces_the_nominal_one():
    scenario = load_scenario("orbit-pwm", assignments=NOMINAL + ("mpc.mass_kg=220",))
    program = mpc_program(scenario, 3)
    path_ddot = np.tile([1e-5, -2e-5, 3e-5], (scenario.mpc.horizon_steps, 1))
    move = program.move(100.0, np.zeros(3), np.zeros(3), path_ddot)
    np.testing.assert_allclose(move.force_n, 220.0 * path_ddot[0], rtol=1e-15)


def test_without_a_camera_the_closed_loops_margin_is_the_disturbance_over_the_mpcs_mass():
    """paper-orbit: the margin is 3 sigma_w alone, which scales with 1/m: the MPC's 250 kg, not
    the plant's 300 kg. Leaving the corridor at 0.1 m/s 1 cm inside it makes the plan break it."""
    scenario = load_scenario("paper-orbit", assignments=NOMINAL)
    assert scenario.camera is None and scenario.orbit.mass_kg == 300.0
    t = 1000.0
    e_h = scenario.bound.a * np.exp(-t / scenario.bound.T) + scenario.bound.b
    program = mpc_program(scenario, 3)
    margin = _tightening(program, scenario, t, np.full(3, e_h - 0.01), np.full(3, 0.1))
    expected = 3.0 * 0.5 * scenario.orbit.disturbance_std_n / 250.0 * scenario.control_period_s**2
    np.testing.assert_allclose(_expected_margin(scenario, 250.0), expected, rtol=1e-15)
    np.testing.assert_allclose(margin, expected, rtol=1e-9)


def _enumerated_box_qp(M, q, low, high):
    """The box QP's optimum by enumeration: every assignment of each variable to its lower
    bound, its upper bound or free, the free ones solved from their stationarity, kept if
    within the bounds; the least objective among those. The optimum lies on one such face."""
    best, best_cost = None, np.inf
    for choice in itertools.product((0, 1, 2), repeat=len(q)):
        choice = np.array(choice)
        a = np.where(choice == 1, low, high)
        free = choice == 0
        if free.any():
            rhs = -(q[free] + M[np.ix_(free, ~free)] @ a[~free])
            a[free] = np.linalg.solve(M[np.ix_(free, free)], rhs)
        if np.all(a >= low - 1e-12) and np.all(a <= high + 1e-12):
            cost = 0.5 * a @ M @ a + q @ a
            if cost < best_cost:
                best, best_cost = a, cost
    return best


@pytest.mark.parametrize("seed", range(40))
def test_the_box_qp_is_the_enumerated_optimum(seed):
    """Random convex programs of 5 variables, some bounds binding, some not, from a wrong guess:
    box_qp's answer is the enumerated optimum (to the linear solves' round-off)."""
    rng = np.random.default_rng(seed)
    L = rng.normal(size=(5, 5))
    M = L @ L.T + 0.1 * np.eye(5)
    q = rng.normal(scale=3.0, size=5)
    low = -rng.uniform(0.1, 1.0, 5)
    high = rng.uniform(0.1, 1.0, 5)
    guess = rng.random(5) < 0.5
    plan = box_qp(M, q, low, high, guess, np.zeros(5, bool), max_iterations=50)
    assert plan is not None
    a, upper, lower = plan
    expected = _enumerated_box_qp(M, q, low, high)
    np.testing.assert_allclose(a, expected, atol=1e-9)
    np.testing.assert_array_equal(upper, np.isclose(expected, high, rtol=0, atol=1e-12))
    np.testing.assert_array_equal(lower, np.isclose(expected, low, rtol=0, atol=1e-12))


def test_the_box_qp_at_the_orbit_pwm_mpcs_size_is_the_kkt_point_and_clarabels_optimum():
    """The program the orbit-pwm MPC solves (30 accelerations, 0.01 N on 300 kg, its weights),
    from states near the corridor's centre where some bounds bind and some do not: box_qp with
    its production iteration limit, from the empty guess, returns a point that this test's own
    KKT check accepts, that Clarabel (on the program scaled to unit size: its 1e-8 tolerances
    then leave about sqrt(1e-8) in the variables) finds too, and that the receding horizon's
    warm start (its own active set) reproduces in one iteration."""
    scenario = load_scenario("orbit-pwm")
    h = condensed_horizon(scenario.mpc, scenario.control_period_s)
    n = scenario.mpc.horizon_steps
    mass = scenario.mpc.mass_kg or scenario.pid.nominal_mass_kg  # as mpc_program
    thrust = scenario.force_limits_n()[0]  # N, along -x and +x
    authority = float(np.max(thrust)) / mass  # m/s^2
    rng = np.random.default_rng(7)
    none, mixed = np.zeros(n, bool), 0
    for _ in range(120):
        x0 = np.array([rng.uniform(-0.02, 0.02), rng.uniform(-3e-4, 3e-4)])
        path_ddot = rng.uniform(-3e-6, 3e-6)
        low = np.full(n, -thrust[0] / mass - path_ddot)
        high = np.full(n, thrust[1] / mass - path_ddot)
        q = h.gradient @ x0
        plan = box_qp(h.hessian, q, low, high, none, none)
        assert plan is not None
        a, upper, lower = plan
        assert np.all(a >= low) and np.all(a <= high)
        gradient = h.hessian @ a + q
        scale = np.max(np.abs(q)) + np.max(np.abs(h.hessian)) * 2 * authority
        free = ~(upper | lower)
        assert np.all(np.abs(gradient[free]) <= 1e-9 * scale)
        assert np.all(gradient[upper] <= 1e-9 * scale) and np.all(gradient[lower] >= -1e-9 * scale)
        np.testing.assert_array_equal(a[upper], high[upper])
        np.testing.assert_array_equal(a[lower], low[lower])
        mixed += 0 < np.count_nonzero(~free) < n

        cost_scale = authority**2 * np.max(h.hessian)
        prog = MathematicalProgram()
        b = prog.NewContinuousVariables(n)  # a / authority
        prog.AddQuadraticCost(
            authority**2 * h.hessian / cost_scale, authority * q / cost_scale, b, is_convex=True
        )
        prog.AddBoundingBoxConstraint(low / authority, high / authority, b)
        result = ClarabelSolver().Solve(prog)
        assert result.is_success()
        reference = authority * result.GetSolution(b)
        np.testing.assert_allclose(a, reference, rtol=0, atol=1e-4 * 2 * authority)
        cost = lambda v: 0.5 * v @ h.hessian @ v + q @ v  # noqa: E731
        assert cost(a) <= cost(reference) + 1e-12 * abs(cost(reference))

        again = box_qp(h.hessian, q, low, high, upper, lower, max_iterations=1)
        assert again is not None
        np.testing.assert_allclose(again[0], a, rtol=0, atol=1e-15 * authority)
    assert mixed >= 10  # the draws reach the regime where the active set is not all or nothing


def test_the_box_qp_returns_nothing_it_has_not_verified():
    """With one iteration from the empty guess, a program whose optimum holds a bound gets None
    (the unconstrained minimiser fails the check), never that minimiser."""
    M, q = np.eye(2), np.array([-5.0, 0.0])  # unconstrained optimum (5, 0), bound a0 <= 1
    low, high = np.full(2, -1.0), np.full(2, 1.0)
    none = np.zeros(2, bool)
    assert box_qp(M, q, low, high, none, none, max_iterations=1) is None
    a, upper, lower = box_qp(M, q, low, high, none, none)
    np.testing.assert_allclose(a, [1.0, 0.0], atol=1e-15)
    assert upper.tolist() == [True, False] and not lower.any()


def test_the_condensed_horizon_is_the_programs_model_and_cost():
    """The condensed horizon's states are the double integrator stepped by hand, and its
    objective is the program's x'Wx + R a'a (terminal weight P on x[N]) up to its constant."""
    mpc = Mpc(horizon_steps=6, velocity_weight=0.3, effort_weight=2.0)
    h = condensed_horizon(mpc, 0.1)
    A, B = sampled_double_integrator(0.1)
    P, _ = terminal_weight(mpc, 0.1)
    rng = np.random.default_rng(0)
    x0, a = rng.normal(size=2), rng.normal(size=6)
    x, states, cost = x0, [], mpc.effort_weight * a @ a
    Q = np.diag([mpc.position_weight, mpc.velocity_weight])
    for k in range(6):
        x = A @ x + B[:, 0] * a[k]
        states.append(x)
        cost += x @ (P if k == 5 else Q) @ x
    np.testing.assert_allclose(h.free @ x0 + h.response @ a, np.concatenate(states), rtol=1e-13)
    W = np.kron(np.eye(6), Q)
    W[-2:, -2:] = P
    constant = (h.free @ x0) @ W @ (h.free @ x0)
    condensed = 0.5 * a @ h.hessian @ a + (h.gradient @ x0) @ a + constant
    np.testing.assert_allclose(condensed, cost, rtol=1e-12)


def test_the_box_qp_refuses_bounds_it_cannot_check():
    """An infinite bound would make the check's tolerances infinite, an empty range has no
    optimum: both get None. Equal bounds fix the variable, without a division by zero."""
    M, q = np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-6.0, 0.0])
    none = np.zeros(2, bool)
    assert box_qp(M, q, np.array([-1.0, -np.inf]), np.array([1.0, np.inf]), none, none) is None
    assert box_qp(M, q, np.array([-1.0, 0.5]), np.array([1.0, 0.4]), none, none) is None
    with np.errstate(all="raise"):
        a, upper, lower = box_qp(M, q, np.full(2, 0.3), np.full(2, 0.3), none, none)
    np.testing.assert_array_equal(a, [0.3, 0.3])
