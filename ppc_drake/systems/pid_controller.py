"""The PID baseline (paper 5, docs/model.md §5) as a discrete controller at the control period."""

from pydrake.systems.framework import LeafSystem

from ppc_drake.systems.safety_filter_state import SafetyFilterState


class DiscretePid(LeafSystem):
    """force = -m_nom (kp e_k + ki sum_{i<=k} e_i T + kd e'_k), sampled and held every period T.

    Drake's PidController integrates its error in continuous time; with a ZeroOrderHold after it
    the integral would still see the continuous error. This one samples e and e' = x2 - y_r'
    (velocity is measured) and accumulates the integral at the samples, as a digital PID does.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
        out `force` (n, N), held over each period; with a safety filter (pid-cbf) also
            `safety_filter` (systems/safety_filter_state.py)
    State (discrete): the force; the integral sum e_i T over the samples before the latest
        (m s); the latest sample's error (m) and time (s).
    Assumptions and limitations: the gains are per unit mass, scaled by nominal_mass_kg; no
        anti-windup and no saturation (the actuators saturate).
    """

    def __init__(self, pid_config, n_axes, period_s, safety_filter=None):
        super().__init__()
        self._gains = pid_config
        self._n = n_axes
        self._period = period_s
        self._state_port = self.DeclareVectorInputPort("state", 2 * n_axes)
        self._reference_port = self.DeclareVectorInputPort("reference", 3 * n_axes)
        self._force_index = self.DeclareDiscreteState(n_axes)
        self._integral_index = self.DeclareDiscreteState(n_axes)
        self._latest_error_index = self.DeclareDiscreteState(n_axes)
        self._latest_time_index = self.DeclareDiscreteState(1)
        # The periodic grid starts at 0, like the loggers', so that both fire at bit-identical
        # times; the initialization event makes the force right at t = 0 (loggers publish before
        # the t = 0 periodic update). The t = 0 periodic sample repeats it without counting e
        # twice; its inputs can differ (an estimator fed with the command sees the first one).
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._sample)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample)
        self.DeclareStateOutputPort("force", self._force_index)
        self._filter = (
            None if safety_filter is None else SafetyFilterState(self, safety_filter, n_axes)
        )

    def _sample(self, context, discrete_state):
        n, g, t = self._n, self._gains, context.get_time()
        x = self._state_port.Eval(context)
        ref = self._reference_port.Eval(context)
        e = x[:n] - ref[:n]
        e_dot = x[n:] - ref[n : 2 * n]
        integral_before = context.get_discrete_state(self._integral_index).get_value()
        latest_error = context.get_discrete_state(self._latest_error_index).get_value()
        latest_time = context.get_discrete_state(self._latest_time_index).get_value()[0]
        # A new sample: the previous one joins the integral (none at first: e = 0).
        if t > latest_time:
            integral_before = integral_before + latest_error * self._period
        integral = integral_before + e * self._period
        force = -g.nominal_mass_kg * (g.kp * e + g.ki * integral + g.kd * e_dot)
        if self._filter is not None:
            force = self._filter.apply(discrete_state, t, force, x, ref)
        discrete_state.set_value(self._force_index, force)
        discrete_state.set_value(self._integral_index, integral_before)
        discrete_state.set_value(self._latest_error_index, e)
        discrete_state.set_value(self._latest_time_index, [t])
