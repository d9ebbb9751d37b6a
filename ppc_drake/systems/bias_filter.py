"""ppc-ff-bias's bias estimate when the controller reads the true state (no camera): a steady
Kalman filter of the bias alone on the velocity's increments (docs/ppc-ff.md)."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from ppc_drake.models.sensing import random_walk_gain


class TrueStateBiasFilter(LeafSystem):
    """Estimate b_hat (n, m/s^2) of the unknown acceleration beyond the command's, per axis.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)], `force_command` (n, N)
        out `bias_acceleration` (n, m/s^2), held between samples
    State (discrete, at period_s): the velocity at the previous sample (n) and b_hat (n).
    Assumptions and limitations: the command read at a sample is the one held over the period
        that just ended (true of every controller here: their force is a discrete state), and it
        reached the plant as force / model_mass_kg; whatever else moved the velocity, the
        actuator's lag or clipping included, is read as bias plus white noise.

    At t = k T (k >= 1) the increment y = (v_k - v_{k-1}) / T - u_{k-1} / m measures b + a,
    with a the period's white acceleration; b_hat+ = b_hat + K (y - b_hat), K the steady gain
    of models/sensing.random_walk_gain. The same model as the camera's augmented filter
    (VelocityEstimator with a bias estimate) with p and v known: only b is left to estimate.
    At t = 0 the command read is the one just computed for [0, T), which has not acted yet: that
    update only records v_0. The updates are on the controller's grid (k T from 0), so that they
    are simultaneous with its samples and read the command held before them: a grid offset by
    one period (T + k T) lands a rounding error away from k T in some samples, which then read
    the new command instead (a test with a ramped command found a bias of 0.4 R T / m).
    Not Drake's LinearSystem, which has no such first sample.
    """

    def __init__(self, bias_estimate, n_axes, period_s, model_mass_kg):
        super().__init__()
        n, T, m = n_axes, period_s, model_mass_kg
        K = random_walk_gain(
            bias_estimate.walk_m_s2_per_sqrt_s, bias_estimate.acceleration_std_m_s2, T
        )
        eye, zero = np.eye(n), np.zeros((n, n))
        # x = [v_prev, b_hat], w = [x1, x2, u]: x+ = A x + B w
        self._A = np.block([[zero, zero], [-K / T * eye, (1.0 - K) * eye]])
        self._B = np.block([[zero, eye, zero], [zero, K / T * eye, -K / m * eye]])
        self._n = n
        self._state_port = self.DeclareVectorInputPort("state", 2 * n)
        self._force_port = self.DeclareVectorInputPort("force_command", n)
        self._index = self.DeclareDiscreteState(2 * n)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)
        self._first_sample_before_s = 0.5 * period_s
        self.DeclareVectorOutputPort(
            "bias_acceleration",
            n,
            lambda context, out: out.SetFromVector(
                context.get_discrete_state(self._index).value()[n:]
            ),
            {self.xd_ticket()},
        )
        self.set_name("bias_filter")

    def _update(self, context, discrete_state):
        x = context.get_discrete_state(self._index).value()
        state = self._state_port.Eval(context)
        if context.get_time() < self._first_sample_before_s:
            discrete_state.set_value(self._index, np.concatenate([state[self._n :], x[self._n :]]))
            return
        w = np.concatenate([state, self._force_port.Eval(context)])
        discrete_state.set_value(self._index, self._A @ x + self._B @ w)

    def initial_estimate(self, position_m, velocity_m_s):
        """The filter's state at t = 0: the previous velocity is the initial one, no bias."""
        return np.concatenate([velocity_m_s, np.zeros(self._n)])
