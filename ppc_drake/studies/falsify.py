"""`ppc-drake falsify`: search the admissible set for the run that comes closest to leaving
the corridor, or leaves it (docs/falsify.md).

The specification is the paper's promise: always |e_j(t)| < e_h(t) on every axis. A run's
robustness (simulation/metrics.robustness) is its normalised margin, negative when the
corridor was left or the run stalled or failed. CMA-ES (the `cma` package) minimises it over
the search file's box, and a uniform random search of the same budget runs beside it as the
baseline. Every evaluation is a single run (never batched), so the worst case's scenario file
reruns it bit for bit.
"""

import csv
import dataclasses as dc
import math
import os
from pathlib import Path

import numpy as np
from pydrake.common.schema import Uniform, UniformVectorX

from ppc_drake.output.files import write_csv, write_json, write_text
from ppc_drake.output.plots import plot_falsification
from ppc_drake.output.provenance import versions
from ppc_drake.scenario import (
    Scenario,
    ScenarioError,
    apply_assignments,
    assignment,
    dump_scenario,
    field_value,
    load_yaml_file,
    validate,
)
from ppc_drake.simulation.controllers import resolve_controller
from ppc_drake.simulation.metrics import robustness
from ppc_drake.simulation.run_status import INVALID, NOT_KEPT
from ppc_drake.studies.campaign import RunTask, differing_sections, map_runs
from ppc_drake.studies.executors import Executor

METHODS = ("cma", "random")  # the optimiser, and the baseline always run beside it
NOT_ADMISSIBLE = 2.0  # what the optimiser is told for an invalid draw: worse than any run
EDGE = 0.01  # a worst case within 1 % of a range's end "sits at the edge" of it


@dc.dataclass
class SearchConfig:
    """A search file: scenario overlay, the box searched (dotted scenario keys, each a !Uniform
    {min, max}, or a !UniformVector {min: [..], max: [..]} for a list field), and the search's
    settings."""

    scenario: Scenario = dc.field(default_factory=Scenario)
    parameters: dict[str, Uniform | UniformVectorX] = dc.field(default_factory=dict)
    search_seed: int = 0
    population: int = 8  # CMA-ES's runs per generation (they fly in parallel)
    initial_step: float = 0.3  # CMA-ES's initial step, in units of each range's width


@dc.dataclass(frozen=True)
class Coordinate:
    """One searched number: key (the scenario field), element (None for a scalar field), range."""

    key: str
    element: int | None
    low: float
    high: float

    @property
    def label(self):
        """The column name: key, or key[element]."""
        return self.key if self.element is None else f"{self.key}[{self.element}]"


def coordinates(config):
    """The box's coordinates in a fixed order (keys sorted, elements in order)."""
    out = []
    for key in sorted(config.parameters):
        p = config.parameters[key]
        if isinstance(p, UniformVectorX):
            low, high = np.atleast_1d(p.min), np.atleast_1d(p.max)
            out += [
                Coordinate(key, i, float(a), float(b)) for i, (a, b) in enumerate(zip(low, high))
            ]
        else:
            out.append(Coordinate(key, None, float(p.min), float(p.max)))
    return out


def parameter_values(config, coords, unit):
    """{key: value} of the point `unit` (one number in [0, 1] per coordinate)."""
    values = {}
    for c, u in zip(coords, unit):
        x = c.low + float(u) * (c.high - c.low)
        if c.element is None:
            values[c.key] = x
        else:
            if c.key not in values:
                values[c.key] = list(field_value(config.scenario, c.key))
            values[c.key][c.element] = x
    return values


