"""run_metrics and breach_line on hand-built RunResults: every number worked out in the comments.

The series have the shapes simulate() logs: t (n,), error (n, 3), bound (n, 1), force (n, 3),
state (n, 6), reference (n, 9), theta_hat (n, 6). The values are short decimals, so the sums
below are exact up to a few ulps: rtol 1e-12.
"""

import json
import math

import numpy as np
import pytest

from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.metrics import breach_line, controller_events, run_metrics
from ppc_drake.simulation.simulator import RunResult

RTOL = 1e-12

# t = 0, 0.1, ..., 0.5 written as literals, so the sample at t = 0.3 is exactly steady_from.
T_FULL = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
ERROR = [
    [0.5, -0.2, 0.1],
    [0.4, -0.3, 0.0],
    [-0.6, 0.1, 0.2],  # t = 0.2: the largest |e_x| of the run, before the steady window
    [0.3, -0.4, 0.1],  # t = 0.3: first steady sample (t >= steady_from is inclusive)
    [-0.5, 0.2, -0.05],
    [0.1, 0.6, 0.0],
]
BOUND = [2.0, 1.8, 1.6, 1.4, 1.2, 1.0]
# The force logged at t_k was held over (t_{k-1}, t_k]; the row at t = 0 is before the first
# interval and carries no impulse (it is large so that counting it would show).
FORCE = [
    [3.5, -3.5, 3.5],
    [1.0, -2.0, 0.5],
    [-3.0, 0.0, 1.5],
    [0.5, 0.5, -0.5],
    [2.0, -1.0, 0.0],
    [-4.0, 3.0, 1.0],  # |-4.0| is the largest force of the run
]


def make_result(
    t, error=ERROR, bound=BOUND, force=FORCE, breach=None, stopped_early=False, status=None
):
    n = len(t)
    series = {
        "t": np.array(t, dtype=float),
        "state": np.zeros((n, 6)),
        "reference": np.zeros((n, 9)),
        "error": np.array(error[:n], dtype=float),
        "bound": np.array(bound[:n], dtype=float)[:, None],
        "force": np.array(force[:n], dtype=float),
        "theta_hat": np.full((n, 6), 0.1),
    }
    status = status or ("breached" if breach else "stalled" if stopped_early else "ok")
    return RunResult(
        controller="ppc",
        series=series,
        breach=breach,
        stopped_early=stopped_early,
        status_message="Simulator successfully reached the boundary time (0.5).",
        status=status,
        wall_time_s=0.25,
        sim_time_s=float(t[-1]),
        integrator_steps=17,
        derivative_evaluations=123,
    )


@pytest.fixture(scope="module")
def scenario():
    # Only duration_s, steady_from_s and random_seed enter run_metrics.
    return load_scenario(
        "paper-orbit", assignments=("duration_s=0.5", "steady_from_s=0.3", "random_seed=7")
    )


def test_steady_window_max_and_rms_per_axis(scenario):
    """Steady samples t = 0.3, 0.4, 0.5 (rows 3-5):
    max|e|: x max(0.3, 0.5, 0.1) = 0.5 (not the 0.6 at t = 0.2), y max(0.4, 0.2, 0.6) = 0.6,
    z max(0.1, 0.05, 0) = 0.1.
    RMS: x sqrt((0.09 + 0.25 + 0.01)/3), y sqrt((0.16 + 0.04 + 0.36)/3),
    z sqrt((0.01 + 0.0025 + 0)/3)."""
    m = run_metrics(make_result(T_FULL), scenario)
    assert m["steady_from_s"] == 0.3
    assert m["steady_max_abs_error_m"] == pytest.approx([0.5, 0.6, 0.1], rel=RTOL)
    rms = [math.sqrt(0.35 / 3), math.sqrt(0.56 / 3), math.sqrt(0.0125 / 3)]
    assert m["steady_rms_error_m"] == pytest.approx(rms, rel=RTOL)


