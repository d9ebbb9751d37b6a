"""The corridor MPC against independent truths: Drake's LQR when no constraint is active, the
actuator's limit when one is (the optimum there checked by its KKT conditions in closed form),
an independently built Drake program with the fuel term, the slack when the corridor cannot
hold, a status on failure.

Tolerances follow from the solver's: CorridorMpc keeps Clarabel's default settings (it passes no
option: "Clarabel (interior point) solves it to 1e-8"), tol_gap_abs = tol_gap_rel = tol_feas =
1e-8, so a move the solver calls solved has an objective within SOLVER_TOL max(1, |J*|) of the
optimum J* (the duality gap; its primal and dual residuals are below 1e-8 too, which moves these
bounds only to higher order). _first_move_tolerance and _at_limit_tolerance turn that gap into
a bound on the first force.
"""

import numpy as np
import pytest
from pydrake.math import DiscreteAlgebraicRiccatiEquation
from pydrake.solvers import ClarabelSolver, MathematicalProgram
from pydrake.systems.controllers import DiscreteTimeLinearQuadraticRegulator

from ppc_drake.models.mpc import Mpc
from ppc_drake.models.prescribed_performance import prescribed_bound
from ppc_drake.scenario.schema import Bound
from ppc_drake.systems import corridor_mpc
from ppc_drake.systems.corridor_mpc import CorridorMpc

T, MASS = 0.1, 300.0
WIDE = Bound(a=0.0, T=100.0, b=10.0)  # a corridor no move of these tests comes near
SOLVER_TOL = 1e-8  # Clarabel's default gap and feasibility tolerances (module docstring)


def _program(mpc=Mpc(), *, limits=None, bound=WIDE, n=3, margin=0.0, shortcut=False, mass=MASS):
    """The program; by default it always solves the QP (the LQR plan's shortcut is tested on
    its own)."""
    return CorridorMpc(
        mpc,
        n_axes=n,
        period_s=T,
        mass_kg=mass,
        force_limits_n=limits,
        bound=bound,
        margin_m=margin,
        shortcut=shortcut,
    )


def _double_integrator():
    return np.array([[1.0, T], [0.0, 1.0]]), np.array([[0.5 * T**2], [T]])


def _lqr_gain(mpc):
    A, B = _double_integrator()
    Q = np.diag([mpc.position_weight, mpc.velocity_weight])
    K, _ = DiscreteTimeLinearQuadraticRegulator(A, B, Q, np.array([[mpc.effort_weight]]))
    return K[0]


def _state_weights(mpc):
    """The weight of x[1..N] (2N, 2N): Q on each, Drake's Riccati solution P on x[N]."""
    A, B = _double_integrator()
    Q = np.diag([mpc.position_weight, mpc.velocity_weight])
    P = DiscreteAlgebraicRiccatiEquation(A, B, Q, np.array([[mpc.effort_weight]]))
    W = np.kron(np.eye(mpc.horizon_steps), Q)
    W[-2:, -2:] = P
    return W, Q, P


def _responses(N):
    """G (2N, N): how [e[k], e'[k]] (k = 1..N, stacked) follow from the plan a[0..N-1] under the
    zero-order hold: e[k] = e[0] + k T e'[0] + sum_{j<k} (k - j - 1/2) T^2 a[j] and e'[k] = e'[0]
    + T sum_{j<k} a[j]. The free response (a = 0) is _free_response."""
    k, j = np.arange(1, N + 1)[:, None], np.arange(N)[None, :]
    G = np.empty((2 * N, N))
    G[0::2] = np.where(j < k, (k - j - 0.5) * T**2, 0.0)
    G[1::2] = np.where(j < k, T, 0.0)
    return G


def _free_response(x0, N):
    k = np.arange(1, N + 1)
    free = np.empty(2 * N)
    free[0::2], free[1::2] = x0[0] + k * T * x0[1], x0[1]
    return free


def _gap(cost):
    """How far above the optimum J* a solved move's objective may be (module docstring)."""
    return SOLVER_TOL * max(1.0, abs(cost))


