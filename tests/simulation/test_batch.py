"""The batched engine against its truth, the single run: same statuses, breaches and numbers
to the integrator's accuracy; a run that breaches ends alone; a batch that fails is split."""

import dataclasses as dc
import math
import re

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator, Sine

from ppc_drake.scenario import load_scenario
from ppc_drake.scenario.schema import Bound
from ppc_drake.simulation import batch
from ppc_drake.simulation.batch import batch_key, build_batch, simulate_batch
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.campaign import RunTask, batch_groups, run_task, run_tasks
from ppc_drake.systems.corridor_monitor import CorridorMonitor
from ppc_drake.systems.ppc_rbfnn_sampler import PpcRbfnnSampler
from tests.cases import STATE_TOL_M

# Drake isolates a witness's zero to accuracy x 1 s (1e-4 s here): two isolations of one crossing
# agree to twice that.
BREACH_TOL_S = 2e-4
# The force is the law of the tracking error, which is about 0.05 m in steady flight: states that
# agree to STATE_TOL_M give forces, and so impulses, that agree to about this fraction.
IMPULSE_RTOL = STATE_TOL_M / 0.05
# theta_hat integrates drives that are the law's, so it agrees like the force does; its values
# here are of order 0.1-1.
THETA_TOL = IMPULSE_RTOL


def _scenarios(disturbances, duration_s=40.0, preset="paper-orbit"):
    masses = [300.0, 230.0, 270.0, 210.0]
    return [
        load_scenario(
            preset,
            (),
            (
                f"random_seed={7 + i}",
                f"orbit.mass_kg={masses[i % 4]}",
                f"orbit.disturbance_std_n={d}",
                f"duration_s={duration_s}",
            ),
        )
        for i, d in enumerate(disturbances)
    ]


def _compare(batched, single, scenario):
    assert batched.status == single.status
    if single.breach:
        assert batched.breach["axis"] == single.breach["axis"]
        assert batched.breach["t_s"] == pytest.approx(single.breach["t_s"], abs=BREACH_TOL_S)
    else:
        assert batched.breach is None
    assert batched.sim_time_s == pytest.approx(single.sim_time_s, abs=BREACH_TOL_S)
    t_b, t_s = batched.series["t"], single.series["t"]
    assert t_b[-1] <= batched.sim_time_s
    if single.stopped_early:  # a single run logs one more sample, at the instant it stopped
        assert len(t_b) in (len(t_s), len(t_s) - 1)
    else:
        assert len(t_b) == len(t_s)
    n = len(t_b)
    np.testing.assert_array_equal(t_b, t_s[:n])
    if single.stopped_early:
        # The last sample before a breach is on the stiff approach to the bound, where the law
        # amplifies the batch's integration differences: compared are the samples before it.
        n -= 1
    # Velocities to the position tolerance per control period: the drift that, held over one
    # period, makes a position difference of that size. Far from the path (the breaching runs'
    # tens of metres) the error control is relative: to its accuracy of the state.
    v_tol = STATE_TOL_M / scenario.control_period_s
    rtol = scenario.simulator_config.accuracy
    for name, cols, tol in (
        ("state", slice(0, 3), STATE_TOL_M),
        ("state", slice(3, 6), v_tol),
        ("error", slice(None), STATE_TOL_M),
        ("theta_hat", slice(None), THETA_TOL),
    ):
        if name not in single.series:  # the PID has no adaptive laws
            continue
        np.testing.assert_allclose(
            batched.series[name][:n, cols],
            single.series[name][:n, cols],
            rtol=rtol,
            atol=tol,
            err_msg=name,
        )
    # Each run's path columns against the path itself (all runs share it, so a run's columns
    # taken from the wrong place would not show against the single run).
    y_r, y_r_dot, y_r_ddot = scenario.planned_path_at(t_b[:, None])  # every sample
    np.testing.assert_allclose(
        batched.series["reference"], np.hstack([y_r, y_r_dot, y_r_ddot]), rtol=0, atol=1e-12
    )
    mb, ms = run_metrics(batched, scenario), run_metrics(single, scenario)
    if ms["steady_max_abs_error_m"] is None:
        assert mb["steady_max_abs_error_m"] is None
    else:
        np.testing.assert_allclose(
            mb["steady_max_abs_error_m"], ms["steady_max_abs_error_m"], rtol=0, atol=STATE_TOL_M
        )
    if not single.breach:
        assert mb["commanded_impulse_n_s"] == pytest.approx(
            ms["commanded_impulse_n_s"], rel=IMPULSE_RTOL
        )


