"""The example plug-in (examples/lqr_controller.py): its gain is the discrete LQR's, and it flies
every preset through the command line and a campaign like a built-in controller."""

import csv
import json
import sys
from pathlib import Path

import numpy as np
import pytest

import ppc_drake as pd
from ppc_drake.cli import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "lqr_controller.py"
SPEC = f"{EXAMPLE}:make"


def _example_module():
    """The example's module as the product imported it (its lqr_gain and DEFAULT_GAINS)."""
    return sys.modules[pd.resolve_controller(SPEC).factory.__module__]


def _riccati_gain(T, q, r, iterations=20000):
    """K of the sampled double integrator by iterating the Riccati difference equation."""
    A = np.array([[1.0, T], [0.0, 1.0]])
    B = np.array([[0.5 * T**2], [T]])
    P = np.diag(q)
    for _ in range(iterations):
        K = np.linalg.solve(r + B.T @ P @ B, B.T @ P @ A)
        P = np.diag(q) + A.T @ P @ (A - B @ K)
    return K


@pytest.mark.parametrize("weights", [(1.0, 0.0, 10.0), (4.0, 0.5, 0.2)])
def test_the_example_gain_is_the_discrete_lqr(weights):
    q_e, q_v, r = weights
    K = _example_module().lqr_gain(0.1, position_weight=q_e, velocity_weight=q_v, effort_weight=r)
    np.testing.assert_allclose(K, _riccati_gain(0.1, [q_e, q_v], r), rtol=1e-9)


def test_the_example_force_is_the_mass_times_the_law():
    scenario = pd.load_scenario("paper-orbit", assignments=["duration_s=5"])
    result = pd.simulate(scenario, SPEC)
    module = _example_module()
    k_e, k_v = module.lqr_gain(0.1, **module.DEFAULT_GAINS)[0]
    # The first sample (t = 0, held and logged at t = 0) from the initial state and the path.
    x, ref = result.series["state"][0], result.series["reference"][0]
    expected = scenario.pid.nominal_mass_kg * (
        ref[6:9] - k_e * (x[:3] - ref[:3]) - k_v * (x[3:] - ref[3:6])
    )
    np.testing.assert_allclose(result.series["force"][0], expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("preset", pd.preset_names())
def test_the_example_flies_every_preset_through_simulate(tmp_path, preset):
    out = tmp_path / preset
    extra = ["--set", "truss_spread.count=1"] if preset == "towing" else []
    argv = ["simulate", preset, "--controller", SPEC, "--duration", "60", *extra]
    assert main([*argv, "--out", str(out)]) == 0
    if preset == "towing":
        with open(out / "towing.csv") as f:
            rows = list(csv.DictReader(f))
        assert [r["controller"] for r in rows] == ["lqr"] and (
            out / "series/truss0-lqr.npz"
        ).exists()
        return
    run = json.loads((out / "metrics.json").read_text())["runs"]["lqr"]
    assert run["status"] in ("ok", "breached") and run["completed_s"] == 60.0
    assert run["plugin"]["spec"] == SPEC and len(run["plugin"]["sha256"]) == 16
    assert (out / "lqr.npz").exists() and (out / "tracking_error.png").exists()


def test_the_example_in_a_campaign_beside_the_pid(tmp_path, capsys):
    out = tmp_path / "c"
    argv = ["campaign", "--runs", "3", "--controllers", SPEC, "pid", "--set", "duration_s=20"]
    assert main([*argv, "--out", str(out), "--workers", "2"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["controllers"]) == ["lqr", "pid"]
    assert summary["controllers"]["lqr"]["runs"] == 3 and summary["controllers"]["lqr"]["ok"] == 3
    assert (out / "envelopes.png").exists()
    assert "lqr" in capsys.readouterr().out


def test_the_example_reads_its_gains_and_assumes_the_pids_mass():
    # Other weights and a heavier tug: the first force is the PID's nominal mass (not the
    # plant's) times the law with the gain of those weights.
    gains = ["controller_gains.position_weight=4", "controller_gains.effort_weight=0.2"]
    scenario = pd.load_scenario(
        "paper-orbit", assignments=["duration_s=5", "orbit.mass_kg=330", *gains]
    )
    result = pd.simulate(scenario, SPEC)
    k_e, k_v = _riccati_gain(0.1, [4.0, 0.0], 0.2)[0]
    x, ref = result.series["state"][0], result.series["reference"][0]
    expected = 300.0 * (ref[6:9] - k_e * (x[:3] - ref[:3]) - k_v * (x[3:] - ref[3:6]))
    np.testing.assert_allclose(result.series["force"][0], expected, rtol=1e-9, atol=1e-12)


def test_the_example_refuses_a_gain_it_does_not_know():
    scenario = pd.load_scenario("paper-orbit", assignments=["controller_gains.position_wieght=4"])
    with pytest.raises(pd.PluginError, match=r"unknown \['position_wieght'\]; known: "):
        pd.simulate(scenario, SPEC)
