"""The design study's table: one row per RBF design, its ablation verdicts recomputed from that
design's own runs, and inconclusive where a design's tuned runs are not all there."""

import csv
from pathlib import Path

from ppc_drake.studies.design_choices import TUNED_SEEDS, designs, rbf_table

ROOT = Path(__file__).resolve().parents[2]


def _committed_rows():
    with open(ROOT / "report" / "design-choices.csv") as f:
        return list(csv.DictReader(f))


def test_every_design_has_a_row_with_verdicts_from_its_own_runs():
    """Each row's tuned counts are those of its own design's CSV rows, counted here by hand;
    each verdict is a verdict word."""
    rows = _committed_rows()
    table = rbf_table(rows)
    assert [(r["reach"], r["width"], (r["l1"], r["l2"])) for r in table] == list(designs())
    for row in table:
        for controller, counts in row["tuned_counts"].items():
            mine = [
                r["status"]
                for r in rows
                if r["study"] == "rbf"
                and float(r["reach"]) == row["reach"]
                and float(r["width"]) == row["width"]
                and int(r["l1"]) == row["l1"]
                and r["scenario"] == "paper-orbit"
                and r["controller"] == controller
            ]
            assert len(mine) == len(TUNED_SEEDS)
            assert {k: counts[k] for k in set(mine)} == {k: mine.count(k) for k in set(mine)}
        for verdict in (row["ppc_only_verdict"], row["rbfnn_only_verdict"]):
            assert verdict.split("**")[1] in ("reproduced", "refuted", "not supported")


def test_a_design_missing_a_tuned_seed_is_inconclusive():
    """Drop one seed's ppc-only run of the first design: "with ours the ablation never fails"
    then rests on 2 of 3 runs."""
    rows = _committed_rows()
    reach, width, (l1, _) = next(iter(designs()))
    first = [
        i
        for i, r in enumerate(rows)
        if r["study"] == "rbf"
        and float(r["reach"]) == reach
        and float(r["width"]) == width
        and int(r["l1"]) == l1
        and r["scenario"] == "paper-orbit"
        and r["controller"] == "ppc-only"
    ]
    del rows[first[0]]
    row = rbf_table(rows)[0]
    assert row["ppc_only_verdict"].startswith("**inconclusive**: ablation has 2 of its runs")
    assert not row["rbfnn_only_verdict"].startswith("**inconclusive**")