def test_a_batch_of_one_is_its_single_run_to_the_bit():
    (scenario,) = _scenarios([0.1])
    loop = build_batch([scenario], "ppc")
    (batched,), _ = batch._fly([scenario], loop)
    single = simulate(scenario, "ppc")
    for name in single.series:
        np.testing.assert_array_equal(batched.series[name], single.series[name], err_msg=name)


@pytest.mark.parametrize("controller, breaking_n", [("ppc", 5000.0), ("pid", 2e4)])
def test_batched_runs_are_their_single_runs_and_a_breach_ends_only_its_run(controller, breaking_n):
    # A white disturbance of thousands of newtons on 210 kg drives the last run out of the
    # corridor; the others, dispersed in mass, disturbance and seed, keep it.
    scenarios = _scenarios([0.1, 0.2, 0.05, breaking_n])
    batched = simulate_batch(scenarios, controller)
    singles = [simulate(s, controller) for s in scenarios]
    assert [r.status for r in singles] == ["ok", "ok", "ok", "breached"]
    # One flight of the whole batch for the runs that kept the corridor (a split would fly
    # them in halves): the breached run was frozen, not left to fail the batch.
    assert len({r.integrator_steps for r in batched[:3]}) == 1
    for b, s, scenario in zip(batched, singles, scenarios):
        _compare(b, s, scenario)
    # The breached run's result is its single run's, to the bit (flown again alone), impulse
    # included: the batch's series stop a sample short of the breach, with a huge force held.
    for name in singles[3].series:
        np.testing.assert_array_equal(batched[3].series[name], singles[3].series[name])
    mb, ms = run_metrics(batched[3], scenarios[3]), run_metrics(singles[3], scenarios[3])
    assert mb["commanded_impulse_n_s"] == ms["commanded_impulse_n_s"]
    if controller == "ppc":  # the PPC stops at its breach; the PID flies on past it
        assert batched[3].sim_time_s == singles[3].sim_time_s < 35.0


def test_a_batch_whose_every_run_breaches_flies_once_then_each_run_alone(monkeypatch):
    """One flight of the whole batch (it ends at the last breach, not split: each breached run
    was frozen), then each run flown alone, whose result is taken, to the bit."""
    scenarios = _scenarios([5000.0, 20000.0])
    flights, real_fly = [], batch._fly

    def fly(members, loop):
        results, wall = real_fly(members, loop)
        flights.append((len(members), results is not None))
        return results, wall

    monkeypatch.setattr(batch, "_fly", fly)
    batched = simulate_batch(scenarios, "ppc")
    monkeypatch.undo()
    assert flights == [(2, True)]
    singles = [simulate(s, "ppc") for s in scenarios]
    assert [r.status for r in singles] == ["breached", "breached"]
    for b, s in zip(batched, singles):
        assert b.breach == s.breach and b.integrator_steps == s.integrator_steps
        for name in s.series:
            np.testing.assert_array_equal(b.series[name], s.series[name])


def test_each_run_is_charged_its_share_of_every_flight_exactly(monkeypatch):
    """Flights of 8 s that fail, 2 s that succeed, 1 s single runs: the 4-run batch fails, its
    first half flies (2 s), its second fails, then runs 2 and 3 alone. Runs 0 and 1: 8/4 + 2/2
    = 3 s; runs 2 and 3: 8/4 + 8/2 + 1 = 7 s; 20 s in all, the flights' own sum."""
    scenarios = _scenarios([0.1, 0.2, 0.05, 0.15], duration_s=10.0)
    bad_seed, real_fly, real_simulate = scenarios[2].random_seed, batch._fly, batch.simulate

    def fly(members, loop):
        if any(s.random_seed == bad_seed for s in members):
            return None, 8.0
        results, _ = real_fly(members, loop)
        return results, 2.0

    monkeypatch.setattr(batch, "_fly", fly)
    monkeypatch.setattr(
        batch, "simulate", lambda *a, **k: dc.replace(real_simulate(*a, **k), wall_time_s=1.0)
    )
    walls = [r.wall_time_s for r in simulate_batch(scenarios, "ppc")]
    assert walls == [3.0, 3.0, 7.0, 7.0]


