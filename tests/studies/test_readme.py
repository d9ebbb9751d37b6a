"""The README's numbers are generated: the committed README is what the committed result files
give, and `report --check` tells a report made by other code from a current one."""

import json
import re
from pathlib import Path

import pytest

from ppc_drake.cli import main
from ppc_drake.output.provenance import versions
from ppc_drake.studies.readme import (
    BLOCK,
    CBF_MASS_FILES,
    FALSIFY_FILES,
    NO_SEARCH,
    REPORT_CAMPAIGNS,
    _towing_bias_rows,
    block_files,
    falsification_worst,
    render,
    report_cost,
)
from ppc_drake.studies.report import check, provenance, stale_result_files

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_readme_is_what_the_committed_result_files_give():
    text = (ROOT / "README.md").read_text()
    names = [m.group("name") for m in BLOCK.finditer(text)]
    assert {
        "headline",
        "claims",
        "beyond",
        "rbf-design",
        "adaptive-drive",
        "bench",
        "report-cost",
        "towing",
    } <= set(names)
    assert render(text, ROOT / "report") == text, "README is stale: run `ppc-drake report --readme`"


def test_a_number_typed_into_a_generated_block_is_caught():
    text = (ROOT / "README.md").read_text()
    block = next(m for m in BLOCK.finditer(text) if m.group("name") == "headline")
    digit = re.search(r"\d", block.group("body"))
    position = block.start("body") + digit.start()
    typed = text[:position] + str((int(text[position]) + 1) % 10) + text[position + 1 :]
    assert render(typed, ROOT / "report") == text  # rendering restores the file's number...
    assert render(typed, ROOT / "report") != typed  # ...so the test above would have failed


def test_report_check_names_what_differs(tmp_path):
    made = provenance()
    (tmp_path / "report.json").write_text(json.dumps({"provenance": made}))
    assert check(tmp_path) == []
    stale = {
        **made,
        "source": "0000000000000000",
        "scenarios": {**made["scenarios"], "air-bearing": "0"},
    }
    (tmp_path / "report.json").write_text(json.dumps({"provenance": stale}))
    problems = check(tmp_path)
    assert any("made by other code" in p for p in problems)
    assert any("scenario air-bearing" in p for p in problems)
    (tmp_path / "report.json").write_text(json.dumps({"claims": []}))
    assert check(tmp_path) == [
        f"{tmp_path / 'report.json'}: records no provenance (made by an older ppc-drake)"
    ]


def test_report_check_with_a_result_file_missing_says_which_without_a_traceback(
    tmp_path, monkeypatch, capsys
):
    """A README block whose file is missing makes the report stale, in one line, exit 1."""
    report = tmp_path / "report"
    report.mkdir()
    (report / "report.json").write_text(json.dumps({"provenance": provenance()}))
    (tmp_path / "README.md").write_text(
        "<!-- begin generated: towing -->\nold\n<!-- end generated: towing -->\n"
    )
    monkeypatch.chdir(tmp_path)
    assert main(["report", "--check", "--out", str(report)]) == 1
    out = capsys.readouterr().out
    assert "cannot render its generated blocks" in out and "towing/summary.json" in out


def test_the_towing_rows_of_the_bias_table_meet_the_target_only_with_every_truss_kept():
    def entry(ok):
        return {
            "trusses": 8,
            "ok": ok,
            "breached": 8 - ok,
            "stalled": 0,
            "failed": 0,
            "median_steady_max_abs_error_m": 0.012,
            "median_propellant_kg": 0.19,
        }

    header = ("scenario", "controller", "kept", "steady", "spent", "target", "result")
    kept = {"ppc-ff-bias": entry(8), "ppc-ff": entry(8)}
    rows = _towing_bias_rows(kept, {"pid": entry(8)}, header)
    assert [r["result"] for r in rows] == ["met", "-", "-"]
    assert rows[0]["spent"].startswith("190 g") and rows[2]["controller"] == "pid (tuned)"
    lost = {"ppc-ff-bias": entry(5), "ppc-ff": entry(8)}
    assert _towing_bias_rows(lost, {"pid": entry(8)}, header)[0]["result"] == "**missed**"


