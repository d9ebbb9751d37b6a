"""The gain search (`ppc-drake tune`): it finds better gains, its overlay reruns the best run, and
bad ranges are refused."""

import csv
import json
import math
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


# The search's bookkeeping, on constructed runs: map_runs is replaced by a table of outcomes
# looked up by the gains and the seed each task assigns, so no simulation runs and the right
# answers are worked out by hand from the table.


def _assigned(task):
    """{key: text} of a task's KEY=VALUE assignments."""
    return dict(a.split("=", 1) for a in task.assignments)


def _fake_runs(monkeypatch, outcome, seen=None):
    """map_runs in the tune module: each task's row is outcome(kp, seed) -> (status, error)."""
    import ppc_drake.studies.tune as tune

    def fake(tasks, on_result, executor=None, **_):
        for task in tasks:
            assigned = _assigned(task)
            status, error, *extra = outcome(float(assigned["pid.kp"]), int(assigned["random_seed"]))
            if seen is not None:
                seen.append(task)
            row = {"run": task.index, "controller": "pid", "status": status, **dict(*extra)}
            on_result(task, {**row, "steady_max_abs_error_m": "" if error is None else error})

    monkeypatch.setattr(tune, "map_runs", fake)


def _fixed_candidates(monkeypatch, kps):
    import ppc_drake.studies.tune as tune

    monkeypatch.setattr(
        tune, "candidates", lambda config, budget: list(enumerate({"pid.kp": kp} for kp in kps))
    )


def test_the_best_is_the_lowest_worst_seed_among_candidates_ok_on_every_seed(
    tmp_path, capsys, monkeypatch
):
    """Five candidates x seeds 3 and 8, outcomes by hand. Worst over the seeds (max): 0.050,
    -, 0.030, 0.028, -. Candidate 1 (best seed 0.010) breached on seed 8 and candidate 4 (0.001)
    stalled on seed 3: both are out, however small their other error. The best is candidate 3
    at 0.028 m; a best-seed objective would pick 2 (0.020), counting any ok seed 1 (0.012),
    the max 0 (0.050). Stalls and breaches of a study are counted results: exit 0."""
    table = {
        (0.3, 3): ("ok", 0.040),
        (0.3, 8): ("ok", 0.050),
        (0.5, 3): ("ok", 0.010),
        (0.5, 8): ("breached", 0.012),  # a PID breach flies on: it has steady numbers
        (0.7, 3): ("ok", 0.030),
        (0.7, 8): ("ok", 0.020),
        (0.9, 3): ("ok", 0.025),
        (0.9, 8): ("ok", 0.028),
        (1.1, 3): ("stalled", None),
        (1.1, 8): ("ok", 0.001),
    }
    _fixed_candidates(monkeypatch, [0.3, 0.5, 0.7, 0.9, 1.1])
    # A seed the tune file does not name is a KeyError here: the runs use seeds 3 and 8.
    _fake_runs(monkeypatch, lambda kp, seed: table[(kp, seed)])
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text("seeds: [3, 8]\nranges:\n  pid.kp: {low: 0.1, high: 2.0}\n")
    out = tmp_path / "t"
    argv = ["tune", "--controller", "pid", "--budget", "4", "--config", str(tune_file)]
    assert main([*argv, "--out", str(out)]) == 0
    with open(out / "history.csv") as f:
        history = list(csv.DictReader(f))
    assert [h["feasible"] for h in history] == ["1", "0", "1", "1", "0"]
    assert [float(h["objective_m"]) for h in history] == [0.050, math.inf, 0.030, 0.028, math.inf]
    assert [h["statuses"] for h in history][1::3] == ["ok breached", "stalled ok"]
    best = (out / "best.yaml").read_text()
    header = "# ppc-drake tune: candidate 3, worst steady max|e| over the seeds 0.028 m\n"
    assert best.startswith(header)
    assert load_scenario("paper-orbit", [out / "best.yaml"]).pid.kp == 0.9
    assert "best (candidate 3): 0.028 m, pid.kp=0.9" in capsys.readouterr().out