def test_steady_window_defaults_to_half_the_duration():
    """steady_from_s unset, steady_fraction 0.5: the window starts at 0.4 of 0.8, rows 4-5:
    max|e| = (0.5, 0.6, 0.05), RMS x sqrt((0.25 + 0.01)/2)."""
    scenario = load_scenario("paper-orbit", assignments=("duration_s=0.8",))
    assert scenario.steady_from_s is None and scenario.steady_fraction == 0.5
    result = make_result(T_FULL)
    result.sim_time_s = 0.8  # the run flew to its end; the logs below stop at 0.5
    m = run_metrics(result, scenario)
    assert m["steady_from_s"] == 0.4
    assert m["steady_max_abs_error_m"] == pytest.approx([0.5, 0.6, 0.05], rel=RTOL)
    assert m["steady_rms_error_m"][0] == pytest.approx(math.sqrt(0.26 / 2), rel=RTOL)


def test_bound_ratio_impulse_and_max_force_of_a_full_run(scenario):
    """max |e|/e_h over all samples and axes: t=0 0.5/2, t=0.1 0.4/1.8, t=0.2 0.6/1.6,
    t=0.3 0.4/1.4, t=0.4 0.5/1.2, t=0.5 0.6/1.0 -> 0.6.
    Impulse, rows k >= 1, each sum_axes |f| times dt = 0.1: (3.5 + 4.5 + 1.5 + 3.0 + 8.0) 0.1 =
    2.05 N s. Max |force| = 4.0 N."""
    m = run_metrics(make_result(T_FULL), scenario)
    assert m["breached"] is False and m["breach"] is None
    assert m["max_bound_ratio"] == pytest.approx(0.6, rel=RTOL)
    assert m["max_bound_ratio_t_s"] == 0.5  # when: the last sample's 0.6/1.0
    assert m["commanded_impulse_n_s"] == pytest.approx(2.05, rel=RTOL)
    assert m["delivered_impulse_n_s"] == m["commanded_impulse_n_s"]  # an ideal force
    assert m["max_force_n"] == 4.0
    assert m["status"] == "ok" and m["completed_s"] == 0.5 and m["steady_window"]["complete"]


def test_impulse_weights_each_logged_force_by_the_interval_before_it(scenario):
    """Unequal intervals (a run that ended at t = 0.47): the last row's force 8.0 N (sum over
    axes) counts for 0.07 s: 12.5 * 0.1 + 8.0 * 0.07 = 1.81 N s. (Holding each force over the
    interval after it would give (10.5 + 3.5 + 4.5 + 1.5) 0.1 + 3.0 0.07 = 2.21.)"""
    t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.47]
    m = run_metrics(make_result(t, stopped_early=True), scenario)
    assert m["commanded_impulse_n_s"] == pytest.approx(1.81, rel=RTOL)


def test_a_run_that_ended_inside_its_steady_window_has_no_steady_numbers(scenario):
    """Stalled at t = 0.47 of 0.5: the window [0.3, 0.5] was flown to 0.47 only. Its max over
    t = 0.3, 0.4, 0.47 would be a number that looks complete: it is None, and the window says
    how far it was flown."""
    t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.47]
    m = run_metrics(make_result(t, stopped_early=True), scenario)
    assert m["status"] == "stalled" and m["completed_s"] == 0.47 and m["duration_s"] == 0.5
    assert m["steady_max_abs_error_m"] is None and m["steady_rms_error_m"] is None
    assert m["steady_max_bound_ratio"] is None
    assert m["steady_window"] == {"from_s": 0.3, "to_s": 0.5, "flown_to_s": 0.47, "complete": False}


def test_delivered_impulse_of_logged_actuator_thrust_is_trapezoidal(scenario):
    """Servo fans: the applied thrust is continuous, logged at t_k; |f| summed over axes at
    t = 0..0.5 is 1, 2, 3, 3, 1, 0 N: trapezoids (1.5 + 2.5 + 3 + 2 + 0.5) 0.1 = 0.95 N s."""
    result = make_result(T_FULL)
    per_axis = np.array([1.0, 2.0, 3.0, 3.0, 1.0, 0.0])
    result.series["applied_force"] = np.column_stack([per_axis / 2, -per_axis / 2, 0 * per_axis])
    m = run_metrics(result, scenario)
    assert m["delivered_impulse_n_s"] == pytest.approx(0.95, rel=RTOL)
    assert m["commanded_impulse_n_s"] == pytest.approx(2.05, rel=RTOL)


