"""Thruster PWM (paper 2.2) and the servo fans, against independent truths.

Truths: the commanded impulse sum_k clip(F(kT), +-F_max) T written out here from the command's
closed form; the plant's own integral of the applied force (a Drake Integrator, a continuous
state, at accuracy 1e-10) and a fine midpoint sampling of the force output; the off instant
kT + |F| T / F_max by hand; m = I / (Isp g0); the first-order lag's closed-form step response.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.common.yaml import yaml_load_typed
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Integrator,
    LogVectorOutput,
    Sine,
)

from ppc_drake.models.actuators import (
    ServoFans,
    Thruster,
    ThrusterSet,
    propellant_mass_kg,
    pwm_on_times,
    side_minimum_impulse_n_s,
    side_minimum_on_time_s,
    side_thrust_n,
)
from ppc_drake.simulation.simulator import advance_exactly
from ppc_drake.systems.servo_fans import ServoFanActuator
from ppc_drake.systems.thruster_pwm import ThrusterPwm

PERIOD = 0.1
F_MAX = 0.01  # N per direction: two 5 mN thrusters
BIT = 1e-4  # N s: the pair's minimum impulse bit, 2 x 5e-5
T_MIN = 0.01  # s: minimum on-time, 5e-5 N s / 5 mN
ISP_G0 = 65.0 * 9.80665  # m/s
ACCURACY = 1e-10
ISOLATION = 0.01 * ACCURACY  # Drake's witness isolation window at this accuracy

# Commands F(t) = amplitude sin(omega t + phase) + offset per axis (N), below and above F_max.
COMMANDS = {
    "constant_below": dict(amplitude=[0.0, 0.0, 0.0], offset=[0.004, -0.0072, 0.0003]),
    "constant_above": dict(amplitude=[0.0, 0.0, 0.0], offset=[0.03, -0.015, 0.012]),
    "sine_below": dict(amplitude=[0.008, 0.0095, 0.0006], offset=[0.0, 0.0005, 0.0]),
    "sine_above": dict(amplitude=[0.025, 0.012, 0.004], offset=[0.0, 0.0, 0.009]),
}
OMEGA = np.array([0.7, 0.3, 1.1])  # rad/s
PHASE = np.array([0.3, 1.0, 2.0])  # rad


def command_at(name, t):
    c = COMMANDS[name]
    return np.asarray(c["amplitude"]) * np.sin(OMEGA * t + PHASE) + np.asarray(c["offset"])


def commanded_impulse(name, n_periods):
    """Cumulative clip(F(kT)) T after each period k = 0..n-1, (n, 3) in N s."""
    t = np.arange(n_periods)[:, None] * PERIOD
    return np.cumsum(np.clip(command_at(name, t), -F_MAX, F_MAX) * PERIOD, axis=0)


def build(name):
    """Command -> ThrusterPwm -> Integrator of the force; loggers at the period starts."""
    c = COMMANDS[name]
    builder = DiagramBuilder()
    sine = builder.AddSystem(Sine(np.asarray(c["amplitude"]), OMEGA, PHASE))
    offset = builder.AddSystem(ConstantVectorSource(np.asarray(c["offset"])))
    command = builder.AddSystem(Adder(2, 3))
    builder.Connect(sine.get_output_port(0), command.get_input_port(0))
    builder.Connect(offset.get_output_port(), command.get_input_port(1))
    pwm = builder.AddNamedSystem("pwm", ThrusterPwm(ThrusterSet()))
    builder.Connect(command.get_output_port(), pwm.GetInputPort("force_command"))
    integral = builder.AddNamedSystem("force_integral", Integrator(3))
    builder.Connect(pwm.GetOutputPort("force"), integral.get_input_port())
    # Publishes at kT see the values just before the period-k events: the cumulative values
    # after k periods.
    impulse_log = LogVectorOutput(pwm.GetOutputPort("impulse_n_s"), builder, PERIOD)
    on_time_log = LogVectorOutput(pwm.GetOutputPort("on_time_s"), builder, PERIOD)
    integral_log = LogVectorOutput(integral.get_output_port(), builder, PERIOD)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_context().SetAccuracy(ACCURACY)
    simulator.get_mutable_integrator().set_target_accuracy(ACCURACY)
    simulator.Initialize()
    return diagram, pwm, simulator, (impulse_log, on_time_log, integral_log)


def per_axis(impulse_per_thruster):
    """Signed impulse per axis (N s) from the per-thruster outputs, in the paper set's order
    (+X, +X, -X, -X, +Y, ...)."""
    impulse = np.asarray(impulse_per_thruster)
    x = impulse.reshape((3, 2, 2) + impulse.shape[1:])
    return x[:, 0].sum(axis=1) - x[:, 1].sum(axis=1)


def test_pwm_arithmetic_by_hand():
    """Duty 0.4, saturation, and a sub-minimum impulse carried until it reaches the bit."""
    ts = ThrusterSet()
    sides, t_min = side_thrust_n(ts), side_minimum_on_time_s(ts)
    assert_allclose(sides, F_MAX, rtol=1e-15)
    assert_allclose(t_min, T_MIN, rtol=1e-12)
    assert_allclose(side_minimum_impulse_n_s(ts), BIT, rtol=1e-12)
    on, side, carry = pwm_on_times(
        [0.004, -0.02, 0.0006],
        [0.0, 0.0, 0.0],
        side_thrust=sides,
        side_min_on_time=t_min,
        period_s=PERIOD,
    )
    # x: 0.004 N x 0.1 s / 0.01 N = 0.04 s on the + side; y: clipped, whole period on the - side,
    # the clipped 0.001 N s dropped; z: 6e-5 N s < 1e-4 N s, not fired, carried.
    assert_allclose(on, [0.04, 0.1, 0.0], rtol=1e-12)
    assert side.tolist() == [1, 0, 1]
    assert_allclose(carry, [0.0, 0.0, 6e-5], atol=1e-18)
    on, side, carry = pwm_on_times(
        [0.004, -0.02, 0.0006], carry, side_thrust=sides, side_min_on_time=t_min, period_s=PERIOD
    )
    assert_allclose(on, [0.04, 0.1, 0.012], rtol=1e-12)  # z: 1.2e-4 N s fires for 12 ms
    assert_allclose(carry, 0.0, atol=1e-18)


def advancer(driver, simulator, pwm):
    """AdvanceTo through advance_exactly, or the plain Simulator (the witness alone switches)."""
    if driver == "advance_exactly":
        return lambda t: advance_exactly(simulator, [pwm], t)
    return simulator.AdvanceTo


@pytest.mark.parametrize(
    "name, driver",
    [(name, "advance_exactly") for name in sorted(COMMANDS)] + [("sine_below", "witness_only")],
)
def test_delivered_impulse_follows_command_within_one_bit(name, driver):
    """Over 300 periods the delivered impulse, read three ways (the PWM's cumulative outputs,
    the plant-side integral of `force`, and the commanded sum), agrees: the first two to
    1e-12 N s (the same pulses), and with the command within one minimum impulse bit per axis
    after every period. Saturated periods deliver exactly F_max T."""
    n = 300
    diagram, pwm, simulator, logs = build(name)
    advancer(driver, simulator, pwm)(n * PERIOD)
    root = simulator.get_context()
    impulse_log, on_time_log, integral_log = (log.FindLog(root) for log in logs)
    # Samples at t = 0, T, ..., nT: cumulative after 0..n periods.
    assert_allclose(impulse_log.sample_times(), np.arange(n + 1) * PERIOD, atol=1e-12)
    delivered = per_axis(impulse_log.data())[:, 1:].T
    integral = integral_log.data()[:, 1:].T
    commanded = commanded_impulse(name, n)
    assert_allclose(integral, delivered, rtol=0, atol=1e-12)
    error = np.abs(delivered - commanded)
    assert np.all(error <= BIT * (1 + 1e-9)), f"max |error| = {error.max(axis=0)} N s"
    print(
        f"{name}, {driver}: max |delivered - commanded| = {error.max(axis=0)} N s, "
        f"|integral - outputs| <= {np.abs(integral - delivered).max():.2g} N s"
    )
    # Saturation per direction: no period delivers more than F_max T; a saturated constant
    # command delivers exactly F_max T every period.
    per_period = np.diff(np.vstack([np.zeros(3), delivered]), axis=0)
    assert np.all(np.abs(per_period) <= F_MAX * PERIOD * (1 + 1e-12))
    if name == "constant_above":
        assert_allclose(
            per_period,
            np.sign(COMMANDS[name]["offset"]) * F_MAX * PERIOD * np.ones_like(per_period),
            rtol=1e-9,
        )
    # Every pulse lasts at least the minimum on-time (or the thrusters stay off).
    pulses = np.diff(on_time_log.data(), axis=1)
    assert np.all((pulses < 1e-12) | (pulses >= T_MIN * (1 - 1e-9)))


@pytest.mark.parametrize("name", ["sine_below", "sine_above"])
def test_force_sampled_finely_integrates_to_delivered_impulse(name):
    """Midpoint samples of `force` every 0.5 ms over 20 periods: the Riemann sum is the
    delivered impulse within F_max x dt per switch observed (a sample straddles each switch),
    an integral independent of the PWM's own accounting."""
    n, dt = 20, 5e-4
    diagram, pwm, simulator, _ = build(name)
    root = simulator.get_context()
    force_port = pwm.GetOutputPort("force")
    samples = []
    for t in (np.arange(round(n * PERIOD / dt)) + 0.5) * dt:
        advance_exactly(simulator, [pwm], t)
        samples.append(force_port.Eval(pwm.GetMyContextFromRoot(root)))
    samples = np.array(samples)
    advance_exactly(simulator, [pwm], n * PERIOD)
    delivered = per_axis(pwm.GetOutputPort("impulse_n_s").Eval(pwm.GetMyContextFromRoot(root)))
    switches = np.sum(np.abs(np.diff(samples, axis=0)) > 0, axis=0) + 1
    print(
        f"{name}: |sampled integral - delivered| = "
        f"{np.abs(samples.sum(axis=0) * dt - delivered)} N s, bound {switches * F_MAX * dt}"
    )
    assert np.all(np.abs(samples.sum(axis=0) * dt - delivered) <= switches * F_MAX * dt)
    assert np.all(np.abs(delivered - commanded_impulse(name, n)[-1]) <= BIT * (1 + 1e-9))


