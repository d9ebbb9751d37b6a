"""The numbers a run is judged by, computed from its logged time series."""

import hashlib
import platform
from importlib import metadata
from pathlib import Path

import numpy as np

from ppc_drake.assumptions import PPC_FAMILY, assess, broken
from ppc_drake.scenario import RBF_BOX_FIELDS


def source_hash():
    """SHA-256 (first 16 hex digits) of the package's own sources and data files: what changes
    when any code, preset or overlay that could change a result does."""
    package = Path(__file__).parent
    digest = hashlib.sha256()
    # readme.py only renders the README from result files: it changes no result.
    for path in sorted(p for p in package.rglob("*") if p.suffix in (".py", ".yaml") and p.is_file()
                       and p.name != "readme.py"):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def versions():
    """The versions that produced a result: Python, drake, numpy, ppc-drake and its source hash."""
    return {"python": platform.python_version(), "drake": metadata.version("drake"),
            "numpy": np.__version__, "ppc_drake": metadata.version("ppc-drake"),
            "ppc_drake_source": source_hash()}


def _per_axis(values):
    return [float(v) for v in values]


def force_limits_n(scenario):
    """(n_axes, 2) largest force the actuators deliver along [-axis, +axis] (N), or None if ideal."""
    if scenario.thrusters is not None:
        from ppc_drake.thrusters import side_thrust_n

        return side_thrust_n(scenario.thrusters)[:len(scenario.axis_names())]
    if scenario.servo_fans is not None:
        return np.full((len(scenario.axis_names()), 2), scenario.servo_fans.thrust_limit_n)
    return None


def steady_window(scenario, completed_s):
    """The steady window [from_s, to_s] and whether the run flew all of it (to its duration)."""
    start, end = scenario.steady_from(), scenario.duration_s
    complete = completed_s >= end - 1e-9 * max(1.0, end)
    return {"from_s": float(start), "to_s": float(end), "flown_to_s": float(min(completed_s, end)),
            "complete": bool(complete)}


def run_metrics(result, scenario):
    """metrics.json's entry for one run: status, breach, steady error (m), bound ratio, impulse (N s), force (N).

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
    ratio = float(ratios.max())
    steady_ratio = float(ratios[steady].max()) if complete else None
    if result.breach:
        ratio = max(ratio, result.breach["error_m"] / result.breach["bound_m"])
    # The force logged at t_k is the one held over (t_{k-1}, t_k]: loggers publish before the
    # controller's update at the same instant.
    commanded = float((np.abs(force[1:]) * np.diff(t)[:, None]).sum())
    # The boxes are placed once here (sampling the plan) for both the assumptions and the record.
    ppc = scenario.resolved_ppc() if result.controller in PPC_FAMILY else None
    checked = assess(s, scenario, result.controller, force_limits_n(scenario), ppc)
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
        # With thrusters: the propellant used (kg).
        **{k: v for k, v in result.extras.items() if k != "delivered_impulse_n_s"},
        # Which of the guarantee's assumptions the run broke, by how much, first when.
        "assumptions": checked,
        "assumptions_broken": broken(checked),
        # The PPC family's network input boxes, as given or placed by the rule: what it rests on.
        **({"rbf_boxes": {k: getattr(ppc, k) for k in RBF_BOX_FIELDS},
            "rbf_width": ppc.rbf_width, "adaptive_drive": ppc.adaptive_drive} if ppc else {}),
    }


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
    return (f"corridor breached at t={breach['t_s']:.3f} s, axis={breach['axis']}, "
            f"|e|={breach['error_m']:.4g} m, e_h={breach['bound_m']:.4g} m")
