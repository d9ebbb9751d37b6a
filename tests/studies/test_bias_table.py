"""The report's ppc-ff-bias table: its verdicts read the statuses and both percentiles."""

from ppc_drake.studies.report import _bias_rows


def _entry(p50, worst, *, breached=0, stalled=0, failed=0, complete=True):
    return {
        "breached": breached,
        "stalled": stalled,
        "failed": failed,
        "simulated": 100,
        "complete": complete,
        "steady_max_abs_error_m": {"p50": p50, "max": worst},
        "median_delivered_impulse_n_s": 12.0,
    }


def _result(bias, rival):
    summary = {"runs": 100, "controllers": {"ppc-ff-bias": bias, "pid": rival}}
    target = ("ppc-ff-bias", "pid", "at most the PID's", True)
    rows = _bias_rows({"air-bearing": (summary, {"ppc-ff-bias": "tuned", "pid": "tuned"}, target)})
    assert rows[1][-1] == "-"  # the rival has no target of its own
    return rows[0][-1]


def test_met_only_when_every_run_kept_the_corridor_and_both_percentiles_are_at_most():
    assert _result(_entry(1e-3, 2e-3), _entry(1.5e-3, 2e-3)) == "met"
    assert _result(_entry(1e-3, 2.1e-3), _entry(1.5e-3, 2e-3)) == "**missed**"  # worst
    assert _result(_entry(1.6e-3, 2e-3), _entry(1.5e-3, 2e-3)) == "**missed**"  # median
    for status in ("breached", "stalled", "failed"):
        assert _result(_entry(1e-3, 2e-3, **{status: 1}), _entry(1.5e-3, 2e-3)) == "**missed**"
    assert _result(_entry(1e-3, 2e-3, complete=False), _entry(1.5e-3, 2e-3)) == "**missed**"
    # Nor against a rival whose campaign is partial.
    assert _result(_entry(1e-3, 2e-3), _entry(1.5e-3, 2e-3, complete=False)) == "**missed**"


def test_the_row_shows_the_counts_the_percentiles_and_the_impulse():
    summary = {"runs": 100, "controllers": {"ppc-ff-bias": _entry(1.234e-3, 2.5e-3, stalled=2)}}
    (row,) = _bias_rows({"orbit-pwm": (summary, {"ppc-ff-bias": "preset"}, None)})
    assert row == (
        "orbit-pwm, 100 runs",
        "ppc-ff-bias (preset)",
        "0 breached, 2 stalled, 0 failed of 100",
        "1.23 / 2.50",
        "12",
        "-",
        "-",
    )
