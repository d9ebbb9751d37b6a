"""The comparison table and the recommendation are made from the campaigns' numbers: the most
precise controller among those that kept the corridor in every run, and never a partial one."""

from ppc_drake.studies.alternatives import COMPARED, comparison_rows, recommendation


def _entry(worst_mm, impulse, breached=0, complete=True, events=None):
    return {
        "simulated": 100,
        "complete": complete,
        "ok": 100 - breached,
        "breached": breached,
        "stalled": 0,
        "failed": 0,
        "breach_or_stall_rate": breached / 100,
        "breach_or_stall_rate_95ci": [0.0, 0.037] if not breached else [0.05, 0.2],
        "steady_max_abs_error_m": {"p50": worst_mm / 2000, "max": worst_mm / 1000},
        "median_delivered_impulse_n_s": impulse,
        "median_saturated_fraction": 0.25,
        **({"controller_events": events} if events else {}),
    }


def _summary(**overrides):
    entries = {c: _entry(10.0 + i, 100.0 + i) for i, c in enumerate(COMPARED)}
    entries.update(overrides)
    return {"runs": 100, "controllers": entries}


def test_the_most_precise_and_the_most_frugal_of_those_that_kept_the_corridor_are_named():
    summary = _summary(
        mpc=_entry(2.0, 500.0, events={"slack_samples": 3, "qp_failed_samples": 0}),
        pid=_entry(1.0, 50.0, breached=4),  # the most precise, but it breached
    )
    (line,) = recommendation({"orbit-pwm": summary})
    assert "for precision, mpc (worst steady max|e| 2.00 mm, against ppc-ff's 10.00 mm)" in line
    assert "for propellant, ppc-ff (median impulse 100 N s)" in line
    assert "Not kept in every run: pid" in line
    assert line.startswith("- **orbit-pwm** (100 runs per controller): ")


def test_a_partial_campaign_is_never_the_recommendation():
    summary = _summary(**{"ppc-ff-cbf": _entry(0.5, 10.0, complete=False)})
    (line,) = recommendation({"paper-orbit": summary})
    assert "for precision, ppc-ff " in line and "Not kept in every run: ppc-ff-cbf" in line


def test_when_nothing_kept_the_corridor_it_says_so_and_names_the_fewest_failures():
    summary = {
        "runs": 100,
        "controllers": {c: _entry(1.0, 1.0, breached=10 + i) for i, c in enumerate(COMPARED)},
    }
    (line,) = recommendation({"orbit-pwm": summary})
    assert "no controller kept the corridor in every run" in line and "ppc-ff (10 %" in line


def test_the_rows_carry_the_counts_and_the_benched_compute():
    summary = _summary(
        mpc=_entry(
            2.0,
            500.0,
            events={"slack_samples": 3, "qp_failed_samples": 1, "controller_samples": 90},
        ),
        **{
            "pid-cbf": _entry(
                3.0,
                50.0,
                events={
                    "filter_infeasible_samples": 4,
                    "filter_saturated_samples": 45,
                    "controller_samples": 90,
                },
            )
        },
    )
    qp = {"orbit-pwm": {"qp": {"median_ms": 2.5, "worst_ms": 9.0}}}
    rows = {r[1]: r for r in comparison_rows({"orbit-pwm": summary}, qp)}
    assert rows["mpc"][7] == "3 slack, 1 failed solves of 90"
    assert rows["pid-cbf"][7] == "4 infeasible of 90"
    # The filter clips to the limits itself: its saturation is the nominal force's.
    assert rows["pid-cbf"][6] == "0.50 (nominal)" and rows["mpc"][6] == "0.25"
    assert rows["mpc"][8] == "QP 2.50 ms median, 9.00 ms worst"
    assert rows["mpc"][2] == "100 of 100" and rows["mpc"][4] == "1.00 / 2.00"
    partial = comparison_rows({"x": _summary(pid=_entry(1.0, 1.0, complete=False))}, {})
    assert {r[1]: r for r in partial}["pid"][2] == "100 of 100 (partial)"