def test_a_candidate_whose_mpc_failed_a_solve_is_out_and_every_sample_is_counted(
    tmp_path, monkeypatch
):
    """Seeds 3 and 8, 100 samples each. Candidate 0: 2 + 1 slack samples, no failed solve,
    0.05 m. Candidate 1: 0.01 m, but one failed solve on seed 8 (the last force held): out,
    whatever its error. History: each candidate's counts summed over its seeds."""
    from ppc_drake.studies.tune import GainRange, TuneConfig

    def outcome(kp, seed):
        failed = 1 if (kp, seed) == (0.5, 8) else 0
        slack = {3: 2, 8: 1}[seed] if kp == 0.3 else 0
        counts = {
            "qp_samples": 10,
            "qp_failed_samples": failed,
            "slack_samples": slack,
            "controller_samples": 100,
        }
        return ("ok", 0.05 if kp == 0.3 else 0.01, counts)

    _fixed_candidates(monkeypatch, [0.3, 0.5])
    _fake_runs(monkeypatch, outcome)
    config = TuneConfig(
        scenario=load_scenario("paper-orbit"), seeds=[3, 8], ranges={"pid.kp": GainRange(0.1, 2.0)}
    )
    history, best = _pid_search(config, 1, tmp_path)
    assert [h["feasible"] for h in history] == [1, 0] and best["candidate"] == 0
    assert [(h["slack_samples"], h["qp_failed_samples"]) for h in history] == [(3, 0), (0, 1)]
    assert {h["controller_samples"] for h in history} == {200}
    with open(tmp_path / "t" / "history.csv") as f:
        assert list(csv.DictReader(f))[1]["qp_failed_samples"] == "1"


def test_a_tune_of_the_mpc_flies_it_and_counts_its_samples(tmp_path):
    """The MPC's weights searched for real: orbit-pwm 2 s, one seed, two candidates; each
    history row counts that run's 20 samples at the 0.1 s period."""
    from ppc_drake.studies.tune import run_search

    scenario = load_scenario("orbit-pwm", assignments=["duration_s=2"])
    config = load_tune_config(None, scenario, "mpc")
    config.seeds = [0]
    history, best = run_search(
        scenario_name="orbit-pwm",
        controller="mpc",
        config=config,
        budget=1,
        out_dir=tmp_path / "t",
        log=lambda line: None,
    )
    assert [h["controller_samples"] for h in history] == [20, 20]
    assert all(h["qp_failed_samples"] == 0 for h in history) and best is not None


def test_a_controller_that_counts_nothing_adds_no_columns(tmp_path, monkeypatch):
    """A PID's history has no sample counts (nothing to count)."""
    from ppc_drake.studies.tune import GainRange, TuneConfig

    _fixed_candidates(monkeypatch, [0.3])
    _fake_runs(monkeypatch, lambda kp, seed: ("ok", 0.02))
    config = TuneConfig(
        scenario=load_scenario("paper-orbit"), seeds=[0], ranges={"pid.kp": GainRange(0.1, 2.0)}
    )
    (h,), _ = _pid_search(config, 0, tmp_path)
    assert "controller_samples" not in h and h["feasible"] == 1


def _pid_search(config, budget, tmp_path):
    """run_search of the PID on paper-orbit into tmp_path/t, silent: (history, best)."""
    from ppc_drake.studies.tune import run_search

    return run_search(
        scenario_name="paper-orbit",
        controller="pid",
        config=config,
        budget=budget,
        out_dir=tmp_path / "t",
        log=lambda line: None,
    )


def test_a_tie_keeps_the_earliest_candidate_so_the_own_gains_stay_unless_beaten(
    tmp_path, monkeypatch
):
    """Candidates 0 and 2 both 0.020 m (candidate 1 0.030): the own gains are kept; a draw
    must be strictly better to replace them (and the answer does not depend on run order)."""
    from ppc_drake.studies.tune import GainRange, TuneConfig

    errors = {0.3: 0.020, 0.5: 0.030, 0.7: 0.020}
    _fixed_candidates(monkeypatch, list(errors))
    _fake_runs(monkeypatch, lambda kp, seed: ("ok", errors[kp]))
    config = TuneConfig(
        scenario=load_scenario("paper-orbit"), seeds=[0], ranges={"pid.kp": GainRange(0.1, 2.0)}
    )
    _, best = _pid_search(config, 2, tmp_path)
    assert (best["candidate"], best["pid.kp"], best["objective_m"]) == (0, 0.3, 0.020)


