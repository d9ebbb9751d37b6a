"""The comparison table and the recommendation are made from the campaigns' numbers: the most
precise controller among those that kept the corridor in every run, and never a partial one."""

from ppc_drake.studies.alternatives import (
    COMPARED,
    comparison_rows,
    event_words,
    kept_everywhere,
    recommendation,
    towing_recommendation,
)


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
    assert "for propellant, ppc-ff (median impulse 100 N s, against ppc-ff-bias's 101 N s)" in line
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
            events={
                "qp_samples": 7,
                "slack_samples": 3,
                "qp_failed_samples": 1,
                "controller_samples": 90,
            },
        ),
        **{
            "pid-cbf": _entry(
                3.0,
                50.0,
                events={
                    "filter_active_samples": 12,
                    "filter_infeasible_samples": 4,
                    "filter_saturated_samples": 45,
                    "controller_samples": 90,
                },
            )
        },
    )
    qp = {
        "orbit-pwm": {
            "qp": {"median_ms": 2.5, "worst_ms": 9.0},
            "barrier_filter": {"median_us": 52.4, "worst_us": 80.6},
        }
    }
    rows = {r[1]: r for r in comparison_rows({"orbit-pwm": summary}, qp)}
    assert rows["mpc"][7] == "QP on 7, 3 slack, 1 failed solves of 90"
    assert rows["pid-cbf"][7] == "changed 12, 4 infeasible of 90"
    # The filter clips to the limits itself: its saturation is the nominal force's.
    assert rows["pid-cbf"][6] == "0.50 (nominal)" and rows["pid"][6] == "0.25"
    assert rows["mpc"][6] == "0.25"  # at its limits for a quarter of the samples: a number
    held = _summary(mpc={**_entry(2.0, 1.0), "median_saturated_fraction": 0.0})
    assert comparison_rows({"x": held}, {})[3][6] == "none (plans within the limits)"
    ideal = _summary(mpc={**_entry(2.0, 1.0), "median_saturated_fraction": None})
    assert comparison_rows({"paper-orbit": ideal}, {})[3][6] == "-"  # no limits to keep
    assert rows["mpc"][8] == "QP 2.50 ms median, 9.00 ms worst"
    assert rows["pid-cbf"][8] == "law + filter 52 µs median, 81 µs worst (closed form)"
    assert rows["pid"][8] == "law"
    assert rows["mpc"][2] == "100 of 100" and rows["mpc"][4] == "1.00 / 2.00"
    partial = comparison_rows({"x": _summary(pid=_entry(1.0, 1.0, complete=False))}, {})
    assert {r[1]: r for r in partial}["pid"][2] == "100 of 100 (partial)"


def test_a_study_that_kept_no_counts_of_a_solving_controller_says_so():
    """An MPC or filter row without counts is "not recorded", not "-" (nothing to record)."""
    assert event_words("mpc", {}) == event_words("ppc-ff-cbf", {}) == "not recorded"
    assert event_words("pid", {}) == "-"


def _not_kept(worst_mm, impulse, **counts):
    """_entry with some runs stalled or failed instead of breached (each one of 100 runs)."""
    lost = sum(counts.values())
    return {
        **_entry(worst_mm, impulse),
        **counts,
        "ok": 100 - lost,
        "breach_or_stall_rate": lost / 100,
    }


def test_a_stall_or_a_failure_loses_the_corridor_like_a_breach_and_two_kept_are_compared():
    """Only ppc-ff (worst 10 mm, 100 N s) and ppc-ff-bias (11 mm, 101 N s) flew every run inside
    the corridor: pid stalled once, mpc failed once (each would be the most precise and the most
    frugal), pid-cbf breached, ppc-ff-cbf both stalled and failed. With two kept, the line names
    the runner-up's margin: 10.00 against 11.00 mm."""
    summary = _summary(
        pid=_not_kept(1.0, 10.0, stalled=1),
        mpc=_not_kept(1.5, 20.0, failed=1),
        **{
            "pid-cbf": _entry(2.0, 30.0, breached=1),
            "ppc-ff-cbf": _not_kept(2.5, 40.0, stalled=1, failed=1),
        },
    )
    (line,) = recommendation({"air-bearing": summary})
    assert line == (
        "- **air-bearing** (100 runs per controller): for precision, ppc-ff (worst steady "
        "max|e| 10.00 mm, against ppc-ff-bias's 11.00 mm); for propellant, ppc-ff (median "
        "impulse 100 N s, against ppc-ff-bias's 101 N s). Not kept in every run: pid, mpc, "
        "pid-cbf, ppc-ff-cbf."
    )
    assert not kept_everywhere(summary["controllers"]["pid"])
    assert not kept_everywhere(summary["controllers"]["mpc"])
    assert kept_everywhere(summary["controllers"]["ppc-ff"])
    # A complete campaign whose draws were all invalid flew nothing: it kept nothing either.
    never = {**_entry(1.0, 1.0), "simulated": 0, "ok": 0}
    assert not kept_everywhere(never)