def test_breach_record_enters_the_bound_ratio(scenario):
    """A breach found between samples by the witness: |e| = 0.93 > e_h = 0.9 at t = 0.47, ratio
    0.93/0.9 = 1.0333 above every logged sample's (0.6)."""
    breach = {"t_s": 0.47, "axis": "y", "error_m": 0.93, "bound_m": 0.9}
    m = run_metrics(make_result(T_FULL, breach=breach, stopped_early=True), scenario)
    assert m["breached"] is True and m["breach"] == breach
    assert m["max_bound_ratio"] == pytest.approx(0.93 / 0.9, rel=RTOL)
    assert m["max_bound_ratio_t_s"] == 0.47  # the breach's time, not a sample's
    assert m["stopped_early"] is True


def test_logged_samples_above_the_breach_record_still_count(scenario):
    """max, not replace: a breach record of ratio 0.5/1.0 leaves the samples' 0.6."""
    breach = {"t_s": 0.5, "axis": "x", "error_m": 0.5, "bound_m": 1.0}
    m = run_metrics(make_result(T_FULL, breach=breach, stopped_early=True), scenario)
    assert m["max_bound_ratio"] == pytest.approx(0.6, rel=RTOL)


def test_run_stopped_before_the_steady_window_has_no_steady_error(scenario):
    """A breach at t = 0.25 < steady_from = 0.3: no steady sample, steady values None; the
    other metrics still come from the samples t = 0, 0.1, 0.2, 0.25 (rows 0-3).
    ratio: max(0.5/2, 0.4/1.8, 0.6/1.6, 0.4/1.4, breach 1.5/1.5) = 1.0.
    impulse: (3.5 + 4.5) 0.1 + 1.5 0.05 = 0.875 N s. max force 3.5 N (the t = 0 row counts)."""
    t = [0.0, 0.1, 0.2, 0.25]
    breach = {"t_s": 0.25, "axis": "x", "error_m": 1.5, "bound_m": 1.5}
    m = run_metrics(make_result(t, breach=breach, stopped_early=True), scenario)
    assert m["steady_max_abs_error_m"] is None
    assert m["steady_rms_error_m"] is None
    assert m["breached"] is True
    assert m["max_bound_ratio"] == pytest.approx(1.0, rel=RTOL)
    assert m["commanded_impulse_n_s"] == pytest.approx(0.875, rel=RTOL)
    assert m["max_force_n"] == 3.5


def test_run_bookkeeping_is_passed_through_and_json_serialisable(scenario):
    """metrics.json's entry: plain Python types, the run's counters and the scenario's seed."""
    result = make_result(T_FULL)
    m = run_metrics(result, scenario)
    assert m["seed"] == 7
    assert m["sim_time_s"] == 0.5 and m["wall_time_s"] == 0.25
    assert m["integrator_steps"] == 17 and m["derivative_evaluations"] == 123
    assert m["stopped_early"] is False
    assert m["message"] == result.status_message and m["status"] == "ok"
    assert json.loads(json.dumps(m)) == m


def test_breach_line():
    assert breach_line(None) == "none"
    breach = {"t_s": 0.4712, "axis": "y", "error_m": 0.931274, "bound_m": 0.9}
    assert breach_line(breach) == (
        "corridor breached at t=0.471 s, axis=y, |e|=0.9313 m, e_h=0.9 m"
    )


