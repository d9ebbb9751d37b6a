"""The corridor MPC and the barrier-filtered controllers in the closed loop (docs/mpc-cbf.md):
the force held is the program's or the filter's for what the controller saw at the sample, the
filter keeps a corridor the PID alone breaches, and every sample's outcome is counted."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

import ppc_drake as pd
from ppc_drake.models.mpc import MpcMove
from ppc_drake.simulation.closed_loop import barrier, mpc_program
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.systems.mpc_controller import MpcController


def _seen(result, n):
    """What the controller read at each sample: (state [x1, x2], reference) rows."""
    s = result.series
    return s.get("estimated_state", s["state"][:, : 2 * n]), s["reference"]


def test_the_mpc_holds_its_programs_first_move_for_the_state_it_sampled():
    scenario = pd.load_scenario("paper-orbit", assignments=["duration_s=3"])
    result = pd.simulate(scenario, "mpc")
    assert result.status == "ok"
    n, mpc, T = 3, scenario.mpc, scenario.control_period_s
    program = mpc_program(scenario, n, shortcut=False)  # the QP itself, at every sample
    x, ref = _seen(result, n)
    t = result.series["t"]
    for k in (0, 7, 20):  # the force logged at t_(k+1) is the sample at t_k
        horizon = t[k] + T * np.arange(mpc.horizon_steps)
        path_ddot = scenario.planned_path_at(horizon[:, None])[2]
        move = program.move(t[k], x[k, :n] - ref[k, :n], x[k, n:] - ref[k, n : 2 * n], path_ddot)
        np.testing.assert_allclose(result.series["force"][k + 1], move.force_n, rtol=1e-7)
    assert run_metrics(result, scenario)["qp_failed_samples"] == 0


class _FailsOnce:
    """A program whose second solve fails: the system must hold the first force and say so."""

    def __init__(self):
        self.calls = 0

    def move(self, t, e, e_dot, path_ddot, active=None):
        self.calls += 1
        if self.calls == 3:  # the initialisation and the t = 0 sample, then the t = 0.1 one
            return MpcMove(np.full(1, np.nan), False, np.zeros(1, bool), 0.0)
        return MpcMove(np.array([float(self.calls)]), True, np.zeros(1, bool), 0.0)


def test_a_failed_solve_holds_the_previous_force_and_is_recorded():
    system = MpcController(
        _FailsOnce(), n_axes=1, period_s=0.1, horizon_steps=2, path_ddot=lambda t: np.zeros((2, 1))
    )
    context = system.CreateDefaultContext()
    system.GetInputPort("state").FixValue(context, np.zeros(2))
    system.GetInputPort("reference").FixValue(context, np.zeros(3))
    simulator = Simulator(system, context)
    simulator.Initialize()
    simulator.AdvanceTo(0.15)  # samples at 0 and 0.1 (the second of them fails)
    state = simulator.get_context()
    assert system.GetOutputPort("force").Eval(state)[0] == 2.0  # the t = 0 sample's force
    np.testing.assert_array_equal(system.GetOutputPort("mpc_status").Eval(state), [0.0, 1.0, 0.0])


class _Records:
    """A program that records the guess it is given and returns its negation as the next."""

    def __init__(self):
        self.given = []

    def move(self, t, e, e_dot, path_ddot, active=None):
        self.given.append(np.array(active, float))
        return MpcMove(np.zeros(1), True, np.zeros(1, bool), 0.0, active=~active)


def test_the_controller_keeps_the_limited_plans_guess_in_its_context():
    """Each sample is given the guess the sample before returned (none at the first), read from
    the Context: a second Context starts again from none, where state kept in the program or
    the System would carry the first Context's last guess over."""
    program = _Records()
    system = MpcController(
        program, n_axes=1, period_s=0.1, horizon_steps=2, path_ddot=lambda t: np.zeros((2, 1))
    )
    for _ in range(2):
        context = system.CreateDefaultContext()
        system.GetInputPort("state").FixValue(context, np.zeros(2))
        system.GetInputPort("reference").FixValue(context, np.zeros(3))
        simulator = Simulator(system, context)
        simulator.Initialize()
        simulator.AdvanceTo(0.15)  # the initialisation, then the samples at 0 and 0.1
    assert [g.shape for g in program.given] == [(1, 2, 2)] * 6
    # Per Context: none, then what the first call returned (all), then the second's (none).
    for offset in (0, 3):
        assert [g.all() for g in program.given[offset : offset + 3]] == [False, True, False]
        assert not program.given[offset].any() and not program.given[offset + 2].any()


