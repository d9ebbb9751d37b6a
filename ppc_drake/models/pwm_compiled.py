"""The thrusters' PWM bookkeeping compiled with numba, for systems/thruster_pwm.py's events.

models/actuators.pwm_on_times (numpy) stays the reference of the on-times, and
tests/models/test_pwm_compiled.py holds on_times() to it; the pulses' closing is checked there
by hand and, through the System, against the plant's integral of the force
(tests/systems/test_thruster_pwm.py). This module exists for speed alone (README, "Speed and
memory"): the PWM handles three or four events per 0.1 s period, each a dozen numpy calls on
3-axis and 12-thruster arrays, which cost a third of an orbit-pwm run in per-call overhead.

Arrays, per thruster: start (s, one for all: the period's), length (planned on-time, s, 0 =
off), on_time (closed pulses' total, s); per axis: carry (impulse commanded, not delivered, N s).
"""

import math

import numpy as np

from ppc_drake.models.compiled import compiled


@compiled
def on_times(force, carry, side_thrust, side_min_on_time, period_s):
    """models/actuators.pwm_on_times, the same operations axis by axis: (on_time_s, side, carry)."""
    n = force.size
    on_time, side, new_carry = np.empty(n), np.empty(n, np.int64), np.empty(n)
    for j in range(n):
        f = force[j]  # clipped as np.clip does: a NaN stays NaN
        if f < -side_thrust[j, 0]:
            f = -side_thrust[j, 0]
        if f > side_thrust[j, 1]:
            f = side_thrust[j, 1]
        impulse = f * period_s + carry[j]
        positive = impulse >= 0.0
        f_max = side_thrust[j, 1] if positive else side_thrust[j, 0]
        on = abs(impulse) / (f_max if f_max > 0.0 else math.inf)
        if on > period_s:
            on = period_s
        t_min = side_min_on_time[j, 1] if positive else side_min_on_time[j, 0]
        if not on >= t_min:  # a NaN fires nothing, as np.where(nan >= t_min, ...) does
            on = 0.0
        on_time[j], side[j] = on, 1 if positive else 0
        new_carry[j] = impulse - (1.0 if positive else -1.0) * f_max * on
    return on_time, side, new_carry


@compiled
def close(start, length, on_time, carry, thrust, t, due_only):
    """Close at t the open pulses (due_only: those whose off instant is at or before t), adding
    their actual on-time t - start and taking what overshot the plan from the axis's carry.
    Returns (whether any closed, on_time, length, carry), new arrays."""
    n_axes, n_thrusters = thrust.shape
    on_time, length, carry = on_time.copy(), length.copy(), carry.copy()
    extra = np.zeros(n_thrusters)
    closed = False
    for i in range(n_thrusters):
        if length[i] > 0.0 and (not due_only or start + length[i] <= t):
            actual = t - start
            extra[i] = actual - length[i]
            on_time[i] += actual
            length[i] = 0.0
            closed = True
    if closed:
        for a in range(n_axes):
            overshoot = 0.0
            for i in range(n_thrusters):
                overshoot += thrust[a, i] * extra[i]
            carry[a] -= overshoot
    return closed, on_time, length, carry


@compiled
def fire(t, start, length, on_time, carry, command, thrust, axes, thruster_side, params):
    """A period start at t: close every open pulse, then plan each thruster's on-time from the
    command (N) and the carry. params: (side_thrust, side_min_on_time, period_s). Returns
    (on_time, length, carry)."""
    side_thrust, side_min_on_time, period_s = params
    _, on_time, length, carry = close(start, length, on_time, carry, thrust, t, False)
    axis_on_time, axis_side, carry = on_times(
        command, carry, side_thrust, side_min_on_time, period_s
    )
    for i in range(length.size):
        a = axes[i]
        length[i] = axis_on_time[a] if axis_side[a] == thruster_side[i] else 0.0
    return on_time, length, carry


@compiled
def shortest(on_time, below_s):
    """The shortest on-time in (0, below_s), or inf if there is none (s)."""
    best = math.inf
    for x in on_time:
        if x > 0.0 and x < below_s and x < best:
            best = x
    return best


@compiled
def predicted_shortest(command, carry, params, below_s):
    """shortest() of the on-times the next period start will plan from the command (N) and the
    carry (N s), both as they are now. params as fire()'s."""
    side_thrust, side_min_on_time, period_s = params
    axis_on_time, _, _ = on_times(command, carry, side_thrust, side_min_on_time, period_s)
    return shortest(axis_on_time, below_s)
