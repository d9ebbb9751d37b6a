"""Monte Carlo campaigns: many runs of a scenario with drawn dispersions, streamed to a CSV file.

A run is (index, controller). Its noise seed is the scenario's random_seed + index, and its
dispersions are drawn from a RandomGenerator seeded with the same number, so any run can be
rerun alone (`ppc-drake simulate --config <out>/runs/<index>.yaml`): with the same result, or,
for a run the batched engine flew beside others (simulation/batch.py), the same to the
integrator's accuracy. Its row is the same whatever the executor or the number of workers.
"""

import csv
import dataclasses as dc
import functools
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.common.schema import (
    Deterministic,
    Gaussian,
    GaussianVectorX,
    Uniform,
    UniformDiscrete,
    UniformVectorX,
)

from ppc_drake.output.files import write_csv, write_json, write_text
from ppc_drake.output.plots import plot_campaign
from ppc_drake.output.provenance import source_hash, versions
from ppc_drake.scenario import (
    Scenario,
    ScenarioError,
    apply_assignments,
    assignment,
    dump_scenario,
    field_value,
    load_scenario,
    load_yaml_file,
    validate,
)
from ppc_drake.simulation.assumptions import table_entries
from ppc_drake.simulation.batch import BATCH_SIZE, batch_key, simulate_batch
from ppc_drake.simulation.controllers import PluginError, resolve_controller, resolve_controllers
from ppc_drake.simulation.metrics import EVENTS, robustness, run_metrics, run_row
from ppc_drake.simulation.run_status import (
    BREACHED,
    FAILED,
    INCOMPLETE,
    INVALID,
    NOT_KEPT,
    OK,
    status_counts,
)
from ppc_drake.studies.executors import CodeChanged, Executor, map_tasks

Distribution = (
    float | Deterministic | Gaussian | Uniform | UniformDiscrete | UniformVectorX | GaussianVectorX
)
VECTOR_DISTRIBUTIONS = (UniformVectorX, GaussianVectorX)
ENVELOPE_STEP_S = 1.0  # resolution of the stored |e| series behind the envelope figure


@dc.dataclass
class CampaignConfig:
    """A campaign file: scenario overlays, and dispersions of any numeric scenario field."""

    # Laid over the preset like a `simulate --config` file, e.g. {duration_s: 500}.
    scenario: Scenario = dc.field(default_factory=Scenario)
    # Dotted scenario key -> a value or a distribution (!Gaussian {mean, stddev},
    # !Uniform {min, max}, !UniformDiscrete {values}, !Deterministic {value}); a list field
    # (e.g. table.slope_rad) takes !UniformVector {min: [..], max: [..]} or
    # !GaussianVector {mu: [..], sigma: [..]}, one entry per element.
    dispersions: dict[str, Distribution] = dc.field(default_factory=dict)


@dc.dataclass
class _Dispersions:
    """The dispersions alone, so that the manifest writes them with their distribution tags."""

    dispersions: dict[str, Distribution] = dc.field(default_factory=dict)


def load_campaign_config(path, scenario):
    """Read a campaign file over `scenario` (the preset); ScenarioError names what is wrong."""
    defaults = CampaignConfig(scenario=scenario)
    if path is None:
        return defaults
    config = load_yaml_file(CampaignConfig, path, defaults)
    validate(config.scenario)
    return config


def draw_dispersions(config, seed):
    """The values drawn for one run, {key: value}, from a generator seeded with `seed`."""
    generator = RandomGenerator(seed)
    drawn = {}
    for key in sorted(config.dispersions):
        distribution = config.dispersions[key]
        drawn[key] = (
            distribution if isinstance(distribution, float) else distribution.Sample(generator)
        )
    return drawn


@dc.dataclass(frozen=True)
class RunTask:
    """Everything a worker needs to simulate one run: plain data, so it pickles."""

    scenario_name: str
    scenario_yaml: str  # the campaign's resolved scenario before dispersion, as YAML text
    assignments: tuple  # --set style KEY=VALUE, the drawn values last
    index: int
    controller: str  # its spec (simulation/controllers.py)
    envelope_path: str