def _first_move_tolerance(mpc, mass, costs):
    """The largest |f[0] - f*[0]| (N) for moves solved (each by its own program) to the gaps of
    the optimal objectives `costs`, against the exact optimum f*.

    The objective's part in the plan a that is quadratic is a'Ha + linear, H = R I + G'WG
    (_responses, _state_weights); the rest (the corridor's slack, the fuel term) is convex. So
    for every feasible a, J(a) - J* >= (a - a*)'H(a - a*) >= (a[0] - a*[0])^2 / (H^-1)[0, 0]
    (optimality of a*, then Cauchy-Schwarz), and J(a) - J* <= gap gives |f[0] - f*[0]| <=
    m sqrt(gap (H^-1)[0, 0]); two solves compared add their bounds.
    """
    N = mpc.horizon_steps
    G = _responses(N)
    W, _, _ = _state_weights(mpc)
    H = mpc.effort_weight * np.eye(N) + G.T @ W @ G
    h00 = np.linalg.inv(H)[0, 0]
    return sum(mass * np.sqrt(_gap(cost) * h00) for cost in costs)


def _saturated_plan(mpc, mass, x0, path_ddot, half, low):
    """The plan that holds every force at -F- = -low (a[k] = -low/m - y_r''[k]): its objective J
    (the slack at its least, s = max(0, |e| - half), priced at rho) and dJ/da there.

    If every component of dJ/da is positive and no predicted |e| sits on its corridor face, the
    plan is the program's optimum (KKT: the lower bounds' multipliers are dJ/da, all positive;
    the slack rows' price is in dJ/da).
    """
    N = mpc.horizon_steps
    G = _responses(N)
    W, _, _ = _state_weights(mpc)
    a = -low / mass - path_ddot
    x = _free_response(x0, N) + G @ a
    e = x[0::2]
    over = np.abs(e) - half
    cost = x @ W @ x + mpc.effort_weight * a @ a + mpc.slack_weight * np.maximum(over, 0.0).sum()
    grad = 2.0 * G.T @ (W @ x) + 2.0 * mpc.effort_weight * a
    grad += mpc.slack_weight * G[0::2].T @ (np.sign(e) * (over > 0.0))
    return cost, grad, np.min(np.abs(over))


def _at_limit_tolerance(mass, cost, grad):
    """How far inside its limit a solved first force can stay when the optimum holds it at the
    limit: Clarabel's gap is sum_i s_i z_i over its inequality rows (to first order in its
    residuals), each term >= 0; the row a[0] >= -F-/m - y_r''[0] has slack a[0] + F-/m +
    y_r''[0] and multiplier z0 = dJ/da[0] (_saturated_plan), so f[0] + F- <= m gap / z0."""
    return mass * _gap(cost) / grad[0]


def _corridor_half_widths(t, bound, N):
    """The corridor at t_1..t_N, in closed form: a exp(-t_k/T) + b."""
    times = t + T * np.arange(1, N + 1)
    return bound.a * np.exp(-times / bound.T) + bound.b


def _independent_program(mpc, mass, x0, path_ddot, half, limits):
    """The docs' program for one axis (docs/mpc-cbf.md) built anew: the force f[0..N-1] as the
    variables (a = f/m - y_r''), the states x[0..N] with x[0] fixed, the thrust limits on f
    itself and the fuel term by Drake's AddL1NormCostInEpigraphForm on f. Clarabel solves it.
    Returns (f, the optimal cost, the solver's status)."""
    N = mpc.horizon_steps
    A, B = _double_integrator()
    _, Q, P = _state_weights(mpc)
    prog = MathematicalProgram()
    f = prog.NewContinuousVariables(N, "f")
    x = prog.NewContinuousVariables(N + 1, 2, "x")
    s = prog.NewContinuousVariables(N, "s")
    prog.AddBoundingBoxConstraint(x0, x0, x[0])
    for k in range(N):
        a = f[k] / mass - path_ddot[k]
        for i in range(2):
            step = A[i, 0] * x[k, 0] + A[i, 1] * x[k, 1] + B[i, 0] * a
            prog.AddLinearEqualityConstraint(x[k + 1, i] - step, 0.0)
        prog.AddQuadraticCost(mpc.effort_weight * a * a, is_convex=True)
        weight = P if k == N - 1 else Q
        p, v = x[k + 1]
        quadratic = weight[0, 0] * p * p + 2.0 * weight[0, 1] * p * v + weight[1, 1] * v * v
        prog.AddQuadraticCost(quadratic, is_convex=True)
        prog.AddLinearConstraint(x[k + 1, 0] - s[k] <= half[k])
        prog.AddLinearConstraint(x[k + 1, 0] + s[k] >= -half[k])
    prog.AddBoundingBoxConstraint(0.0, np.inf, s)
    prog.AddLinearCost(mpc.slack_weight * np.ones(N), 0.0, s)
    if mpc.fuel_weight > 0.0:
        prog.AddL1NormCostInEpigraphForm(mpc.fuel_weight * np.eye(N), np.zeros(N), f)
    if limits is not None:
        prog.AddBoundingBoxConstraint(-limits[0], limits[1], f)
    result = ClarabelSolver().Solve(prog)
    assert result.is_success()
    return result.GetSolution(f), result.get_optimal_cost(), result.get_solver_details().status


