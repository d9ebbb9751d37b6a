"""System-level behaviour of the closed loop: the paper's claims, the corridor, the hold, seeds."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.clohessy_wiltshire import clohessy_wiltshire_matrices
from ppc_drake.models.prescribed_performance import prescribed_bound
from ppc_drake.scenario import AXIS_NAMES, load_scenario
from ppc_drake.simulation.closed_loop import build_closed_loop
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.simulation.simulator import make_simulator, simulate

SEEDS = (0, 1, 2)  # seeds 0-9 are checked by `ppc-drake simulate --seed N` (see README)


@pytest.mark.parametrize("seed", SEEDS)
def test_paper_orbit_ppc_stays_in_corridor_and_beats_pid(run, seed):
    """Fig. 9 claim: PPC inside e_h throughout, and a smaller steady max|e| than PID on every
    axis."""
    scenario, ppc = run("paper-orbit", "ppc", (f"random_seed={seed}",))
    _, pid = run("paper-orbit", "pid", (f"random_seed={seed}",))
    m_ppc, m_pid = run_metrics(ppc, scenario), run_metrics(pid, scenario)
    assert ppc.breach is None and not ppc.stopped_early
    assert m_ppc["max_bound_ratio"] < 1.0
    for axis, (e_ppc, e_pid) in enumerate(
        zip(m_ppc["steady_max_abs_error_m"], m_pid["steady_max_abs_error_m"])
    ):
        assert e_ppc < e_pid, f"axis {AXIS_NAMES[axis]}: PPC {e_ppc:.4f} m >= PID {e_pid:.4f} m"


def test_logged_error_and_bound_are_the_corridor_of_the_logged_state(run):
    """The corridor monitor's outputs agree with e = x1 - y_r and e_h(t) computed here."""
    scenario, result = run("paper-orbit", "ppc", ("random_seed=0",))
    s = result.series
    assert_allclose(s["error"], s["state"][:, :3] - s["reference"][:, :3], atol=1e-12)
    b = scenario.bound
    assert_allclose(s["bound"][:, 0], prescribed_bound(s["t"], b), rtol=1e-12)
    assert_allclose(np.diff(s["t"]), scenario.control_period_s, atol=1e-9)  # logged at the hold


def test_literal_preset_breach_is_reported_at_the_crossing(run):
    """The paper's own gains reach the bound (docs/model.md §10); the run stops there with the
    breach found."""
    scenario, result = run("paper-orbit-literal", "ppc")
    assert result.breach is not None and result.stopped_early
    breach = result.breach
    assert breach["t_s"] == pytest.approx(result.sim_time_s)
    # Against a reference run of the same loop at runge_kutta5, accuracy 1e-10: the same axis,
    # and a time within 2 s (1 % of it). The approach to the bound is sensitive to integration
    # error because the transformed error's gain grows like 1/(e_h^2 - e^2)^2.
    _, reference = run(
        "paper-orbit-literal",
        "ppc",
        ("simulator_config.integration_scheme=runge_kutta5", "simulator_config.accuracy=1e-10"),
    )
    assert reference.status == "breached"
    assert breach["axis"] == reference.breach["axis"]
    assert abs(breach["t_s"] - reference.breach["t_s"]) < 2.0
    # Located by the witness function: |e| equals e_h to the isolation tolerance (accuracy 1e-4).
    assert breach["error_m"] == pytest.approx(breach["bound_m"], rel=1e-3)
    b = scenario.bound
    assert breach["bound_m"] == pytest.approx(prescribed_bound(breach["t_s"], b))
    # Every logged value is finite: the run stopped before the law became undefined.
    for name, values in result.series.items():
        assert np.all(np.isfinite(values)), name
    # No stall near the bound (a continuous-time loop took 1e-7 s steps there): the integrator's
    # step count stays of the order of one or two steps per control period, a count that does
    # not depend on the machine.
    assert result.integrator_steps < 3 * breach["t_s"] / scenario.control_period_s


def test_pid_breach_is_recorded_and_the_run_goes_on(run):
    """PID is not stopped by the corridor; its first crossing is recorded where the logs show it."""
    scenario, result = run("paper-orbit", "pid", ("bound.b=0.08",))
    assert not result.stopped_early and result.sim_time_s == scenario.duration_s
    breach = result.breach
    assert breach is not None
    s = result.series
    ratio = np.abs(s["error"]).max(axis=1) / s["bound"][:, 0]
    first_logged_outside = s["t"][np.argmax(ratio > 1.0)]
    assert breach["t_s"] <= first_logged_outside < breach["t_s"] + scenario.control_period_s
    assert np.all(ratio[s["t"] < breach["t_s"]] < 1.0)


