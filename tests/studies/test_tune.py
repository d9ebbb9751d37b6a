"""The gain search (`ppc-drake tune`): it finds better gains, its overlay reruns the best run, and
bad ranges are refused."""

import json

from ppc_drake.cli import main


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