def test_every_candidate_flies_the_tune_files_seeds_with_the_same_dispersions(
    tmp_path, monkeypatch
):
    """Seeds 3 and 8: each candidate's runs assign random_seed 3 and 8 (not the seeds' places 0,
    1), and draw the dispersions from Drake's generator seeded with the seed itself, the same
    draw for every candidate (common random numbers: candidates differ only by their gains)."""
    from pydrake.common import RandomGenerator
    from pydrake.common.schema import Uniform

    from ppc_drake.studies.tune import GainRange, TuneConfig

    seen = []
    _fake_runs(monkeypatch, lambda kp, seed: ("ok", 0.01 * kp), seen)
    mass = Uniform(290.0, 310.0)
    config = TuneConfig(
        scenario=load_scenario("paper-orbit"),
        seeds=[3, 8],
        dispersions={"orbit.mass_kg": mass},
        ranges={"pid.kp": GainRange(0.1, 2.0)},
    )
    history, _ = _pid_search(config, 3, tmp_path)
    # The truth: the documented rule, a generator seeded with the run's seed (Drake's own).
    expected = {(str(s), repr(mass.Sample(RandomGenerator(s)))) for s in (3, 8)}
    assert len(expected) == 2 and len(seen) == 4 * 2
    for h in history:
        runs = [_assigned(t) for t in seen if _assigned(t)["pid.kp"] == repr(h["pid.kp"])]
        assert {(a["random_seed"], a["orbit.mass_kg"]) for a in runs} == expected, h


def test_tune_set_overrides_the_tune_files_scenario_for_every_run(tmp_path, monkeypatch):
    """--set comes last, as in simulate: over the tune file's pid {kp: 0.5, kd: 2.0} it makes
    candidate 0 (the own gains) kp 0.7 and every run's scenario kd 3.0; the tune file's
    duration, which --set leaves alone, stays 40 s."""
    import yaml

    seen = []
    _fake_runs(monkeypatch, lambda kp, seed: ("ok", 0.01), seen)
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text(
        "scenario: {duration_s: 40.0, pid: {kp: 0.5, kd: 2.0}}\nseeds: [0]\n"
        "ranges:\n  pid.kp: {low: 0.1, high: 1.0}\n"
    )
    argv = ["tune", "--controller", "pid", "--budget", "2", "--config", str(tune_file)]
    argv += ["--set", "pid.kp=0.7", "--set", "pid.kd=3.0", "--out", str(tmp_path / "t")]
    assert main(argv) == 0
    with open(tmp_path / "t" / "history.csv") as f:
        assert float(next(csv.DictReader(f))["pid.kp"]) == 0.7
    assert len(seen) == 3 and _assigned(seen[0])["pid.kp"] == "0.7"
    for task in seen:
        scenario = yaml.safe_load(task.scenario_yaml)
        assert (scenario["duration_s"], scenario["pid"]["kd"]) == (40.0, 3.0)


def test_a_range_of_no_field_is_refused_before_anything_is_written(tmp_path, capsys):
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text("seeds: [0]\nranges:\n  ppc.K99: {low: 0.1, high: 1.0}\n")
    out = tmp_path / "o"
    assert main(["tune", "--budget", "1", "--config", str(tune_file), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'ppc.K99' is not a scenario field" in err[0]
    assert not out.exists()


def test_a_dispersion_of_no_field_is_refused_naming_it(tmp_path, capsys, monkeypatch):
    import ppc_drake.studies.tune as tune
    from ppc_drake.studies.campaign import run_tasks

    # In-process runs (a refused draw is an invalid row, never simulated): no worker start-up.
    monkeypatch.setattr(
        tune,
        "map_runs",
        lambda tasks, on_result, executor=None: [
            on_result(t, r) for t, r in zip(tasks, run_tasks(list(tasks)))
        ],
    )
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text(
        "scenario: {duration_s: 2.0}\nseeds: [0]\n"
        "dispersions:\n  orbit.mass_kgg: !Uniform {min: 290.0, max: 310.0}\n"
        "ranges:\n  pid.kp: {low: 0.1, high: 1.0}\n"
    )
    out = tmp_path / "o"
    argv = ["tune", "--controller", "pid", "--budget", "1", "--config", str(tune_file)]
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "orbit.mass_kgg" in err[0]
    assert not out.exists()