def test_the_falsification_table_sets_each_search_beside_its_monte_carlo():
    from ppc_drake.studies.readme import FALSIFIED, FALSIFIED_SCENARIOS, falsification

    def method(best, first=None, complete=True):
        return {
            "best_robustness": best,
            "best_evaluation": 3,
            "violations": 0 if first is None else 2,
            "first_violation": first,
            "complete": complete,
        }

    def summary(cma, random, worst=None):
        return {"budget": 8, "methods": {"cma": cma, "random": random}, "worst": worst}

    breach = {"status": "breached", "method": "cma", "evaluation": 5, "at_edge": ["a", "b"]}
    files = {
        f"falsify/{s}-{c}/summary.json": summary(method(0.5), method(0.6))
        for s in FALSIFIED_SCENARIOS
        for c in FALSIFIED
    }
    files["falsify/air-bearing-pid/summary.json"] = summary(
        method(-0.25, first=5), method(0.4, complete=False), breach
    )
    entry = {"simulated": 10, "breached": 1, "stalled": 0, "failed": 0, "worst_robustness": -0.9}
    files["report.json"] = {
        "compare_campaigns": {"air-bearing": {"controllers": {"pid": entry}}},
        "campaign": {"controllers": {"ppc": {**entry, "breached": 0, "worst_robustness": 0.7}}},
    }
    lines = falsification(files).splitlines()[2:]  # below the header and its rule
    rows = {tuple(cells[:2]): cells for cells in (x.strip("| ").split(" | ") for x in lines)}
    assert len(rows) == len(FALSIFIED_SCENARIOS) * len(FALSIFIED)
    pid = rows[("air-bearing", "pid")]
    assert pid[2] == "10 runs, 1 not kept, worst -0.900"
    assert pid[4] == "-0.250 (evaluation 3); 2 violations, the first at evaluation 5"
    assert pid[5] == "0.400 (evaluation 3) (partial)"
    assert pid[6] == "breached (cma 5); 2 of its values at a range's end"
    assert rows[("paper-orbit", "ppc")][2] == "10 runs, 0 not kept, worst 0.700"
    assert rows[("orbit-pwm", "ppc")][2] == "no campaign"
    files["falsify/orbit-pwm-mpc/summary.json"] = None  # a search report/falsify.sh did not run
    rows = {
        tuple(cells[:2]): cells
        for cells in (x.strip("| ").split(" | ") for x in falsification(files).splitlines()[2:])
    }
    assert rows[("orbit-pwm", "mpc")][4] == NO_SEARCH


def test_a_missing_search_renders_as_not_searched_but_a_missing_report_still_fails(tmp_path):
    text = "<!-- begin generated: falsification -->\n<!-- end generated: falsification -->\n"
    with pytest.raises(FileNotFoundError, match="report.json"):
        render(text, tmp_path)
    (tmp_path / "report.json").write_text(
        json.dumps({"compare_campaigns": {}, "campaign": {"controllers": {}}})
    )
    assert render(text, tmp_path).count(NO_SEARCH) == len(FALSIFY_FILES)


def test_report_check_names_a_result_file_another_code_made(tmp_path):
    """The files the README's blocks read record their source: one made by other code, one
    with none (an older bench.json), one unreadable: each named, exit 1; the current one not."""
    report = tmp_path / "report"
    (report / "towing").mkdir(parents=True)
    (report / "report.json").write_text(json.dumps({"provenance": provenance()}))
    now = versions()
    (report / "bench.json").write_text(json.dumps({"machine": {"cpu": "x"}}))
    (report / "towing" / "summary.json").write_text(
        json.dumps({"versions": {**now, "ppc_drake_source": "0000000000000000"}})
    )
    names = ["bench.json", "towing/summary.json"]
    problems = stale_result_files(report, names)
    assert len(problems) == 2
    assert "bench.json: records no source hash" in problems[0]
    assert "towing/summary.json: made by other code: source 0000000000000000" in problems[1]
    (report / "bench.json").write_text(
        json.dumps({"machine": {"ppc_drake_source": now["ppc_drake_source"]}})
    )
    (report / "towing" / "summary.json").write_text("{not json")
    problems = stale_result_files(report, names)
    assert len(problems) == 1 and "towing/summary.json: unreadable" in problems[0]


