"""The bench's per-sample costs: the MPC's replay is what the run solved; the law's two timings
are of the same arithmetic; the callbacks' ablation times the same run without them; the README
lines read them (and are absent for an older bench)."""

import numpy as np

from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.closed_loop import build_closed_loop
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.bench import (
    CALLBACK_ABLATIONS,
    FLIGHT_SLOWDOWN,
    callback_costs,
    format_report,
    qp_costs,
    qp_targets,
    replayed_samples,
    unit_costs,
)
from ppc_drake.studies.readme import _callback_cost_line, _law_cost_line


def test_the_qp_costs_replay_the_runs_samples_and_count_those_that_needed_the_qp():
    costs = qp_costs(5.0, presets=("orbit-pwm", "paper-orbit", "towing"))
    pwm, orbit = costs["orbit-pwm"], costs["paper-orbit"]
    # 10 mN thrusters: the LQR's plan asks for more at every sample, but in the first seconds
    # the plan under the limits alone keeps the 1.1 m corridor, so no sample needs the QP;
    # paper-orbit's ideal force never does then either.
    assert pwm["samples"] == orbit["samples"] == costs["towing"]["samples"] == 50
    assert pwm["qp_samples"] == orbit["qp_samples"] == 0
    for c in costs.values():
        assert c["replayed_samples"] == 10  # every fifth of the 50
        q = c["qp"]
        assert 0 < q["median_ms"] <= q["p95_ms"] <= q["worst_ms"]
        assert q["failed_samples"] == c["with_shortcut"]["failed_samples"] == 0
        assert c["flight_worst_ms"] == FLIGHT_SLOWDOWN * q["worst_ms"]
        assert c["flight_default_worst_ms"] == FLIGHT_SLOWDOWN * c["with_shortcut"]["worst_ms"]
        f = c["barrier_filter"]
        assert 0 < f["median_us"] <= f["p95_us"] <= f["worst_us"]


def test_the_replay_is_what_the_controller_saw_and_the_force_it_then_held():
    """air-bearing 5 s (thrust limits, camera): the program solved again at each replayed
    sample gives the force the run logged a period later, to the solver's digits."""
    from ppc_drake.scenario import load_scenario
    from ppc_drake.simulation.closed_loop import mpc_program
    from ppc_drake.simulation.simulator import simulate

    scenario = load_scenario("air-bearing", assignments=["duration_s=5"])
    inputs, held = replayed_samples(scenario, simulate(scenario, "mpc").series, every=1)
    program = mpc_program(scenario, len(scenario.axis_names()))
    assert len(inputs) == 50
    moves = [program.move(*args).force_n for args in inputs]
    np.testing.assert_allclose(moves, held, rtol=1e-9, atol=1e-12)


def test_the_flight_budget_is_half_the_period_for_the_qp_and_for_the_default_path():
    """orbit-pwm's 0.1 s period: 50 ms. A 60 ms worst QP misses, a 20 ms default path meets;
    exactly 50 ms meets."""
    targets = qp_targets({"orbit-pwm": {"flight_worst_ms": 60.0, "flight_default_worst_ms": 50.0}})
    assert list(targets.values()) == [False, True]
    qp, default = targets
    assert "worst QP x 20 (flight computer) within half the 0.1 s period" in qp
    assert "worst sample of the default path x 20" in default


def test_a_replayed_solve_that_fails_is_counted(monkeypatch):
    """Clarabel reporting failure at every solve: every replayed QP sample is a failed solve,
    counted, not raised; the shortcut's plans never call it on orbit-pwm's first seconds."""
    from pydrake.solvers import MathematicalProgramResult

    from ppc_drake.systems import corridor_mpc

    class Failing:
        def Solve(self, prog):
            return MathematicalProgramResult()  # not a success

    monkeypatch.setattr(corridor_mpc, "ClarabelSolver", Failing)
    c = qp_costs(2.0, presets=("orbit-pwm",))["orbit-pwm"]
    assert c["qp"]["failed_samples"] == c["replayed_samples"] == 4
    assert c["with_shortcut"]["failed_samples"] == 0


def test_the_unit_costs_time_the_law_in_numpy_and_compiled_and_the_readme_quotes_both():
    u = unit_costs(load_scenario("paper-orbit"))
    assert {"ppc_update_us", "ppc_law_numpy_us", "ppc_law_compiled_us", "pid_update_us"} <= set(u)
    assert all(v > 0 for v in u.values())
    line = _law_cost_line({"ppc_law_numpy_us": 120.0, "ppc_law_compiled_us": 12.0})
    assert "120 µs in numpy" in line and "12.0 µs compiled" in line and "(10x)" in line
    assert _law_cost_line({"ppc_update_us": 175.0}) == ""