def test_precision_is_the_worst_run_not_the_median_one():
    """pid: median 1.5 mm, worst 2 mm; mpc: median 0.5 mm but worst 5 mm. The recommendation's
    precision is the worst steady max|e| (what a mission must allow for): pid first, then mpc,
    although mpc's median is the lower."""
    pid = {**_entry(2.0, 100.0), "steady_max_abs_error_m": {"p50": 0.0015, "max": 0.002}}
    mpc = {**_entry(5.0, 100.0), "steady_max_abs_error_m": {"p50": 0.0005, "max": 0.005}}
    (line,) = recommendation({"paper-orbit": _summary(pid=pid, mpc=mpc)})
    assert "for precision, pid (worst steady max|e| 2.00 mm, against mpc's 5.00 mm)" in line


def test_the_fewest_failures_are_those_of_the_controller_named():
    """Nothing kept the corridor: 10 + i of 100 runs breached for the i-th controller, except pid
    (3 of 100): pid has the fewest, 3 %, not the first controller's 10 %."""
    controllers = {c: _entry(1.0, 1.0, breached=10 + i) for i, c in enumerate(COMPARED)}
    controllers["pid"] = _entry(1.0, 1.0, breached=3)
    (line,) = recommendation({"orbit-pwm": {"runs": 100, "controllers": controllers}})
    assert line.endswith("the fewest failures: pid (3 % of runs).")


def test_the_kept_count_leaves_out_stalls_and_failures_and_a_zero_impulse_is_a_number():
    """pid: 2 stalled and 1 failed of 100 -> 97 of 100 kept the corridor. mpc's median impulse
    0 N s is a measured value ("0"), not a missing one ("-")."""
    summary = _summary(pid=_not_kept(1.0, 10.0, stalled=2, failed=1), mpc=_entry(2.0, 0.0))
    rows = {r[1]: r for r in comparison_rows({"paper-orbit": summary}, {})}
    assert rows["pid"][2] == "97 of 100 (2 stalled, 1 failed)"
    assert rows["mpc"][5] == "0" and rows["ppc-ff"][5] == "100"
    assert rows["mpc"][8] == "not timed here (`ppc-drake bench`)"
    assert rows["ppc-ff-cbf"][8] == "law + closed-form filter"


def test_with_nothing_kept_a_campaign_not_started_is_not_the_fewest_failures():
    """Every controller breached 10 + i of 100 runs, pid 3; mpc's campaign has not started
    (nothing simulated, rate None): the line names pid (3 %), not mpc."""
    controllers = {c: _entry(1.0, 1.0, breached=10 + i) for i, c in enumerate(COMPARED)}
    controllers["pid"] = _entry(1.0, 1.0, breached=3)
    controllers["mpc"] = {
        **_entry(1.0, 1.0),
        "simulated": 0,
        "ok": 0,
        "complete": False,
        "breach_or_stall_rate": None,
    }
    (line,) = recommendation({"orbit-pwm": {"runs": 100, "controllers": controllers}})
    assert line.endswith("the fewest failures: pid (3 % of runs).")


