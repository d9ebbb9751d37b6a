"""The corridor MPC against independent truths: Drake's LQR when no constraint is active, the
actuator's limit when one is, the slack when the corridor cannot hold, a status on failure."""

import numpy as np
import pytest
from pydrake.systems.controllers import DiscreteTimeLinearQuadraticRegulator

from ppc_drake.models.mpc import Mpc
from ppc_drake.models.prescribed_performance import prescribed_bound
from ppc_drake.scenario.schema import Bound
from ppc_drake.systems.corridor_mpc import CorridorMpc

T, MASS = 0.1, 300.0
WIDE = Bound(a=0.0, T=100.0, b=10.0)  # a corridor no move of these tests comes near


def _program(mpc=Mpc(), *, limits=None, bound=WIDE, n=3, margin=0.0, shortcut=False):
    """The program; by default it always solves the QP (the LQR plan's shortcut is tested on
    its own)."""
    return CorridorMpc(
        mpc,
        n_axes=n,
        period_s=T,
        mass_kg=MASS,
        force_limits_n=limits,
        bound=bound,
        margin_m=margin,
        shortcut=shortcut,
    )


def _lqr_gain(mpc):
    A = np.array([[1.0, T], [0.0, 1.0]])
    B = np.array([[0.5 * T**2], [T]])
    Q = np.diag([mpc.position_weight, mpc.velocity_weight])
    K, _ = DiscreteTimeLinearQuadraticRegulator(A, B, Q, np.array([[mpc.effort_weight]]))
    return K[0]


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


@pytest.mark.parametrize(
    "limits, bound, solved_axes",
    [(np.full((3, 2), 0.01), WIDE, [0, 1, 2]), (None, Bound(a=0.0, b=0.004), [1])],
    ids=["thrust limit", "corridor"],
)
def test_the_shortcut_solves_the_qp_when_the_lqr_plan_breaks_a_constraint(
    limits, bound, solved_axes
):
    """y leaves at 1 cm/s: the LQR brakes it too late for a 4 mm corridor; every axis's LQR
    asks for more than 10 mN. Only the axes whose plan breaks a constraint are solved; the
    others take the LQR plan, their exact optimum (the solver's is within 2e-5 of it, 1 mm
    from an inactive corridor face)."""
    e, e_dot = np.array([0.003, -0.002, 0.001]), np.array([0.0, -0.01, 0.0])
    args = (0.0, e, e_dot, np.zeros((30, 3)))
    planned = _program(limits=limits, bound=bound, shortcut=True).move(*args)
    solved = _program(limits=limits, bound=bound).move(*args)
    assert planned.qp and solved.qp
    np.testing.assert_allclose(planned.force_n[solved_axes], solved.force_n[solved_axes], rtol=1e-9)
    K = _lqr_gain(Mpc())
    lqr = -MASS * (K[0] * e + K[1] * e_dot)
    planned_axes = [j for j in range(3) if j not in solved_axes]
    np.testing.assert_allclose(planned.force_n[planned_axes], lqr[planned_axes], rtol=1e-12)
    np.testing.assert_allclose(
        planned.force_n[planned_axes], solved.force_n[planned_axes], rtol=1e-4
    )
    assert np.all(np.abs(planned.force_n[solved_axes] - lqr[solved_axes]) > 1e-3 * 0.01)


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


def test_the_corridor_rows_are_the_corridor_at_the_predicted_samples():
    """x[1..N] are the states at t + T .. t + N T: the corridor there, not at t .. t + (N-1) T."""
    bound = Bound(a=1.0, T=1.0, b=0.01)  # fast enough that one sample's shift shows
    program = _program(bound=bound, n=1)
    program.move(0.0, np.zeros(1), np.zeros(1), np.zeros((30, 1)))
    upper = program._axes[0]._corridor.evaluator().upper_bound()[:30]
    np.testing.assert_allclose(upper, prescribed_bound(T * np.arange(1, 31), bound), rtol=1e-14)


def test_the_shortcut_checks_each_sides_limit():
    """The LQR asks for about -0.027 N: past F- = 5 mN, inside F+ = 50 mN."""
    limits = np.array([[0.005, 0.05]])
    args = (0.0, np.array([3e-4]), np.zeros(1), np.zeros((30, 1)))
    planned = _program(limits=limits, n=1, shortcut=True).move(*args)
    solved = _program(limits=limits, n=1).move(*args)
    assert planned.qp
    np.testing.assert_allclose(planned.force_n, solved.force_n, rtol=1e-9)


def test_the_limits_bound_the_force_with_the_paths_acceleration_in_it():
    """f = m (a + y_r''): the limit is on the force, so a's bounds shift by y_r''."""
    limits = np.array([[0.01, 0.01]])
    move = _program(limits=limits, n=1).move(
        0.0, np.array([0.5]), np.zeros(1), np.full((30, 1), 1e-4)
    )
    assert move.force_n[0] == pytest.approx(-0.01, abs=1e-7)