@pytest.fixture(scope="module")
def orbit_pwm():
    scenario = pd.load_scenario("orbit-pwm", assignments=["duration_s=300"])
    return scenario, {c: pd.simulate(scenario, c) for c in ("pid", "pid-cbf")}


def test_the_filter_keeps_the_corridor_the_pid_breaches_and_counts_what_it_could_not(orbit_pwm):
    """orbit-pwm: the paper's PID saturates the 10 mN thrusters and leaves the corridor (at
    217 s); the same PID behind the barrier stays inside, and the samples where the barrier and
    the thrusters could not both hold are counted, not hidden."""
    scenario, runs = orbit_pwm
    assert runs["pid"].status == "breached"
    filtered = run_metrics(runs["pid-cbf"], scenario)
    assert filtered["status"] == "ok" and filtered["max_bound_ratio"] < 1.0
    # The run records what its barrier rested on: the preset's mass range, the rule's rate.
    assert filtered["barrier"]["mass_range_kg"] == scenario.cbf.mass_range_kg
    assert filtered["barrier"]["rate_1_s"] >= filtered["barrier"]["least_rate_1_s"] > 0
    assert "barrier" not in run_metrics(runs["pid"], scenario)
    assert filtered["filter_active_samples"] > 0
    assert filtered["filter_infeasible_samples"] > 0
    assert filtered["controller_samples"] == len(runs["pid-cbf"].series["t"]) - 1


def test_the_held_force_is_the_filters_for_what_the_pid_saw(orbit_pwm):
    """Recompute the barrier's interval from the logged estimate at each sample: every held
    force lies in it and in the thrusters' limits, or the sample is flagged infeasible."""
    scenario, runs = orbit_pwm
    result, n = runs["pid-cbf"], 3
    filtering = barrier(scenario)
    x, ref = _seen(result, n)
    t, force = result.series["t"], result.series["force"]
    record = result.series["safety_filter"]
    limits = scenario.force_limits_n()
    for k in range(0, len(t) - 1, 37):
        # The filtered force is a fixed point of the filter: projecting it again changes nothing.
        again = filtering.apply(
            t[k], force[k + 1], x[k, :n] - ref[k, :n], x[k, n:] - ref[k, n : 2 * n], ref[k, 2 * n :]
        )
        feasible = record[k + 1, n : 2 * n] == 0.0
        np.testing.assert_allclose(again.force_n[feasible], force[k + 1][feasible], rtol=1e-12)
        # The held force is feasible where the record says the sample was: the same verdict.
        np.testing.assert_array_equal(again.infeasible, ~feasible)
        assert np.all(force[k + 1] >= -limits[:, 0]) and np.all(force[k + 1] <= limits[:, 1])


def test_where_the_filter_did_not_act_the_held_force_is_the_pids_own_law():
    """The filter works on the PID's command: at every sample it neither changed nor clipped,
    the held force is -m (kp e + ki T sum(e) + kd e') written out from the logged errors; where
    it acted (the start, on paper-orbit), the force is not that."""
    scenario = pd.load_scenario("paper-orbit", assignments=["duration_s=60"])
    result, n, g = pd.simulate(scenario, "pid-cbf"), 3, scenario.pid
    x, ref = _seen(result, n)
    e, e_dot = x[:-1, :n] - ref[:-1, :n], x[:-1, n:] - ref[:-1, n : 2 * n]
    integral = scenario.control_period_s * np.cumsum(e, axis=0)
    law = -g.nominal_mass_kg * (g.kp * e + g.ki * integral + g.kd * e_dot)
    held, acted = result.series["force"][1:], result.series["safety_filter"][1:].any(axis=1)
    assert 0 < acted.sum() < 0.1 * len(acted)
    np.testing.assert_allclose(held[~acted], law[~acted], rtol=1e-12, atol=1e-12)
    assert np.all(np.any(held[acted] != law[acted], axis=1))


