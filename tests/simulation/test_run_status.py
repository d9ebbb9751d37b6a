"""Run statuses end to end: a stalled run says so in metrics.json, the simulate table, the exit
code, a campaign row, the summary and the report's verdicts; nothing counts it as a success."""

import csv
import json

import pytest

from ppc_drake.cli import EXIT_INCOMPLETE, main
from ppc_drake.simulation.run_status import ALL_STATUSES, status_counts
from ppc_drake.studies.campaign import format_summary
from ppc_drake.studies.verdicts import corridor_verdict

# One integrator step allowed per control period: normal runs take one or two, so the guard
# ends this one in its first periods (RunGuard).
STALL = ["--set", "max_steps_per_period=1"]


def test_a_forced_stall_is_stalled_in_metrics_table_and_exit_code(tmp_path, capsys):
    out = tmp_path / "stall"
    code = main(["simulate", "--duration", "20", "--controller", "ppc", *STALL, "--out", str(out)])
    assert code == EXIT_INCOMPLETE
    run = json.loads((out / "metrics.json").read_text())["runs"]["ppc"]
    assert run["status"] == "stalled" and not run["breached"]
    assert run["completed_s"] < 20.0 and "integrator stalled" in run["message"]
    # The window t >= 10 s was not flown to its end: no number that reads as complete.
    assert run["steady_max_abs_error_m"] is None and run["steady_window"]["complete"] is False
    text = capsys.readouterr().out
    row = next(line for line in text.splitlines() if line.startswith("ppc "))
    assert row.split()[1] == "stalled"
    assert "ppc: STALLED: integrator stalled" in text  # on stdout, not only stderr


def test_stalled_campaign_rows_are_counted_and_no_verdict_says_reproduced(tmp_path, capsys):
    out = tmp_path / "c"
    assert (
        main(
            [
                "campaign",
                "--runs",
                "2",
                "--controllers",
                "ppc",
                "--set",
                "duration_s=20",
                *STALL,
                "--out",
                str(out),
                "--workers",
                "1",
            ]
        )
        == 0
    )
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["stalled", "stalled"]
    assert all(r["steady_max_abs_error_m"] == "" and "stalled" in r["message"] for r in rows)
    ppc = json.loads((out / "summary.json").read_text())["controllers"]["ppc"]
    assert (ppc["ok"], ppc["breached"], ppc["stalled"], ppc["simulated"]) == (0, 0, 2, 2)
    assert ppc["breach_rate"] == 0.0 and ppc["breach_or_stall_rate"] == 1.0
    assert ppc["steady_max_abs_error_m"] is None  # no run flew its window: no percentiles
    table = capsys.readouterr().out
    line = next(line for line in table.splitlines() if line.startswith("ppc "))
    # ok, breached, stalled, failed, invalid
    assert line.split()[1:6] == ["0", "0", "2", "0", "0"]
    # The corridor claim read from this summary is not reproduced: a stall refutes it.
    verdict = corridor_verdict(ppc, expected_runs=2)
    assert "reproduced" not in verdict and "2 stalled" in verdict


def test_summary_table_shows_every_status_and_an_incomplete_campaign():
    entry = {**status_counts(["ok", "breached", "stalled", "invalid"]), "runs": 4, "simulated": 3}
    entry.update(
        {
            "complete": False,
            "breach_rate": 1 / 3,
            "breach_rate_95ci": [0.06, 0.79],
            "breach_or_stall_rate": 2 / 3,
            "breach_or_stall_rate_95ci": [0.21, 0.94],
            "steady_max_abs_error_m": {
                "p5": 0.01,
                "p50": 0.02,
                "p95": 0.03,
                "max": 0.03,
                "runs": 2,
            },
        }
    )
    text = format_summary({"scenario": "paper-orbit", "runs": 6, "controllers": {"ppc": entry}})
    line = next(line for line in text.splitlines() if line.startswith("ppc "))
    assert line.split()[1:6] == ["1", "1", "1", "0", "1"]
    assert "0.333 [0.060, 0.790]" in line and "0.667 [0.210, 0.940]" in line
    assert "INCOMPLETE: runs missing: ppc 2" in text


def test_status_counts_refuses_an_unknown_word():
    assert status_counts(["ok", "stalled", "ok"]) == {
        **dict.fromkeys(ALL_STATUSES, 0),
        "ok": 2,
        "stalled": 1,
    }
    with pytest.raises(ValueError, match="stopped"):
        status_counts(["stopped"])