@pytest.mark.parametrize("driver", ["advance_exactly", "witness_only"])
def test_off_instants_are_exact_and_steps_are_few(driver):
    """Constant +0.004 N on x: on from kT to kT + 0.04 s. 1e-9 s before the off instant the
    +X pair is on (force 0.01 N), 1e-9 s after it is off. With advance_exactly the cumulative
    on-time is 0.04 s per period to rounding (1e-14 s) and a period takes at most 5 steps on
    average (period start and its margin step, the x and y off instants, z's every few
    periods); the witness alone switches within its isolation window plus 64 ulps, with more
    steps (its bisection; printed), still far fewer than a tick fine enough for that."""
    diagram, pwm, simulator, logs = build("constant_below")
    root = simulator.get_context()
    advance = advancer(driver, simulator, pwm)
    force = pwm.GetOutputPort("force")
    on = pwm.GetOutputPort("thruster_on")
    for k in (3, 4, 17):
        t_off = k * PERIOD + 0.04
        advance(t_off - 1e-9)
        context = pwm.GetMyContextFromRoot(root)
        assert force.Eval(context)[0] == pytest.approx(F_MAX, rel=1e-15)
        assert on.Eval(context)[:4].tolist() == [1.0, 1.0, 0.0, 0.0]
        advance(t_off + 1e-9)
        assert force.Eval(pwm.GetMyContextFromRoot(root))[0] == 0.0
        assert on.Eval(pwm.GetMyContextFromRoot(root))[:4].tolist() == [0.0, 0.0, 0.0, 0.0]
    n = 100
    steps_before = simulator.get_num_steps_taken()
    t_start = root.get_time()
    advance(n * PERIOD)
    steps = simulator.get_num_steps_taken() - steps_before
    steps_per_period = steps / (n * PERIOD - t_start) * PERIOD
    # Cumulative on-time of a +X thruster after k periods against 0.04 k: a late switch-off
    # overshoots by its lateness, which the carry takes off the next pulse, so the cumulative
    # error is the latest lateness. Rounding of sums of ~4 s: 1e-14 s.
    cumulative = logs[1].FindLog(root).data()[0]
    lateness = cumulative - 0.04 * np.arange(len(cumulative))
    print(
        f"{driver}: {steps_per_period:.2f} steps per period, cumulative on-time - 0.04 k in "
        f"[{lateness.min():.3g}, {lateness.max():.3g}] s"
    )
    if driver == "advance_exactly":
        assert steps_per_period <= 5.0
        assert np.all(np.abs(lateness) <= 1e-14)
    else:
        margin = 64 * np.spacing(10.0)  # the witness's zero is 64 ulps after the off instant
        assert np.all((lateness >= -1e-14) & (lateness <= ISOLATION + margin + 1e-14))
        assert steps_per_period <= 60.0