def test_the_readme_blocks_files_leave_out_a_search_not_run_only(tmp_path):
    text = (
        "<!-- begin generated: cbf-mass -->\nx\n<!-- end generated: cbf-mass -->\n"
        "<!-- begin generated: falsification -->\nx\n<!-- end generated: falsification -->\n"
    )
    names = block_files(text, tmp_path)
    assert set(CBF_MASS_FILES) <= set(names) and "report.json" in names
    assert not set(FALSIFY_FILES) & set(names)  # none run: left out, rendered as not searched
    (tmp_path / FALSIFY_FILES[0]).parent.mkdir(parents=True)
    (tmp_path / FALSIFY_FILES[0]).write_text("{}")
    assert FALSIFY_FILES[0] in block_files(text, tmp_path)


def test_the_worst_case_block_names_every_search_that_found_a_violation_and_only_those():
    def summary(violations, status, breach_t_s):
        method = {"violations": violations, "evaluations": 16}
        worst = {
            "status": status,
            "robustness": -0.25 if violations else 0.5,
            "breach_t_s": breach_t_s,
            "max_bound_ratio_t_s": 12.5,
            "at_edge": ["orbit.mass_kg at its max (300)"] if violations else [],
            "rerun": "ppc-drake simulate x --config w.yaml",
        }
        return {"methods": {"cma": method, "random": {**method, "violations": 0}}, "worst": worst}

    files = dict.fromkeys(FALSIFY_FILES)
    files["falsify/orbit-pwm-pid/summary.json"] = summary(3, "breached", 3000.0)
    files["falsify/paper-orbit-ppc/summary.json"] = summary(0, "ok", None)
    text = falsification_worst(files)
    first = text.splitlines()[0]
    assert first == (
        f"Searches run: 2 of {len(FALSIFY_FILES)}. A violation (breach, stall or failure) was "
        "found in: orbit-pwm pid (cma 3 of 16, random 0 of 16)."
    )
    assert "| orbit-pwm | pid | breached at t = 3000 s | -0.250 | orbit.mass_kg at its max" in text
    assert "| paper-orbit | ppc | kept, largest \\|e\\|/e_h at t = 12.5 s | 0.500 | none |" in text
    files["falsify/orbit-pwm-pid/summary.json"] = None
    assert "None found a violation." in falsification_worst(files)


def test_the_stall_block_without_its_search_says_what_to_run():
    from ppc_drake.studies.readme import STALL_FILES, stall

    assert "report/falsify.sh orbit-pwm" in stall(dict.fromkeys(STALL_FILES))


def test_the_report_cost_block_reads_every_campaign_the_committed_report_has():
    """A campaign the report flies but the block does not read would leave its cost out."""
    folders = {p.name for p in (ROOT / "report").glob("campaign-*") if p.is_dir()}
    assert folders == set(REPORT_CAMPAIGNS)


def test_the_report_cost_is_runs_times_their_mean_wall_time_per_controller():
    """Two controllers of 10 runs at 6 s and 12 s: 180 s of runs; at 1000 runs each, 18000 s,
    9000 s = 2.5 h on 2 cores; a controller that flew nothing adds nothing. The other
    campaigns cost 0."""
    empty = {"runs": 10, "controllers": {}}
    files = {f"{c}/summary.json": empty for c in REPORT_CAMPAIGNS}
    files["campaign-orbit-pwm/summary.json"] = {
        "runs": 10,
        "controllers": {
            "pid": {"simulated": 10, "mean_wall_time_s": 6.0},
            "mpc": {"simulated": 10, "mean_wall_time_s": 12.0},
            "ppc": {"simulated": 0, "mean_wall_time_s": None},
        },
    }
    text = report_cost(files)
    assert "| campaign-orbit-pwm | 3 x 10 | 3.0 | 6.00-12.00 | 2.5 |" in text
    assert "| campaign-paper-orbit | 0 x 10 | 0.0 | - | 0.0 |" in text
    # 180 s = 0.05 h of runs, 90 s of wall; 9000 s at the target, 30x its 300 s.
    assert text.endswith(
        "In all, 0.1 h of runs, about 0.0 h of wall time on 2 cores; at 1000 runs per "
        "controller, 2.5 h, 30x the target of 5 minutes. A batched run's wall time is its "
        "batch's shared out (docs/batch.md); the others are each run's own, two at a time."
    )


