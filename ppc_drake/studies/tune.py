"""`ppc-drake tune`: a seeded random search of a controller's gains over seeds and dispersions.

Candidate 0 is the scenario's own gains; candidates 1..budget are drawn log-uniformly within the
ranges. A candidate's objective is its worst steady max|e| over the seeds; any breach, stall or
invalid run, or a failed solve of the MPC, makes it infeasible. Runs go through the study
executors (studies/executors.py), so a search runs on all cores or on Dask, and its result does
not depend on which.
"""

import dataclasses as dc
import math
from pathlib import Path

import numpy as np

from ppc_drake.output.files import write_csv, write_text
from ppc_drake.output.plots import plot_search_history
from ppc_drake.scenario import (
    Scenario,
    ScenarioError,
    assignment,
    dump_scenario,
    field_value,
    load_yaml_file,
    validate,
)
from ppc_drake.simulation.metrics import EVENTS
from ppc_drake.simulation.run_status import OK
from ppc_drake.studies.campaign import (
    Distribution,
    RunTask,
    _event_totals,
    check_dispersion_keys,
    draw_dispersions,
    map_runs,
)
from ppc_drake.studies.executors import Executor


@dc.dataclass
class GainRange:
    """A searched gain: drawn in [low, high], log-uniformly when `log`."""

    low: float = 0.1
    high: float = 10.0
    log: bool = True


@dc.dataclass
class TuneConfig:
    """A tune file: scenario overlay, the seeds and dispersions every candidate must survive,
    and the searched ranges (dotted scenario keys)."""

    scenario: Scenario = dc.field(default_factory=Scenario)
    seeds: list[int] = dc.field(default_factory=lambda: [0, 1, 2])
    dispersions: dict[str, Distribution] = dc.field(default_factory=dict)
    ranges: dict[str, GainRange] = dc.field(default_factory=dict)
    search_seed: int = 0


# Ranges used when the tune file gives none: an order of magnitude or more around the gains
# that work on paper-orbit (ours), so that the search can find better ones or show there are none.
DEFAULT_RANGES = {
    "ppc": {
        "ppc.K11": GainRange(1.0, 10.0),
        "ppc.K21": GainRange(0.2, 20.0),
        "ppc.eps1": GainRange(1e-3, 0.1),
        "ppc.eps2": GainRange(1e-3, 0.1),
    },
}
DEFAULT_RANGES["ppc-ff"] = DEFAULT_RANGES["ppc-ff-bias"] = DEFAULT_RANGES["ppc"]
DEFAULT_RANGES["pid"] = {
    "pid.kp": GainRange(0.05, 5.0),
    "pid.ki": GainRange(1e-4, 0.3),
    "pid.kd": GainRange(0.3, 10.0),
}
# The filtered controllers: their nominal law's gains and the barrier's rate (docs/mpc-cbf.md).
DEFAULT_RANGES["pid-cbf"] = {**DEFAULT_RANGES["pid"], "cbf.rate_1_s": GainRange(3e-3, 0.3)}
DEFAULT_RANGES["ppc-ff-cbf"] = {**DEFAULT_RANGES["ppc"], "cbf.rate_1_s": GainRange(3e-3, 0.3)}
# The MPC's weights relative to the position's (1/m^2): R from a stiff loop (K0 ~ 2 1/s^2) to
# one gentle enough for 10 mN thrusters on 300 kg (K0 ~ 1e-3 1/s^2).
DEFAULT_RANGES["mpc"] = {
    "mpc.effort_weight": GainRange(0.1, 1.0e6),
    "mpc.velocity_weight": GainRange(1e-3, 100.0),
}
TUNABLE_CONTROLLERS = tuple(DEFAULT_RANGES)


def load_tune_config(path, scenario, controller):
    """The tune file over `scenario`, with the default ranges of `controller` if it gives none."""
    config = TuneConfig(scenario=scenario)
    if path is not None:
        config = load_yaml_file(TuneConfig, path, config)
        validate(config.scenario)
    if not config.ranges:
        if controller not in DEFAULT_RANGES:
            raise ScenarioError(
                f"ranges: {controller} has no default ranges; name the fields to search in the "
                "tune file (ranges: {<field>: {low: ..., high: ...}}; a plug-in's gains are "
                "controller_gains.<gain>)"
            )
        config.ranges = dict(DEFAULT_RANGES[controller])
    for key, r in config.ranges.items():
        if not (math.isfinite(r.low) and math.isfinite(r.high) and 0 < r.low <= r.high):
            raise ScenarioError(f"ranges.{key}: need 0 < low <= high, got [{r.low}, {r.high}]")
    if not config.seeds:
        raise ScenarioError("seeds: at least one is needed")
    check_dispersion_keys(config.scenario, config.dispersions, "dispersions")
    return config