def test_with_nothing_kept_a_partial_campaign_is_not_the_fewest_failures():
    """ppc-ff-cbf has flown 40 of its 100 runs without a failure, every finished campaign
    breached: the fewest failures are a finished campaign's (pid, 3 %); with no campaign
    finished, the line says so and names none."""
    controllers = {c: _entry(1.0, 1.0, breached=10 + i) for i, c in enumerate(COMPARED)}
    controllers["pid"] = _entry(1.0, 1.0, breached=3)
    controllers["ppc-ff-cbf"] = {
        **_entry(1.0, 1.0, complete=False),
        "simulated": 40,
        "ok": 40,
        "breach_or_stall_rate": 0.0,
    }
    (line,) = recommendation({"orbit-pwm": {"runs": 100, "controllers": controllers}})
    assert line.endswith("the fewest failures: pid (3 % of runs).")
    for c in COMPARED:
        controllers[c] = {**controllers[c], "complete": False}
    (line,) = recommendation({"orbit-pwm": {"runs": 100, "controllers": controllers}})
    assert line.endswith(
        "no controller kept the corridor in every run, and no campaign is complete."
    )


def test_controllers_equal_to_the_last_bits_are_named_together_against_the_next():
    """pid-cbf's filter never acted: its worst error is pid's but for 4e-16 m (the committed
    air-bearing numbers), and their impulses are equal: both are named, tied, against the
    first behind them. A 1 % difference is not a tie."""
    pid_max = 0.0027675204008965615
    summary = _summary(
        pid=_entry(1000 * pid_max, 50.0),
        **{"pid-cbf": _entry(1000 * 0.0027675204008961174, 50.0)},
        mpc=_entry(1000 * pid_max * 1.01, 60.0),
    )
    (line,) = recommendation({"air-bearing": summary})
    assert (
        "for precision, pid-cbf and pid, tied (worst steady max|e| 2.77 mm, against mpc's "
        "2.80 mm); for propellant, pid and pid-cbf, tied (median impulse 50 N s, against mpc's "
        "60 N s)"
    ) in line


def test_with_nothing_kept_tied_failure_rates_are_named_together():
    controllers = {c: _entry(1.0, 1.0, breached=10 + i) for i, c in enumerate(COMPARED)}
    controllers["pid"] = _entry(1.0, 1.0, breached=3)
    controllers["mpc"] = _entry(1.0, 1.0, breached=3)
    (line,) = recommendation({"orbit-pwm": {"runs": 100, "controllers": controllers}})
    assert line.endswith("the fewest failures: pid and mpc, tied (3 % of runs).")


def _truss_entry(ok, error_m, propellant_kg, trusses=8):
    return {
        "trusses": trusses,
        "ok": ok,
        "median_steady_max_abs_error_m": error_m,
        "median_propellant_kg": propellant_kg,
    }


def test_the_towing_answer_names_the_best_of_the_controllers_that_kept_every_truss():
    """ppc-ff and its filter tied (the filter never acted), pid behind on both; ppc-ff-bias
    more precise and cheaper but it lost 3 trusses; ppc stalled on every one (no error)."""
    line = towing_recommendation(
        {
            "ppc": _truss_entry(0, None, None),
            "ppc-ff": _truss_entry(8, 0.0349, 0.456),
            "ppc-ff-bias": _truss_entry(5, 0.0121, 0.190),
            "pid": _truss_entry(8, 0.0992, 3.307),
            "ppc-ff-cbf": _truss_entry(8, 0.0349, 0.456),
        }
    )
    assert line == (
        "- **towing** (8 trusses of the spread, each unknown to every controller): for "
        "precision, ppc-ff and ppc-ff-cbf, tied (median steady max|e| 34.9 mm, against pid's "
        "99.2 mm); for propellant, ppc-ff and ppc-ff-cbf, tied (median propellant 456 g, "
        "against pid's 3307 g). Not every truss kept: ppc, ppc-ff-bias."
    )
    # A study of fewer trusses does not race, however good; a zero error is a value.
    fewer = towing_recommendation(
        {"pid": _truss_entry(8, 0.05, 1.0), "mpc": _truss_entry(3, 0.0, 0.1, trusses=3)}
    )
    assert "for precision, pid (" in fewer and fewer.endswith("Not every truss kept: mpc.")
    zero = towing_recommendation(
        {"pid": _truss_entry(8, 0.05, 1.0), "mpc": _truss_entry(8, 0.0, 0.1)}
    )
    assert "for precision, mpc (median steady max|e| 0.0 mm, against pid's 50.0 mm)" in zero
    lost = towing_recommendation({"ppc": _truss_entry(0, None, None)})
    assert lost.endswith("no controller flew every truss without a breach, stall or failure.")
