"""The towing study (docs/model.md §8, §9): each controller flies each truss of the spread
through the site; the clearance each keeps, against the clearance map of models/clearance.py."""

import dataclasses as dc
import math
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_load_typed

from ppc_drake.models.clearance import box_corridor_clearance_bound, truss_clearance
from ppc_drake.models.paths import path_at
from ppc_drake.models.prescribed_performance import prescribed_bound
from ppc_drake.models.truss import (
    cantilever_frequencies_rad_s,
    deflection_bound_m,
    draw_trusses,
    towed_truss,
)
from ppc_drake.output.files import write_atomic, write_csv, write_json, write_text
from ppc_drake.output.plots import plot_towing
from ppc_drake.output.provenance import versions
from ppc_drake.scenario import Scenario, dump_scenario
from ppc_drake.simulation.controllers import resolve_controller
from ppc_drake.simulation.metrics import EVENTS, run_metrics, run_row
from ppc_drake.simulation.run_status import OK, RUN_STATUSES, status_counts
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.campaign import _event_totals
from ppc_drake.studies.executors import Executor, map_tasks

# The paper's law is flown to show it cannot fly the transfer (README); ppc-ff and PID can.
TOWING_CONTROLLERS = ("ppc", "ppc-ff", "ppc-ff-bias", "pid")

# Standard deviations of the Gaussian disturbance added to the thrust limit in the a-priori
# deflection bound. The disturbance is unbounded, so this is a 4-sigma bound: 4 sigma is exceeded
# in 6e-5 of the samples, about once or twice per 1200 s run on the two bending axes.
DISTURBANCE_SIGMAS = 4.0


def truss_scenarios(scenario):
    """The scenario once per truss of its spread (or its one truss), with the truss drawn in."""
    if scenario.truss_spread is None:
        return [scenario]
    trusses = draw_trusses(
        scenario.truss_spread,
        scenario.truss,
        tug_mass_kg=scenario.orbit.mass_kg,
        seed=scenario.random_seed,
    )
    return [dc.replace(scenario, truss=t, truss_spread=None) for t in trusses]


def truss_summary(truss, model):
    """Mass (kg), first mode (Hz) clamped at the root and of the free tug and truss (model, the
    TowedTruss without the orbit rate), and damping."""
    A, _, _ = model.state_space()
    eigenvalues = np.linalg.eigvals(A)
    coupled = np.abs(eigenvalues.imag[eigenvalues.imag > 0]).min()  # the tug's own are at 0
    return {
        "truss_mass_kg": truss.mass_kg(),
        "first_mode_hz": float(cantilever_frequencies_rad_s(truss, 1)[0] / (2 * math.pi)),
        "coupled_first_mode_hz": float(coupled / (2 * math.pi)),
        "damping_ratio": truss.damping_ratio,
    }


def truss_points_m(scenario):
    """Distances (m) from the root of the points the clearance and the bound are taken at."""
    return np.linspace(0.0, scenario.truss.length_m, scenario.site.truss_points)


def deflection_bound(scenario, model=None):
    """The a-priori (4-sigma) bound (m) of the truss's bending deflection, over its points, for
    the scenario's actuator limit plus DISTURBANCE_SIGMAS of its disturbance."""
    model = model or towed_truss(scenario.truss, scenario.orbit.mass_kg, 0.0)
    limits = scenario.force_limits_n()
    if limits is None:
        return math.inf  # an ideal force has no limit
    # The stronger side: a force history may push with it one way and the weaker the other.
    on_axis = limits.max(axis=1) + DISTURBANCE_SIGMAS * scenario.orbit.disturbance_std_n
    # The force along a bending direction e is at most sum |e_i| F_i.
    per_direction = np.abs(model.directions) @ on_axis
    return float(deflection_bound_m(model, per_direction, truss_points_m(scenario)).max())


def planned_points(scenario, roots_m):
    """The undeformed truss's points (n, points, 3) for root positions roots_m (n, 3), in m."""
    axis = np.asarray(scenario.truss.axis, dtype=float) / np.linalg.norm(scenario.truss.axis)
    return np.asarray(roots_m)[:, None, :] + truss_points_m(scenario)[:, None] * axis


def planned_corridor_clearance(scenario):
    """On the control grid over the whole duration: times (s) and the clearance (m) of the
    undeformed truss on the plan to the boxes grown by e_h, the map's terms the plan fixes."""
    t = (
        np.arange(round(scenario.duration_s / scenario.control_period_s) + 1)
        * scenario.control_period_s
    )
    roots = np.array([path_at(scenario.path, tk)[0] for tk in t])
    b = scenario.bound
    return t, box_corridor_clearance_bound(
        planned_points(scenario, roots),
        scenario.site.boxes,
        radius_m=scenario.truss.radius_m,
        bound_m=prescribed_bound(t, b),
        deflection_bound_m=0.0,
    )