def test_force_is_held_between_samples_while_estimates_move():
    """The force changes only at multiples of the period; theta_hat is continuous in between."""
    scenario = load_scenario("paper-orbit")
    loop = build_closed_loop(scenario, "ppc")
    simulator = make_simulator(scenario, loop)
    context = simulator.get_context()
    control = loop.systems["controller"]
    force_port, theta_port = control.GetOutputPort("force"), control.GetOutputPort("theta_hat")
    simulator.Initialize()
    period = scenario.control_period_s
    for k in range(5):
        inside = [(k + f) * period for f in (0.1, 0.5, 0.9)]
        forces, thetas = [], []
        for t in inside:
            simulator.AdvanceTo(t)
            control_context = control.GetMyContextFromRoot(context)
            forces.append(force_port.Eval(control_context).copy())
            thetas.append(theta_port.Eval(control_context).copy())
        assert_allclose(forces[0], forces[1], rtol=0, atol=0)
        assert_allclose(forces[1], forces[2], rtol=0, atol=0)
        assert np.all(np.abs(thetas[2] - thetas[0]) > 0), "theta_hat frozen between samples"
        simulator.AdvanceTo((k + 1.1) * period)
        next_force = force_port.Eval(control.GetMyContextFromRoot(context))
        assert not np.array_equal(next_force, forces[2]), (
            f"force not updated at t={(k + 1) * period}"
        )


def test_force_at_t0_is_the_law_at_the_initial_state(run):
    """The initialization event makes the held force right at t = 0 (not zero until 0.1 s)."""
    from ppc_drake.models.paths import sinusoid_at
    from ppc_drake.models.ppc_law import PpcRbfnnLaw
    from ppc_drake.models.prescribed_performance import prescribed_bound_rate

    scenario, result = run("paper-orbit", "ppc", ("random_seed=0",))
    b, p = scenario.bound, scenario.orbit
    y_r, y_r_dot, _ = sinusoid_at(scenario.reference, 0.0)
    theta0 = np.array(scenario.ppc.theta_hat0)
    expected = (
        PpcRbfnnLaw(scenario.resolved_ppc())
        .evaluate(
            x1=np.array(p.initial_position_m),
            x2=np.array(p.initial_velocity_m_s),
            y_r=y_r,
            y_r_dot=y_r_dot,
            e_h=prescribed_bound(0.0, b),
            e_h_dot=prescribed_bound_rate(0.0, b),
            theta1_hat=np.full(3, theta0[0]),
            theta2_hat=np.full(3, theta0[1]),
        )
        .force_n
    )
    assert (
        np.abs(expected).max() > 1.0
    )  # a real command (y starts 10 m off), so this means something
    assert_allclose(result.series["force"][0], expected, rtol=1e-12)
    # theta_hat(0) reached the adaptive laws' state.
    assert_allclose(result.series["theta_hat"][0], np.repeat(theta0, 3), rtol=0, atol=0)


def test_same_seed_same_run_other_seed_other_noise(run):
    """Always deterministic: a seed fixes the disturbance; another seed changes it."""
    scenario = load_scenario("paper-orbit", assignments=["duration_s=20"])
    first, again = simulate(scenario, "pid"), simulate(scenario, "pid")
    for name in first.series:
        assert np.array_equal(first.series[name], again.series[name]), name
    other = simulate(
        load_scenario("paper-orbit", assignments=["duration_s=20", "random_seed=7"]), "pid"
    )
    assert not np.array_equal(first.series["state"], other.series["state"])
    # Without disturbance the seed no longer matters: the difference above is the noise only.
    quiet = ["duration_s=20", "orbit.disturbance_std_n=0"]
    a = simulate(load_scenario("paper-orbit", assignments=quiet), "pid")
    b = simulate(load_scenario("paper-orbit", assignments=quiet + ["random_seed=7"]), "pid")
    assert np.array_equal(a.series["state"], b.series["state"])


