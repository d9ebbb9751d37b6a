"""The PWM arithmetic of models/actuators.py on a set whose sides differ, against hand values.

The paper's set (tests/systems/test_thruster_pwm.py) has equal thrusters on every side; here one
axis carries 0.25 N and 0.75 N thrusters on its + side and one 0.5 N thruster on its - side, so
that the side's F_max, its minimum on-time (the longest of its thrusters') and the minimum
impulse bit all differ per side. Every value is a dyadic fraction, so the arithmetic is exact
and the minimum on-time's edge can be hit exactly.
"""

from numpy.testing import assert_allclose, assert_array_equal
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from ppc_drake.models.actuators import (
    Thruster,
    ThrusterSet,
    pwm_on_times,
    side_minimum_impulse_n_s,
    side_minimum_on_time_s,
    side_thrust_n,
)
from ppc_drake.simulation.simulator import advance_exactly
from ppc_drake.systems.thruster_pwm import ThrusterPwm

BIT = 0.0625  # N s, the smallest impulse one thruster delivers reliably
PERIOD = 1.0  # s


def uneven_set():
    """+X: 0.25 N and 0.75 N (the weaker first); -X: 0.5 N. One axis."""
    return ThrusterSet(
        thrusters=[
            Thruster(direction=[1.0], thrust_n=0.25),
            Thruster(direction=[1.0], thrust_n=0.75),
            Thruster(direction=[-1.0], thrust_n=0.5),
        ],
        min_impulse_bit_n_s=BIT,
        pwm_period_s=PERIOD,
    )


def fire(command, carry, on_time, side, new_carry):
    """One period from `command` (N) and `carry` (N s): its on-time, side and carry, exactly."""
    ts = uneven_set()
    got = pwm_on_times(
        [command],
        [carry],
        side_thrust=side_thrust_n(ts),
        side_min_on_time=side_minimum_on_time_s(ts),
        period_s=PERIOD,
    )
    for value, expected in zip(got, ([on_time], [side], [new_carry])):
        assert_array_equal(value, expected)


def test_each_side_has_its_own_thrust_minimum_on_time_and_bit():
    """[-X, +X]: F_max 0.5 and 1.0 N; minimum on-time BIT / thrust of the side's slowest
    thruster, 0.0625 / 0.5 = 0.125 s and 0.0625 / 0.25 = 0.25 s (the 0.75 N thruster alone
    would allow 0.083 s, but the side fires together); the side's bit F_max t_min, 0.0625 and
    0.25 N s. Exact in binary."""
    ts = uneven_set()
    assert_array_equal(side_thrust_n(ts), [[0.5, 1.0]])
    assert_array_equal(side_minimum_on_time_s(ts), [[0.125, 0.25]])
    assert_array_equal(side_minimum_impulse_n_s(ts), [[0.0625, 0.25]])


def test_an_on_time_of_exactly_the_minimum_fires_and_a_shorter_one_is_carried():
    """+0.25 N for 1 s is 0.25 N s: 0.25 s of the + side's 1 N, exactly its minimum: fired, no
    carry. -0.0625 N: 0.125 s of the - side's 0.5 N, exactly its minimum: fired. +0.1875 N:
    0.1875 s < 0.25 s, not fired, 0.1875 N s carried; with +0.0625 N the next period the
    impulse is 0.25 N s and fires. Saturation: +3 N is clipped at 1 N (a whole period, the
    2 N s beyond dropped, not carried), -3 N at the - side's 0.5 N. All exact."""
    fire(0.25, 0.0, 0.25, 1, 0.0)
    fire(-0.0625, 0.0, 0.125, 0, 0.0)
    fire(0.1875, 0.0, 0.0, 1, 0.1875)
    fire(0.0625, 0.1875, 0.25, 1, 0.0)
    fire(3.0, 0.0, 1.0, 1, 0.0)
    fire(-3.0, 0.0, 1.0, 0, 0.0)
    # Carried toward the - side: -0.03125 N s of carry (below the side's 0.0625 N s bit) and
    # -0.0625 N of command make -0.09375 N s, 0.1875 s of 0.5 N (>= 0.125 s): fired, used up.
    fire(-0.0625, -0.03125, 0.1875, 0, 0.0)


def test_each_thruster_of_a_side_is_on_for_the_side_s_pulse_and_counts_its_own_thrust():
    """The set in Drake under a constant +0.1875 N: period 0 carries its 0.1875 N s (below the
    + side's 0.25 N s bit), period 1 fires 0.375 N s for 0.375 s, period 2 carries, period 3
    fires: after 4 periods each + thruster was on 0.75 s and the - one never. The thrusters'
    impulses are then 0.25 x 0.75 and 0.75 x 0.75 N s (each its own thrust), their sum is the
    plant-side integral of `force` (a Drake Integrator, exact for a piecewise-constant force
    whose switches are step ends) and propellant_kg is that sum over Isp g0, 65 x 9.80665 m/s
    (the standard gravity's defined value). Switches at step ends: round-off only, 1e-14."""
    builder = DiagramBuilder()
    command = builder.AddSystem(ConstantVectorSource([0.1875]))
    pwm = builder.AddSystem(ThrusterPwm(uneven_set(), switch_by_witness=False))
    builder.Connect(command.get_output_port(), pwm.GetInputPort("force_command"))
    integral = builder.AddSystem(Integrator(1))
    builder.Connect(pwm.GetOutputPort("force"), integral.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    advance_exactly(simulator, [pwm], 3.9)  # after period 3's pulse, before period 4 starts
    root = simulator.get_context()
    context = pwm.GetMyContextFromRoot(root)
    assert_allclose(pwm.GetOutputPort("on_time_s").Eval(context), [0.75, 0.75, 0.0], atol=1e-14)
    assert_allclose(
        pwm.GetOutputPort("impulse_n_s").Eval(context), [0.1875, 0.5625, 0.0], atol=1e-14
    )
    delivered = integral.get_output_port().Eval(integral.GetMyContextFromRoot(root))
    assert_allclose(delivered, [0.75], atol=1e-14)
    assert_allclose(
        pwm.GetOutputPort("propellant_kg").Eval(context), [0.75 / (65.0 * 9.80665)], rtol=1e-14
    )