def clearance_series(scenario, result):
    """Per logged instant: the truss's clearance to the site (m), the nearest box, the clearance
    of the undeformed truss on the planned path, that clearance to the boxes grown by e_h (the
    map without its deflection term), the largest bending deflection (m)."""
    truss, site = scenario.truss, scenario.site
    model = towed_truss(truss, scenario.orbit.mass_kg, scenario.orbit.mean_motion_rad_s())
    size = model.mass.shape[0]
    x = truss_points_m(scenario)
    g = result.series["truss_state"][:, :size]
    points = model.points(g, x)
    rigid = g[:, None, :3] + x[:, None] * model.axis
    planned = planned_points(scenario, result.series["reference"][:, :3])
    clearance, nearest = truss_clearance(points, site.boxes, truss.radius_m)
    nominal, _ = truss_clearance(planned, site.boxes, truss.radius_m)
    corridor = box_corridor_clearance_bound(
        planned,
        site.boxes,
        radius_m=truss.radius_m,
        bound_m=result.series["bound"][:, 0],
        deflection_bound_m=0.0,
    )
    return {
        "t": result.series["t"],
        "clearance_m": clearance,
        "nearest_box": nearest,
        "nominal_clearance_m": nominal,
        "corridor_clearance_m": corridor,
        "deflection_m": np.linalg.norm(points - rigid, axis=2).max(axis=1),
    }


@dc.dataclass(frozen=True)
class TowingTask:
    """One truss flown by one controller: plain data, so it pickles to a worker."""

    scenario_yaml: str  # the scenario with this truss, resolved
    truss_index: int
    controller: str  # its spec (simulation/controllers.py); rows and files carry its name
    series_path: str  # where the run's npz of positions and clearance goes


def run_towing_task(task):
    """Simulate one task; save its series; return its table row (dict). Runs in a worker."""
    scenario = yaml_load_typed(schema=Scenario, data=task.scenario_yaml)
    result = simulate(scenario, task.controller)
    m = run_metrics(result, scenario)
    c = clearance_series(scenario, result)
    bound = result.series["bound"][:, 0]
    without_orbit = towed_truss(scenario.truss, scenario.orbit.mass_kg, 0.0)
    apriori = deflection_bound(scenario, without_orbit)
    _, plan_corridor = planned_corridor_clearance(scenario)
    # The map covers the instants the tug is inside its corridor (all of them, unless breached).
    inside = np.abs(result.series["error"]).max(axis=1) < bound
    flown_map = c["corridor_clearance_m"] - c["deflection_m"].max()
    worst = int(np.argmin(c["clearance_m"]))
    run = run_row(m)
    row = {
        "truss": task.truss_index,
        "controller": result.controller,
        **truss_summary(scenario.truss, without_orbit),
        **{
            k: run[k]
            for k in (
                "status",
                "completed_s",
                "duration_s",
                "breach_t_s",
                "max_bound_ratio",
                "steady_max_abs_error_m",
            )
        },
        "min_clearance_m": float(c["clearance_m"][worst]),
        "min_clearance_t_s": float(c["t"][worst]),
        "nearest_box": scenario.site.boxes[int(c["nearest_box"][worst])].name,
        "min_nominal_clearance_m": float(c["nominal_clearance_m"].min()),
        "max_deflection_m": float(c["deflection_m"].max()),
        "deflection_bound_m": apriori,
        # The map with the a-priori deflection bound over the whole plan: what can be
        # promised before flying (the same for every controller).
        "min_clearance_map_m": float((plan_corridor - apriori).min()),
        # The map with the flown deflection, at every instant the tug was in its corridor.
        "map_holds": bool(np.all(c["clearance_m"][inside] >= flown_map[inside] - 1e-9)),
        "propellant_kg": result.extras.get("propellant_kg"),
        **{k: run[k] for k in ("sim_time_s", "wall_time_s", "message", "assumptions_broken")},
        # The safety filter's and the MPC's samples (None for the others): every solve counted.
        **{k: run[k] for k in EVENTS},
    }
    np.savez_compressed(
        task.series_path,
        position_m=result.series["state"][:, :3],
        reference_m=result.series["reference"][:, :3],
        bound_m=bound,
        **c,
    )
    return row