def test_disturbance_has_the_configured_spread():
    """The disturbance is N(0, 0.1 N) per axis, resampled every 0.1 s (checked on 3 x 2000
    draws)."""

    scenario = load_scenario("paper-orbit", assignments=["duration_s=200"])
    loop = build_closed_loop(scenario, "pid")
    simulator = make_simulator(scenario, loop)
    scale = loop.diagram.GetSubsystemByName("disturbance_std")
    context = simulator.get_context()
    samples = []
    simulator.Initialize()
    for k in range(2000):
        simulator.AdvanceTo(k * 0.1 + 0.05)
        samples.append(scale.get_output_port().Eval(scale.GetMyContextFromRoot(context)).copy())
    samples = np.array(samples)
    # Standard error of a std estimate from 2000 draws is 0.1/sqrt(4000) = 0.0016 N: 4 sigma.
    assert_allclose(samples.std(axis=0), 0.1, atol=0.0064)
    assert_allclose(samples.mean(axis=0), 0.0, atol=4 * 0.1 / np.sqrt(2000))
    # Held over the period: consecutive half-period samples inside one period are identical.
    simulator.AdvanceTo(200.02)
    a = scale.get_output_port().Eval(scale.GetMyContextFromRoot(context)).copy()
    simulator.AdvanceTo(200.08)
    b = scale.get_output_port().Eval(scale.GetMyContextFromRoot(context)).copy()
    assert np.array_equal(a, b)


@pytest.mark.parametrize("y0_m", [40.5, 45.0])  # e(0) = y0 - 10 m: on the bound, beyond it
def test_sample_outside_the_corridor_stops_the_run_as_a_breach(y0_m):
    """Validation refuses this, so bypass it: the law itself must refuse an undefined sample."""
    scenario = load_scenario("paper-orbit", assignments=["duration_s=10"])
    scenario.orbit.initial_position_m = [0.0, y0_m, 0.0]  # y_r(0) = 10 m, e_h(0) = 30.5 m
    result = simulate(scenario, "ppc")
    assert result.stopped_early and result.sim_time_s == 0.0
    assert result.breach == {"t_s": 0.0, "axis": "y", "error_m": y0_m - 10.0, "bound_m": 30.5}
    assert result.series["t"].tolist() == [0.0]
    assert np.all(np.isfinite(result.series["force"]))


