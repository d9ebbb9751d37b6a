"""The compiled PWM bookkeeping (models/pwm_compiled.py) against its references.

Truths: models/actuators.pwm_on_times, the numpy reference of the on-times; the pulses'
closing and the per-thruster plan worked out by hand for the paper's 12 thrusters (+X, +X, -X,
-X, +Y, ...: two 5 mN per direction). The System around them is held to the plant's integral
of its force in tests/systems/test_thruster_pwm.py.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from ppc_drake.models import pwm_compiled
from ppc_drake.models.actuators import (
    Thruster,
    ThrusterSet,
    pwm_on_times,
    side_minimum_on_time_s,
    side_thrust_n,
    thrust_matrix,
    thruster_axes,
)

PERIOD = 0.1
PAPER = ThrusterSet()
# Only +X (10 mN) and -Y (5 mN): the other two sides have no thruster, F_max = 0.
ONE_SIDED = ThrusterSet(
    thrusters=[Thruster(direction=[1.0, 0.0], thrust_n=0.01), Thruster([0.0, -1.0], 0.005)]
)


def _sides(ts):
    return side_thrust_n(ts), side_minimum_on_time_s(ts)


def _cases(n_axes, rng):
    """Commands (N) and carries (N s): inside, beyond and at the limits, below the minimum
    bit, exactly zero, and non-finite."""
    special = [0.0, 1e-4, -1e-4, 0.0099, 0.01, -0.01, 0.02, -0.5, 6e-4, np.inf, -np.inf, np.nan]
    cases = []
    for f in special:
        for c in (0.0, 6e-5, -6e-5, 9.99e-5, np.nan):
            cases.append((np.full(n_axes, f), np.full(n_axes, c)))
    for _ in range(300):
        cases.append((rng.uniform(-0.03, 0.03, n_axes), rng.uniform(-1e-4, 1e-4, n_axes)))
    return cases


@pytest.mark.parametrize("ts", [PAPER, ONE_SIDED], ids=["paper", "one-sided"])
def test_on_times_are_the_reference_to_the_bit(ts):
    """The same operations in the same order: equal to the bit, NaN where it is NaN."""
    sides, t_min = _sides(ts)
    n_axes = sides.shape[0]
    for force, carry in _cases(n_axes, np.random.default_rng(3)):
        expected = pwm_on_times(
            force, carry, side_thrust=sides, side_min_on_time=t_min, period_s=PERIOD
        )
        got = pwm_compiled.on_times(force, carry, sides, t_min, PERIOD)
        for e, g in zip(expected, got):
            assert_array_equal(g, e)


def test_close_by_hand():
    """At t = 10.05 s, pulses of the period started at 10.0 s: +X pair planned 0.04 s (due at
    10.04: closed 0.01 s late, 2 x 5 mN x 0.01 s = 1e-4 N s overshoot taken from x's carry),
    -Y pair planned 0.07 s (not due: left open unless every pulse is closed)."""
    thrust = np.ascontiguousarray(thrust_matrix(PAPER))
    length = np.zeros(12)
    length[[0, 1]] = 0.04
    length[[6, 7]] = 0.07
    on_time, carry = np.full(12, 1.0), np.array([2e-4, 0.0, 0.0])
    closed, on, left, new_carry = pwm_compiled.close(
        10.0, length, on_time, carry, thrust, 10.05, True
    )
    assert closed
    assert_allclose(on[[0, 1]], 1.05, rtol=1e-15)
    assert_array_equal(on[2:], 1.0)
    assert_array_equal(left[[0, 1]], 0.0)
    assert_array_equal(left[[6, 7]], 0.07)
    assert_allclose(new_carry, [1e-4, 0.0, 0.0], atol=1e-17)
    assert_array_equal(length[[0, 1]], 0.04)  # the inputs are not written

    closed, on, left, new_carry = pwm_compiled.close(
        10.0, length, on_time, carry, thrust, 10.05, False
    )
    assert closed
    assert_allclose(on[[6, 7]], 1.05, rtol=1e-15)
    assert_array_equal(left, 0.0)
    # -Y closed 0.02 s early: it delivered 2 x 5 mN x 0.02 s less toward -Y, so y's carry
    # gains that much impulse toward -Y: -2e-4 N s.
    assert_allclose(new_carry, [1e-4, -2e-4, 0.0], atol=1e-17)

    closed, *_ = pwm_compiled.close(10.0, length, on_time, carry, thrust, 10.03, True)
    assert not closed


def test_fire_plans_each_thruster_from_its_axis():
    """A period start closes the open pulses, then fires the side of each axis's impulse: the
    reference's per-axis on-times, placed on that side's thrusters and zero on the other."""
    ts = PAPER
    sides, t_min = _sides(ts)
    thrust = np.ascontiguousarray(thrust_matrix(ts))
    axes, signs = thruster_axes(ts)
    thruster_side = (signs > 0).astype(np.int64)
    command = np.array([0.004, -0.02, 0.0006])
    length = np.zeros(12)
    length[[4, 5]] = 0.03  # +Y open since 0.0 s, planned to 0.03 s: closed at 0.1 s, 0.07 late
    on_time, length, carry = pwm_compiled.fire(
        0.1,
        0.0,
        length,
        np.zeros(12),
        np.zeros(3),
        command,
        thrust,
        axes,
        thruster_side,
        (sides, t_min, PERIOD),
    )
    assert_allclose(on_time[[4, 5]], 0.1, rtol=1e-15)
    # y's carry after closing: -2 x 5 mN x 0.07 s = -7e-4 N s; then y fires -0.02 N (clipped
    # to -0.01 N) x 0.1 s - 7e-4 N s: the whole period on the -Y side.
    expected_on, expected_side, expected_carry = pwm_on_times(
        command,
        [0.0, -7e-4, 0.0],
        side_thrust=sides,
        side_min_on_time=t_min,
        period_s=PERIOD,
    )
    assert_allclose(carry, expected_carry, atol=1e-17)
    assert expected_side.tolist() == [1, 0, 1]
    assert_allclose(length[[0, 1]], expected_on[0], rtol=1e-15)  # +X: 0.04 s
    assert_allclose(length[[6, 7]], 0.1, rtol=1e-15)  # -Y
    assert_array_equal(length[[2, 3, 4, 5, 8, 9, 10, 11]], 0.0)  # z's 6e-5 N s is carried


def test_shortest_pulses():
    """The earliest off instant among pulses shorter than the bound; inf without one."""
    assert pwm_compiled.shortest(np.array([0.0, 0.05, 0.02, 0.1]), 0.1) == 0.02
    assert pwm_compiled.shortest(np.array([0.0, 0.1]), 0.1) == np.inf
    assert pwm_compiled.shortest(np.array([np.nan, 0.03]), 0.1) == 0.03
    sides, t_min = _sides(PAPER)
    command, carry = np.array([0.004, 0.0, -0.0006]), np.array([0.0, 0.0, -6e-5])
    expected = pwm_on_times(
        command, carry, side_thrust=sides, side_min_on_time=t_min, period_s=PERIOD
    )[0]
    got = pwm_compiled.predicted_shortest(command, carry, (sides, t_min, PERIOD), 0.1)
    assert got == np.min(expected[expected > 0.0])  # z: 1.2e-4 N s fires 12 ms, x 40 ms
    assert_allclose(got, 0.012, rtol=1e-12)