def test_report_check_reads_the_readme_beside_the_report_from_any_working_folder(
    tmp_path, monkeypatch, capsys
):
    """From another folder the check still reads the README beside report/ (it skipped it, and
    every file its blocks read, and passed); with no README there it says what it did not check."""
    report = tmp_path / "repo" / "report"
    report.mkdir(parents=True)
    (report / "report.json").write_text(json.dumps({"provenance": provenance()}))
    (report.parent / "README.md").write_text(
        "<!-- begin generated: towing -->\nold\n<!-- end generated: towing -->\n"
    )
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    assert main(["report", "--check", "--out", str(report)]) == 1
    assert "towing/summary.json" in capsys.readouterr().out
    (report.parent / "README.md").unlink()
    assert main(["report", "--check", "--out", str(report)]) == 0
    assert "only report.json checked" in capsys.readouterr().out


def test_a_result_made_with_other_library_versions_is_stale(tmp_path):
    """numba compiles the law and drake integrates it: another version can move the last
    digits, so a file that records one is named, like one made by other code."""
    now = versions()
    (tmp_path / "summary.json").write_text(
        json.dumps({"versions": {**now, "numba": "0.0.1", "drake": "0.1"}})
    )
    problems = stale_result_files(tmp_path, ["summary.json"])
    assert problems == [
        f"{tmp_path / 'summary.json'}: made with drake 0.1, this is {now['drake']}",
        f"{tmp_path / 'summary.json'}: made with numba 0.0.1, this is {now['numba']}",
    ]


def test_report_check_names_a_report_made_with_another_numba(tmp_path):
    now = versions()
    (tmp_path / "report.json").write_text(
        json.dumps({"provenance": provenance(), "versions": {**now, "numba": "0.0.1"}})
    )
    assert check(tmp_path) == [f"made with numba 0.0.1, this is {now['numba']}"]


def test_report_check_names_a_search_the_readme_was_written_from_but_the_report_lacks(
    tmp_path, capsys
):
    """A missing search renders as "not searched" (the README still builds), but the words
    around the falsification blocks were written from the searches: --check names each one."""
    report = tmp_path / "report"
    report.mkdir()
    (report / "report.json").write_text(
        json.dumps({"provenance": provenance(), "compare_campaigns": {}, "campaign": {}})
    )
    block = "falsification-worst"
    text = f"<!-- begin generated: {block} -->\nx\n<!-- end generated: {block} -->\n"
    (tmp_path / "README.md").write_text(render(text, report))
    assert main(["report", "--check", "--out", str(report)]) == 1
    out = capsys.readouterr().out
    assert out.count("missing (report/falsify.sh)") == len(FALSIFY_FILES)
    assert f"{report / FALSIFY_FILES[0]}: missing (report/falsify.sh)" in out


def test_report_check_names_a_campaign_folder_that_is_not_the_reports_copy(tmp_path):
    """The README's cost block reads the folders' summaries, the comparison blocks report.json's
    copies: a folder flown again (10 runs grown to 20) after the report is named."""
    copy = {"runs": 10, "controllers": {"pid": {"runs": 10, "simulated": 10}}}
    (tmp_path / "report.json").write_text(
        json.dumps({"provenance": provenance(), "compare_campaigns": {"orbit-pwm": copy}})
    )
    folder = tmp_path / "campaign-orbit-pwm-compare"
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps(copy))
    assert check(tmp_path) == []
    grown = {"runs": 20, "controllers": {"pid": {"runs": 20, "simulated": 20}}}
    (folder / "summary.json").write_text(json.dumps(grown))
    assert check(tmp_path) == [
        f"{folder / 'summary.json'}: not the summary report.json holds (changed after the report)"
    ]


def test_the_comparison_block_says_how_many_replayed_solves_failed():
    """A bench that counted its replayed solves: the block names the failures of each path."""
    from ppc_drake.studies.readme import TOWING_ALTERNATIVES, TOWING_FILES, alternatives
    from tests.studies.test_alternatives import _summary

    cost = {
        "qp": {"median_ms": 3.0, "worst_ms": 5.0, "failed_samples": 2},
        "with_shortcut": {"median_ms": 0.5, "worst_ms": 4.0, "failed_samples": 1},
        "samples": 100,
        "qp_samples": 7,
        "replayed_samples": 20,
    }
    report = {"compare_campaigns": {"orbit-pwm": _summary()}, "recommendation": ["- pick"]}
    truss = {"trusses": 2, "ok": 0, "median_steady_max_abs_error_m": None}
    files = {
        "report.json": report,
        "bench.json": {"qp_costs": {"orbit-pwm": cost}},
        **{
            f: {"controllers": dict.fromkeys(("pid", *TOWING_ALTERNATIVES), truss)}
            for f in TOWING_FILES
        },
    }
    text = alternatives(files)
    assert (
        "- orbit-pwm: the QP was needed on 7 of 100 samples; with that shortcut a sample takes "
        "0.50 ms median, 4.00 ms worst. Of its 20 samples solved again, the QP failed on 2, "
        "the default path on 1." in text
    )
    assert "- pick\n- **towing** (2 trusses" in text


