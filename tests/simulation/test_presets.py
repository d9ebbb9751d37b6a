"""The presets beyond paper-orbit, flown closed loop: air-bearing (paper 6) and orbit-pwm (ours),
and ppc-ff on paper-orbit."""

import numpy as np
import pytest

from ppc_drake.models.constants import STANDARD_GRAVITY_M_S2 as G0
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.simulation.simulator import simulate


@pytest.mark.parametrize("seed", [0, 1])
def test_air_bearing_ppc_keeps_the_corridor_and_reaches_millimetres(seed):
    """Paper 6: inside e_h throughout, and after 1000 s at most 5 mm on both axes (paper 6)."""
    scenario = load_scenario("air-bearing", assignments=[f"random_seed={seed}"])
    result = simulate(scenario, "ppc")
    metrics = run_metrics(result, scenario)
    assert result.breach is None and not result.stopped_early, result.status_message
    assert max(metrics["steady_max_abs_error_m"]) <= 0.005
    assert metrics["max_bound_ratio"] < 1.0
    # The servo fans never exceed their limit: the applied force is what the plant received.
    applied = result.series["applied_force"]
    assert np.abs(applied).max() <= scenario.servo_fans.thrust_limit_n + 1e-12


def test_orbit_pwm_runs_the_thrusters_and_reports_propellant():
    """Real thrusters, camera noise and the estimator in the loop for 300 s: the applied force
    only takes the thruster levels, and the propellant is the delivered impulse / (Isp g0)."""
    scenario = load_scenario("orbit-pwm", assignments=["duration_s=300"])
    result = simulate(scenario, "ppc")
    metrics = run_metrics(result, scenario)
    assert result.breach is None and not result.stopped_early, result.status_message
    levels = np.unique(np.round(np.abs(result.series["applied_force"]), 12))
    assert set(levels) <= {0.0, 0.01}  # two 5 mN thrusters per direction, on or off
    delivered = metrics["delivered_impulse_n_s"]
    assert delivered > 0
    assert metrics["propellant_kg"] == pytest.approx(
        delivered / (scenario.thrusters.specific_impulse_s * G0), rel=1e-12
    )
    # The controller saw the estimate, not the truth: they differ by about the camera noise.
    estimate_error = result.series["estimated_state"][:, :3] - result.series["state"][:, :3]
    assert 1e-4 < np.abs(estimate_error).mean() < scenario.camera.noise_std_m


def test_ppc_ff_tracks_paper_orbit_inside_the_corridor(run):
    """Measured, not proved: the feed-forward removes the error the law needed to move, to mm."""
    from ppc_drake.simulation.metrics import run_metrics

    scenario, result = run("paper-orbit", "ppc-ff", ("random_seed=0",))
    m = run_metrics(result, scenario)
    assert not m["breached"] and not m["stopped_early"]
    # Measured 2.0 mm; 10x below the paper's PID (117 mm) is the target, 3 mm the regression bound.
    assert max(m["steady_max_abs_error_m"]) < 0.003