def test_a_batch_that_fails_is_split_until_the_failing_run_flies_alone(monkeypatch):
    scenarios = _scenarios([0.1, 0.2, 0.05, 0.15], duration_s=10.0)
    bad_seed = scenarios[2].random_seed
    flown = []
    real_fly = batch._fly

    def fly(members, loop):
        flown.append([s.random_seed for s in members])
        if any(s.random_seed == bad_seed for s in members):
            return None, 8.0  # as a stalled batch, after 8 s
        return real_fly(members, loop)

    monkeypatch.setattr(batch, "_fly", fly)
    results = simulate_batch(scenarios, "ppc")
    seeds = [s.random_seed for s in scenarios]
    assert flown == [seeds, seeds[:2], seeds[2:]]  # then seeds[2] and seeds[3] alone
    for r, s in zip(results, scenarios):
        _compare(r, simulate(s, "ppc"), s)
    # The split flights' 8 s each are charged to their runs: 2 s each of the first, 4 s each of
    # the second's two runs, beyond what their own flights took.
    assert all(r.wall_time_s > 2.0 for r in results[:2])
    assert all(r.wall_time_s > 6.0 for r in results[2:])


def test_only_what_a_campaign_disperses_may_differ_within_a_batch():
    a, b = _scenarios([0.1, 0.2])
    assert batch_key(a, "ppc") == batch_key(b, "ppc") is not None
    assert batch_key(a, "ppc") != batch_key(a, "pid")
    (c,) = _scenarios([0.1], duration_s=50.0)
    assert batch_key(c, "ppc") != batch_key(a, "ppc")
    for preset in ("air-bearing", "orbit-pwm", "towing"):
        assert batch_key(load_scenario(preset), "ppc") is None
    assert batch_key(a, "ppc-ff-bias") is None
    with pytest.raises(ValueError, match="differ"):
        build_batch([a, c], "ppc")


def _error_sines(amplitudes, omega):
    """A Diagram feeding the monitor e_k = A_k sin(omega t), one axis per run."""
    builder = DiagramBuilder()
    sine = builder.AddSystem(
        Sine(np.asarray(amplitudes), np.full(len(amplitudes), omega), np.zeros(len(amplitudes)))
    )
    bound = Bound(a=3.0, T=10.0, b=0.5)
    monitor = builder.AddSystem(CorridorMonitor(bound, 1, False, runs=len(amplitudes)))
    builder.Connect(sine.get_output_port(0), monitor.get_input_port())
    # A continuous state, so that the integrator takes steps (of at most its maximum) in which
    # the witness looks for sign changes; without one the simulator leaps to the boundary.
    clock = builder.AddSystem(Integrator(1))
    builder.Connect(
        builder.AddSystem(ConstantVectorSource([1.0])).get_output_port(), clock.get_input_port()
    )
    return builder.Build(), monitor, bound


def _first_crossing(amplitude, omega, bound, t_max):
    """The first t with |A sin(omega t)| = e_h(t), by a fine scan and bisection (numpy)."""
    t = np.linspace(0.0, t_max, 200001)
    margin = bound.a * np.exp(-t / bound.T) + bound.b - np.abs(amplitude * np.sin(omega * t))
    i = int(np.flatnonzero(margin <= 0)[0])
    lo, hi = t[i - 1], t[i]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        e_h = bound.a * math.exp(-mid / bound.T) + bound.b
        lo, hi = (mid, hi) if e_h > abs(amplitude * math.sin(omega * mid)) else (lo, mid)
    return lo


def test_the_monitor_records_each_runs_first_crossing_and_keeps_watching_the_others():
    amplitudes, omega = [0.2, 1.0, 2.0], 0.7  # run 0 never reaches the bound (>= 0.5 m)
    diagram, monitor, bound = _error_sines(amplitudes, omega)
    simulator = Simulator(diagram)
    simulator.get_mutable_context().SetAccuracy(1e-8)
    # Steps shorter than any excursion past the bound, as a plant's would be.
    simulator.get_mutable_integrator().set_maximum_step_size(0.05)
    simulator.AdvanceTo(30.0)
    context = monitor.GetMyContextFromRoot(simulator.get_context())
    assert monitor.breach_record(context, 0).breached == 0.0
    for run in (1, 2):
        record = monitor.breach_record(context, run)
        assert record.breached == 1.0
        # Run 2 crosses first; run 1 later, which a witness over all runs still sees.
        assert record.t_s == pytest.approx(
            _first_crossing(amplitudes[run], omega, bound, 30.0), abs=1e-6
        )
    assert monitor.breach_record(context, 2).t_s < monitor.breach_record(context, 1).t_s