def test_reference_system_is_the_planned_path(run):
    """The Sine-based reference Diagram logs y_r, y_r', y_r'' equal to the closed-form path."""
    from ppc_drake.models.paths import sinusoid_at

    scenario, result = run("paper-orbit", "ppc", ("random_seed=0",))
    t = result.series["t"]
    expected = np.array([np.concatenate(sinusoid_at(scenario.reference, tk)) for tk in t])
    assert_allclose(result.series["reference"], expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("controller", ["ppc", "pid"])
def test_logged_force_at_t_k_is_the_force_held_before_t_k(controller):
    """The impulse metric rests on this: the row logged at t_k is the force held over
    (t_{k-1}, t_k], read here from the port in mid-period of the same simulation."""
    scenario = load_scenario("paper-orbit", assignments=["duration_s=60"])
    loop = build_closed_loop(scenario, controller)
    simulator = make_simulator(scenario, loop)
    context = simulator.get_context()
    control = loop.systems["controller"]
    period = scenario.control_period_s
    held = []
    simulator.Initialize()
    for k in range(1, 601):
        simulator.AdvanceTo((k - 0.5) * period)
        held.append(
            control.GetOutputPort("force").Eval(control.GetMyContextFromRoot(context)).copy()
        )
    simulator.AdvanceTo(scenario.duration_s)
    logged = loop.loggers["force"].FindLog(context).data().T
    assert logged.shape == (601, 3)
    assert np.array_equal(logged[1:], np.array(held))
    assert np.array_equal(logged[0], logged[1])  # the force at t = 0 is the one held over (0, T]


def test_a_stalling_integrator_ends_the_run_with_a_message():
    """RunGuard: with a cap of one step per period (normal runs take one or two), the run ends
    early, says why, and leaves only finite logs; no breach is invented."""
    scenario = load_scenario("paper-orbit", assignments=["duration_s=50"])
    capped = load_scenario("paper-orbit", assignments=["duration_s=50", "max_steps_per_period=1"])
    result = simulate(capped, "ppc")
    assert result.stopped_early and result.breach is None and result.status == "stalled"
    assert "integrator stalled" in result.status_message
    assert all(np.all(np.isfinite(v)) for v in result.series.values())
    uncapped = simulate(scenario, "ppc")  # the default cap leaves it alone
    assert uncapped.stopped_early is False and uncapped.status == "ok"


def test_one_built_loop_serves_many_runs():
    """Nothing is cached on the systems: reusing a Diagram across seeds gives the fresh results."""
    scenario = load_scenario("paper-orbit", assignments=["duration_s=20"])
    loop = build_closed_loop(scenario, "ppc")
    for seed in (4, 5, 4):
        scenario.random_seed = seed
        reused, fresh = simulate(scenario, "ppc", loop=loop), simulate(scenario, "ppc")
        for name in fresh.series:
            assert np.array_equal(reused.series[name], fresh.series[name]), (seed, name)


def test_ppc_ff_bias_finds_the_table_slope(run):
    """On the table the constant unknown force is the slope's, -g sin(slope) per axis; the
    drag adds -drag v / m (up to 7 % of it on the 0.011 m/s circle). The camera's augmented
    filter finds it within 10 %, and the loop uses its estimate (ports wired, series logged)."""
    scenario, result = run("air-bearing", "ppc-ff-bias", ("duration_s=400",))
    assert result.status == "ok"
    t, b_hat = result.series["t"], result.series["bias_acceleration"]
    slope = -9.80665 * np.sin(scenario.table.slope_rad)
    late = b_hat[t >= 200.0].mean(axis=0)
    assert_allclose(late, slope, rtol=0.1)


def test_ppc_ff_bias_without_a_camera_estimates_from_the_true_state(run):
    """paper-orbit has no camera: the bias filter reads the true state. With the mass at 200 kg
    and the feed-forward's 300 kg, the command u accelerates the plant by u / m where the
    filter's model expects u / m_ff; the orbit adds the CW accelerations, which no controller
    models. The bias is the sum (models/clohessy_wiltshire), plus the white disturbance: over
    10 s windows (the disturbance averages out) the estimate is that, within 5 %."""
    scenario, result = run("paper-orbit", "ppc-ff-bias", ("orbit.mass_kg=200", "duration_s=300"))
    loop = build_closed_loop(scenario, "ppc-ff-bias")
    assert "bias_filter" in loop.systems and "estimator" not in loop.systems
    t = result.series["t"]
    late = (t >= 100.0) & (t < 300.0)
    A, _ = clohessy_wiltshire_matrices(scenario.orbit.mean_motion_rad_s(), 200.0)
    cw = (result.series["state"] @ A.T)[late, 3:6]
    truth = cw + (1 / 200 - 1 / 300) * result.series["force"][late]
    b_hat = result.series["bias_acceleration"][late]

    def windows(x):
        return x[: len(x) // 100 * 100].reshape(-1, 100, 3).mean(axis=1)

    scale = np.max(np.abs(windows(truth)))
    assert scale > 5e-3  # the path's 0.039 m/s^2 over 200 kg: a bias worth finding
    assert np.max(np.abs(windows(b_hat) - windows(truth))) < 0.05 * scale


def test_ppc_ff_bias_removes_the_standing_error_the_slope_leaves_ppc_ff(run):
    """Without integral action ppc-ff holds off the slope's force with a standing error (about
    1 mm here); cancelling the estimate removes it. A cancellation of the wrong sign would
    double the force the feedback must hold off, and the standing error with it."""
    means = {}
    for controller in ("ppc-ff", "ppc-ff-bias"):
        _, result = run("air-bearing", controller, ("duration_s=400",))
        t, e = result.series["t"], result.series["error"]
        means[controller] = np.abs(e[t >= 200.0].mean(axis=0))
    assert np.all(means["ppc-ff"] > 5e-4)
    assert np.all(means["ppc-ff-bias"] < 0.1 * means["ppc-ff"])


def test_the_camera_filter_takes_the_command_through_the_feedforward_mass():
    """towing: the camera's own model mass is unset and ppc-ff's m_ff is 657 kg (not the
    1200 kg bound): the augmented filter's command columns are B / 657."""
    scenario = load_scenario("towing")
    loop = build_closed_loop(scenario, "ppc-ff-bias")
    kalman = loop.systems["estimator"].GetSubsystemByName("kalman_filter")
    n, T = 3, scenario.camera.period_s
    B_command = kalman.B()[:, n:]
    B1 = np.array([[T**2 / 2.0], [T], [0.0]])
    assert scenario.camera.model_mass_kg is None and scenario.ppc.feedforward_mass_kg == 657.0
    assert_allclose(B_command, np.kron(B1, np.eye(n)) / 657.0, rtol=1e-14)