def test_propellant_is_total_impulse_over_isp_g0():
    """m = sum of the thrusters' impulses / (Isp g0), Isp = 65 s. 100 saturated periods: the
    +X, -Y and +Z pairs (6 thrusters of 5 mN) on for 10 s each, 0.3 N s."""
    diagram, pwm, simulator, _ = build("constant_above")
    advance_exactly(simulator, [pwm], 100 * PERIOD)
    context = pwm.GetMyContextFromRoot(simulator.get_context())
    impulse = pwm.GetOutputPort("impulse_n_s").Eval(context)
    propellant = pwm.GetOutputPort("propellant_kg").Eval(context)[0]
    assert_allclose(impulse.sum(), 6 * 0.005 * 10.0, rtol=1e-12)
    assert_allclose(propellant, 0.3 / ISP_G0, rtol=1e-12)
    assert_allclose(propellant_mass_kg(impulse.sum(), 65.0), propellant, rtol=1e-15)


def test_thruster_set_from_yaml_two_axes_one_sided():
    """A set loaded with yaml_load_typed: two axes, only +X (one 10 mN thruster) and -Y. A
    command of +0.006 N on x fires 0.06 s; -0.003 N on y fires 0.03 s; the other directions
    have no thruster, so commands toward them deliver nothing. Off-axis is rejected."""
    ts = yaml_load_typed(
        schema=ThrusterSet,
        data="""
        thrusters: [{direction: [1, 0], thrust_n: 0.01}, {direction: [0, -1], thrust_n: 0.005}]
        min_impulse_bit_n_s: 5e-5
    """,
    )
    for command, expected in (([0.006, -0.003], [0.006, -0.003]), ([-0.006, 0.003], [0.0, 0.0])):
        builder = DiagramBuilder()
        source = builder.AddSystem(ConstantVectorSource(command))
        pwm = builder.AddSystem(ThrusterPwm(ts))
        builder.Connect(source.get_output_port(), pwm.GetInputPort("force_command"))
        integral = builder.AddSystem(Integrator(2))
        builder.Connect(pwm.GetOutputPort("force"), integral.get_input_port())
        simulator = Simulator(builder.Build())
        simulator.get_mutable_context().SetAccuracy(1e-10)
        simulator.Initialize()
        advance_exactly(simulator, [pwm], 10 * PERIOD)
        delivered = integral.get_output_port().Eval(
            integral.GetMyContextFromRoot(simulator.get_context())
        )
        assert_allclose(delivered, np.array(expected) * 10 * PERIOD, atol=1e-15)
    with pytest.raises(ValueError, match="unit vector along"):
        ThrusterPwm(ThrusterSet(thrusters=[Thruster(direction=[0.6, 0.8, 0.0])]))