def _tasks(tmp_path, disturbances, controller="ppc"):
    return [
        RunTask(
            "paper-orbit",
            "duration_s: 20.0\n",
            (f"random_seed={i}", f"orbit.disturbance_std_n={d}"),
            i,
            controller,
            str(tmp_path / f"{i}-{controller}.npy"),
        )
        for i, d in enumerate(disturbances)
    ]


def test_batches_are_blocks_of_run_indices_sharing_a_key(tmp_path):
    tasks = _tasks(tmp_path, [0.1] * 7)
    assert [[t.index for t in g] for g in batch_groups(tasks, 3)] == [[0, 1, 2], [3, 4, 5], [6]]
    # The same blocks whatever is still to do (a resumed campaign).
    assert [[t.index for t in g] for g in batch_groups(tasks[4:], 3)] == [[4, 5], [6]]
    assert all(len(g) == 1 for g in batch_groups(tasks, 1))
    # A run that cannot be batched (an invalid draw here) flies alone.
    tasks[1] = dc.replace(tasks[1], assignments=("random_seed=1", "orbit.mass_kg=-1"))
    assert [[t.index for t in g] for g in batch_groups(tasks[:3], 3)] == [[0, 2], [1]]


def test_a_batched_campaign_row_is_its_single_runs_row(tmp_path):
    tasks = _tasks(tmp_path, [0.1, 0.2, 5e4])
    rows = run_tasks(tasks)
    for task, row in zip(tasks, rows):
        alone = run_task(task)
        assert row["status"] == alone["status"]
        assert row["breach_axis"] == alone["breach_axis"]
        for key in ("steady_max_abs_error_m", "breach_t_s"):
            if alone[key] is None:
                assert row[key] is None
            else:
                tol = BREACH_TOL_S if key == "breach_t_s" else STATE_TOL_M
                assert row[key] == pytest.approx(alone[key], abs=tol)
    assert [r["status"] for r in rows] == ["ok", "ok", "breached"]


# The law refusing a sample the corridor witness did not see cross, and the freeze of one run
# inside a batch (each test here caught a mutation the tests above let through).
def _sampler(scenario, runs):
    return PpcRbfnnSampler(
        ppc_config=scenario.resolved_ppc(),
        bound_config=scenario.bound,
        n_axes=3 * runs,
        period_s=scenario.control_period_s,
        runs=runs,
    )


def _sample(sampler, context, t):
    """One periodic sample at time t; the sampler's discrete state is updated in place."""
    context.SetTime(t)
    values = sampler.EvalUniquePeriodicDiscreteUpdate(context)
    for group in range(values.num_groups()):
        context.SetDiscreteState(group, values.get_vector(group).CopyToVector())


def _fix(sampler, context, x1, x2, theta0):
    n = x1.size
    sampler.GetInputPort("state").FixValue(context, np.concatenate([x1, x2]))
    sampler.GetInputPort("reference").FixValue(context, np.zeros(3 * n))
    sampler.GetInputPort("theta_hat").FixValue(context, np.repeat(theta0, n))


def test_the_sampler_freezes_only_the_undefined_run_and_keeps_its_first_time():
    (scenario,) = _scenarios([0.1])
    outside = 2.0 * (scenario.bound.a + scenario.bound.b)  # past e_h(t) for every t >= 0
    x1_0, x2_0 = np.array([0.01, -0.02, 0.015]), np.array([0.001, 0.0, -0.002])
    theta0 = np.asarray(scenario.ppc.theta_hat0, dtype=float)
    batched = _sampler(scenario, 2)
    context = batched.CreateDefaultContext()
    _fix(
        batched,
        context,
        np.concatenate([x1_0, [outside, 0.0, 0.0]]),
        np.concatenate([x2_0, np.zeros(3)]),
        theta0,
    )
    single = _sampler(scenario, 1)
    single_context = single.CreateDefaultContext()
    _fix(single, single_context, x1_0, x2_0, theta0)
    for t in (0.0, 0.1):  # two samples: the undefined run stays outside
        _sample(batched, context, t)
        _sample(single, single_context, t)
        force = context.get_discrete_state(0).CopyToVector()
        drive = context.get_discrete_state(1).CopyToVector()
        alone_force = single_context.get_discrete_state(0).CopyToVector()
        alone_drive = single_context.get_discrete_state(1).CopyToVector()
        # Run 0 is its single run's law; run 1 (axes 3-5, drives [3:6] and [9:12]) is held at 0.
        np.testing.assert_allclose(force[:3], alone_force, rtol=1e-12, atol=0)
        np.testing.assert_allclose(drive[[0, 1, 2, 6, 7, 8]], alone_drive, rtol=1e-12, atol=0)
        assert np.all(force[3:] == 0.0)
        assert np.all(drive[[3, 4, 5, 9, 10, 11]] == 0.0)
        assert np.all(np.isfinite(alone_force)) and np.any(alone_force != 0.0)
        # Its first undefined sample, not its latest; -1 for the run still flying.
        np.testing.assert_array_equal(batched.undefined_times(context), [-1.0, 0.0])