def load_search_config(path, scenario, assignments=()):
    """The search file over `scenario`, then --set style `assignments` (on fields it does not
    search); ScenarioError names a parameter that is not a real number of the scenario, a bad
    range, or a range end the scenario's validation refuses."""
    config = load_yaml_file(SearchConfig, path, SearchConfig(scenario=scenario))
    validate(config.scenario)
    for a in assignments:
        key = a.partition("=")[0].strip()
        if any(key == p or key.startswith(f"{p}.") for p in config.parameters):
            raise ScenarioError(f"--set {a}: {key} is searched (parameters.{key}); drop one")
    config.scenario = apply_assignments(config.scenario, assignments)
    if not config.parameters:
        raise ScenarioError("parameters: name at least one scenario field to search")
    if config.population < 2:
        raise ScenarioError(f"population: need at least 2, got {config.population}")
    if not 0.0 < config.initial_step <= 1.0:
        raise ScenarioError(f"initial_step: need 0 < initial_step <= 1, got {config.initial_step}")
    for key in sorted(config.parameters):
        try:
            value = field_value(config.scenario, key)
        except ScenarioError as err:
            raise ScenarioError(
                f"parameters: {err} (a null group's fields need the group in "
                "the search file's scenario block)"
            ) from None
        if value is None:
            raise ScenarioError(
                f"parameters.{key}: the field is null in the scenario; give it a value in the "
                "search file's scenario block (e.g. perturbation: {bias_n: [0.0, 0.0, 0.0]})"
            )
        p = config.parameters[key]
        vector = isinstance(p, UniformVectorX)
        integer = f"parameters.{key}: an integer field ({value!r}); the search is over reals"
        if isinstance(value, (bool, int)):
            raise ScenarioError(integer)
        if vector != isinstance(value, list):
            raise ScenarioError(
                f"parameters.{key}: a list field takes !UniformVector, a number !Uniform "
                f"(the field is {value!r})"
            )
        if vector and any(isinstance(v, (bool, int)) for v in value):
            raise ScenarioError(integer)
        if vector and not len(np.atleast_1d(p.min)) == len(np.atleast_1d(p.max)) == len(value):
            raise ScenarioError(
                f"parameters.{key}: min and max need {len(value)} entries each, one per "
                f"entry of the field (got {len(np.atleast_1d(p.min))} and "
                f"{len(np.atleast_1d(p.max))})"
            )
    coords = coordinates(config)
    for c in coords:
        if not (math.isfinite(c.low) and math.isfinite(c.high) and c.low < c.high):
            raise ScenarioError(f"parameters.{c.label}: need min < max, got [{c.low}, {c.high}]")
    # The box's centre, and each end of each range with the others at the centre, must be
    # scenarios the validation accepts.
    centre = np.full(len(coords), 0.5)
    ends = [("parameters: the box's centre", centre)]
    for i, c in enumerate(coords):
        for end_name, u in (("min", 0.0), ("max", 1.0)):
            point = centre.copy()
            point[i] = u
            ends.append((f"parameters.{c.label}: its {end_name}", point))
    for words, point in ends:
        values = parameter_values(config, coords, point)
        try:
            apply_assignments(config.scenario, tuple(assignment(k, v) for k, v in values.items()))
        except ScenarioError as err:
            raise ScenarioError(f"{words} is outside what the scenario allows ({err})") from None
    return config


class Falsification:
    """One search's output folder: search.yaml (what its rows depend on), evaluations.csv (a
    row per run, streamed, so a killed search resumes), worst.yaml, summary.json, the plot."""

    def __init__(self, out_dir, *, scenario_name, controller, config, budget, methods=METHODS):
        self.out = Path(out_dir)
        self.scenario_name, self.controller, self.config = scenario_name, controller, config
        self.name = resolve_controller(controller).name
        self.budget, self.methods = budget, tuple(methods)
        self.coords = coordinates(config)
        self.scenario_yaml = dump_scenario(config.scenario)
        self.csv_path = self.out / "evaluations.csv"
        self.stopped = None  # why CMA-ES stopped before the budget, if it did

    def manifest(self):
        """The settings and code its rows depend on (the budget may grow; rows are kept)."""
        v = versions(__name__)
        return "\n".join(
            [
                "# Everything this folder's rows depend on: reusing it with any of it different",
                "# is refused (the budget may grow; evaluations already done are kept).",
                f"preset: {self.scenario_name}",
                f"controller: {self.controller}",
                f"search: {{seed: {self.config.search_seed}, population: "
                f"{self.config.population}, initial_step: {self.config.initial_step}, "
                f"cma: {_cma_version()}}}",
                "parameters:",
                *(f"  {c.label}: [{c.low!r}, {c.high!r}]" for c in self.coords),
                f"code: {{ppc_drake: {v['ppc_drake']}, source: {v['ppc_drake_source']}, "
                f"drake: {v['drake']}, numpy: {v['numpy']}, numba: {v['numba']}, "
                f"python: {v['python']}}}",
                "scenario:",
                *(f"  {line}" for line in self.scenario_yaml.splitlines()),
                "",
            ]
        )

    def prepare(self):
        """Create the folder; ScenarioError if it holds another search's rows."""
        manifest = self.out / "search.yaml"
        if manifest.exists():
            differ = differing_sections(manifest.read_text(), self.manifest())
            if differ:
                raise ScenarioError(
                    f"--out {self.out}: its evaluations were made with other "
                    f"{', '.join(differ)} (see its search.yaml); use another folder, or delete it"
                )
        elif self.csv_path.exists():
            raise ScenarioError(f"--out {self.out}: evaluations.csv without its search.yaml")
        (self.out / "series").mkdir(parents=True, exist_ok=True)
        if not manifest.exists():
            write_text(manifest, self.manifest())
        if self.csv_path.exists():  # a killed writer's torn last line, cut before appending
            text = self.csv_path.read_text()
            if not text.endswith("\n"):
                write_text(self.csv_path, text[: text.rfind("\n") + 1])

    def read_rows(self):
        """{(method, evaluation): row} of the complete rows of evaluations.csv."""
        if not self.csv_path.exists():
            return {}
        text = self.csv_path.read_text()
        text = text[: text.rfind("\n") + 1]  # a torn last line (prepare cuts it) is no row
        return {(r["method"], int(r["evaluation"])): r for r in csv.DictReader(text.splitlines())}

    def fieldnames(self):
        """The columns of evaluations.csv."""
        return [
            "method",
            "evaluation",
            "generation",
            *(c.label for c in self.coords),
            "robustness",
            "status",
            "completed_s",
            "duration_s",
            "breach_t_s",
            "breach_axis",
            "max_bound_ratio",
            "max_bound_ratio_t_s",
            "steady_max_abs_error_m",
            "delivered_impulse_n_s",
            "wall_time_s",
            "message",
        ]

    def assignments(self, unit):
        """The --set style assignments of a point of the unit box."""
        values = parameter_values(self.config, self.coords, unit)
        return tuple(assignment(k, v) for k, v in values.items())