def test_servo_fans_lag_and_saturate():
    """Step of 2 N on x (above the 0.5 N limit) and -0.2 N on y: thrust = u_sat (1 - e^(-t/tau)),
    tau = 0.2 s, checked at t = tau and 5 tau to the integrator's accuracy."""
    fans = ServoFans()
    builder = DiagramBuilder()
    command = builder.AddSystem(ConstantVectorSource([2.0, -0.2]))
    actuator = builder.AddSystem(ServoFanActuator(fans, 2))
    builder.Connect(command.get_output_port(), actuator.GetInputPort("force_command"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_context().SetAccuracy(1e-10)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    saturated = np.array([fans.thrust_limit_n, -0.2])
    for t in (fans.time_constant_s, 5 * fans.time_constant_s):
        simulator.AdvanceTo(t)
        thrust = actuator.GetOutputPort("force").Eval(
            actuator.GetMyContextFromRoot(simulator.get_context())
        )
        assert_allclose(thrust, saturated * (1 - np.exp(-t / fans.time_constant_s)), atol=1e-8)


class _NeverDue(LeafSystem):
    """A PWM whose off instant (0.05 s) never closes anything: a broken bookkeeping."""

    def next_off_time_s(self, context):
        return 0.05

    def switch_off_due(self, context):
        return False


def test_an_off_instant_that_closes_nothing_is_an_error_not_an_endless_loop():
    """advance_exactly stops at 0.05 s; there nothing closes and the next stop is 0.05 s again:
    it raises, naming the instant, instead of asking for the same stop forever."""
    pwm = _NeverDue()
    simulator = Simulator(pwm)
    simulator.Initialize()
    with pytest.raises(RuntimeError, match="no pulse due at its off instant t=0.05"):
        advance_exactly(simulator, [pwm], 1.0)
    assert simulator.get_context().get_time() == 0.05