def _fuel_run(impulse, steady, status="ok", controller="mpc"):
    return {
        "runs": {
            controller: {
                "status": status,
                "completed_s": 4000.0 if status == "ok" else 1200.0,
                "steady_max_abs_error_m": steady,
                "max_bound_ratio": 0.25,
                "delivered_impulse_n_s": impulse,
                "propellant_kg": impulse / 640.0,
                "qp_samples": 40000,
                "controller_samples": 40000,
                "slack_samples": 0,
                "qp_failed_samples": 0,
                "wall_time_s": 150.0,
            }
        }
    }


def test_the_mpc_weights_block_gives_each_setting_against_the_preset_and_ppc_ff_bias():
    """Impulse 20 (preset) -> 18, 10, 30, 12 N s (-10 %, -50 %, +50 %, -40 %); worst axis
    40 -> 36, 50, 20, 44 mm (-10 %, +25 %, -50 %, +10 %). The 10 N s setting breached: the
    least spent among those that kept the corridor is 12 N s, their best worst error 20 mm,
    beside ppc-ff-bias's 5 N s and 6 mm."""
    from ppc_drake.studies.readme import FUEL_FILES, fuel

    runs = [
        _fuel_run(20.0, [0.040, 0.01, 0.02]),
        _fuel_run(18.0, [0.036, 0.01, 0.02]),
        _fuel_run(10.0, [0.02, 0.05, 0.02], "breached"),
        _fuel_run(30.0, [0.02, 0.01, 0.01]),
        _fuel_run(12.0, [0.044, 0.01, 0.02]),
        _fuel_run(5.0, [0.006, 0.001, 0.002], controller="ppc-ff-bias"),
    ]
    runs[2]["runs"]["mpc"]["breach"] = {"t_s": 1604.8, "axis": "y"}
    text = fuel(dict(zip(FUEL_FILES, runs)))
    assert "| 1e5 | 0.3 | breach at 1604.8 s on y | 20.0 / 50.0 / 20.0 | 0.250 | 10.0 N s |" in text
    assert text.endswith(
        "Against the preset's weights, at R = 1e5, c = 0.03 the impulse changes by -10 % and "
        "the worst axis's steady max|e| by -10 %; at R = 1e5, c = 0.3 the impulse changes by "
        "-50 % and the worst axis's steady max|e| by +25 %, but the run did not keep the "
        "corridor (breach at 1604.8 s on y); at R = 1e4, c = 0 the impulse changes by +50 % "
        "and the worst axis's steady max|e| by -50 %; at R = 1e6, c = 0 the impulse changes "
        "by -40 % and the worst axis's steady max|e| by +10 %. On the same run ppc-ff-bias (no "
        "breach) spent 5.0 N s with a worst steady max|e| of 6.0 mm; the MPC's settings that "
        "kept the corridor spent at least 12.0 N s, and their best worst steady max|e| was "
        "20.0 mm."
    )
    runs[4] = _fuel_run(1.0, None, "stalled")
    stalled = fuel(dict(zip(FUEL_FILES, runs)))
    assert stalled.endswith("A run did not fly its steady window: the trade is not measured.")


def _table_run(controller, steady, status="ok", saturated=0.01, broken=("saturation",)):
    run = {
        "status": status,
        "completed_s": 2000.0 if status == "ok" else 512.3,
        "steady_max_abs_error_m": steady,
        "max_bound_ratio": 0.08 if status == "ok" else 1.0,
        "assumptions": {"saturation": {"measure": saturated}},
        "assumptions_broken": list(broken),
    }
    if status == "breached":
        run["breach"] = {"t_s": 512.3, "axis": "x"}
    return {"runs": {controller: run}}


