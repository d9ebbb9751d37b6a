"""ppc-ff's feed-forward terms against the paper's law, and the gain search."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.cli import main
from ppc_drake.models.ppc_law import PpcRbfnnLaw
from ppc_drake.scenario import load_scenario


def _laws():
    config = load_scenario("paper-orbit").resolved_ppc()
    paper, ff = PpcRbfnnLaw(config), PpcRbfnnLaw(config, "ppc-ff")
    for law in (paper, ff):  # a known basis energy, so that x2's shift below changes nothing else
        law.net1.energy = lambda X: np.full(len(X), 2.5)
        law.net2.energy = lambda X: np.full(len(X), 40.0)
    return config, paper, ff


def test_ppc_ff_is_the_paper_law_on_the_velocity_error_plus_the_path_acceleration():
    """alpha1_ff = y_r' + alpha1, so z2_ff(x2) = z2(x2 - y_r'); u_ff = u(x2 - y_r') + y_r''/phi_low_2."""
    config, paper, ff = _laws()
    x1, x2 = np.array([0.3, -1.2, 0.05]), np.array([0.4, -0.1, 0.02])
    y_r, y_r_dot, y_r_ddot = np.array([0.1, -1.0, 0.0]), np.array([0.5, 0.2, -0.3]), np.array([0.02, -0.04, 0.01])
    e_h, e_h_dot, th1, th2 = 2.0, -0.1, np.full(3, 0.07), np.full(3, 0.03)
    args = dict(x1=x1, y_r=y_r, y_r_dot=y_r_dot, e_h=e_h, e_h_dot=e_h_dot, theta1_hat=th1, theta2_hat=th2)
    with_ff = ff.evaluate(x2=x2, y_r_ddot=y_r_ddot, **args)
    shifted = paper.evaluate(x2=x2 - y_r_dot, **args)
    assert_allclose(with_ff.z2, shifted.z2, rtol=1e-14)
    assert_allclose(with_ff.force_n, shifted.force_n + y_r_ddot / config.phi_low_2, rtol=1e-13)
    assert_allclose(with_ff.theta2_drive, shifted.theta2_drive, rtol=1e-13)
    assert_allclose(with_ff.theta1_drive, shifted.theta1_drive, rtol=1e-14)
    # The feed-forward is not small here: 300 kg x 0.04 m/s^2 = 12 N on y.
    assert abs(with_ff.force_n[1] - shifted.force_n[1]) == pytest.approx(12.0)


def test_ppc_ff_without_path_motion_is_the_paper_law():
    _, paper, ff = _laws()
    args = dict(x1=np.array([0.3, -0.2, 0.1]), x2=np.array([0.1, 0.0, -0.1]), y_r=np.zeros(3),
                y_r_dot=np.zeros(3), e_h=1.0, e_h_dot=-0.05, theta1_hat=np.full(3, 0.1),
                theta2_hat=np.full(3, 0.1))
    assert_allclose(ff.evaluate(**args, y_r_ddot=np.zeros(3)).force_n, paper.evaluate(**args).force_n,
                    rtol=0)


def test_ppc_ff_tracks_paper_orbit_inside_the_corridor(run):
    """Measured, not proved: the feed-forward removes the error the law needed to move, to mm."""
    from ppc_drake.simulation.metrics import run_metrics

    scenario, result = run("paper-orbit", "ppc-ff", ("random_seed=0",))
    m = run_metrics(result, scenario)
    assert not m["breached"] and not m["stopped_early"]
    # Measured 2.0 mm; 10x below the paper's PID (117 mm) is the target, 3 mm the regression bound.
    assert max(m["steady_max_abs_error_m"]) < 0.003


def test_tune_finds_good_gains_and_its_overlay_reproduces_the_best_run(tmp_path, capsys):
    """Own PID gains made bad (kd = 0.05: the loop rings with metres of error); the search over
    a range that holds good ones finds a candidate 100x better, and best.yaml reruns it exactly."""
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text(
        "scenario: {duration_s: 80.0, pid: {kd: 0.05}}\n"
        "seeds: [0]\n"
        "ranges:\n"
        "  pid.kd: {low: 0.5, high: 5.0}\n"
        "  pid.kp: {low: 0.2, high: 2.0}\n")
    out = tmp_path / "tune"
    assert main(["tune", "--controller", "pid", "--budget", "6", "--config", str(tune_file),
                 "--out", str(out), "--workers", "2"]) == 0
    import csv
    history = list(csv.DictReader(open(out / "history.csv")))
    assert len(history) == 7 and float(history[0]["objective_m"]) > 1.0  # the own gains
    best = min((h for h in history if h["feasible"] == "1"), key=lambda h: float(h["objective_m"]))
    assert float(best["objective_m"]) < float(history[0]["objective_m"]) / 100
    # The overlay reproduces the best candidate's run (seed 0 is the only seed).
    rerun = tmp_path / "rerun"
    assert main(["simulate", "--set", "duration_s=80", "--config", str(out / "best.yaml"),
                 "--controller", "pid", "--out", str(rerun)]) == 0
    metrics = json.loads((rerun / "metrics.json").read_text())["runs"]["pid"]
    assert max(metrics["steady_max_abs_error_m"]) == float(best["objective_m"])
    assert (out / "tune.png").exists()


def test_tune_bad_range(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("ranges:\n  ppc.K11: {low: 0.0, high: 1.0}\n")
    assert main(["tune", "--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "ranges.ppc.K11" in capsys.readouterr().err