def _append(search, row):
    new = not search.csv_path.exists()
    with open(search.csv_path, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=search.fieldnames(), extrasaction="ignore")
        if new:
            writer.writeheader()
        writer.writerow(row)
        f.flush()
        os.fsync(f.fileno())


def _columns(search, unit):
    """{label: value} of a point of the unit box as evaluations.csv writes them (repr: exact)."""
    return {c.label: repr(c.low + float(u) * (c.high - c.low)) for c, u in zip(search.coords, unit)}


def _evaluate(search, method, generation, first, points, done, executor, log):
    """Robustness of each point (evaluations first, first + 1, ...), flying those not in
    `done` and appending their rows; an invalid point is NOT_ADMISSIBLE for the optimiser."""
    tasks, pending = [], {}
    for k, unit in enumerate(points):
        index = first + k
        if (method, index) in done:
            row = done[(method, index)]
            if any(row[label] != value for label, value in _columns(search, unit).items()):
                raise ScenarioError(
                    f"{search.csv_path}: {method} evaluation {index} is not the point this "
                    "search draws (the file was edited, or made by another cma version)"
                )
            continue
        task = RunTask(
            search.scenario_name,
            search.scenario_yaml,
            search.assignments(unit),
            index,
            search.controller,
            str(search.out / "series" / f"{method}-{index}.npy"),
        )
        tasks.append(task)
        pending[index] = unit

    def record(task, row):
        value = robustness(row)
        full = {
            **row,
            **_columns(search, pending[task.index]),
            "method": method,
            "evaluation": task.index,
            "generation": generation,
            "robustness": "" if value is None else repr(value),
        }
        _append(search, full)
        # As read_rows would read it back: the file's columns, as text.
        done[(method, task.index)] = {
            k: "" if full.get(k) is None else str(full[k]) for k in search.fieldnames()
        }
        log(f"  {method} {task.index}: {row['status']}, robustness {full['robustness'] or '-'}")

    if tasks:
        # One run per task: the worst case's file must rerun it bit for bit (simulation/batch.py
        # flies a batch to the integrator's accuracy only).
        map_runs(tasks, record, dc.replace(executor, batch=1))
    scores = []
    for k in range(len(points)):
        value = done[(method, first + k)]["robustness"]
        scores.append(float(value) if value not in ("", None) else NOT_ADMISSIBLE)
    return scores


def _cma_version():
    import cma

    return cma.__version__


def _run_cma(search, done, executor, log):
    """CMA-ES to the budget, or until it stops (its step has shrunk below any effect, or every
    point scored the same), which is recorded. cma seeds and draws from numpy's global
    generator."""
    import cma

    d = len(search.coords)
    es = cma.CMAEvolutionStrategy(
        np.full(d, 0.5),
        search.config.initial_step,
        {
            "bounds": [0.0, 1.0],
            # cma takes 0 (and None) as "seed from the clock": its seed is search_seed + 1.
            "seed": search.config.search_seed + 1,
            "popsize": search.config.population,
            "verbose": -9,
        },
    )
    evaluated, generation = 0, 0
    while evaluated < search.budget:
        if es.stop():
            search.stopped = {k: str(v) for k, v in es.stop().items()}
            log(f"  cma: stopped after {evaluated} evaluations ({', '.join(search.stopped)})")
            break
        points = es.ask()[: search.budget - evaluated]
        scores = _evaluate(search, "cma", generation, evaluated, points, done, executor, log)
        if len(points) == es.popsize:  # a generation the budget cut short is not told
            es.tell(points, scores)
        evaluated += len(points)
        generation += 1


def _run_random(search, done, executor, log):
    d = len(search.coords)
    rng = np.random.default_rng(search.config.search_seed)
    points = rng.uniform(size=(search.budget, d))
    _evaluate(search, "random", 0, 0, list(points), done, executor, log)