def _blind_witness(monkeypatch, until_s):
    """The corridor witness misses every crossing before until_s (an excursion that leaves and
    re-enters within one integrator step, as CorridorMonitor's docstring allows)."""
    margin = CorridorMonitor._margin

    def blind(self, context):
        return 1.0 if context.get_time() < until_s else margin(self, context)

    monkeypatch.setattr(CorridorMonitor, "_margin", blind)


@pytest.mark.parametrize("seen_from_s", [math.inf, 6.0])
def test_a_breach_the_witness_missed_ends_its_run_at_the_refused_sample(monkeypatch, seen_from_s):
    # Run 3 leaves the corridor at about 4.5 s; its law refuses the sample of 5.8 s. With
    # seen_from_s = 6 the witness then sees the frozen run drifting outside: that crossing is
    # not its breach (the run had ended at the refused sample, as it does alone).
    _blind_witness(monkeypatch, seen_from_s)
    scenarios = _scenarios([0.1, 0.2, 0.05, 5000.0], duration_s=10.0)
    # The batch's own reading of the run's end (simulate_batch then flies it again alone).
    batched, _ = batch._fly(scenarios, build_batch(scenarios, "ppc"))
    singles = [simulate(s, "ppc") for s in scenarios]
    assert [r.status for r in singles] == ["ok", "ok", "ok", "breached"]
    assert len({r.integrator_steps for r in batched}) == 1  # one flight, no split
    for b, s, scenario in zip(batched, singles, scenarios):
        _compare(b, s, scenario)
        assert b.stopped_early == s.stopped_early
    assert batched[3].breach["t_s"] == pytest.approx(singles[3].breach["t_s"], abs=1e-9)
    assert batched[3].sim_time_s < seen_from_s


def test_run_tasks_returns_no_row_for_a_run_not_kept(tmp_path):
    # Invalid draws (a negative mass): rows without a simulation, so this is instant.
    tasks = [
        RunTask(
            "paper-orbit",
            "duration_s: 2.0\n",
            (f"random_seed={i}", "orbit.mass_kg=-1"),
            i,
            "ppc",
            str(tmp_path / f"{i}-ppc.npy"),
        )
        for i in range(3)
    ]
    rows = run_tasks(tasks, keep=[False, True, False])
    assert rows[0] is None and rows[2] is None
    assert rows[1]["run"] == 1 and rows[1]["status"] == "invalid"


def test_an_rbfnn_only_run_flies_on_past_its_breach_in_a_batch_as_it_does_alone():
    """rbfnn-only has no transformed error, so its law is defined past the corridor: alone, a
    breach is recorded and the run flies to its end (closed_loop.py, stop_on_breach). In a batch
    it must too, not end at its breach like the PPC's runs. Truth: the single runs."""
    scenarios = _scenarios([0.1, 5e4], duration_s=10.0)
    # The batch's own reading of the run's end (simulate_batch then flies it again alone).
    batched, _ = batch._fly(scenarios, build_batch(scenarios, "rbfnn-only"))
    singles = [simulate(s, "rbfnn-only") for s in scenarios]
    assert [r.status for r in singles] == ["ok", "breached"]
    assert singles[1].sim_time_s == 10.0 and singles[1].breach["t_s"] < 5.0  # flew on
    assert len({r.integrator_steps for r in batched}) == 1  # one flight, no split
    for b, s, scenario in zip(batched, singles, scenarios):
        _compare(b, s, scenario)
        assert b.stopped_early == s.stopped_early


