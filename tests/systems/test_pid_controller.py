"""The discrete PID baseline (paper 5, docs/model.md §5) and its stability claim.

Truth for DiscretePid: its documented recurrence written out by hand here,
    e_k = x1(kT) - y_r(kT),  ed_k = x2(kT) - y_r'(kT),  I_k = sum_{i<=k} e_i T,
    force_k = -m (kp e_k + ki I_k + kd ed_k),
sampled at t = 0 by the initialization event and then at t = T, 2T, ... and held in between.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import Simulator

from ppc_drake.scenario.schema import Pid
from ppc_drake.systems.pid_controller import DiscretePid

# Inputs in the package's layout: state = [x1 (n), x2 (n)], reference = [y_r, y_r', y_r''].
STATE_3 = np.array([1.0, -2.0, 0.5, 0.1, 0.0, -0.3])
REFERENCE_3 = np.array([0.2, -1.0, 0.0, 0.05, 0.4, -0.1, 9.0, 9.0, 9.0])  # y_r'' unused
STATE_2 = np.array([0.03, -0.01, 0.002, 0.0])
REFERENCE_2 = np.array([0.0, -0.02, 0.001, 0.001, 5.0, 5.0])


def expected_force(gains, errors, error_rates, period):
    """The recurrence above, for a sequence of samples (rows)."""
    integral = np.cumsum(np.asarray(errors) * period, axis=0)
    return -gains.nominal_mass_kg * (
        gains.kp * np.asarray(errors) + gains.ki * integral + gains.kd * np.asarray(error_rates)
    )


def make_pid(n_axes, period, state, reference, gains=None):
    gains = Pid() if gains is None else gains
    pid = DiscretePid(gains, n_axes, period)
    simulator = Simulator(pid)
    context = simulator.get_mutable_context()
    pid.GetInputPort("state").FixValue(context, state)
    pid.GetInputPort("reference").FixValue(context, reference)
    simulator.Initialize()
    return gains, pid, simulator, context


@pytest.mark.parametrize(
    "n_axes, state, reference", [(3, STATE_3, REFERENCE_3), (2, STATE_2, REFERENCE_2)]
)
@pytest.mark.parametrize("period", [0.1, 0.5])
def test_force_follows_recurrence_with_constant_inputs(n_axes, state, reference, period):
    """Constant inputs, so e_k and ed_k are constant and I_k = (k + 1) e T. The output at
    t = (k + 1/2) T (mid-interval, away from event times) is force_k. A few multiplications:
    rtol 1e-12."""
    gains, pid, simulator, context = make_pid(n_axes, period, state, reference)
    n = n_axes
    e = state[:n] - reference[:n]
    ed = state[n:] - reference[n : 2 * n]
    num = 6
    expected = expected_force(gains, [e] * num, [ed] * num, period)
    for k in range(num):
        simulator.AdvanceTo(k * period + 0.5 * period)
        force = pid.GetOutputPort("force").Eval(context)
        assert force.shape == (n,)
        assert_allclose(force, expected[k], rtol=1e-12, err_msg=f"sample k = {k}")


def test_force_is_held_between_samples_and_changes_at_multiples_of_period():
    """Evaluate inside each interval [kT, (k+1)T) at several times: constant within the
    interval (exactly: the output is a held discrete state), and the value of sample k. Then
    change the measured state at t = 0.25 (between samples): the output must not change until
    t = 0.3, where the new e enters both the P term and the integral. T = 0.1 s."""
    T = 0.1
    gains, pid, simulator, context = make_pid(3, T, STATE_3, REFERENCE_3)
    n = 3
    e_a = STATE_3[:n] - REFERENCE_3[:n]
    ed_a = STATE_3[n:] - REFERENCE_3[n : 2 * n]
    state_b = STATE_3 + np.array([0.5, -0.5, 1.0, 0.02, -0.01, 0.03])
    e_b = state_b[:n] - REFERENCE_3[:n]
    ed_b = state_b[n:] - REFERENCE_3[n : 2 * n]
    # Samples at t = 0, 0.1, 0.2 see state A; t = 0.3, 0.4, 0.5 see state B.
    expected = expected_force(gains, [e_a] * 3 + [e_b] * 3, [ed_a] * 3 + [ed_b] * 3, T)
    force_port = pid.GetOutputPort("force")
    for k in range(6):
        values = []
        for frac in (0.05, 0.5, 0.95):
            t = (k + frac) * T
            simulator.AdvanceTo(t)
            if k == 2 and frac == 0.5:
                pid.GetInputPort("state").FixValue(context, state_b)  # change at t = 0.25
            values.append(force_port.Eval(context).copy())
        for v in values:
            # rtol 1e-12: a few multiplications; the held value itself is bitwise constant.
            assert_allclose(v, expected[k], rtol=1e-12, err_msg=f"interval k = {k}")
        assert_allclose(values[1], values[0], rtol=0, atol=0)
        assert_allclose(values[2], values[0], rtol=0, atol=0)
    # Sanity of the setup: consecutive samples really differ (the integral grows), so the
    # constancy checks above can fail.
    assert np.all(np.abs(np.diff(expected, axis=0)) > 1e-6)


def test_gains_are_per_unit_mass():
    """Doubling nominal_mass_kg doubles the force (force = m x PID output, docs/model.md §5):
    compared with the recurrence at m = 600. rtol 1e-12."""
    gains = Pid(nominal_mass_kg=600.0)
    _, pid, simulator, context = make_pid(3, 0.1, STATE_3, REFERENCE_3, gains)
    simulator.AdvanceTo(0.05)
    e = STATE_3[:3] - REFERENCE_3[:3]
    ed = STATE_3[3:] - REFERENCE_3[3:6]
    expected = -600.0 * (gains.kp * e + gains.ki * e * 0.1 + gains.kd * ed)
    assert_allclose(pid.GetOutputPort("force").Eval(context), expected, rtol=1e-12)


# ---- docs/model.md §5: Routh-Hurwitz on the continuous loop m x'' = u,
# u = -(kp e + ki int e + kd e'):
# characteristic polynomial a3 s^3 + a2 s^2 + a1 s + a0 with all a_i > 0 is Hurwitz iff
# a2 a1 > a3 a0.


def routh_stable(a3, a2, a1, a0):
    return min(a3, a2, a1, a0) > 0 and a2 * a1 > a3 * a0


def test_paper_gains_as_force_gains_on_300_kg_are_unstable():
    """m s^3 + kd s^2 + kp s + ki, m = 300: a root with positive real part (numpy.roots), and
    Routh says so too (2.533 * 0.3399 = 0.861 < 300 * 0.01098 = 3.294)."""
    g = Pid()
    roots = np.roots([300.0, g.kd, g.kp, g.ki])
    assert roots.real.max() > 1e-4  # clearly unstable, not a numerical zero
    assert not routh_stable(300.0, g.kd, g.kp, g.ki)
    assert_allclose(g.kd * g.kp, 0.86096670, rtol=1e-8)  # hand product, 8 digits
    assert_allclose(300.0 * g.ki, 3.294, rtol=1e-12)


def test_paper_gains_per_unit_mass_are_stable():
    """s^3 + kd s^2 + kp s + ki (force = m x PID output): every root in the open left
    half-plane, and Routh agrees (0.861 > 0.01098)."""
    g = Pid()
    roots = np.roots([1.0, g.kd, g.kp, g.ki])
    assert roots.real.max() < -1e-4
    assert routh_stable(1.0, g.kd, g.kp, g.ki)


@pytest.mark.parametrize("mass", [1.0, 10.0, 50.0, 70.0, 90.0, 150.0, 300.0, 1000.0])
def test_routh_condition_agrees_with_roots(mass):
    """With the paper's gains as force gains, the loop is stable iff m < kd kp / ki ~ 78.4 kg.
    The roots' sign decides independently of the Routh inequality; masses are kept away from
    78.4 kg so the largest real part is clearly nonzero (|Re| > 1e-6)."""
    g = Pid()
    max_real = np.roots([mass, g.kd, g.kp, g.ki]).real.max()
    assert abs(max_real) > 1e-6
    assert (max_real < 0) == routh_stable(mass, g.kd, g.kp, g.ki)
    assert (max_real < 0) == (mass < g.kd * g.kp / g.ki)