def test_saturation_counts_clipped_commands_and_reports_the_first():
    """Limits [-1, +2] N (the -axis side first) on one axis. Logged rows are the commands held
    before each t_k, so rows 1..4 are the commands of t_0..t_3: 1.5 (fits +2 only), -1.5 (over
    the -1 limit), 3 (over), -0.5 -> the commands at t_1 and t_2 clipped, the first at t_1."""
    from ppc_drake.simulation.assumptions import saturation

    force = np.array([[1.5], [1.5], [-1.5], [3.0], [-0.5]])
    limits = np.array([[1.0, 2.0]])
    t = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    assert saturation(force, limits, t) == {
        "held": False,
        "measure": 0.5,
        "limit": 0.0,
        "first_t_s": 0.1,
        "unit": "fraction of samples",
    }
    assert saturation(force, None, t) is None
    assert saturation(np.array([[0.5], [1.5], [-0.9]]), limits, t[:3])["held"] is True


def test_the_controller_events_count_samples_from_the_second_row_once_each():
    """The first row repeats the first sample; a sample touching two axes counts once."""
    record = np.array(
        [[1, 0, 1, 0, 1, 1], [1, 0, 1, 0, 0, 0], [0, 0, 1, 1, 0, 1], [0, 0, 0, 0, 1, 1]],
        dtype=float,
    )
    events = controller_events({"t": np.arange(4.0), "safety_filter": record})
    assert events == {
        "filter_active_samples": 1,
        "filter_infeasible_samples": 2,
        "filter_saturated_samples": 2,
        "controller_samples": 3,
    }
    status = np.array([[1, 1, 0], [0, 1, 0], [1, 0, 0], [1, 1, 1]], dtype=float)
    events = controller_events({"t": np.arange(4.0), "mpc_status": status})
    assert (events["qp_samples"], events["qp_failed_samples"], events["slack_samples"]) == (2, 1, 1)


def test_the_steady_bound_ratio_is_the_margin_kept_inside_the_window_only(scenario):
    """e_h at t = 0.2 lowered to 0.7: |e|/e_h there is 0.6/0.7 = 0.857, the run's largest, and
    before the window. The steady ratio is over t = 0.3, 0.4, 0.5 only:
    max(0.4/1.4, 0.5/1.2, 0.6/1.0) = 0.6 at t = 0.5; the whole run's 0.857 at t = 0.2."""
    bound = [2.0, 1.8, 0.7, 1.4, 1.2, 1.0]
    m = run_metrics(make_result(T_FULL, bound=bound), scenario)
    assert m["max_bound_ratio"] == pytest.approx(0.6 / 0.7, rel=RTOL)
    assert m["max_bound_ratio_t_s"] == 0.2
    assert m["steady_max_bound_ratio"] == pytest.approx(0.6, rel=RTOL)


def test_the_steady_window_is_flown_to_a_rounding_short_of_the_end_and_no_more(scenario):
    """duration 0.5 s, so the tolerance is 1e-9 * max(1, 0.5) = 1e-9 s: a run ending 1e-12 s short
    of 0.5 (the integrator's rounding) flew its window; one ending 1e-4 s short (a stall in the
    last step) did not, and neither did one 1e-3 s short. A run a rounding past the end has
    flown the window to its end, 0.5, not beyond it."""
    from ppc_drake.simulation.metrics import steady_window

    rounded = steady_window(scenario, 0.5 - 1e-12)
    assert rounded["complete"] is True and rounded["flown_to_s"] == 0.5 - 1e-12
    assert steady_window(scenario, 0.4999)["complete"] is False
    assert steady_window(scenario, 0.499)["complete"] is False
    past = steady_window(scenario, 0.5 + 1e-12)
    assert past == {"from_s": 0.3, "to_s": 0.5, "flown_to_s": 0.5, "complete": True}
    # The run metrics read it: the same logs ended a rounding short still have steady numbers.
    result = make_result(T_FULL)
    result.sim_time_s = 0.5 - 1e-12
    assert run_metrics(result, scenario)["steady_max_abs_error_m"] == pytest.approx(
        [0.5, 0.6, 0.1], rel=RTOL
    )


