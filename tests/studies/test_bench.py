"""The bench's per-sample costs: the MPC's replay is what the run solved; the law's two timings
are of the same arithmetic; the README line reads them (and is absent for an older bench)."""

from ppc_drake.scenario import load_scenario
from ppc_drake.studies.bench import FLIGHT_SLOWDOWN, qp_costs, unit_costs
from ppc_drake.studies.readme import _law_cost_line


def test_the_qp_costs_replay_the_runs_samples_and_count_those_that_needed_the_qp():
    costs = qp_costs(5.0, presets=("orbit-pwm", "paper-orbit"))
    pwm, orbit = costs["orbit-pwm"], costs["paper-orbit"]
    # 10 mN thrusters: the LQR's plan asks for more at every sample, but in the first seconds
    # the plan under the limits alone keeps the 1.1 m corridor, so no sample needs the QP;
    # paper-orbit's ideal force never does then either.
    assert pwm["samples"] == orbit["samples"] == 50
    assert pwm["qp_samples"] == orbit["qp_samples"] == 0
    for c in costs.values():
        q = c["qp"]
        assert 0 < q["median_ms"] <= q["p95_ms"] <= q["worst_ms"]
        assert c["flight_worst_ms"] == FLIGHT_SLOWDOWN * q["worst_ms"]


def test_the_unit_costs_time_the_law_in_numpy_and_compiled_and_the_readme_quotes_both():
    u = unit_costs(load_scenario("paper-orbit"))
    assert {"ppc_update_us", "ppc_law_numpy_us", "ppc_law_compiled_us", "pid_update_us"} <= set(u)
    assert all(v > 0 for v in u.values())
    line = _law_cost_line({"ppc_law_numpy_us": 120.0, "ppc_law_compiled_us": 12.0})
    assert "120 µs in numpy" in line and "12.0 µs compiled" in line and "(10x)" in line
    assert _law_cost_line({"ppc_update_us": 175.0}) == ""
