"""The numbers a run is judged by, computed from its logged time series."""

import numpy as np

from ppc_drake.scenario import RBF_BOX_FIELDS
from ppc_drake.simulation.assumptions import PPC_FAMILY, assess, broken
from ppc_drake.simulation.closed_loop import barrier
from ppc_drake.simulation.controllers import FILTERED
from ppc_drake.simulation.run_status import BREACHED, INCOMPLETE, NOT_KEPT, OK


def _per_axis(values):
    return [float(v) for v in values]


def steady_window(scenario, completed_s):
    """The steady window [from_s, to_s] and whether the run flew all of it (to its duration)."""
    start, end = scenario.steady_from(), scenario.duration_s
    complete = completed_s >= end - 1e-9 * max(1.0, end)
    return {
        "from_s": float(start),
        "to_s": float(end),
        "flown_to_s": float(min(completed_s, end)),
        "complete": bool(complete),
    }


def run_metrics(result, scenario):
    """metrics.json's entry for one run.

    Status, breach, steady error (m), bound ratio, impulse (N s), force (N).

    The steady statistics are None unless the run flew its whole steady window: a stalled or
    stopped run's numbers over part of it would read as complete ones.
    """
    s = result.series
    t, error, bound, force = s["t"], s["error"], s["bound"], s["force"]
    window = steady_window(scenario, result.sim_time_s)
    steady = t >= window["from_s"]
    complete = window["complete"] and steady.any()
    steady_max = _per_axis(np.abs(error[steady]).max(axis=0)) if complete else None
    steady_rms = _per_axis(np.sqrt((error[steady] ** 2).mean(axis=0))) if complete else None
    ratios = np.abs(error).max(axis=1) / bound[:, 0]
    ratio, ratio_t = float(ratios.max()), float(t[np.argmax(ratios)])
    steady_ratio = float(ratios[steady].max()) if complete else None
    if result.breach and result.breach["error_m"] / result.breach["bound_m"] >= ratio:
        ratio = result.breach["error_m"] / result.breach["bound_m"]
        ratio_t = float(result.breach["t_s"])
    # The force logged at t_k is the one held over (t_{k-1}, t_k]: loggers publish before the
    # controller's update at the same instant.
    commanded = float((np.abs(force[1:]) * np.diff(t)[:, None]).sum())
    # The boxes are placed once here (sampling the plan) for both the assumptions and the record.
    ppc = scenario.resolved_ppc() if result.controller in PPC_FAMILY else None
    checked = assess(
        s, scenario, result.controller, force_limits=scenario.force_limits_n(), ppc=ppc
    )
    return {
        "status": result.status,
        "completed_s": float(result.sim_time_s),
        "duration_s": float(scenario.duration_s),
        "message": result.status_message,
        "breached": result.breach is not None,
        "breach": result.breach,
        "steady_window": window,
        "steady_from_s": window["from_s"],
        "steady_max_abs_error_m": steady_max,
        "steady_rms_error_m": steady_rms,
        "max_bound_ratio": ratio,
        # When: a floor the start sets (the initial offset) reads as such.
        "max_bound_ratio_t_s": ratio_t,
        # The whole-run maximum is often the initial offset; the steady one is the margin kept.
        "steady_max_bound_ratio": steady_ratio,
        # What the controller asked for, and what the actuators gave (N s, summed over axes).
        "commanded_impulse_n_s": commanded,
        "delivered_impulse_n_s": _delivered_impulse(result, commanded),
        "max_force_n": float(np.abs(force).max()),
        "sim_time_s": float(result.sim_time_s),
        "wall_time_s": float(result.wall_time_s),
        "seed": int(scenario.random_seed),
        "integrator_steps": int(result.integrator_steps),
        "derivative_evaluations": int(result.derivative_evaluations),
        "stopped_early": bool(result.stopped_early),
        # The filtered controllers' and the MPC's account of their samples (docs/mpc-cbf.md).
        **controller_events(s),
        # What the filtered controllers' barrier rests on (models/safety_filter.py).
        **({"barrier": barrier(scenario).account()} if result.controller in FILTERED else {}),
        # With thrusters: the propellant used (kg).
        **{k: v for k, v in result.extras.items() if k != "delivered_impulse_n_s"},
        # Which of the guarantee's assumptions the run broke, by how much, first when.
        "assumptions": checked,
        "assumptions_broken": broken(checked),
        # The PPC family's network input boxes, as given or placed by the rule: what it rests on.
        **(
            {
                "rbf_boxes": {k: getattr(ppc, k) for k in RBF_BOX_FIELDS},
                "rbf_width": ppc.rbf_width,
                "adaptive_drive": ppc.adaptive_drive,
            }
            if ppc
            else {}
        ),
    }