def _peak_path_acceleration(reference):
    """max over the axes of A (2 pi / P)^2 (m/s^2), the sinusoid path's peak acceleration."""
    amplitude, period = np.array(reference.amplitude_m), np.array(reference.period_s)
    return float(np.max(amplitude * (2 * np.pi / period) ** 2))


def test_the_closed_loops_barrier_rests_on_the_scenarios_corridor_path_disturbance_and_thrust():
    """barrier(scenario) against the rules written out from the preset's own fields: orbit-pwm's
    thrusters (the weakest side: its two 5 mN thrusters), paper-orbit's ideal forces; and a
    scenario without a mass range holds for the PID's nominal mass."""
    pwm = pd.load_scenario("orbit-pwm")
    m_lo, m_hi = pwm.cbf.mass_range_kg
    margin = pwm.orbit.disturbance_std_n / m_lo
    least = np.sqrt((margin + (m_hi / m_lo - 1) * _peak_path_acceleration(pwm.reference)) / 0.1)
    side = sum(t.thrust_n for t in pwm.thrusters.thrusters if t.direction == [1.0, 0.0, 0.0])
    thrust_rule = np.sqrt(0.5 * side / m_hi / pwm.bound.b)
    account = barrier(pwm).account()
    assert account["margin_m_s2"] == pytest.approx(margin, rel=1e-12)
    assert account["least_rate_1_s"] == pytest.approx(least, rel=1e-12)
    assert account["rate_1_s"] == pytest.approx(max(thrust_rule, least), rel=1e-12)
    assert thrust_rule > least  # orbit-pwm's rate is the thrust rule's

    orbit = pd.load_scenario("paper-orbit")
    m_lo, m_hi = orbit.cbf.mass_range_kg
    margin = orbit.orbit.disturbance_std_n / m_lo
    peak = _peak_path_acceleration(orbit.reference)
    ideal = np.sqrt((margin + 2 * (m_hi / m_lo - 1) * peak) / orbit.bound.b)
    assert barrier(orbit).rate_1_s == pytest.approx(max(0.1, ideal), rel=1e-12)

    known = pd.load_scenario(
        "paper-orbit", assignments=["cbf.mass_range_kg=null", "pid.nominal_mass_kg=250"]
    )
    nominal = known.pid.nominal_mass_kg
    assert barrier(known).account()["mass_range_kg"] == [nominal, nominal]
    assert barrier(known).margin_m_s2 == pytest.approx(known.orbit.disturbance_std_n / nominal)


def test_a_filtered_runs_saturation_is_the_nominal_laws_not_the_clipped_forces():
    """The filter clips the PID's force to the thrusters, so the force held never exceeds them;
    the saturation assumption reads what the PID asked: the share of samples where its law,
    written out from the logged estimate, is beyond the 10 mN."""
    scenario = pd.load_scenario("orbit-pwm", assignments=["duration_s=60"])
    result, n, g = pd.simulate(scenario, "pid-cbf"), 3, scenario.pid
    x, ref = _seen(result, n)
    e, e_dot = x[:-1, :n] - ref[:-1, :n], x[:-1, n:] - ref[:-1, n : 2 * n]
    law = -g.nominal_mass_kg * (
        g.kp * e + g.ki * scenario.control_period_s * np.cumsum(e, axis=0) + g.kd * e_dot
    )
    limits = scenario.force_limits_n()
    over = ((law < -limits[:, 0]) | (law > limits[:, 1])).any(axis=1)
    held = result.series["force"][1:]
    assert np.all(held >= -limits[:, 0]) and np.all(held <= limits[:, 1])
    checked = run_metrics(result, scenario)["assumptions"]["saturation"]
    assert over.any() and not checked["held"]
    assert checked["measure"] == pytest.approx(over.mean(), abs=1e-12)