def run_falsification(search, executor=Executor(), log=print):
    """Run (or resume) the search: every method to its budget; write the worst case, the
    summary and the convergence plot. Returns the summary."""
    search.prepare()
    done = search.read_rows()
    for method in search.methods:
        log(f"  {method}: {search.budget} evaluations")
        (_run_cma if method == "cma" else _run_random)(search, done, executor, log)
    # In order, every row (a larger budget run before is kept); the summary reads the budget's.
    rows = sorted(done.values(), key=lambda r: (METHODS.index(r["method"]), int(r["evaluation"])))
    write_csv(search.csv_path, rows, search.fieldnames())
    summary = summarize(search, [r for r in rows if int(r["evaluation"]) < search.budget])
    worst = summary["worst"]
    if worst is not None:
        write_text(search.out / "worst.yaml", _worst_file(search, worst))
    write_json(search.out / "summary.json", summary)
    title = f"falsify {search.scenario_name}, {search.name}, budget {search.budget} per method"
    plot_falsification(search.out / "convergence.png", summary["convergence"], title)
    return summary


def summarize(search, rows):
    """Per method: evaluations, violations, the best robustness and when it was found; the
    worst case over all methods with the parameters at a range's edge."""
    methods, convergence, worst = {}, {}, None
    for method in search.methods:
        mine = [r for r in rows if r["method"] == method]
        scored = [(int(r["evaluation"]), float(r["robustness"])) for r in mine if r["robustness"]]
        best = min(scored, key=lambda s: s[1]) if scored else None
        curve, low = [], math.inf
        for i, value in sorted(scored):
            low = min(low, value)
            curve.append((i, low))
        convergence[method] = curve
        stopped = search.stopped if method == "cma" else None
        methods[method] = {
            "evaluations": len(mine),
            # The budget flown, or CMA-ES stopped before it (its reasons).
            "complete": len(mine) == search.budget or stopped is not None,
            "stopped": stopped,
            "invalid": sum(r["status"] == INVALID for r in mine),
            "violations": sum(r["status"] in NOT_KEPT for r in mine),
            "first_violation": next(
                (int(r["evaluation"]) for r in mine if r["status"] in NOT_KEPT), None
            ),
            "best_robustness": best[1] if best else None,
            "best_evaluation": best[0] if best else None,
        }
        if best and (worst is None or best[1] < worst["robustness"]):
            row = next(r for r in mine if int(r["evaluation"]) == best[0])
            worst = _worst_entry(search, method, row)
    return {
        "scenario": search.scenario_name,
        "controller": search.name,
        "budget": search.budget,
        "versions": versions(__name__),
        "methods": methods,
        "worst": worst,
        "convergence": convergence,
    }


def _worst_entry(search, method, row):
    values = {c.label: float(row[c.label]) for c in search.coords}
    unit = {c.label: (values[c.label] - c.low) / (c.high - c.low) for c in search.coords}
    edges = [
        f"{c.label} at its {'min' if unit[c.label] < 0.5 else 'max'} ({values[c.label]:g})"
        for c in search.coords
        if min(unit[c.label], 1.0 - unit[c.label]) < EDGE
    ]
    return {
        "method": method,
        "evaluation": int(row["evaluation"]),
        "robustness": float(row["robustness"]),
        "status": row["status"],
        "breach_t_s": _float_or_none(row["breach_t_s"]),
        # When |e|/e_h was largest: at the start, the box's initial offset sets the floor.
        "max_bound_ratio_t_s": _float_or_none(row.get("max_bound_ratio_t_s")),
        "parameters": values,
        "unit": unit,
        "at_edge": edges,
        "rerun": f"ppc-drake simulate {search.scenario_name} --controller {search.controller} "
        f"--config {search.out / 'worst.yaml'}",
    }


def _float_or_none(text):
    """A CSV cell as a float, or None where it is empty (or absent: a file from older code)."""
    return float(text) if text not in ("", None) else None


def _worst_file(search, worst):
    """The worst case's resolved scenario, with what it scored and the command that reruns it.
    The values are the evaluated ones (the CSV's), so the file reruns that run exactly."""
    values = {}
    for c in search.coords:
        x = worst["parameters"][c.label]
        if c.element is None:
            values[c.key] = x
        else:
            values.setdefault(c.key, list(field_value(search.config.scenario, c.key)))[
                c.element
            ] = x
    scenario = apply_assignments(
        search.config.scenario, tuple(assignment(k, v) for k, v in values.items())
    )
    return (
        f"# ppc-drake falsify: the worst case found for {search.name} ({worst['method']} "
        f"evaluation {worst['evaluation']}), robustness {worst['robustness']!r}, "
        f"{worst['status']}\n# rerun: {worst['rerun']}\n" + dump_scenario(scenario)
    )
