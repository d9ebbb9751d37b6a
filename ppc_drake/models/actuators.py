"""Actuators (paper 2.2-2.3, docs/model.md §6): the thrusters and their PWM arithmetic, the
table's servo fans, and the force each can deliver.

The dataclasses are the scenario's `thrusters` and `servo_fans` groups. The functions are the
PWM arithmetic that systems/thruster_pwm.py calls at its events, kept here so it can be tested
alone.
"""

import dataclasses as dc

import numpy as np

from ppc_drake.models.constants import STANDARD_GRAVITY_M_S2


@dc.dataclass
class Thruster:
    """One on/off thruster through the centre of mass."""

    # Unit vector of the force the thruster applies to the spacecraft, in the body (= orbit)
    # frame; it must lie along one axis (the PWM drives each axis by its own thrusters).
    direction: list[float] = dc.field(default_factory=lambda: [1.0, 0.0, 0.0])
    thrust_n: float = 0.005


def _paper_thrusters():
    """The paper's 12 cold-gas thrusters: two of 0.005 N per direction on +-X, +-Y, +-Z."""
    thrusters = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            direction = [0.0, 0.0, 0.0]
            direction[axis] = sign
            thrusters += [Thruster(direction=list(direction), thrust_n=0.005) for _ in range(2)]
    return thrusters


@dc.dataclass
class ThrusterSet:
    """The on/off thrusters and their pulse-width modulation (paper 2.2: n-butane cold gas)."""

    thrusters: list[Thruster] = dc.field(default_factory=_paper_thrusters)
    # Smallest impulse one thruster delivers reliably, in N s: it sets the minimum on-time
    # min_impulse_bit_n_s / thrust_n (10 ms for 5 mN here). Ours: the paper gives none; 10 ms is
    # a typical minimum on-time of small cold-gas solenoid valves (5-10 ms), so 5 mN x 10 ms.
    min_impulse_bit_n_s: float = 5e-5
    # n-butane cold gas, vacuum: NASA Ames, "State-of-the-Art of Small Spacecraft Technology",
    # ch. 4 Propulsion, Table 4-1 gives 65-70 s for cold gas (GN2/butane). We take the low end,
    # 65 s: a 5 mN butane thruster runs at the propellant's low vapour pressure with a small
    # nozzle, so it does not reach the ideal, and the low end does not understate propellant use.
    specific_impulse_s: float = 65.0
    pwm_period_s: float = 0.1  # one on-time per axis per period, from the period start


@dc.dataclass
class ServoFans:
    """Servo-fan thrusters of the air-bearing table (paper 2.3, 6): values are ours, none given.

    Thrust = command, saturated at +-thrust_limit_n per axis, through a first-order lag.
    0.5 N per axis: the air-bearing path needs at most about 300 kg x 1.2e-4 m/s^2 ~ 0.04 N
    (y_r'' of a 1 m circle in 570 s), so 0.5 N leaves over 10x margin for the learning transient
    and table slope, and is what a few small ducted fans deliver. 0.2 s: the spin-up of a small
    fan's rotor (its inertia against the motor torque), a few tenths of a second.
    """

    thrust_limit_n: float = 0.5
    time_constant_s: float = 0.2


def thruster_axes(thruster_set):
    """(axis index, sign +-1) of each thruster; raises ValueError for a direction off the axes."""
    directions = np.array([t.direction for t in thruster_set.thrusters], dtype=float)
    if directions.ndim != 2 or len(directions) == 0:
        raise ValueError("thrusters: need at least one, all with the same number of axes")
    axes = np.argmax(np.abs(directions), axis=1)
    signs = np.sign(directions[np.arange(len(directions)), axes])
    aligned = np.zeros_like(directions)
    aligned[np.arange(len(directions)), axes] = signs
    if not np.allclose(directions, aligned, atol=1e-12):
        raise ValueError("thrusters: each direction must be a unit vector along +-X, +-Y or +-Z")
    return axes, signs