def test_with_no_constraint_active_the_first_move_is_the_lqr_move():
    mpc = Mpc(velocity_weight=0.5)
    e, e_dot = np.array([0.01, -0.02, 0.005]), np.array([0.001, 0.0, -0.002])
    path_ddot = np.tile([1e-4, -2e-4, 0.0], (mpc.horizon_steps, 1))
    move = _program(mpc).move(500.0, e, e_dot, path_ddot)
    K = _lqr_gain(mpc)
    expected = MASS * (path_ddot[0] - (K[0] * e + K[1] * e_dot))
    assert move.solved and move.qp and not move.slack_used.any()
    np.testing.assert_allclose(move.force_n, expected, rtol=1e-9, atol=1e-12)
    # The shortcut takes the LQR's plan when it keeps every constraint: the same move.
    planned = _program(mpc, shortcut=True).move(500.0, e, e_dot, path_ddot)
    assert planned.solved and not planned.qp
    np.testing.assert_allclose(planned.force_n, expected, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("horizon", [1, 7, 40])
def test_with_the_riccati_terminal_weight_the_first_move_does_not_depend_on_the_horizon(horizon):
    """P is the infinite-horizon cost-to-go, so with no constraint active every horizon's QP
    gives the LQR's first move (Drake's DiscreteTimeLinearQuadraticRegulator), as N = 30 does."""
    mpc = Mpc(horizon_steps=horizon, velocity_weight=0.5)
    e, e_dot = np.array([0.01, -0.02, 0.005]), np.array([0.001, 0.0, -0.002])
    path_ddot = np.tile([1e-4, -2e-4, 0.0], (horizon, 1))
    move = _program(mpc).move(500.0, e, e_dot, path_ddot)
    K = _lqr_gain(mpc)
    assert move.solved and move.qp and not move.slack_used.any()
    np.testing.assert_allclose(
        move.force_n, MASS * (path_ddot[0] - (K[0] * e + K[1] * e_dot)), rtol=1e-9, atol=1e-12
    )


def test_the_shortcut_solves_the_qp_when_the_lqr_plan_breaks_the_corridor():
    """y leaves at 1 cm/s: the LQR brakes it too late for a 4 mm corridor. Only the axis whose
    plan breaks it is solved; the others take the LQR plan, their exact optimum, which the
    solver's answer matches to the bound its tolerance gives (_first_move_tolerance: the
    optimum's cost is the LQR's value x0'(P - Q) x0, Drake's P, as the program leaves out the
    fixed x[0]'Q x[0])."""
    bound, solved_axes = Bound(a=0.0, b=0.004), [1]
    e, e_dot = np.array([0.003, -0.002, 0.001]), np.array([0.0, -0.01, 0.0])
    args = (0.0, e, e_dot, np.zeros((30, 3)))
    planned = _program(bound=bound, shortcut=True).move(*args)
    solved = _program(bound=bound).move(*args)
    assert planned.qp and solved.qp
    np.testing.assert_allclose(planned.force_n[solved_axes], solved.force_n[solved_axes], rtol=1e-9)
    K = _lqr_gain(Mpc())
    lqr = -MASS * (K[0] * e + K[1] * e_dot)
    planned_axes = [j for j in range(3) if j not in solved_axes]
    np.testing.assert_allclose(planned.force_n[planned_axes], lqr[planned_axes], rtol=1e-12)
    _, Q, P = _state_weights(Mpc())
    for j in planned_axes:
        x0 = np.array([e[j], e_dot[j]])
        tolerance = _first_move_tolerance(Mpc(), MASS, [x0 @ (P - Q) @ x0])
        assert abs(planned.force_n[j] - solved.force_n[j]) <= tolerance
    assert np.all(np.abs(planned.force_n[solved_axes] - lqr[solved_axes]) > 1e-3 * 0.01)


def _solved_cost(limits, bound, x0, path_ddot):
    """The optimal objective of one axis's program, solved anew (_independent_program)."""
    mpc = Mpc()
    half = _corridor_half_widths(0.0, bound, mpc.horizon_steps)
    return _independent_program(mpc, MASS, x0, path_ddot, half, limits)[1]


@pytest.mark.parametrize("path_ddot", [0.0, 2e-5], ids=["still path", "accelerating path"])
def test_under_a_thrust_limit_the_limited_plan_is_the_optimum_without_a_solve(path_ddot):
    """Every axis's LQR asks for more than its 10 mN, the corridor is wide: the optimum under the
    thrust limits alone (models/mpc.box_qp) keeps the corridor, so it is the program's and the
    QP is not called. The solver's answer matches it to the bound its tolerance gives
    (_first_move_tolerance, at the independently built program's optimal cost), and the first
    force sits at the limit the LQR's exceeds."""
    limits = np.array([[0.01, 0.01], [0.01, 0.01], [0.004, 0.02]])
    e, e_dot = np.array([0.003, -0.002, 0.001]), np.array([0.0, -0.01, 0.0])
    args = (0.0, e, e_dot, np.full((30, 3), path_ddot))
    planned = _program(limits=limits, shortcut=True).move(*args)
    solved = _program(limits=limits).move(*args)
    assert planned.solved and not planned.qp and solved.qp
    assert not planned.slack_used.any()
    for j in range(3):
        x0 = np.array([e[j], e_dot[j]])
        cost = _solved_cost(limits[j], WIDE, x0, np.full(30, path_ddot))
        tolerance = _first_move_tolerance(Mpc(), MASS, [cost])
        assert abs(planned.force_n[j] - solved.force_n[j]) <= tolerance
    K = _lqr_gain(Mpc())
    lqr = MASS * path_ddot - MASS * (K[0] * e + K[1] * e_dot)
    assert np.all(np.abs(lqr) > limits.max(axis=1))
    np.testing.assert_allclose(
        planned.force_n, np.where(lqr > 0, limits[:, 1], -limits[:, 0]), rtol=1e-12
    )


def test_when_the_limited_plan_breaks_the_corridor_the_qp_is_solved():
    """y leaves at 1 cm/s inside 4 mm: under 10 mN it cannot brake in time, so the limited plan
    breaks the corridor and the QP (with its slack) decides y; x and z keep theirs without it."""
    limits = np.full((3, 2), 0.01)
    bound = Bound(a=0.0, b=0.004)
    e, e_dot = np.array([0.003, -0.002, 0.001]), np.array([0.0, -0.01, 0.0])
    args = (0.0, e, e_dot, np.zeros((30, 3)))
    planned = _program(limits=limits, bound=bound, shortcut=True).move(*args)
    solved = _program(limits=limits, bound=bound).move(*args)
    assert planned.qp_axes.tolist() == [False, True, False]
    assert planned.slack_used[1] and solved.slack_used[1]
    np.testing.assert_allclose(planned.force_n[1], solved.force_n[1], rtol=1e-12)
    for j in (0, 2):
        cost = _solved_cost(limits[j], bound, np.array([e[j], e_dot[j]]), np.zeros(30))
        tolerance = _first_move_tolerance(Mpc(), MASS, [cost])
        assert abs(planned.force_n[j] - solved.force_n[j]) <= tolerance


def test_the_margin_tightens_the_corridor():
    """1 mm off is inside a 10 mm corridor, outside one tightened by 9.5 mm (and 10 mN cannot
    bring it back within one sample)."""
    bound, e, limits = Bound(a=0.0, b=0.01), np.array([0.001]), np.array([[0.01, 0.01]])
    args = (0.0, e, np.zeros(1), np.zeros((30, 1)))
    loose = _program(bound=bound, n=1, limits=limits).move(*args)
    tight = _program(bound=bound, n=1, limits=limits, margin=0.0095).move(*args)
    assert not loose.slack_used[0] and tight.slack_used[0]


def test_a_failed_solve_is_a_status_not_an_exception():
    move = _program(n=1).move(0.0, np.array([np.nan]), np.zeros(1), np.zeros((30, 1)))
    assert not move.solved


@pytest.mark.parametrize("limits", [None, np.array([[0.01, 0.01]])], ids=["ideal", "limited"])
@pytest.mark.parametrize("nan_in", ["e", "e_dot"])
def test_with_the_shortcut_a_nan_error_gets_the_qps_failed_status(nan_in, limits):
    """The closed loop runs with the shortcut (closed_loop.mpc_program): a NaN error (a broken
    estimate) must not come back solved with a NaN force, which MpcController would hold.
    Without the shortcut it is a failed solve; with it, the same status."""
    state = {"e": np.zeros(1), "e_dot": np.zeros(1)}
    state[nan_in] = np.array([np.nan])
    args = (0.0, state["e"], state["e_dot"], np.zeros((30, 1)))
    reference = _program(n=1, limits=limits).move(*args)
    move = _program(n=1, limits=limits, shortcut=True).move(*args)
    assert not move.solved
    assert (move.solved, move.qp) == (reference.solved, reference.qp)
    np.testing.assert_array_equal(move.slack_used, reference.slack_used)
    np.testing.assert_array_equal(np.isnan(move.force_n), np.isnan(reference.force_n))


@pytest.mark.parametrize("limits", [None, np.array([[0.01, 0.01]])], ids=["ideal", "limited"])
@pytest.mark.parametrize("shortcut", [False, True], ids=["qp", "shortcut"])
def test_a_nan_path_acceleration_is_not_a_solved_move(shortcut, limits):
    """A NaN y_r'' enters only the force (ideal actuators) or the thrust rows' bounds, which
    Clarabel takes: either way the move comes back solved with a NaN force."""
    path_ddot = np.full((30, 1), np.nan)
    move = _program(n=1, limits=limits, shortcut=shortcut).move(
        0.0, np.zeros(1), np.zeros(1), path_ddot
    )
    assert not move.solved


def test_the_corridor_rows_are_the_corridor_at_the_predicted_samples():
    """x[1..N] are the states at t + T .. t + N T: the corridor there, not at t .. t + (N-1) T."""
    bound = Bound(a=1.0, T=1.0, b=0.01)  # fast enough that one sample's shift shows
    program = _program(bound=bound, n=1)
    program.move(0.0, np.zeros(1), np.zeros(1), np.zeros((30, 1)))
    upper = program._axes[0]._corridor.evaluator().upper_bound()[:30]
    np.testing.assert_allclose(upper, prescribed_bound(T * np.arange(1, 31), bound), rtol=1e-14)


def test_the_shortcut_checks_each_sides_limit():
    """The LQR asks for about -0.027 N: past F- = 5 mN, inside F+ = 50 mN. Its plan is refused
    and the limited plan holds F- (the solver's answer to its tolerance)."""
    limits = np.array([[0.005, 0.05]])
    args = (0.0, np.array([3e-4]), np.zeros(1), np.zeros((30, 1)))
    planned = _program(limits=limits, n=1, shortcut=True).move(*args)
    solved = _program(limits=limits, n=1).move(*args)
    assert not planned.qp and solved.qp
    np.testing.assert_allclose(planned.force_n, [-0.005], rtol=1e-12)
    cost = _solved_cost(limits[0], WIDE, np.array([3e-4, 0.0]), np.zeros(30))
    assert abs(planned.force_n[0] - solved.force_n[0]) <= _first_move_tolerance(Mpc(), MASS, [cost])


def test_the_limits_bound_the_force_with_the_paths_acceleration_in_it():
    """f = m (a + y_r''): the limit is on the force, so a's bounds shift by y_r''. 0.5 m off,
    the optimum holds every force at -10 mN (its KKT conditions, _saturated_plan); the solved
    first force is at most the solver's bound inside it (_at_limit_tolerance), never past it."""
    mpc, limit, path = Mpc(), 0.01, np.full(30, 1e-4)
    x0 = np.array([0.5, 0.0])
    cost, grad, off_face = _saturated_plan(mpc, MASS, x0, path, np.full(30, WIDE.b), limit)
    assert np.all(grad > 0.0) and off_face > 1.0
    move = _program(limits=np.array([[limit, limit]]), n=1).move(0.0, x0[:1], x0[1:], path[:, None])
    assert move.solved
    assert -limit <= move.force_n[0] <= -limit + _at_limit_tolerance(MASS, cost, grad)


@pytest.mark.parametrize(
    "mass, e, e_dot", [(300.0, 0.6, 0.0), (300.0, 0.6, 0.02), (1200.0, 0.6, 0.02)]
)
def test_with_the_corridor_lost_the_force_still_keeps_the_thrust_limit(mass, e, e_dot):
    """0.6 m off a 0.1 m corridor with 10 mN: the slack is used and the optimum brakes at the
    limit on every move (its KKT conditions, _saturated_plan). Priced at rho = 1e6, the slack
    leaves the solver's first move past the limit by more than its rounding (by 6e-7 to 1.2e-6 N
    in these cases, within the solver's feasibility tolerance), so the force the move returns
    must be clipped: |f| <= F exactly, and within the solver's bound of F (_at_limit_tolerance)."""
    mpc, limit, bound, path = Mpc(), 0.01, Bound(a=0.0, T=100.0, b=0.1), np.full(30, 1e-4)
    x0 = np.array([e, e_dot])
    half = _corridor_half_widths(0.0, bound, 30)
    cost, grad, off_face = _saturated_plan(mpc, mass, x0, path, half, limit)
    assert np.all(grad > 0.0) and off_face > 0.1
    move = _program(limits=np.array([[limit, limit]]), n=1, bound=bound, mass=mass).move(
        0.0, x0[:1], x0[1:], path[:, None]
    )
    assert move.solved and move.slack_used[0]
    assert abs(move.force_n[0]) <= limit
    assert move.force_n[0] <= -limit + _at_limit_tolerance(mass, cost, grad)


# The fuel term's tests: a problem large enough that the optimum's cost is above 1, so the
# gap's relative part sets the tolerance (_first_move_tolerance: about 0.4 % of the forces here
# against 6 % for the same problem at a hundredth of the size, which scales every force and
# cost with it), and a mass that is not MASS.
FUEL_MASS, FUEL_TIME, FUEL_BOUND = 250.0, 3.0, Bound(a=5.0, T=20.0, b=2.0)
FUEL_PATH = np.column_stack([0.1 * np.cos(0.2 * np.arange(30)), -0.08 + 2e-3 * np.arange(30)])


def _program_with_fuel_mass(*args, **kwargs):
    return _program(*args, mass=FUEL_MASS, **kwargs)


def test_the_fuel_term_is_the_l1_norm_of_the_force_with_the_paths_acceleration_in_it():
    """c |f[k]|, f = m (a + y_r''), against the same problem built anew (_independent_program):
    the same first forces, to both solves' bounds (_first_move_tolerance), with the path's
    acceleration in every move and asymmetric limits. The fuel term changes the answer far
    beyond that bound: without it, x's first force is 14.9 N and y's sits at F- = 30 N; with it,
    x holds 0 N and y brakes at 24.8 N, tapering to 0 N by the fifth move."""
    limits = np.array([[40.0, 30.0], [30.0, 50.0]])
    e, e_dot = np.array([0.4, -0.3]), np.array([-0.1, 0.2])
    mpc = Mpc(fuel_weight=0.1, velocity_weight=0.5)
    program = _program_with_fuel_mass(mpc, n=2, limits=limits, bound=FUEL_BOUND, shortcut=True)
    move = program.move(FUEL_TIME, e, e_dot, FUEL_PATH)
    assert move.solved and move.qp and not move.slack_used.any()
    half = _corridor_half_widths(FUEL_TIME, FUEL_BOUND, mpc.horizon_steps)
    without_fuel = Mpc(velocity_weight=0.5)
    changed = []
    for j in range(2):
        x0 = np.array([e[j], e_dot[j]])
        f, cost, status = _independent_program(mpc, FUEL_MASS, x0, FUEL_PATH[:, j], half, limits[j])
        assert status == "Solved"
        tolerance = _first_move_tolerance(mpc, FUEL_MASS, [cost, cost])
        assert abs(move.force_n[j] - f[0]) <= tolerance
        plain, plain_cost, _ = _independent_program(
            without_fuel, FUEL_MASS, x0, FUEL_PATH[:, j], half, limits[j]
        )
        changed.append(
            abs(plain[0] - f[0])
            / (tolerance + _first_move_tolerance(without_fuel, FUEL_MASS, [plain_cost]))
        )
    assert max(changed) > 10.0


def test_with_a_fuel_term_the_shortcut_solves_the_qp():
    """Taking the LQR plan is right only without the fuel term: here the plan keeps every
    constraint (no limits, a wide corridor), yet the optimum with fuel is another move."""
    mpc = Mpc(fuel_weight=0.1, velocity_weight=0.5)
    e, e_dot = np.array([0.4, -0.3]), np.array([-0.1, 0.2])
    program = _program_with_fuel_mass(mpc, n=2, bound=WIDE, shortcut=True)
    move = program.move(FUEL_TIME, e, e_dot, FUEL_PATH)
    assert move.solved and move.qp
    # Without the fuel term the same sample takes the plan: the state is the shortcut's.
    plain = _program_with_fuel_mass(Mpc(velocity_weight=0.5), n=2, bound=WIDE, shortcut=True)
    assert not plain.move(FUEL_TIME, e, e_dot, FUEL_PATH).qp
    half = _corridor_half_widths(FUEL_TIME, WIDE, mpc.horizon_steps)
    K = _lqr_gain(mpc)
    for j in range(2):
        x0 = np.array([e[j], e_dot[j]])
        f, cost, status = _independent_program(mpc, FUEL_MASS, x0, FUEL_PATH[:, j], half, None)
        assert status == "Solved"
        tolerance = _first_move_tolerance(mpc, FUEL_MASS, [cost, cost])
        assert abs(move.force_n[j] - f[0]) <= tolerance
        lqr = FUEL_MASS * (FUEL_PATH[0, j] - K @ x0)
        assert abs(lqr - f[0]) > 10.0 * tolerance


def test_when_the_limited_plan_finds_no_verified_optimum_the_qp_decides(monkeypatch):
    """box_qp returning None (no active set passed its check) sends every axis to the solver:
    the move is then the QP's own."""
    monkeypatch.setattr(corridor_mpc, "box_qp", lambda *args, **kwargs: None)
    limits = np.full((3, 2), 0.01)
    e, e_dot = np.array([0.003, -0.002, 0.001]), np.array([0.0, -0.01, 0.0])
    args = (0.0, e, e_dot, np.zeros((30, 3)))
    planned = _program(limits=limits, shortcut=True).move(*args)
    solved = _program(limits=limits).move(*args)
    assert planned.qp_axes.all()
    np.testing.assert_array_equal(planned.force_n, solved.force_n)


def test_a_move_depends_on_its_arguments_alone():
    """The limited plan's starting guess comes in and goes out with the move (MpcController
    keeps it in its Context): the same arguments give the same move after other moves, and the
    guess passed in is not written to."""
    program = _program(limits=np.full((3, 2), 0.01), shortcut=True)
    e, e_dot = np.array([0.003, -0.002, 0.001]), np.array([0.0, -0.01, 0.0])
    first = program.move(0.0, e, e_dot, np.zeros((30, 3)))
    assert first.active.shape == (3, 2, 30) and first.active.any()
    guess = np.zeros((3, 2, 30), bool)
    guess[:, 0] = True  # every upper bound: wrong for the axes that brake at F-
    given = guess.copy()
    again = program.move(0.1, e, e_dot, np.zeros((30, 3)), guess)
    assert not np.array_equal(again.active, given)
    program.move(0.2, -e, 2 * e_dot, np.full((30, 3), 1e-5), again.active)
    repeat = program.move(0.1, e, e_dot, np.zeros((30, 3)), guess)
    np.testing.assert_array_equal(guess, given)
    np.testing.assert_array_equal(repeat.force_n, again.force_n)
    np.testing.assert_array_equal(repeat.active, again.active)
