"""The corridor MPC's quadratic program (models/mpc.py, docs/mpc-cbf.md), built once with
Drake's MathematicalProgram and solved by Clarabel at the samples the cheaper plans do not
settle."""

import time

import numpy as np
from pydrake.solvers import ClarabelSolver, MathematicalProgram

from ppc_drake.models.mpc import (
    MpcMove,
    box_qp,
    condensed_horizon,
    lqr_plan,
    sampled_double_integrator,
    terminal_weight,
)
from ppc_drake.models.prescribed_performance import prescribed_bound


class CorridorMpc:
    """The program for n axes, built once; `move` solves one sample.

    Nothing couples the axes (each is its own double integrator, corridor and thrust limits),
    so the program is n programs of one axis: an axis whose LQR plan keeps its constraints
    takes that plan (models/mpc.lqr_plan: it is the program's solution) without calling the
    solver; with thrust limits, one whose optimum under the limits alone keeps the corridor
    takes that (models/mpc.box_qp: the program's solution too, docs/mpc-cbf.md); only the
    others are solved. `shortcut=False`, or a fuel term, always solves.
    The states stay variables (a sparse program: Clarabel solved it in 2.5 ms a sample for
    three axes, the condensed one with the states eliminated in 7.7 ms), and each kind of row
    is one binding (Drake translates every binding at every solve).
    """

    def __init__(
        self, mpc, *, n_axes, period_s, mass_kg, force_limits_n, bound, margin_m, shortcut=True
    ):
        """force_limits_n (n, 2) [F-, F+] in N or None (ideal actuators); bound the corridor."""
        self._n, self._N, self._T = n_axes, mpc.horizon_steps, period_s
        self._mass, self._bound, self._margin = mass_kg, bound, margin_m
        self._limits = None if force_limits_n is None else np.asarray(force_limits_n, float)
        self._A, _ = sampled_double_integrator(period_s)
        _, self._K = terminal_weight(mpc, period_s)
        self._shortcut = shortcut and mpc.fuel_weight == 0.0
        self._axes = [
            _AxisProgram(mpc, period_s, mass_kg, self._limits is not None) for _ in range(n_axes)
        ]
        self._horizon = condensed_horizon(mpc, period_s)
        # Clarabel (interior point) solves it to 1e-8. OSQP (ADMM), the other QP solver of
        # Drake's wheel, returned at its default tolerances a first move 65 % short of the
        # thrust limit it should sit at; at 1e-8 it agreed, in 6x Clarabel's time.
        self._solver = ClarabelSolver()

    def move(self, t, e, e_dot, path_ddot, active=None):
        """The force (n, N) to hold from t (s) for error e (m), its rate e_dot (m/s) and the
        planned path's acceleration path_ddot (N, n: m/s^2 at t_0..t_{N-1}).

        active (n, 2, N) bool: per axis the thrust bounds [upper, lower] active at its last
        limited plan, where that plan starts its search (None: none). The move carries the new
        ones: the caller keeps them (MpcController in its Context), so that a move depends on
        its arguments alone.
        """
        n, N, T = self._n, self._N, self._T
        start = time.perf_counter()
        active = np.zeros((n, 2, N), bool) if active is None else np.array(active, bool)
        if not all(np.isfinite(v).all() for v in (e, e_dot, path_ddot)):
            # A failed solve: NaN passes the shortcut's comparisons, and Clarabel takes NaN bounds.
            return MpcMove(
                np.full(n, np.nan),
                False,
                np.zeros(n, bool),
                time.perf_counter() - start,
                active=active,
            )
        half = prescribed_bound(t + T * np.arange(1, N + 1), self._bound) - self._margin
        force, slack = np.empty(n), np.zeros(n, bool)
        solve = np.ones(n, bool)
        if self._shortcut:
            positions, accelerations = lqr_plan(self._K, T, np.column_stack([e, e_dot]), N)
            forces = self._mass * (accelerations + path_ddot)
            solve = np.any(np.abs(positions) > half[:, None], axis=0)
            if self._limits is not None:
                solve |= np.any((forces < -self._limits[:, 0]) | (forces > self._limits[:, 1]), 0)
            force[~solve] = forces[0, ~solve]
            if self._limits is not None:
                for j in np.flatnonzero(solve):
                    move = self._limited_plan(j, e[j], e_dot[j], path_ddot[:, j], half, active)
                    if move is not None:
                        force[j], solve[j] = move, False
        for j in np.flatnonzero(solve):
            limits = None if self._limits is None else self._limits[j]
            axis = self._axes[j]
            axis.set_sample(self._A @ np.array([e[j], e_dot[j]]), half, limits, path_ddot[:, j])
            result = self._solver.Solve(axis.prog)
            if not result.is_success():
                elapsed = time.perf_counter() - start
                return MpcMove(np.full(n, np.nan), False, np.zeros(n, bool), elapsed, active=active)
            force[j] = self._mass * (result.GetSolution(axis.a[0]) + path_ddot[0, j])
            slack[j] = result.GetSolution(axis.s).max() > 1e-9
        if self._limits is not None:  # the solver's tolerance can overshoot a bound (~1e-6 N)
            force = np.clip(force, -self._limits[:, 0], self._limits[:, 1])
        return MpcMove(
            force,
            True,
            slack,
            time.perf_counter() - start,
            qp=bool(solve.any()),
            qp_axes=solve,
            active=active,
        )

    def _limited_plan(self, j, e, e_dot, path_ddot, half, active):
        """Axis j's force (N) if the optimum under its thrust limits alone keeps the corridor,
        else None; active[j] (the search's start) becomes that optimum's active bounds. Like the
        LQR plan: the optimum of the program without the corridor rows is, when it keeps them,
        the program's (with no slack used)."""
        h, m = self._horizon, self._mass
        low = -self._limits[j, 0] / m - path_ddot
        high = self._limits[j, 1] / m - path_ddot
        x0 = np.array([e, e_dot])
        # The guess: the last plan's active bounds, one sample on (the horizon recedes).
        upper, lower = (np.append(b[1:], b[-1]) for b in active[j])
        plan = box_qp(h.hessian, h.gradient @ x0, low, high, upper, lower)
        if plan is None:
            return None
        a, active[j, 0], active[j, 1] = plan
        positions = (h.free @ x0 + h.response @ a)[0::2]
        if np.any(np.abs(positions) > half):
            return None
        return m * (a[0] + path_ddot[0])