def test_a_run_whose_law_refused_a_sample_inside_the_corridor_fails_at_that_sample(monkeypatch):
    """The law refusing a sample (non-finite) while the sampled error is inside the corridor
    is a failure, not a breach (simulate() decides so: no crossing, stopped early -> failed).
    The flight is the real one; only its end is read as if run 1's law had refused the sample
    of 5 s: that run must end there, failed, with no breach and no steady numbers (its window
    [5, 10] s was not flown), its series its own up to 5 s, the others untouched."""
    scenarios = _scenarios([0.1, 0.2, 0.05], duration_s=10.0)
    flown = []
    real_advance, real_times = batch.advance, PpcRbfnnSampler.undefined_times

    def advance(*args, **kwargs):
        result = real_advance(*args, **kwargs)
        flown.append(True)
        return result

    def undefined_times(self, context):
        times = real_times(self, context)
        if flown:  # read after the flight (by _fly): run 1 refused at 5 s
            times[1] = 5.0
        return times

    monkeypatch.setattr(batch, "advance", advance)
    monkeypatch.setattr(PpcRbfnnSampler, "undefined_times", undefined_times)
    # The batch's own reading of the run's end (simulate_batch then flies it again alone).
    batched, _ = batch._fly(scenarios, build_batch(scenarios, "ppc"))
    monkeypatch.undo()
    singles = [simulate(s, "ppc") for s in scenarios]
    assert len(flown) == 1 and len({r.integrator_steps for r in batched}) == 1  # no split
    assert [r.status for r in batched] == ["ok", "failed", "ok"]
    failed, single = batched[1], singles[1]
    assert failed.breach is None and failed.stopped_early and failed.sim_time_s == 5.0
    assert failed.status_message.startswith("PPC law undefined at t=5 s")
    t = failed.series["t"]
    period = scenarios[1].control_period_s
    assert 5.0 - period < t[-1] <= 5.0
    n = len(t)
    np.testing.assert_array_equal(t, single.series["t"][:n])
    np.testing.assert_allclose(
        failed.series["error"], single.series["error"][:n], rtol=0, atol=STATE_TOL_M
    )
    # The message gives its last sample's max |e|/e_h, inside (< 1): the single run's to the
    # state tolerance over e_h, plus the message's 6 significant digits.
    bound = single.series["bound"][n - 1, 0]
    ratio = np.abs(single.series["error"][n - 1]).max() / bound
    said = float(re.search(r"\|e\|/e_h = ([-+.0-9e]+)", failed.status_message).group(1))
    assert ratio < 1.0 and said == pytest.approx(ratio, rel=1e-5, abs=STATE_TOL_M / bound)
    m = run_metrics(failed, scenarios[1])
    assert m["status"] == "failed" and m["steady_max_abs_error_m"] is None
    for k in (0, 2):
        _compare(batched[k], singles[k], scenarios[k])


@pytest.mark.parametrize(
    "assignment",
    [
        "camera={}",
        "thrusters={}",
        "servo_fans={}",
        "perturbation={}",
        "truss={}",
        "ppc.adaptive_drive=continuous",
    ],
)
def test_a_run_the_engine_cannot_fly_is_never_batched_and_flies_alone(tmp_path, assignment):
    """The batch Diagram has the CW plant with ideal forces, the true state and held drives
    only (build_batch): a run with a camera, actuators, a perturbation, a truss or continuous
    adaptive laws has no batch key, so a campaign flies it alone: its row is then its single
    run's to the bit (the wall time aside). A camera run batched would fly on the true state."""
    a, b = _scenarios([0.1, 0.2])
    assert batch_key(a, "ppc") is not None  # the same runs without it do batch
    overlay = "duration_s: 2.0\n"
    tasks = [
        RunTask(
            "paper-orbit",
            overlay,
            (f"random_seed={i}", assignment),
            i,
            "ppc",
            str(tmp_path / f"{i}-ppc.npy"),
        )
        for i in range(2)
    ]
    scenario = load_scenario("paper-orbit", (), tasks[0].assignments, overlay_text=overlay)
    assert batch_key(scenario, "ppc") is None
    assert [len(g) for g in batch_groups(tasks, 25)] == [1, 1]
    if assignment == "camera={}":  # the cheapest of them to fly (0.1 s a run)
        timing = {"wall_time_s"}
        rows = [{k: v for k, v in r.items() if k not in timing} for r in run_tasks(tasks)]
        alone = [{k: v for k, v in run_task(t).items() if k not in timing} for t in tasks]
        assert rows == alone