# The per-sample records a controller may log, and the counts kept of them.
EVENTS = (
    "filter_active_samples",
    "filter_infeasible_samples",
    "filter_saturated_samples",
    "qp_samples",
    "qp_failed_samples",
    "slack_samples",
    "controller_samples",
)


def controller_events(series):
    """{count: samples} of the safety filter's and the MPC's records (none for the others).

    The record logged at t_k is that of the sample at t_(k-1) (the force's rule, above), and
    the first row repeats the first sample: the samples are rows 1 on. A sample counts once
    whatever the number of axes it touched.
    """
    counts = {}
    if "safety_filter" in series:
        record = series["safety_filter"][1:]
        n = record.shape[1] // 3
        counts["filter_active_samples"] = int(record[:, :n].any(axis=1).sum())
        counts["filter_infeasible_samples"] = int(record[:, n : 2 * n].any(axis=1).sum())
        counts["filter_saturated_samples"] = int(record[:, 2 * n :].any(axis=1).sum())
    if "mpc_status" in series:
        record = series["mpc_status"][1:]
        # The other samples took the LQR plan or the plan under the thrust limits alone.
        counts["qp_samples"] = int((record[:, 1] == 1.0).sum())
        counts["qp_failed_samples"] = int((record[:, 0] == 0.0).sum())
        counts["slack_samples"] = int(record[:, 2:].any(axis=1).sum())
    if counts:
        counts["controller_samples"] = int(len(series["t"]) - 1)
    return counts


def _delivered_impulse(result, commanded):
    """The impulse the actuators delivered (N s): the PWM's exact count, the servo fans' logged
    thrust (trapezoids at the control period), or the command itself for an ideal force."""
    if "delivered_impulse_n_s" in result.extras:
        return float(result.extras["delivered_impulse_n_s"])
    if "applied_force" in result.series:
        t, applied = result.series["t"], np.abs(result.series["applied_force"])
        return float((0.5 * (applied[1:] + applied[:-1]) * np.diff(t)[:, None]).sum())
    return commanded


def breach_line(breach):
    """The one-line report of a corridor breach, or 'none'."""
    if breach is None:
        return "none"
    return (
        f"corridor breached at t={breach['t_s']:.3f} s, axis={breach['axis']}, "
        f"|e|={breach['error_m']:.4g} m, e_h={breach['bound_m']:.4g} m"
    )


def run_row(m):
    """The columns a study's table keeps of one run's metrics (None where a value is absent)."""
    steady, breach = m["steady_max_abs_error_m"], m["breach"]
    return {
        "status": m["status"],
        "completed_s": m["completed_s"],
        "duration_s": m["duration_s"],
        "breached": int(m["breached"]),
        "breach_t_s": breach["t_s"] if breach else None,
        "breach_axis": breach["axis"] if breach else None,
        "steady_max_abs_error_m": max(steady) if steady else None,
        "max_bound_ratio": m["max_bound_ratio"],
        "max_bound_ratio_t_s": m["max_bound_ratio_t_s"],
        "steady_max_bound_ratio": m["steady_max_bound_ratio"],
        "commanded_impulse_n_s": m["commanded_impulse_n_s"],
        "delivered_impulse_n_s": m["delivered_impulse_n_s"],
        "sim_time_s": m["sim_time_s"],
        "wall_time_s": m["wall_time_s"],
        **{k: m.get(k) for k in EVENTS},
        # Why a run ended early without a breach; a completed or breached run needs no words.
        "message": m["message"] if m["status"] in INCOMPLETE else "",
        "assumptions_broken": " ".join(m["assumptions_broken"]),
    }


def robustness(row):
    """A run's normalised robustness against "always |e_j(t)| < e_h(t)" (docs/falsify.md), from
    its row: 1 - max |e|/e_h in (0, 1] if it kept the corridor, -(T - t) / T if it breached,
    stalled or failed at t (a PPC run ends at its breach, where its law is undefined, so the
    margin cannot go below 0; the time keeps falling for every controller; a breach at the last
    instant scores -0, its status still says breached); None if invalid."""
    status = row["status"]
    if status == OK:
        return 1.0 - float(row["max_bound_ratio"])
    if status in NOT_KEPT:
        stop = row.get("breach_t_s" if status == BREACHED else "completed_s")
        if stop in ("", None):  # never flew (a plug-in that refused its draw): as failed at 0
            return -1.0
        duration = float(row["duration_s"])
        return -(duration - float(stop)) / duration
    return None