@functools.lru_cache(maxsize=8)
def _base_scenario(scenario_name, scenario_yaml):
    # A study's runs share it; parsing it is most of the cost of loading a run's scenario.
    return load_scenario(scenario_name, overlay_text=scenario_yaml)


def _load(task):
    """A task's scenario: load_scenario(name, (), assignments, overlay_text=scenario_yaml)."""
    return apply_assignments(
        _base_scenario(task.scenario_name, task.scenario_yaml), task.assignments
    )


def run_task(task):
    """Simulate one run; return its CSV row (dict). Runs in a worker process."""
    return run_tasks([task])[0]


def run_tasks(tasks, keep=None):
    """Simulate the runs; their CSV rows (dicts), in order. Runs that share a batch key
    (simulation/batch.py) fly as one batch. keep[i] False: run i flies (for its batch's sake)
    but writes no series and returns no row (None). Runs in a worker process."""
    keep = keep or [True] * len(tasks)
    rows, batches = [None] * len(tasks), {}
    for i, task in enumerate(tasks):
        row = {"run": task.index, "controller": resolve_controller(task.controller).name}
        try:
            scenario = _load(task)
        except ScenarioError as err:
            # A draw outside the valid range (e.g. a negative mass) is a result of the campaign.
            rows[i] = {**row, "status": INVALID, "message": str(err)}
            continue
        key = batch_key(scenario, task.controller) if len(tasks) > 1 else None
        batches.setdefault(key or i, []).append((i, scenario, row))
    for members in batches.values():
        controller = tasks[members[0][0]].controller
        try:
            results = simulate_batch([scenario for _, scenario, _ in members], controller)
        except PluginError as err:  # a plug-in that cannot fly this draw: the run's result
            for i, scenario, row in members:
                rows[i] = {**row, "seed": scenario.random_seed, "status": FAILED}
                rows[i]["message"] = str(err)
            continue
        for (i, scenario, row), result in zip(members, results):
            if keep[i]:
                rows[i] = _row(tasks[i], scenario, result, row)
    return [row if k else None for row, k in zip(rows, keep)]


def _row(task, scenario, result, row):
    """The CSV row of one simulated run; writes its envelope series."""
    m = run_metrics(result, scenario)
    row = {
        **row,
        "seed": scenario.random_seed,
        **run_row(m),
        **_assumption_measures(m["assumptions"]),
    }
    # None unless the whole steady window was flown; a CSV writes None as an empty cell.
    for axis, value in zip(scenario.axis_names(), m["steady_max_abs_error_m"] or []):
        row[f"steady_max_abs_error_{axis}_m"] = value
    # max_j |e_j| and e_h on a 1 s grid, for the envelope figure: small, and written per run so
    # that memory stays flat in the number of runs.
    s = result.series
    keep = np.isclose(np.mod(s["t"] + 1e-9, ENVELOPE_STEP_S), 1e-9, atol=1e-6)
    np.save(
        task.envelope_path,
        np.column_stack([s["t"][keep], np.abs(s["error"][keep]).max(axis=1), s["bound"][keep, 0]]),
    )
    return row


def map_runs(tasks, on_result, executor=Executor(), *, wanted=None):
    """map_tasks over RunTasks, those that can share a batch grouped into batches
    (batch_groups); on_result(task, row) is called for each run that is wanted(task) (default:
    all). Only the batches that hold a wanted run fly, whole."""
    wanted = wanted or (lambda task: True)
    groups = [
        RunGroup(group, tuple(map(wanted, group)), source_hash(__name__))
        for group in batch_groups(tasks, executor.batch_size)
        if any(map(wanted, group))
    ]

    def record(group, rows):
        for task, row in zip(group.tasks, rows):
            if row is not None:
                on_result(task, row)

    map_tasks(groups, record, run_group, executor=executor, weight=lambda g: len(g.tasks))