def candidates(config, budget):
    """[(index, {key: value})]: the scenario's own gains first, then `budget` seeded draws."""
    rng = np.random.default_rng(config.search_seed)
    own = {}
    for key in sorted(config.ranges):
        try:
            value = field_value(config.scenario, key)
            # None: the scenario's rule stands for the value (e.g. cbf.rate_1_s).
            own[key] = None if value is None else float(value)
        except ScenarioError as err:
            hint = (
                " (candidate 0 is the scenario's own gains: give the plug-in's in the tune "
                "file's scenario block, scenario: {controller_gains: {<gain>: <value>}})"
                if key.startswith("controller_gains.")
                else ""
            )
            raise ScenarioError(f"ranges: {err}{hint}") from None
    out = [(0, own)]
    for index in range(1, budget + 1):
        drawn = {}
        for key in sorted(config.ranges):
            r = config.ranges[key]
            u = rng.uniform()
            drawn[key] = (
                math.exp(math.log(r.low) + u * (math.log(r.high) - math.log(r.low)))
                if r.log
                else r.low + u * (r.high - r.low)
            )
        out.append((index, drawn))
    return out


def run_search(
    *, scenario_name, controller, config, budget, out_dir, executor=Executor(), log=print
):
    """Evaluate every candidate on every seed; write history.csv, best.yaml and tune.png."""
    gains = candidates(config, budget)  # refuses a range of no field before anything is made
    out = Path(out_dir)
    (out / "series").mkdir(parents=True, exist_ok=True)
    scenario_yaml = dump_scenario(config.scenario)
    tasks = []
    for index, values in gains:
        for j, seed in enumerate(config.seeds):
            drawn = draw_dispersions(config, seed)
            assignments = (
                *(assignment(k, v) for k, v in values.items() if v is not None),
                f"random_seed={seed}",
                *(assignment(k, v) for k, v in drawn.items()),
            )
            tasks.append(
                RunTask(
                    scenario_name,
                    scenario_yaml,
                    assignments,
                    index * len(config.seeds) + j,
                    controller,
                    str(out / "series" / f"{index}-{j}.npy"),
                )
            )
    rows = {}

    def record(task, row):
        rows[task.index] = row
        if len(rows) % max(1, len(tasks) // 10) == 0 or len(rows) == len(tasks):
            log(f"  {len(rows)}/{len(tasks)} runs")

    map_runs(tasks, record, executor)
    # The MPC's and the safety filter's samples, summed over each candidate's seeds: every
    # solve accounted for, in columns every candidate has (docs/mpc-cbf.md).
    counted = [k for k in EVENTS if any(r.get(k) not in ("", None) for r in rows.values())]
    history = []
    for index, values in gains:
        per_seed = [rows[index * len(config.seeds) + j] for j in range(len(config.seeds))]
        events = _event_totals(per_seed).get("controller_events", {})
        # A failed solve held the last force: gains that fail to compute a command are out.
        feasible = all(r.get("status") == OK for r in per_seed)
        feasible = feasible and not events.get("qp_failed_samples")
        errors = [
            float(r["steady_max_abs_error_m"])
            for r in per_seed
            if r.get("steady_max_abs_error_m") not in ("", None)
        ]
        objective = max(errors) if feasible and errors else math.inf
        history.append(
            {
                "candidate": index,
                **values,
                "feasible": int(feasible),
                "objective_m": objective,
                "statuses": " ".join(r.get("status", "?") for r in per_seed),
                **{k: events.get(k, "") for k in counted},
            }
        )
    write_csv(out / "history.csv", history)
    plot_search_history(out / "tune.png", history, controller)
    feasible = [h for h in history if h["feasible"]]
    best = min(feasible, key=lambda h: h["objective_m"]) if feasible else None
    if best is not None:
        _write_overlay(out / "best.yaml", best, config.ranges)
    return history, best


def _write_overlay(path, best, ranges):
    """The best gains as a YAML overlay for `simulate --config`."""
    groups = {}
    for key in sorted(ranges):
        group, field = key.rsplit(".", 1)
        groups.setdefault(group, {})[field] = best[key]
    lines = [
        f"# ppc-drake tune: candidate {best['candidate']}, worst steady max|e| over the seeds "
        f"{best['objective_m']:.6g} m"
    ]
    for group, fields in groups.items():
        lines.append(f"{group}:")
        lines += [f"  {field}: {value!r}" for field, value in fields.items()]
    write_text(path, "\n".join(lines) + "\n")