def towing_tasks(scenario, controllers, out_dir):
    """The study's tasks: every truss of the spread with every controller."""
    tasks = []
    for i, drawn in enumerate(truss_scenarios(scenario)):
        text = dump_scenario(drawn)
        for spec in controllers:
            name = resolve_controller(spec).name
            tasks.append(TowingTask(text, i, spec, str(Path(out_dir) / f"truss{i}-{name}.npz")))
    return tasks


def run_study(scenario, controllers, out_dir, *, executor=Executor(), log=None):
    """Fly every truss with every controller (in worker processes); rows in task order."""
    tasks = towing_tasks(scenario, controllers, out_dir)
    rows = {}

    def record(task, row):
        rows[(task.truss_index, task.controller)] = row
        if log:
            log(
                f"  [{len(rows)}/{len(tasks)}] truss {task.truss_index} {row['controller']}: "
                f"{row['status']}, "
                f"min clearance {row['min_clearance_m']:.3f} m"
            )

    map_tasks(tasks, record, run_towing_task, executor=executor)
    return [rows[(t.truss_index, t.controller)] for t in tasks]


def format_study(rows):
    """The study as a text table, one line per truss and controller."""
    lines = [
        f"{'truss':>5} {'mass kg':>7} {'f1 Hz':>6} {'f1 free':>7} {'zeta':>6} "
        f"{'controller':>10} {'status':>8} "
        f"{'max|e|/e_h':>10} {'steady |e| m':>12} {'clear. m':>8} {'map m':>7} {'defl. m':>8} "
        f"{'bound m':>8} {'prop. kg':>8}"
    ]
    for r in rows:
        steady = (
            f"{r['steady_max_abs_error_m']:.4f}"
            if r["steady_max_abs_error_m"] is not None
            else "n/a"
        )
        lines.append(
            f"{r['truss']:>5} {r['truss_mass_kg']:7.0f} {r['first_mode_hz']:6.3f} "
            f"{r['coupled_first_mode_hz']:7.3f} {r['damping_ratio']:6.4f} "
            f"{r['controller']:>10} {r['status']:>8} {r['max_bound_ratio']:10.3f} {steady:>12} "
            f"{r['min_clearance_m']:8.3f} {r['min_clearance_map_m']:7.2f} "
            f"{r['max_deflection_m']:8.4f} "
            f"{r['deflection_bound_m']:8.3f} {r['propellant_kg'] or 0:8.3f}"
        )
    return "\n".join(lines)


def summarize_study(rows):
    """Per controller: trusses flown, each run status counted, and the worst clearance (m) over
    the runs that flew the whole transfer (a run that ended early covers part of it only)."""
    summary = {}
    for controller in dict.fromkeys(r["controller"] for r in rows):
        mine = [r for r in rows if r["controller"] == controller]
        whole = [r for r in mine if r["completed_s"] >= r["duration_s"]]  # breached or not
        ok = [r for r in mine if r["status"] == OK]
        steady = [
            r["steady_max_abs_error_m"] for r in mine if r["steady_max_abs_error_m"] is not None
        ]
        counts = status_counts(r["status"] for r in mine)
        summary[controller] = {
            "trusses": len(mine),
            **{status: counts[status] for status in RUN_STATUSES},
            "flew_whole_transfer": len(whole),
            "min_clearance_m": min(r["min_clearance_m"] for r in whole) if whole else None,
            "median_steady_max_abs_error_m": float(np.median(steady)) if steady else None,
            # Over the runs that flew the whole transfer: what the same job cost.
            "median_propellant_kg": float(np.median([r["propellant_kg"] for r in whole]))
            if whole and all(r.get("propellant_kg") is not None for r in whole)
            else None,
            "map_holds": all(r["map_holds"] for r in ok) if ok else None,
            # The MPC's and the safety filter's samples, summed over the trusses, as a campaign's.
            **_event_totals(mine),
        }
    return summary


def write_study(out_dir, *, scenario, rows, summary):
    """scenario.yaml, towing.csv, summary.json and towing.png into out_dir (its series/ holds
    the runs' npz files)."""
    out = Path(out_dir)
    write_text(out / "scenario.yaml", dump_scenario(scenario))
    write_csv(out / "towing.csv", rows)
    write_json(
        out / "summary.json",
        {"scenario": scenario.name, "versions": versions(__name__), "controllers": summary},
    )
    write_atomic(
        out / "towing.png", lambda p: plot_towing(scenario, rows, series_dir=out / "series", path=p)
    )