class _AxisProgram:
    """One axis's program: its variables and the bindings whose bounds change per sample."""

    def __init__(self, mpc, period_s, mass_kg, limited):
        N = self._N = mpc.horizon_steps
        self._mass = mass_kg
        A, B = sampled_double_integrator(period_s)
        P, _ = terminal_weight(mpc, period_s)
        weights = np.kron(np.eye(N), np.diag([mpc.position_weight, mpc.velocity_weight]))
        weights[-2:, -2:] = P
        prog = self.prog = MathematicalProgram()
        a = self.a = prog.NewContinuousVariables(N, "a")  # m/s^2
        x = prog.NewContinuousVariables(2 * N, "x")  # [x[1]; ...; x[N]]
        s = self.s = prog.NewContinuousVariables(N, "s")  # m
        # x[k+1] - A x[k] - B a[k] = 0 for k >= 1, and x[1] - B a[0] = A x[0] (set per sample).
        model_rows = np.hstack(
            [np.eye(2 * N) - np.kron(np.eye(N, k=-1), A), -np.kron(np.eye(N), B)]
        )
        self._model = prog.AddLinearEqualityConstraint(
            model_rows, np.zeros(2 * N), np.concatenate([x, a])
        )
        prog.AddQuadraticCost(2.0 * weights, np.zeros(2 * N), x, is_convex=True)
        prog.AddQuadraticCost(2.0 * mpc.effort_weight * np.eye(N), np.zeros(N), a, is_convex=True)
        prog.AddLinearCost(mpc.slack_weight * np.ones(N), 0.0, s)
        prog.AddBoundingBoxConstraint(0.0, np.inf, s)
        position = np.kron(np.eye(N), [[1.0, 0.0]])
        self._corridor = prog.AddLinearConstraint(
            np.block([[position, -np.eye(N)], [position, np.eye(N)]]),
            np.full(2 * N, -np.inf),
            np.full(2 * N, np.inf),
            np.concatenate([x, s]),
        )
        self._accel = prog.AddBoundingBoxConstraint(-np.inf, np.inf, a) if limited else None
        self._fuel = None
        if mpc.fuel_weight > 0.0:
            # w >= |f| = m |a + y_r''|: w - m a >= m y_r'' and w + m a >= -m y_r''.
            w = prog.NewContinuousVariables(N, "w")
            prog.AddLinearCost(mpc.fuel_weight * np.ones(N), 0.0, w)
            self._fuel = prog.AddLinearConstraint(
                np.block([[np.eye(N), -mass_kg * np.eye(N)], [np.eye(N), mass_kg * np.eye(N)]]),
                np.full(2 * N, -np.inf),
                np.full(2 * N, np.inf),
                np.concatenate([w, a]),
            )

    def set_sample(self, first, half, limits, path_ddot):
        """Bounds for one sample: A x[0] (2,), the tightened corridor half-width (N,) in m, the
        axis's [F-, F+] in N (None: unlimited) and the path's acceleration (N,) in m/s^2."""
        N = self._N
        model = np.zeros(2 * N)
        model[:2] = first
        self._model.evaluator().set_bounds(model, model)
        self._corridor.evaluator().set_bounds(
            np.concatenate([np.full(N, -np.inf), -half]), np.concatenate([half, np.full(N, np.inf)])
        )
        if self._accel is not None:
            low, high = limits
            self._accel.evaluator().set_bounds(
                -low / self._mass - path_ddot, high / self._mass - path_ddot
            )
        if self._fuel is not None:
            f_path = self._mass * path_ddot
            self._fuel.evaluator().set_bounds(
                np.concatenate([f_path, -f_path]), np.full(2 * N, np.inf)
            )