def thrust_matrix(thruster_set):
    """(n_axes, N) matrix whose column i is thruster i's force when on, in N."""
    directions = np.array([t.direction for t in thruster_set.thrusters], dtype=float)
    return (directions * np.array([t.thrust_n for t in thruster_set.thrusters])[:, None]).T


def side_thrust_n(thruster_set):
    """(n_axes, 2) total thrust of the thrusters pushing [-axis, +axis], in N (F_max per side)."""
    axes, signs = thruster_axes(thruster_set)
    n_axes = len(thruster_set.thrusters[0].direction)
    thrust = np.array([t.thrust_n for t in thruster_set.thrusters])
    sides = np.zeros((n_axes, 2))
    np.add.at(sides, (axes, (signs > 0).astype(int)), thrust)
    return sides


def side_minimum_on_time_s(thruster_set):
    """(n_axes, 2) minimum on-time of each side's set, in s: the longest of its thrusters'."""
    axes, signs = thruster_axes(thruster_set)
    n_axes = len(thruster_set.thrusters[0].direction)
    t_min = thruster_set.min_impulse_bit_n_s / np.array(
        [t.thrust_n for t in thruster_set.thrusters]
    )
    sides = np.zeros((n_axes, 2))
    np.maximum.at(sides, (axes, (signs > 0).astype(int)), t_min)
    return sides


def side_minimum_impulse_n_s(thruster_set):
    """(n_axes, 2) impulse of each side's set fired for its minimum on-time, in N s.

    This is the bound of the per-axis error between commanded and delivered impulse
    (1e-4 N s for the paper's set: two 5 mN thrusters for 10 ms).
    """
    return side_thrust_n(thruster_set) * side_minimum_on_time_s(thruster_set)


def pwm_on_times(force_command_n, carry_n_s, *, side_thrust, side_min_on_time, period_s):
    """One period's (on_time_s, side) per axis and the new carry (N s), from the command.

    The command is clipped at the side's F_max; the impulse to deliver is command x period plus
    the carry. It is fired by the set on its side for |impulse| / F_max (duty <= 1); an on-time
    shorter than the set's minimum is not fired and stays in the carry. What saturation cuts from
    the command is dropped, not carried, so the carry never exceeds one minimum impulse bit.
    side is 1 for the +axis set, 0 for the -axis set.
    """
    force = np.clip(np.asarray(force_command_n, dtype=float), -side_thrust[:, 0], side_thrust[:, 1])
    impulse = force * period_s + np.asarray(carry_n_s, dtype=float)
    positive = impulse >= 0.0
    side = positive.astype(int)
    f_max = np.where(positive, side_thrust[:, 1], side_thrust[:, 0])
    # A side without thrusters (F_max = 0) fires nothing: divide by inf instead of 0.
    on_time = np.minimum(np.abs(impulse) / np.where(f_max > 0.0, f_max, np.inf), period_s)
    on_time = np.where(
        on_time >= np.where(positive, side_min_on_time[:, 1], side_min_on_time[:, 0]), on_time, 0.0
    )
    carry = impulse - np.where(positive, 1.0, -1.0) * f_max * on_time
    return on_time, side, carry


def propellant_mass_kg(total_impulse_n_s, specific_impulse_s):
    """Propellant used for a total impulse, m = I / (Isp g0), in kg."""
    return np.asarray(total_impulse_n_s) / (specific_impulse_s * STANDARD_GRAVITY_M_S2)


def force_limits_n(thruster_set, servo_fans, n_axes):
    """(n_axes, 2) largest force the actuators deliver along [-axis, +axis] (N).

    None if the actuators are ideal.
    """
    if thruster_set is not None:
        return side_thrust_n(thruster_set)[:n_axes]
    if servo_fans is not None:
        return np.full((n_axes, 2), servo_fans.thrust_limit_n)
    return None
