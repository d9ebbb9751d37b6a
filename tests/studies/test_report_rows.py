"""The report page's rows, built from summaries and run metrics: the beyond-the-paper targets
say met or missed only over complete campaigns whose runs flew their steady window."""

import copy
import json
from pathlib import Path

from ppc_drake.studies.report import _beyond_rows

ROOT = Path(__file__).resolve().parents[2]


def _run(steady=(0.001, 0.001)):
    return {
        "status": "ok",
        "completed_s": 2000.0,
        "steady_max_abs_error_m": list(steady),
        "breach": None,
    }


def _beyond(summary, tuned):
    rows = _beyond_rows(summary, tuned, {"ppc-ff": _run(), "pid": _run((0.002, 0.002))}, 100)
    return {r[0]: r[3] for r in rows}


def test_the_targets_read_met_or_missed_only_over_whole_campaigns():
    """The committed campaigns decide each target; with the tuned ppc-ff campaign cut to 3 of
    its 100 runs, each target that reads it says inconclusive (it said missed, or met)."""
    report = json.loads((ROOT / "report" / "report.json").read_text())
    summary, tuned = report["campaign"], report["campaign_tuned"]
    words = _beyond(summary, tuned)
    assert words["ppc-ff (tuned) keeps the corridor"] in ("met", "**missed**")
    assert words["ppc-ff at least 10x below the paper's PID"] in ("met", "**missed**")
    partial = copy.deepcopy(tuned)
    partial["controllers"]["ppc-ff"].update(runs=3, simulated=3, ok=3, complete=False)
    words = _beyond(summary, partial)
    assert words["ppc-ff (tuned) keeps the corridor"].startswith("**inconclusive**: 3 of 100")
    for target in (
        "ppc-ff at least 10x below the paper's PID",
        "ppc-ff at least 3x below the tuned PID",
    ):
        assert words[target].startswith("**inconclusive**: ppc-ff (tuned) has 3 of its runs")
    assert words["air-bearing: ppc-ff no worse than PID, inside the corridor"] == "met"