@dc.dataclass(frozen=True)
class RunGroup:
    """Runs that fly together in one worker (a batch, or one run); keep[i]: run i writes."""

    tasks: tuple
    keep: tuple
    source: str = ""  # the study's source hash (output/provenance.py), "" not to check it

    @property
    def controller(self):
        """The controller's spec (for messages)."""
        return self.tasks[0].controller

    @property
    def index(self):
        """The run indices (for messages)."""
        return ", ".join(str(task.index) for task in self.tasks)


def run_group(group):
    """run_tasks of a RunGroup: what map_runs sends to a worker. CodeChanged if the worker's
    package sources are not the study's: its rows would be another code's under this one's
    hash."""
    if group.source and source_hash(__name__) != group.source:
        raise CodeChanged(
            f"a worker runs ppc-drake sources {source_hash(__name__)}, the study "
            f"{group.source}: the package changed while the study ran; the rows finished "
            "before it are kept"
        )
    return run_tasks(group.tasks, group.keep)


def batch_groups(tasks, size):
    """The tasks in groups (tuples), each flown as one batch or one run, in task order.

    A batch holds the runs of one block of `size` consecutive run indices
    that share a batch key (simulation/batch.py). The blocks are fixed by the indices alone,
    so a run flies in the same company whatever the executor, the number of workers, or
    which runs a resumed study still has to do: its row does not depend on them.
    """
    groups = {}
    for task in tasks:
        key = None
        if size > 1:
            try:
                key = batch_key(_load(task), task.controller)
            except ScenarioError:
                pass  # an invalid draw: its row is written without a simulation
        groups.setdefault((task.index // size, key) if key else id(task), []).append(task)
    return [tuple(group) for group in groups.values()]


ASSUMPTION_COLUMNS = (
    "mass_ratio",
    "saturated_fraction",
    "rbf1_outside_fraction",
    "rbf2_outside_fraction",
    "sensing_share",
    "hold_lam_t",
)


def _assumption_measures(assumptions):
    """The assumptions' measures as CSV columns ("" where one does not apply)."""
    values = table_entries(assumptions)
    return {k: (v["measure"] if v is not None else "") for k, v in zip(ASSUMPTION_COLUMNS, values)}


def _worst_robustness(rows):
    values = [v for v in map(robustness, rows) if v is not None]  # invalid draws have none
    return min(values) if values else None


def wilson_interval(successes, trials, z=1.959964):
    """95 % Wilson score interval of a binomial proportion (no scipy needed)."""
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    centre = (p + z**2 / (2 * trials)) / (1 + z**2 / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z**2 / (4 * trials**2)) / (1 + z**2 / trials)
    return (max(0.0, centre - half), min(1.0, centre + half))


def check_dispersion_keys(scenario, dispersions, where="--config dispersions"):
    """Refuse a dispersion of a field that is not a number of the scenario (a draw that is
    out of range is a run's result, recorded as invalid); `where` names the file's section."""
    for key in sorted(dispersions):
        try:
            value = field_value(scenario, key)
        except ScenarioError as err:
            raise ScenarioError(f"{where}: {err}") from None
        distribution = dispersions[key]
        if isinstance(distribution, VECTOR_DISTRIBUTIONS):
            drawn = distribution.Sample(RandomGenerator(0))
            if not isinstance(value, list) or len(value) != len(drawn):
                raise ScenarioError(
                    f"{where}: {key!r} needs a list of {len(drawn)} numbers "
                    f"for its {type(distribution).__name__} (got {value!r})"
                )
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(f"{where}: {key!r} is not a number (got {type(value).__name__})")


class Campaign:
    """One campaign's output folder: results.csv (streamed), runs/<i>.yaml, series/, summary."""

    def __init__(self, out_dir, *, scenario_name, runs, controllers, config):
        self.out = Path(out_dir)
        self.scenario_name = scenario_name
        # Specs select the controllers (campaign.yaml keeps them, so the folder reruns); rows,
        # series files and the summary carry their names (simulation/controllers.py).
        self.controllers = list(controllers)
        self.names = [c.name for c in resolve_controllers(self.controllers)]
        self.config = config
        self.runs = runs
        self.base = config.scenario
        self.scenario_yaml = dump_scenario(config.scenario)
        self.csv_path = self.out / "results.csv"
        self.batch = BATCH_SIZE  # run_campaign sets the executor's

    def check_dispersion_keys(self):
        """Refuse a dispersion of a field that is not a number of the scenario."""
        check_dispersion_keys(self.base, self.config.dispersions)

    def tasks(self, pending_only=True):
        """Every (run, controller) not yet in results.csv (or, pending_only False, every one),
        in a fixed order."""
        done = self.done() if pending_only else set()
        for index in range(self.runs):
            seed = self.base.random_seed + index
            drawn = draw_dispersions(self.config, seed)
            assignments = (f"random_seed={seed}",) + tuple(
                assignment(k, v) for k, v in drawn.items()
            )
            for spec, name in zip(self.controllers, self.names):
                if (index, name) not in done:
                    yield RunTask(
                        self.scenario_name,
                        self.scenario_yaml,
                        assignments,
                        index,
                        spec,
                        str(self.out / "series" / f"{index}-{name}.npy"),
                    )

    def done(self):
        """The (run, controller name) pairs already in results.csv."""
        return {(int(r["run"]), r["controller"]) for r in self.read_rows()}

    def manifest(self):
        """What the rows of this folder depend on, section by section: the preset, the
        controllers, the seed rule, the code, the dispersions and the resolved scenario."""
        from pydrake.common.yaml import yaml_dump_typed

        v = versions(__name__)
        dispersions = yaml_dump_typed(_Dispersions(self.config.dispersions)).strip()
        return "\n".join(
            [
                "# Everything this folder's rows depend on: "
                "reusing the folder with any of it different",
                "# is refused (the number of runs may grow; runs already done are kept).",
                f"preset: {self.scenario_name}",
                f"controllers: [{', '.join(self.controllers)}]",
                *(
                    f"plug-in {c.name}: {{source_sha256: {c.source_sha256}}}"
                    for c in resolve_controllers(self.controllers)
                    if c.is_plugin
                ),
                f"seeds: random_seed + run index, random_seed = {self.base.random_seed}",
                # A batched run's numbers depend on its company (simulation/batch.py).
                f"batch: {self.batch} runs per block of run indices",
                f"code: {{ppc_drake: {v['ppc_drake']}, source: {v['ppc_drake_source']}, "
                f"drake: {v['drake']}, numpy: {v['numpy']}, numba: {v['numba']}, "
                f"python: {v['python']}}}",
                dispersions,
                "scenario:",
                *(f"  {line}" for line in self.scenario_yaml.splitlines()),
                "",
            ]
        )

    def prepare(self, replace_stale=False):
        """Create the folders; rewrite results.csv without a torn last line (a killed writer).

        A folder made by another campaign (any section of campaign.yaml different) is refused
        with a ScenarioError naming the sections, before anything is written; with replace_stale
        (the report, which owns its folders) its results are deleted instead. Returns the names
        of the sections that differed (empty for a new or matching folder).
        """
        manifest_path = self.out / "campaign.yaml"
        differ = []
        if manifest_path.exists():
            differ = differing_sections(manifest_path.read_text(), self.manifest())
        elif self.csv_path.exists():
            differ = ["campaign.yaml (missing)"]
        if differ and not replace_stale:
            raise ScenarioError(
                f"--out {self.out}: its runs were made with other {', '.join(differ)} "
                "(see its campaign.yaml); use another folder, or delete it"
            )
        if differ:
            for name in ("results.csv", "summary.json", "envelopes.png", "campaign.yaml"):
                (self.out / name).unlink(missing_ok=True)
            for folder in ("runs", "series"):
                for path in (self.out / folder).glob("*"):
                    path.unlink()
        (self.out / "series").mkdir(parents=True, exist_ok=True)
        (self.out / "runs").mkdir(exist_ok=True)
        if not manifest_path.exists():
            write_text(manifest_path, self.manifest())
        rows = self.read_rows()
        if self.csv_path.exists():
            self._rewrite(rows)
        return differ

    def read_rows(self):
        """The complete rows of results.csv (a row is complete when it ends with a newline)."""
        if not self.csv_path.exists():
            return []
        text = self.csv_path.read_text()
        if not text.endswith("\n"):
            text = text[: text.rfind("\n") + 1]
        return list(csv.DictReader(text.splitlines()))

    def _rewrite(self, rows):
        write_csv(self.csv_path, rows, self.fieldnames())

    def fieldnames(self):
        """results.csv's columns, in order."""
        keys = [
            "run",
            "controller",
            "seed",
            "status",
            "completed_s",
            "duration_s",
            "breached",
            "breach_t_s",
            "breach_axis",
            "steady_max_abs_error_m",
        ]
        keys += [f"steady_max_abs_error_{a}_m" for a in self.base.axis_names()]
        keys += [
            "max_bound_ratio",
            "max_bound_ratio_t_s",
            "steady_max_bound_ratio",
            "commanded_impulse_n_s",
            "delivered_impulse_n_s",
            "sim_time_s",
            "wall_time_s",
            *EVENTS,
        ]
        keys += ["assumptions_broken", *ASSUMPTION_COLUMNS]
        keys += [f"drawn:{k}" for k in sorted(self.config.dispersions)] + ["message"]
        return keys

    def append(self, task, row):
        """Append one finished run, flushed to disk before the next is taken."""
        row = {
            **row,
            **{
                f"drawn:{a.split('=')[0]}": a.split("=", 1)[1]
                for a in task.assignments
                if a.split("=")[0] in self.config.dispersions
            },
        }
        new = not self.csv_path.exists()
        with open(self.csv_path, "a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fieldnames(), extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)
            f.flush()
            os.fsync(f.fileno())
        run_file = self.out / "runs" / f"{task.index}.yaml"
        if row.get("status") != INVALID and not run_file.exists():
            write_text(run_file, dump_scenario(_load(task)))


def _sections(text):
    """campaign.yaml's top-level sections, {key: text}; comments are not part of any."""
    sections, key = {}, None
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        if not line[0].isspace():
            key = line.split(":", 1)[0]
            sections[key] = ""
        sections[key] += line + "\n"
    return sections


def differing_sections(old, new):
    """The names of the campaign.yaml sections that differ between two manifests."""
    a, b = _sections(old), _sections(new)
    return [key for key in dict.fromkeys([*b, *a]) if a.get(key) != b.get(key)]


def execute(campaign, executor=Executor(), log=None):
    """Run the campaign's pending tasks; rows are appended as they finish."""
    tasks = list(campaign.tasks())
    pending = {(t.index, t.controller) for t in tasks}
    total = campaign.runs * len(campaign.controllers)
    count = {"done": total - len(tasks), "breaches": 0, "stalls": 0}
    start = time.perf_counter()
    log = log or _progress_printer(total)

    def record(task, row):
        campaign.append(task, row)
        count["done"] += 1
        count["breaches"] += row.get("status") == BREACHED
        count["stalls"] += row.get("status") in INCOMPLETE
        log(
            count["done"],
            count["breaches"],
            count["stalls"],
            time.perf_counter() - start,
            len(tasks),
        )

    if tasks:
        # A batch's company is that of its whole block: a block a kill left half-written flies
        # again whole, and only its missing rows are written, so that they are the rows an
        # uninterrupted campaign writes.
        map_runs(
            list(campaign.tasks(pending_only=False)),
            record,
            executor,
            wanted=lambda t: (t.index, t.controller) in pending,
        )


def _progress_printer(total):
    tty = sys.stderr.isatty()
    last = [0.0]

    def report(done, breaches, stalls, elapsed, pending):
        finished_now = done - (total - pending)
        left = elapsed / finished_now * (total - done) if finished_now else float("nan")
        line = (
            f"  {done}/{total} runs, {breaches} breached, {stalls} stalled or failed so far, "
            f"{left:.0f} s left"
        )
        if tty:
            print("\r" + line, end="" if done < total else "\n", file=sys.stderr, flush=True)
        elif done == total or done / total >= last[0] + 0.1:
            last[0] = done / total
            print(line, file=sys.stderr, flush=True)

    return report


def summarize(campaign):
    """Per controller: every status counted, the breach rate and the breach-or-stall rate with
    their 95 % intervals, steady error percentiles (m) over the runs that flew the whole window."""
    # Only this campaign's runs: a folder may hold more runs from an earlier, larger command.
    rows = [r for r in campaign.read_rows() if int(r["run"]) < campaign.runs]

    summary = {
        "scenario": campaign.scenario_name,
        "runs": campaign.runs,
        "versions": versions(__name__),
        "controllers": {},
    }
    for controller in campaign.names:
        # One row per run: two commands writing the same folder at once would each have
        # flown every run (the same seeds, the same code: the same row but its wall time).
        first = {}
        for r in rows:
            if r["controller"] == controller:
                first.setdefault(int(r["run"]), r)
        mine = [first[i] for i in sorted(first)]
        counts = status_counts(r["status"] for r in mine)
        simulated = len(mine) - counts[INVALID]
        breached = counts[BREACHED]
        not_kept = sum(counts[s] for s in NOT_KEPT)
        errors = np.array(
            [
                float(r["steady_max_abs_error_m"])
                for r in mine
                if r["status"] != INVALID and r["steady_max_abs_error_m"] not in ("", None)
            ]
        )
        # Runs that flew: not invalid draws, nor plug-ins that refused theirs (no wall time).
        walls = [float(r["wall_time_s"]) for r in mine if r.get("wall_time_s") not in ("", None)]
        summary["controllers"][controller] = {
            "runs": len(mine),
            "complete": len(mine) == campaign.runs,  # distinct indices below campaign.runs
            "simulated": simulated,
            **counts,
            "breach_rate": breached / simulated if simulated else None,
            "breach_rate_95ci": list(wilson_interval(breached, simulated)),
            # Breached, stalled or failed: the corridor was not kept by finite control to the end.
            "breach_or_stall_rate": not_kept / simulated if simulated else None,
            "breach_or_stall_rate_95ci": list(wilson_interval(not_kept, simulated)),
            "steady_max_abs_error_m": None
            if not errors.size
            else {
                "p5": float(np.percentile(errors, 5)),
                "p50": float(np.percentile(errors, 50)),
                "p95": float(np.percentile(errors, 95)),
                "max": float(errors.max()),
                "runs": int(errors.size),
            },
            "mean_wall_time_s": float(np.mean(walls)) if walls else None,
            # The lowest corridor robustness of its runs (simulation/metrics.robustness), what
            # `ppc-drake falsify` searches to minimise: the Monte Carlo's worst case.
            "worst_robustness": _worst_robustness(mine),
            # The actuators' delivered impulse (sum over axes of the integral of |force|, N s)
            # over the runs that completed: what the controller spends on the same job.
            "median_delivered_impulse_n_s": _median(
                r["delivered_impulse_n_s"] for r in mine if r["status"] == OK
            ),
            # The share of the samples whose command the actuator cut (assumptions.py).
            "median_saturated_fraction": _median(
                r.get("saturated_fraction") for r in mine if r["status"] != INVALID
            ),
            # How many runs broke each of the guarantee's assumptions (assumptions.py).
            "assumptions_broken": _count_words(
                r.get("assumptions_broken", "") for r in mine if r["status"] != INVALID
            ),
            # The MPC's and the safety filter's samples, summed over the runs (docs/mpc-cbf.md).
            **_event_totals(mine),
        }
    return summary


def _event_totals(rows):
    """{"controller_events": {count: total}} over the rows that record it; {} if none does."""
    totals = {}
    for key in EVENTS:
        values = [int(r[key]) for r in rows if r.get(key) not in ("", None)]
        if values:
            totals[key] = sum(values)
    return {"controller_events": totals} if totals else {}


def _median(texts):
    values = [float(t) for t in texts if t not in ("", None)]
    return float(np.median(values)) if values else None


def _count_words(texts):
    counts = {}
    for text in texts:
        for word in text.split():
            counts[word] = counts.get(word, 0) + 1
    return dict(sorted(counts.items()))


def format_summary(summary):
    """The summary as a plain-text table: every status counted, both rates, the steady error."""
    lines = [
        f"{summary['scenario']}: {summary['runs']} runs per controller",
        f"{'controller':11} {'ok':>4} {'breached':>8} {'stalled':>7} {'failed':>6} {'invalid':>7} "
        f"{'breach rate (95% CI)':>22} {'breach or stall (95% CI)':>24} "
        f"{'steady max|e| p5 / p50 / p95 (m)':>34} {'of':>4}",
    ]

    def rate(value, interval):
        return f"{value:.3f} [{interval[0]:.3f}, {interval[1]:.3f}]" if value is not None else "n/a"

    for name, c in summary["controllers"].items():
        e = c["steady_max_abs_error_m"]
        err = f"{e['p5']:.4f} / {e['p50']:.4f} / {e['p95']:.4f}" if e else "n/a"
        lines.append(
            f"{name:11} {c['ok']:>4} {c['breached']:>8} {c['stalled']:>7} {c['failed']:>6} "
            f"{c['invalid']:>7} {rate(c['breach_rate'], c['breach_rate_95ci']):>22} "
            f"{rate(c['breach_or_stall_rate'], c['breach_or_stall_rate_95ci']):>24} "
            f"{err:>34} {e['runs'] if e else 0:>4}"
        )
    for name, c in summary["controllers"].items():
        if c.get("assumptions_broken"):
            lines.append(
                f"{name}: assumptions broken (runs): "
                + ", ".join(f"{k} {v}" for k, v in c["assumptions_broken"].items())
            )
    missing = {
        n: summary["runs"] - c["runs"]
        for n, c in summary["controllers"].items()
        if not c["complete"]
    }
    if missing:
        lines.append(
            "INCOMPLETE: runs missing: "
            + ", ".join(f"{n} {k}" for n, k in missing.items())
            + " (run the same command again to finish)"
        )
    return "\n".join(lines)


def write_summary(campaign, summary):
    """summary.json and envelopes.png (envelopes over time, steady-error histograms)."""
    write_json(campaign.out / "summary.json", summary)
    # The per-run series behind the envelopes are bulk, regenerated by the runs, and not
    # committed: a folder whose rows are all done but whose series are not here keeps its figure
    # rather than draw one from part of the runs.
    rows = [  # the runs that flew, and so wrote a series
        r
        for r in campaign.read_rows()
        if r.get("wall_time_s") not in ("", None) and int(r["run"]) < campaign.runs
    ]
    missing = [
        r
        for r in rows
        if not (campaign.out / "series" / f"{r['run']}-{r['controller']}.npy").exists()
    ]
    if missing and (campaign.out / "envelopes.png").exists():
        print(
            f"  {campaign.out.name}: envelopes.png kept: the series of {len(missing)} runs are not "
            "in this folder (rerun the campaign in a new folder to redraw it)",
            file=sys.stderr,
        )
        return
    plot_campaign(campaign, summary)


def run_campaign(campaign, executor=Executor(), *, replace_stale=False, announce=None, log=None):
    """The campaign from start to end: check its dispersion keys, prepare its folder (refusing,
    or with replace_stale replacing, one made by another campaign), call announce(sections that
    differed), run what is pending, and write the summary. Returns (summary, those sections).

    log, if given, is called after each run as log(done, breached, stalled_or_failed,
    elapsed_s, pending_at_start); None prints a progress line to stderr.
    """
    campaign.check_dispersion_keys()
    campaign.batch = executor.batch_size
    replaced = campaign.prepare(replace_stale=replace_stale)
    if announce:
        announce(replaced)
    execute(campaign, executor, log)
    summary = summarize(campaign)
    write_summary(campaign, summary)
    return summary, replaced
