"""The cold-gas thrusters under pulse-width modulation (paper 2.2, docs/model.md §6.1)."""

import numpy as np
from pydrake.systems.framework import LeafSystem, UnrestrictedUpdateEvent, WitnessFunctionDirection

from ppc_drake.models import pwm_compiled
from ppc_drake.models.actuators import (
    STANDARD_GRAVITY_M_S2,
    side_minimum_on_time_s,
    side_thrust_n,
    thrust_matrix,
    thruster_axes,
)

# A pulse this close to the whole period is closed by the next period's event, not by the
# witness: isolating a zero that coincides with a timed event would only add steps.
_FULL_PULSE = 1.0 - 1e-9
_STOP_MARGIN_ULPS = 64


class ThrusterPwm(LeafSystem):
    """On/off thrusters fired each PWM period for |F| T / F_max of the commanded force (N).

    Ports:
        in  `force_command` (n_axes, N, body = orbit frame), read at each period start
        out `force` (n_axes, N, applied), `thruster_on` (0/1 per thruster), `on_time_s` and
            `impulse_n_s` (cumulative per thruster, s and N s), `propellant_kg` (1, kg)
    State (discrete): closed pulses' on-time (s), the open pulses' start and planned length
        (s), the per-axis carry of undelivered impulse (N s).
    Assumptions and limitations: thrusters along the axes through the centre of mass; thrust
        on or off with no rise time; the minimum impulse bit as a minimum on-time.

    Every pwm_period_s, from t = 0, the set of thrusters on the side of each axis's impulse
    (command x period + carry) turns on; it turns off after on_time = |impulse| / F_max (at most
    the period). Impulses below the set's minimum are not fired but carried to the next period,
    so the delivered impulse follows the (clipped) command within one minimum impulse bit.

    Off switching, exact: pydrake cannot override DoCalcNextUpdateTime, so a timed event at a
    state-dependent instant is not available, and a fine periodic tick would be both inexact and
    costly. Instead the off instants are step boundaries:
    - simulation/simulator.advance_exactly() drives the Simulator: it calls
      AdvanceTo(next off instant), which ends its last step exactly there, and closes the due
      pulses before the next step. Exact to the bit, about one step per off instant.
    - Without it, a witness function w = (earliest off instant) - t, with an unrestricted update
      that closes the pulses, still switches them: Drake isolates the zero within
      max(min step, 0.01 x accuracy) (1e-6 s at accuracy 1e-4), at the cost of its bisection,
      which approaches the zero from below (measured: about 6 extra steps per instant at
      accuracy 1e-4, 15 at 1e-10); the overshoot impulse is taken from the carry.
    Either way no integration step spans a switch, and the force output depends on discrete
    state only, so it is cached between events (no Python on the integrator's inner loop).
    The command is read at the period start as the pre-event value: a controller that updates
    at the same instants reaches the thrusters one period later, as a real PWM driver would.
    """

    def __init__(self, thruster_set, switch_by_witness=True):
        """switch_by_witness=False when advance_exactly() drives the Simulator: its stops make
        the witness redundant, and the witness is evaluated in Python at every step."""
        super().__init__()
        self._switch_by_witness = switch_by_witness
        self._thrust = np.ascontiguousarray(thrust_matrix(thruster_set))
        self._axes, signs = thruster_axes(thruster_set)
        self._thruster_side = (signs > 0).astype(np.int64)
        self._params = (
            side_thrust_n(thruster_set),
            side_minimum_on_time_s(thruster_set),
            float(thruster_set.pwm_period_s),
        )
        self._thrust_n = np.array([t.thrust_n for t in thruster_set.thrusters])
        self._exhaust_velocity = thruster_set.specific_impulse_s * STANDARD_GRAVITY_M_S2
        self._period = thruster_set.pwm_period_s
        n_axes, n_thrusters = self._thrust.shape
        self._command_port = self.DeclareVectorInputPort("force_command", n_axes)
        # Closed pulses' on-time (s); the open pulses' start (s) and planned on-time (s, 0 = off);
        # per axis the impulse commanded but not delivered (N s).
        self._on_time_index = self.DeclareDiscreteState(n_thrusters)
        # Before the first period fires at t = 0 the "open" period is the one before it.
        self._pulse_start_index = self.DeclareDiscreteState([-self._period])
        self._pulse_length_index = self.DeclareDiscreteState(n_thrusters)
        self._carry_index = self.DeclareDiscreteState(n_axes)
        # On the controllers' and loggers' grid (offset 0, same floating-point instants), so
        # that every period reads the command of the sample before: one period of delay, always.
        self.DeclarePeriodicUnrestrictedUpdateEvent(self._period, 0.0, self._fire)
        self._off_witness = self.MakeWitnessFunction(
            "thruster_off",
            WitnessFunctionDirection.kPositiveThenNonPositive,
            self._time_to_off,
            UnrestrictedUpdateEvent(self._switch_off),
        )
        state = {self.xd_ticket()}
        state_and_time = {self.xd_ticket(), self.time_ticket()}
        self.DeclareVectorOutputPort("force", n_axes, self._calc_force, state)
        self.DeclareVectorOutputPort("thruster_on", n_thrusters, self._calc_on, state)
        self.DeclareVectorOutputPort("on_time_s", n_thrusters, self._calc_on_time, state_and_time)
        self.DeclareVectorOutputPort("impulse_n_s", n_thrusters, self._calc_impulse, state_and_time)
        self.DeclareVectorOutputPort("propellant_kg", 1, self._calc_propellant, state_and_time)

    def DoGetWitnessFunctions(self, context):
        return [self._off_witness] if self._switch_by_witness else []

    def _pulses(self, context):
        start = context.get_discrete_state(self._pulse_start_index).get_value()[0]
        return start, context.get_discrete_state(self._pulse_length_index).get_value()

    def _write(self, state, on_time, start, length, carry):
        xd = state.get_mutable_discrete_state()
        xd.set_value(self._on_time_index, on_time)
        xd.set_value(self._pulse_start_index, [start])
        xd.set_value(self._pulse_length_index, length)
        xd.set_value(self._carry_index, carry)

    def _fire(self, context, state):
        start, length = self._pulses(context)
        t = context.get_time()
        on_time, length, carry = pwm_compiled.fire(
            t,
            start,
            length,
            context.get_discrete_state(self._on_time_index).get_value(),
            context.get_discrete_state(self._carry_index).get_value(),
            self._command_port.Eval(context),
            self._thrust,
            self._axes,
            self._thruster_side,
            self._params,
        )
        self._write(state, on_time, t, length, carry)

    def next_off_time_s(self, context):
        """The earliest off instant a witness isolates (s), or inf: full-period pulses excluded."""
        start, length = self._pulses(context)
        return start + pwm_compiled.shortest(length, _FULL_PULSE * self._period)

    def predicted_next_off_time_s(self, context):
        """The earliest off instant of the NEXT period (s), or inf if it fires no short pulse.

        The next period start reads the command held now (simultaneous events see pre-update
        values) and the carry left once the open pulses close exactly (as advance_exactly
        closes them), so its on-times are known before it starts.
        """
        t_next = self._pulses(context)[0] + self._period
        return t_next + pwm_compiled.predicted_shortest(
            self._command_port.Eval(context),
            context.get_discrete_state(self._carry_index).get_value(),
            self._params,
            _FULL_PULSE * self._period,
        )

    def next_period_start_s(self, context):
        """Just after the next period start (s), so that AdvanceTo there handles its event."""
        t_next = self._pulses(context)[0] + self._period
        return t_next + _STOP_MARGIN_ULPS * np.spacing(t_next)

    def _time_to_off(self, context):
        t_off = self.next_off_time_s(context)
        if not np.isfinite(t_off):
            return self._period  # any positive value: nothing to switch before the next period
        # Zero a few ulps after t_off, so that a step ending exactly at t_off (advance_exactly's
        # stop) does not trigger it; the witness alone still switches within its window.
        return t_off + _STOP_MARGIN_ULPS * np.spacing(t_off) - context.get_time()

    def _closed(self, context, t):
        """(on_time, length, carry) once the pulses due at t are closed, or None if none is due:
        then nothing is written, as writing the same state would still invalidate every cache
        downstream."""
        start, length = self._pulses(context)
        closed, on_time, length, carry = pwm_compiled.close(
            start,
            length,
            context.get_discrete_state(self._on_time_index).get_value(),
            context.get_discrete_state(self._carry_index).get_value(),
            self._thrust,
            t,
            True,
        )
        return (on_time, length, carry) if closed else None

    def _switch_off(self, context, event, state):
        closed = self._closed(context, context.get_time())
        if closed is not None:
            self._write(state, closed[0], self._pulses(context)[0], closed[1], closed[2])

    def switch_off_due(self, context):
        """Close, in this System's context, the pulses whose off instant is at or before now;
        whether any was."""
        closed = self._closed(context, context.get_time())
        if closed is None:
            return False
        on_time, length, carry = closed
        context.SetDiscreteState(self._on_time_index, on_time)
        context.SetDiscreteState(self._pulse_length_index, length)
        context.SetDiscreteState(self._carry_index, carry)
        return True

    def _open(self, context):
        return context.get_discrete_state(self._pulse_length_index).get_value() > 0.0

    def _on_time(self, context):
        start, length = self._pulses(context)
        elapsed = np.where(length > 0.0, context.get_time() - start, 0.0)
        return context.get_discrete_state(self._on_time_index).get_value() + elapsed

    def _calc_force(self, context, output):
        output.SetFromVector(self._thrust @ self._open(context))

    def _calc_on(self, context, output):
        output.SetFromVector(self._open(context).astype(float))

    def _calc_on_time(self, context, output):
        output.SetFromVector(self._on_time(context))

    def _calc_impulse(self, context, output):
        output.SetFromVector(self._thrust_n * self._on_time(context))

    def _calc_propellant(self, context, output):
        output.SetFromVector(
            [np.sum(self._thrust_n * self._on_time(context)) / self._exhaust_velocity]
        )
