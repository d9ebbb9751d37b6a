"""The corridor MPC (systems/corridor_mpc.py) as a controller sampled every control period."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class MpcController(LeafSystem):
    """Solves the MPC at every sample and holds its first force over the period.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
        out `force` (n, N), held over each period; `mpc_status` [solved, by the QP, slack
            used (n)] of the latest sample, each 1 or 0
    State (discrete): the force, the status, and per axis the thrust bounds active at its last
        limited plan (models/mpc.py: where the next one starts), in the Context so that a run
        depends on its initial Context alone.
    Assumptions and limitations: the model is a double integrator per axis of the assumed mass
        (models/mpc.py); when the solver fails, the previous force is held and the sample says
        so (never an exception).

    path_ddot(times) gives the planned path's acceleration (len(times), n) over the horizon: the
    path is planned, so the controller knows it ahead, as the corridor.
    """

    def __init__(self, program, *, n_axes, period_s, horizon_steps, path_ddot):
        super().__init__()
        self._program, self._n, self._path_ddot = program, n_axes, path_ddot
        self._horizon = period_s * np.arange(horizon_steps)
        self._state_port = self.DeclareVectorInputPort("state", 2 * n_axes)
        self._reference_port = self.DeclareVectorInputPort("reference", 3 * n_axes)
        self._force_index = self.DeclareDiscreteState(n_axes)
        self._status_index = self.DeclareDiscreteState(2 + n_axes)
        self._active_shape = (n_axes, 2, horizon_steps)
        self._active_index = self.DeclareDiscreteState(2 * n_axes * horizon_steps)
        # The same grid and initialisation as the other controllers (systems/pid_controller.py).
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._sample)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample)
        self.DeclareStateOutputPort("force", self._force_index)
        self.DeclareStateOutputPort("mpc_status", self._status_index)

    def _sample(self, context, discrete_state):
        n, t = self._n, context.get_time()
        x = self._state_port.Eval(context)
        ref = self._reference_port.Eval(context)
        active = context.get_discrete_state(self._active_index).get_value()
        move = self._program.move(
            t,
            x[:n] - ref[:n],
            x[n:] - ref[n : 2 * n],
            self._path_ddot(t + self._horizon),
            active.reshape(self._active_shape) > 0.5,
        )
        if move.solved:
            discrete_state.set_value(self._force_index, move.force_n)
        if move.active is not None:
            discrete_state.set_value(self._active_index, move.active.ravel() * 1.0)
        discrete_state.set_value(
            self._status_index,
            np.concatenate([[float(move.solved), float(move.qp)], move.slack_used * 1.0]),
        )
