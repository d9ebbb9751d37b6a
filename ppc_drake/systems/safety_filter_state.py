"""The safety filter inside a sampled controller (docs/mpc-cbf.md): the force is filtered at the
sample, before it is held, so the filter adds no period of delay (a separate discrete system at
the same instant would read the controller's previous force)."""

import numpy as np


class SafetyFilterState:
    """Declares, on `system`, the filter's record of the latest sample and its output port
    `safety_filter` [active (n), infeasible (n), nominal saturated (n)] (1 or 0 per axis);
    `apply` filters a force."""

    def __init__(self, system, barrier, n_axes):
        self._barrier, self._n = barrier, n_axes
        self._index = system.DeclareDiscreteState(3 * n_axes)
        system.DeclareStateOutputPort("safety_filter", self._index)

    def apply(self, discrete_state, t, force, x, ref):
        """The filtered force (n, N) for state x [x1, x2] and reference [y_r, y_r', y_r'']."""
        n = self._n
        f = self._barrier.apply(t, force, x[:n] - ref[:n], x[n:] - ref[n : 2 * n], ref[2 * n :])
        discrete_state.set_value(
            self._index, np.concatenate([f.active, f.infeasible, f.saturated]) * 1.0
        )
        return f.force_n
