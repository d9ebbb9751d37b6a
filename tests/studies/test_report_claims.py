"""The claims rows of the report's page, built from summaries and run metrics: the corridor
claim over the campaign and over the deep, batched one, each with its own verdict."""

import copy
import json
from pathlib import Path

from ppc_drake.studies.report import _paper_orbit_claims

ROOT = Path(__file__).resolve().parents[2]


def _run(status="ok", steady=(0.05, 0.05, 0.05)):
    return {
        "status": status,
        "completed_s": 1000.0,
        "steady_max_abs_error_m": list(steady),
        "breach": None,
        "breached": False,
        "max_bound_ratio": 0.3,
    }


def _rows(deep):
    summary = json.loads((ROOT / "report" / "report.json").read_text())["campaign"]
    runs = {k: _run() for k in ("ppc", "pid", "ppc-only", "rbfnn-only")}
    return {r[0]: r for r in _paper_orbit_claims(runs, runs, summary, 100, "mass 200-300 kg", deep)}


def test_the_deep_campaign_has_its_own_corridor_row_and_verdict():
    """The committed 100-run campaign as the deep one with 1000 runs promised: inconclusive
    (100 of 1000 present), while the campaign's own row stays as its numbers say; one breach
    in a complete deep campaign refutes the claim there."""
    summary = json.loads((ROOT / "report" / "report.json").read_text())["campaign"]
    deep = {**copy.deepcopy(summary), "runs": 1000}
    rows = _rows(deep)
    row = rows["... over ten times the runs"]
    assert row[1].startswith("paper-orbit campaign, 1000 runs")
    assert row[3].startswith("**inconclusive**: 100 of 1000 runs present")
    assert rows["PPC-RBFNN always within e_h (paper 5, Fig. 9)"][3].startswith("**reproduced**")

    ppc = deep["controllers"]["ppc"]
    ppc.update(runs=1000, simulated=1000, ok=999, breached=1, complete=True)
    assert _rows(deep)["... over ten times the runs"][3].startswith(
        "**refuted**: 1 breached, 0 stalled, 0 failed of 1000"
    )
