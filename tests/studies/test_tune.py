"""The gain search (`ppc-drake tune`): it finds better gains, its overlay reruns the best run, and
bad ranges are refused."""

import csv
import json
from pathlib import Path

import pytest

from ppc_drake.cli import main
from ppc_drake.scenario import load_scenario
from ppc_drake.studies.tune import candidates, load_tune_config


def test_tune_finds_good_gains_and_its_overlay_reproduces_the_best_run(tmp_path, capsys):
    """Own PID gains made bad (kd = 0.05: the loop rings with metres of error); the search over
    a range that holds good ones finds a candidate 100x better, and best.yaml reruns it exactly."""
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text(
        "scenario: {duration_s: 80.0, pid: {kd: 0.05}}\n"
        "seeds: [0]\n"
        "ranges:\n"
        "  pid.kd: {low: 0.5, high: 5.0}\n"
        "  pid.kp: {low: 0.2, high: 2.0}\n"
    )
    out = tmp_path / "tune"
    assert (
        main(
            [
                "tune",
                "--controller",
                "pid",
                "--budget",
                "6",
                "--config",
                str(tune_file),
                "--out",
                str(out),
                "--workers",
                "2",
            ]
        )
        == 0
    )
    import csv

    history = list(csv.DictReader(open(out / "history.csv")))
    assert len(history) == 7 and float(history[0]["objective_m"]) > 1.0  # the own gains
    best = min((h for h in history if h["feasible"] == "1"), key=lambda h: float(h["objective_m"]))
    assert float(best["objective_m"]) < float(history[0]["objective_m"]) / 100
    # The overlay reproduces the best candidate's run (seed 0 is the only seed).
    rerun = tmp_path / "rerun"
    assert (
        main(
            [
                "simulate",
                "--set",
                "duration_s=80",
                "--config",
                str(out / "best.yaml"),
                "--controller",
                "pid",
                "--out",
                str(rerun),
            ]
        )
        == 0
    )
    metrics = json.loads((rerun / "metrics.json").read_text())["runs"]["pid"]
    assert max(metrics["steady_max_abs_error_m"]) == float(best["objective_m"])
    assert (out / "tune.png").exists()


def test_tune_bad_range(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("ranges:\n  ppc.K11: {low: 0.0, high: 1.0}\n")
    assert main(["tune", "--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "ranges.ppc.K11" in capsys.readouterr().err


EXAMPLE = f"{Path(__file__).resolve().parents[2] / 'examples' / 'lqr_controller.py'}:make"


def test_a_plugin_is_tuned_over_its_controller_gains(tmp_path, capsys):
    tune_file = tmp_path / "tune.yaml"
    ranges = "ranges:\n  controller_gains.effort_weight: {low: 0.1, high: 100.0}\n"
    tune_file.write_text("scenario: {duration_s: 40.0}\nseeds: [0]\n" + ranges)
    out = tmp_path / "t"
    argv = ["tune", "--controller", EXAMPLE, "--budget", "3", "--config", str(tune_file)]
    # Candidate 0 is the scenario's own gains: without them the search cannot start.
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "scenario: {controller_gains: {<gain>: <value>}}" in err[0]
    tune_file.write_text(
        "scenario: {duration_s: 40.0, controller_gains: {effort_weight: 10.0}}\nseeds: [0]\n"
        + ranges
    )
    assert main([*argv, "--out", str(out)]) == 0
    with open(out / "history.csv") as f:
        history = list(csv.DictReader(f))
    weights = [float(h["controller_gains.effort_weight"]) for h in history]
    objectives = {h["objective_m"] for h in history}
    assert len(history) == 4 and weights[0] == 10.0 and len(objectives) == 4
    assert "controller_gains:\n  effort_weight:" in (out / "best.yaml").read_text()


def test_a_controller_without_default_ranges_needs_a_tune_file(tmp_path, capsys):
    from ppc_drake.scenario import ScenarioError, load_scenario
    from ppc_drake.studies.tune import load_tune_config

    with pytest.raises(ScenarioError, match="ranges: ppc-only has no default ranges"):
        load_tune_config(None, load_scenario("paper-orbit"), "ppc-only")
    # With ranges, the plug-in's ports are checked before any run (one line, exit 2).
    bad = f"{Path(__file__).resolve().parents[1] / 'plugins' / 'bad.py'}:unknown_input"
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text("ranges:\n  pid.kp: {low: 0.1, high: 1.0}\n")
    argv = ["tune", "--controller", bad, "--config", str(tune_file)]
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    assert "input port 'wind' is not one of" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_a_gain_whose_value_is_a_rule_is_candidate_0_by_its_rule():
    """cbf.rate_1_s is None in the presets (the barrier's rule picks it): candidate 0 keeps the
    rule, assigning nothing, and the draws give it values from the range."""
    config = load_tune_config(None, load_scenario("orbit-pwm"), "pid-cbf")
    (index, own), *drawn = candidates(config, 3)
    assert index == 0 and own["cbf.rate_1_s"] is None and own["pid.kp"] == 0.3399
    low, high = config.ranges["cbf.rate_1_s"].low, config.ranges["cbf.rate_1_s"].high
    assert all(low <= values["cbf.rate_1_s"] <= high for _, values in drawn)