def test_the_estimator_block_decides_each_claim_as_the_claims_table_and_says_what_changes():
    """Constructed runs. Preset: PPC 4.0 / 4.1 mm (inside 3-7 mm), the ablations as good (the
    claim refuted). Force as process noise: PPC breaches (corridor refuted, accuracy
    inconclusive, ablations not supported). A tenth of the process noise: PPC 6.9 / 7.1 mm,
    partly outside 3-7 mm. Ten times: PPC kept, the PID breached (left out of PID against PPC).
    True state: PPC 1 mm (below), rbfnn-only 1.2 mm (worse by more than 5 %), the PID 0.5 / 5 mm
    (its worst axis above PPC's, its best below). PID's worst axis is below PPC's under 3 of the
    4 estimators where both kept the corridor: the preset, process-noise-10x (which flies the
    preset's runs here) and a tenth of the process noise; not the true state."""
    from ppc_drake.studies.readme import ESTIMATOR_FILES, ESTIMATORS, FAST_FANS, estimator

    def runs(ppc, status="ok", pid=([0.0015, 0.0017], "ok"), rbfnn=(0.0041, 0.0040)):
        return {
            "ppc": _table_run("ppc", ppc, status, broken=("saturation", "hold")),
            "ppc-only": _table_run("ppc-only", [0.0040, 0.0041]),
            "rbfnn-only": _table_run("rbfnn-only", list(rbfnn)),
            "pid": _table_run("pid", *pid),
        }

    flown = {
        "known-command": runs([0.0040, 0.0041]),
        "process-noise": runs(None, "breached"),
        "process-0.1x": runs([0.0069, 0.0071]),
        "process-10x": runs([0.0040, 0.0041], pid=([0.001, 0.001], "breached")),
        "true-state": runs([0.0010, 0.0010], pid=([0.0005, 0.005], "ok"), rbfnn=(0.0012, 0.0)),
    }

    def files(flown):
        made = {
            f"estimator/{folder}-{c}/metrics.json": flown.get(folder, flown["known-command"])[c]
            for _, folder in ESTIMATORS
            for c in ("ppc", "ppc-only", "rbfnn-only", "pid")
        }
        made[FAST_FANS] = _table_run("ppc", [0.0019, 0.0018], saturated=0.05)
        return made

    assert set(files(flown)) == set(ESTIMATOR_FILES)
    text = estimator(files(flown))
    lines = text.splitlines()
    preset_row = next(line for line in lines if line.startswith("| Kalman filter fed"))
    assert "| no breach; 0.080 | 4.0 / 4.1 | 1 % | ppc-only 4.1, rbfnn-only 4.1 |" in preset_row
    assert "| **reproduced** | **reproduced** (within 3–7 mm) |" in preset_row
    assert "| 1.5 / 1.7 (no breach) |" in preset_row
    assert "rbfnn-only 1.2 |" in text and "| **refuted**: partly outside 3–7 mm |" in text
    assert lines[-6:] == [
        "- within e_h throughout: with the preset's estimator **reproduced**; the same filter, "
        "the force as process noise: **refuted** (breached).",
        "- about 5 mm after 1000 s: with the preset's estimator **reproduced** (within 3–7 mm); "
        "the same filter, the force as process noise: **inconclusive**: PPC breach at 512.3 s "
        "on x, before the end of its steady window; fed the force, process noise a tenth: "
        "**refuted**: partly outside 3–7 mm; the true state (no camera): **refuted**: below "
        "3–7 mm.",
        "- the ablations: with the preset's estimator **refuted**: no ablation fails, and each "
        "does as well as the full law; the same filter, the force as process noise: **not "
        "supported**: the full law fails too; the true state (no camera): **refuted**: no "
        "ablation fails, though one is worse by more than 5 % in its steady error.",
        "- The PPC runs were tested outside the law's assumptions: hold (6 runs), saturation "
        "(6 runs).",
        "- PID against PPC: PID's worst axis is below PPC's under 3 of the 4 estimators where "
        "both kept the corridor.",
        "- The true state with the fans' lag cut to 0.01 s: PPC no breach, steady max|e| "
        "1.9 / 1.8 mm, 5 % of its samples saturating the fans.",
    ]
    unchanged = estimator(files({"known-command": flown["known-command"]}))
    assert (
        "- the ablations: with the preset's estimator **refuted**: no ablation fails, and each "
        "does as well as the full law; the same under every other estimator flown.\n"
    ) in unchanged