def test_a_complete_run_whose_logs_hold_no_steady_sample_has_no_steady_numbers(scenario):
    """The run flew to 0.5 but its logs stop at t = 0.2, before steady_from = 0.3: there is no
    steady sample to take a max or an RMS of, so the steady values are None (not a max over no
    samples, which numpy refuses)."""
    result = make_result([0.0, 0.1, 0.2])
    result.sim_time_s = 0.5
    m = run_metrics(result, scenario)
    assert m["steady_window"]["complete"] is True
    assert m["steady_max_abs_error_m"] is None and m["steady_rms_error_m"] is None
    assert m["steady_max_bound_ratio"] is None


def test_each_event_count_reads_its_own_columns_and_counts_a_sample_once():
    """Two axes, the filter's columns [active x, y | infeasible x, y | saturated x, y]. Row 0
    repeats the first sample (all set, so counting it would show). Samples (rows 1-4):
    active on both axes, active + infeasible on one, saturated on both, saturated on one ->
    active 2 (not the 3 axis-flags), infeasible 1, saturated 2 (the infeasible columns hold 1).
    The MPC's [solved, by the QP, slack x, y, z], three axes: QP with slack on x and y, QP
    without, a failed solve -> QP 2, failed 1, slack 1 (one sample, not its 2 axis-flags)."""
    record = np.array(
        [
            [1, 1, 1, 1, 1, 1],
            [1, 1, 0, 0, 0, 0],
            [0, 1, 1, 0, 0, 0],
            [0, 0, 0, 0, 1, 1],
            [0, 0, 0, 0, 0, 1],
        ],
        dtype=float,
    )
    assert controller_events({"t": np.arange(5.0), "safety_filter": record}) == {
        "filter_active_samples": 2,
        "filter_infeasible_samples": 1,
        "filter_saturated_samples": 2,
        "controller_samples": 4,
    }
    status = np.array(
        [[0, 0, 1, 1, 1], [1, 1, 1, 1, 0], [1, 1, 0, 0, 0], [0, 0, 0, 0, 0]], dtype=float
    )
    assert controller_events({"t": np.arange(4.0), "mpc_status": status}) == {
        "qp_samples": 2,
        "qp_failed_samples": 1,
        "slack_samples": 1,
        "controller_samples": 3,
    }


def test_the_thrusters_exact_impulse_is_the_delivered_one(scenario):
    """With thrusters the PWM counts the impulse it fired exactly (extras): 1.25 N s is the
    delivered impulse, not the commanded 2.05 N s of the logged force (see the full run above),
    and the other totals (propellant) are passed through."""
    result = make_result(T_FULL)
    result.extras = {"delivered_impulse_n_s": 1.25, "propellant_kg": 0.01}
    m = run_metrics(result, scenario)
    assert m["delivered_impulse_n_s"] == 1.25
    assert m["commanded_impulse_n_s"] == pytest.approx(2.05, rel=RTOL)
    assert m["propellant_kg"] == 0.01


def test_a_rows_steady_error_is_the_worst_axis_and_only_an_early_end_keeps_its_message(scenario):
    """run_row keeps max over axes of the steady max|e|: (0.5, 0.6, 0.1) -> 0.6 (y, not the
    first axis). The simulator's message explains a stalled or failed run only; an ok or
    breached run's row has none (its status says it all)."""
    from ppc_drake.simulation.metrics import run_row

    ok = run_row(run_metrics(make_result(T_FULL), scenario))
    assert ok["steady_max_abs_error_m"] == pytest.approx(0.6, rel=RTOL)
    assert ok["message"] == "" and ok["breached"] == 0 and ok["breach_t_s"] is None
    t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.47]
    stalled = make_result(t, stopped_early=True)
    stalled.status_message = "RunGuard: the steps collapsed at t=0.47"
    row = run_row(run_metrics(stalled, scenario))
    assert row["message"] == "RunGuard: the steps collapsed at t=0.47"
    assert row["steady_max_abs_error_m"] is None
    breach = {"t_s": 0.47, "axis": "y", "error_m": 0.93, "bound_m": 0.9}
    row = run_row(run_metrics(make_result(T_FULL, breach=breach, stopped_early=True), scenario))
    assert row["message"] == "" and (row["breached"], row["breach_axis"]) == (1, "y")
    assert row["breach_t_s"] == 0.47