def test_the_callbacks_ablation_flies_the_same_run_and_restores_the_witness():
    """Without the witness and the guard an ok run takes the same steps to the same state (the
    ablation times the callbacks, not other work); callback_costs leaves the witness on."""
    scenario = load_scenario("orbit-pwm", assignments=["duration_s=20"])
    loop = build_closed_loop(scenario, "ppc")
    whole = simulate(scenario, "ppc", loop=loop)
    loop.systems["corridor"].locates_breach = False
    bare = simulate(scenario, "ppc", loop=loop, guard=False)
    loop.systems["corridor"].locates_breach = True
    assert whole.status == bare.status == "ok"
    assert whole.integrator_steps == bare.integrator_steps
    np.testing.assert_array_equal(whole.series["state"][-1], bare.series["state"][-1])

    costs = callback_costs(scenario, "ppc", repeats=1, loop=loop)
    assert loop.systems["corridor"].locates_breach is True  # restored after the ablation
    assert set(costs["wall_s"]) == set(CALLBACK_ABLATIONS)
    assert all(w > 0 for w in costs["wall_s"].values())
    assert costs["rtf_with_neither"] == 20.0 / costs["wall_s"]["neither"]


def test_without_its_witness_the_breach_is_only_the_sample_the_law_refused():
    """What makes an ablated run a timing only: the literal gains breach at about 239.28 s; the
    witness locates the crossing (|e| = e_h there), without it the run ends at the next sample,
    239.3 s, already well outside (the law is undefined there)."""
    scenario = load_scenario("paper-orbit-literal", assignments=["duration_s=300"])
    loop = build_closed_loop(scenario, "ppc")
    located = simulate(scenario, "ppc", loop=loop).breach
    loop.systems["corridor"].locates_breach = False
    sampled = simulate(scenario, "ppc", loop=loop).breach
    assert abs(located["error_m"] - located["bound_m"]) < 1e-4 * located["bound_m"]
    assert located["t_s"] < sampled["t_s"] < located["t_s"] + scenario.control_period_s
    assert sampled["t_s"] == round(sampled["t_s"] / 0.1) * 0.1  # on the sampler's grid
    assert sampled["error_m"] > 2 * sampled["bound_m"]


def test_the_readme_line_quotes_each_profiled_loops_four_timings():
    line = _callback_cost_line(
        {
            "orbit-pwm/ppc": {
                "wall_s": {
                    "everything": 7.0,
                    "no run guard": 6.5,
                    "no corridor witness": 6.0,
                    "neither": 5.0,
                },
                "rtf_with_neither": 200.0,
            }
        }
    )
    assert (
        "orbit-pwm/ppc 7.00 s, 6.00 s without the witness, 6.50 s without the guard, 5.00 s "
        "without both (200x real time)."
    ) in line
    assert _callback_cost_line(None) == ""


def test_the_text_report_prints_every_section_of_a_full_bench():
    """The committed bench.json with a callbacks section (the last section added): the text
    names the ablation and still the campaign's speedup (a loop variable once shadowed it)."""
    import json
    from pathlib import Path

    report = json.loads((Path(__file__).resolve().parents[2] / "report" / "bench.json").read_text())
    report["callbacks"] = {
        "orbit-pwm/ppc": {
            "wall_s": dict.fromkeys(CALLBACK_ABLATIONS, 5.0),
            "rtf_with_neither": 200.0,
        }
    }
    report["qp_costs"] = {
        "orbit-pwm": {
            "qp": {"median_ms": 3.0, "p95_ms": 4.0, "worst_ms": 5.0, "failed_samples": 1},
            "with_shortcut": {"median_ms": 0.25, "worst_ms": 2.0, "failed_samples": 0},
            "samples": 100,
            "qp_samples": 7,
            "replayed_samples": 20,
            "barrier_filter": {"median_us": 50.0, "p95_us": 60.0, "worst_us": 90.0},
        }
    }
    text = format_report(report)
    assert (
        "mpc on orbit-pwm: QP per sample 3.00 ms median, 4.00 p95, 5.00 worst; with the LQR and "
        "limited plans first 0.250 ms median (7 of 100 samples needed the QP; 1 of 20 replayed "
        "solves failed); barrier filter 50 us median, 90 us worst" in text
    )
    assert "orbit-pwm/ppc per-step callbacks: 5.000 s" in text
    assert f"campaign speedup {report['campaign']['speedup']:.1f}" in text
