"""The corridor MPC's quadratic program (models/mpc.py, docs/mpc-cbf.md), built once with
Drake's MathematicalProgram and solved by Clarabel at every sample."""

import time

import numpy as np
from pydrake.solvers import ClarabelSolver, MathematicalProgram

from ppc_drake.models.mpc import MpcMove, lqr_plan, sampled_double_integrator, terminal_weight
from ppc_drake.models.prescribed_performance import prescribed_bound


class CorridorMpc:
    """The program for n axes, built once; `move` solves one sample.

    The states stay variables (a sparse program: Clarabel solved it in 2.5 ms a sample, the
    condensed one with the states eliminated in 7.7 ms) and each kind of row is one binding per
    axis (Drake translates every binding at every solve). Without a fuel term, a sample whose
    LQR plan keeps every constraint takes that plan (models/mpc.lqr_plan: it is the program's
    solution) without calling the solver; `shortcut=False` always solves.
    """

    def __init__(
        self, mpc, *, n_axes, period_s, mass_kg, force_limits_n, bound, margin_m, shortcut=True
    ):
        """force_limits_n (n, 2) [F-, F+] in N or None (ideal actuators); bound the corridor."""
        self._n, self._N, self._T = n_axes, mpc.horizon_steps, period_s
        self._mass, self._bound, self._margin = mass_kg, bound, margin_m
        self._limits = None if force_limits_n is None else np.asarray(force_limits_n, float)
        n, N = n_axes, mpc.horizon_steps
        A, B = sampled_double_integrator(period_s)
        P, self._K = terminal_weight(mpc, period_s)
        self._shortcut = shortcut and mpc.fuel_weight == 0.0
        weights = np.kron(np.eye(N), np.diag([mpc.position_weight, mpc.velocity_weight]))
        weights[-2:, -2:] = P
        prog = self._prog = MathematicalProgram()
        a = self._a = prog.NewContinuousVariables(n, N, "a")  # m/s^2
        x = [prog.NewContinuousVariables(2 * N, f"x{j}") for j in range(n)]  # [x[1]; ...; x[N]]
        s = self._s = prog.NewContinuousVariables(n, N, "s")  # m
        self._A = A
        self._model, self._corridor, self._accel_bounds, self._fuel = [], [], [], []
        # x[k+1] - A x[k] - B a[k] = 0 for k >= 1, and x[1] - B a[0] = A x[0] (set per sample).
        model_rows = np.hstack(
            [np.eye(2 * N) - np.kron(np.eye(N, k=-1), A), -np.kron(np.eye(N), B)]
        )
        position = np.kron(np.eye(N), [[1.0, 0.0]])
        corridor_rows = np.block([[position, -np.eye(N)], [position, np.eye(N)]])
        for j in range(n):
            self._model.append(
                prog.AddLinearEqualityConstraint(
                    model_rows, np.zeros(2 * N), np.concatenate([x[j], a[j]])
                )
            )
            prog.AddQuadraticCost(2.0 * weights, np.zeros(2 * N), x[j], is_convex=True)
            prog.AddQuadraticCost(
                2.0 * mpc.effort_weight * np.eye(N), np.zeros(N), a[j], is_convex=True
            )
            prog.AddLinearCost(mpc.slack_weight * np.ones(N), 0.0, s[j])
            prog.AddBoundingBoxConstraint(0.0, np.inf, s[j])
            self._corridor.append(
                prog.AddLinearConstraint(
                    corridor_rows,
                    np.full(2 * N, -np.inf),
                    np.full(2 * N, np.inf),
                    np.concatenate([x[j], s[j]]),
                )
            )
            if self._limits is not None:
                self._accel_bounds.append(prog.AddBoundingBoxConstraint(-np.inf, np.inf, a[j]))
            if mpc.fuel_weight > 0.0:
                # w >= |f| = m |a + y_r''|: w - m a >= m y_r'' and w + m a >= -m y_r''.
                w = prog.NewContinuousVariables(N, f"w{j}")
                prog.AddLinearCost(mpc.fuel_weight * np.ones(N), 0.0, w)
                rows = np.block(
                    [[np.eye(N), -mass_kg * np.eye(N)], [np.eye(N), mass_kg * np.eye(N)]]
                )
                self._fuel.append(
                    prog.AddLinearConstraint(
                        rows,
                        np.full(2 * N, -np.inf),
                        np.full(2 * N, np.inf),
                        np.concatenate([w, a[j]]),
                    )
                )
        # Clarabel (interior point) solves it to 1e-8. OSQP (ADMM), the other QP solver of
        # Drake's wheel, returned at its default tolerances a first move 65 % short of the
        # thrust limit it should sit at; at 1e-8 it agreed, in 6x Clarabel's time.
        self._solver = ClarabelSolver()

    def move(self, t, e, e_dot, path_ddot):
        """The force (n, N) to hold from t (s) for error e (m), its rate e_dot (m/s) and the
        planned path's acceleration path_ddot (N, n: m/s^2 at t_0..t_{N-1})."""
        n, N, T = self._n, self._N, self._T
        half = prescribed_bound(t + T * np.arange(1, N + 1), self._bound) - self._margin
        if self._shortcut:
            start = time.perf_counter()
            positions, accelerations = lqr_plan(self._K, T, np.column_stack([e, e_dot]), N)
            forces = self._mass * (accelerations + path_ddot)
            inside = np.all(np.abs(positions) <= half[:, None])
            if self._limits is not None:
                inside = inside and np.all(
                    (forces >= -self._limits[:, 0]) & (forces <= self._limits[:, 1])
                )
            if inside:
                elapsed = time.perf_counter() - start
                return MpcMove(forces[0], True, np.zeros(n, bool), elapsed, qp=False)
        for j in range(n):
            model = np.zeros(2 * N)
            model[:2] = self._A @ np.array([e[j], e_dot[j]])
            self._model[j].evaluator().set_bounds(model, model)
            self._corridor[j].evaluator().set_bounds(
                np.concatenate([np.full(N, -np.inf), -half]),
                np.concatenate([half, np.full(N, np.inf)]),
            )
            if self._limits is not None:
                low, high = self._limits[j]
                self._accel_bounds[j].evaluator().set_bounds(
                    -low / self._mass - path_ddot[:, j], high / self._mass - path_ddot[:, j]
                )
            if self._fuel:
                f_path = self._mass * path_ddot[:, j]
                self._fuel[j].evaluator().set_bounds(
                    np.concatenate([f_path, -f_path]), np.full(2 * N, np.inf)
                )
        start = time.perf_counter()
        result = self._solver.Solve(self._prog)
        elapsed = time.perf_counter() - start
        if not result.is_success():
            return MpcMove(np.full(n, np.nan), False, np.zeros(n, bool), elapsed)
        a0 = np.reshape(result.GetSolution(self._a[:, 0]), n)
        slack = np.reshape(result.GetSolution(self._s), (n, N)).max(axis=1)
        force = self._mass * (a0 + path_ddot[0])
        if self._limits is not None:  # the solver's tolerance can overshoot a bound by ~1e-9
            force = np.clip(force, -self._limits[:, 0], self._limits[:, 1])
        return MpcMove(force, True, slack > 1e-9, elapsed)
