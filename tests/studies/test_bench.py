"""The bench's per-sample cost of the MPC: what it replays is what the run solved."""

from ppc_drake.studies.bench import FLIGHT_SLOWDOWN, qp_costs


def test_the_qp_costs_replay_the_runs_samples_and_count_those_that_needed_the_qp():
    costs = qp_costs(5.0, presets=("orbit-pwm", "paper-orbit"))
    pwm, orbit = costs["orbit-pwm"], costs["paper-orbit"]
    # 10 mN thrusters: the LQR's plan asks for more at every sample, so each needs the QP;
    # paper-orbit's ideal force never does in its first seconds.
    assert pwm["qp_samples"] == pwm["samples"] == 50
    assert orbit["qp_samples"] == 0
    for c in costs.values():
        q = c["qp"]
        assert 0 < q["median_ms"] <= q["p95_ms"] <= q["worst_ms"]
        assert c["flight_worst_ms"] == FLIGHT_SLOWDOWN * q["worst_ms"]
