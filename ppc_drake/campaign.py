"""Monte Carlo campaigns: many runs of a scenario with drawn dispersions, streamed to a CSV file.

A run is (index, controller). Its noise seed is the scenario's random_seed + index, and its
dispersions are drawn from a RandomGenerator seeded with the same number, so any run can be
rerun alone (`ppc-drake simulate --config <out>/runs/<index>.yaml`) with the same result,
whatever the executor or the number of workers.
"""

import csv
import dataclasses as dc
import json
import math
import os
import sys
import time
import typing
from pathlib import Path

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.common.schema import Deterministic, Gaussian, Uniform, UniformDiscrete

from ppc_drake.scenario import (Scenario, ScenarioError, dump_scenario, load_scenario,
                                load_yaml_file, validate)

Distribution = typing.Union[float, Deterministic, Gaussian, Uniform, UniformDiscrete]
ENVELOPE_STEP_S = 1.0  # resolution of the stored |e| series behind the envelope figure
RUNS_PER_WORKER = 25  # runs a worker process makes before it is replaced (memory, see execute)


@dc.dataclass
class CampaignConfig:
    """A campaign file: scenario overlays, and dispersions of any numeric scenario field."""

    # Laid over the preset like a `simulate --config` file, e.g. {duration_s: 500}.
    scenario: Scenario = dc.field(default_factory=Scenario)
    # Dotted scenario key -> a value or a distribution (!Gaussian {mean, stddev},
    # !Uniform {min, max}, !UniformDiscrete {values}, !Deterministic {value}).
    dispersions: typing.Dict[str, Distribution] = dc.field(default_factory=dict)


def load_campaign_config(path, scenario):
    """Read a campaign file over `scenario` (the preset); ScenarioError names what is wrong."""
    defaults = CampaignConfig(scenario=scenario)
    if path is None:
        return defaults
    config = load_yaml_file(CampaignConfig, path, defaults)
    validate(config.scenario)
    return config


def _yaml_scalar(value):
    return repr(float(value)) if isinstance(value, float) else str(value)


def draw_dispersions(config, seed):
    """The values drawn for one run, {key: value}, from a generator seeded with `seed`."""
    generator = RandomGenerator(seed)
    drawn = {}
    for key in sorted(config.dispersions):
        distribution = config.dispersions[key]
        drawn[key] = distribution if isinstance(distribution, float) else distribution.Sample(generator)
    return drawn


@dc.dataclass(frozen=True)
class RunTask:
    """Everything a worker needs to simulate one run: plain data, so it pickles."""

    scenario_name: str
    scenario_yaml: str  # the campaign's resolved scenario before dispersion, as YAML text
    assignments: tuple  # --set style KEY=VALUE, the drawn values last
    index: int
    controller: str
    envelope_path: str


def run_task(task):
    """Simulate one run; return its CSV row (dict). Runs in a worker process."""
    from ppc_drake.metrics import run_metrics
    from ppc_drake.simulation import simulate

    row = {"run": task.index, "controller": task.controller}
    try:
        scenario = load_scenario(task.scenario_name, (), task.assignments, task.scenario_yaml)
    except ScenarioError as err:
        # A draw outside the valid range (e.g. a negative mass) is a result of the campaign.
        return {**row, "status": "invalid", "message": str(err)}
    result = simulate(scenario, task.controller)
    m = run_metrics(result, scenario)
    steady = m["steady_max_abs_error_m"]
    row.update({
        "seed": scenario.random_seed,
        "status": "breached" if m["breached"] else ("stopped" if m["stopped_early"] else "ok"),
        "breached": int(m["breached"]),
        "breach_t_s": m["breach"]["t_s"] if m["breach"] else "",
        "breach_axis": m["breach"]["axis"] if m["breach"] else "",
        "steady_max_abs_error_m": max(steady) if steady else "",
        "max_bound_ratio": m["max_bound_ratio"],
        "steady_max_bound_ratio": m["steady_max_bound_ratio"] if steady else "",
        "total_impulse_n_s": m["total_impulse_n_s"],
        "sim_time_s": m["sim_time_s"],
        "wall_time_s": m["wall_time_s"],
        "message": "" if m["breached"] or not m["stopped_early"] else m["status"],
    })
    for axis, value in zip(scenario.axis_names(), steady or []):
        row[f"steady_max_abs_error_{axis}_m"] = value
    # max_j |e_j| and e_h on a 1 s grid, for the envelope figure: small, and written per run so
    # that memory stays flat in the number of runs.
    s = result.series
    keep = np.isclose(np.mod(s["t"] + 1e-9, ENVELOPE_STEP_S), 1e-9, atol=1e-6)
    np.save(task.envelope_path, np.column_stack([
        s["t"][keep], np.abs(s["error"][keep]).max(axis=1), s["bound"][keep, 0]]))
    return row


def wilson_interval(successes, trials, z=1.959964):
    """95 % Wilson score interval of a binomial proportion (no scipy needed)."""
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    centre = (p + z**2 / (2 * trials)) / (1 + z**2 / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z**2 / (4 * trials**2)) / (1 + z**2 / trials)
    return (max(0.0, centre - half), min(1.0, centre + half))


class Campaign:
    """One campaign's output folder: results.csv (streamed), runs/<i>.yaml, series/, summary."""

    def __init__(self, out_dir, scenario_name, runs, controllers, config):
        self.out = Path(out_dir)
        self.scenario_name = scenario_name
        self.controllers = list(controllers)
        self.config = config
        self.runs = runs
        self.base = config.scenario
        self.scenario_yaml = dump_scenario(config.scenario)
        self.csv_path = self.out / "results.csv"

    def check_dispersion_keys(self):
        """Refuse a dispersion of a field that is not a number of the scenario (a draw that is
        out of range is a run's result, recorded as invalid)."""
        for key in sorted(self.config.dispersions):
            value = self.base
            for part in key.split("."):
                if not dc.is_dataclass(value) or not hasattr(value, part):
                    raise ScenarioError(f"--config dispersions: {key!r} is not a scenario field")
                value = getattr(value, part)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ScenarioError(f"--config dispersions: {key!r} is not a number "
                                    f"(got {type(value).__name__})")

    def tasks(self):
        """Every (run, controller) not yet in results.csv, in a fixed order."""
        done = {(int(r["run"]), r["controller"]) for r in self.read_rows()}
        for index in range(self.runs):
            seed = self.base.random_seed + index
            drawn = draw_dispersions(self.config, seed)
            assignments = (f"random_seed={seed}",) + tuple(
                f"{k}={_yaml_scalar(v)}" for k, v in drawn.items())
            for controller in self.controllers:
                if (index, controller) not in done:
                    yield RunTask(self.scenario_name, self.scenario_yaml, assignments, index,
                                  controller, str(self.out / "series" / f"{index}-{controller}.npy"))

    def manifest(self):
        """What the rows of this folder depend on: the resolved scenario and the dispersions."""
        from pydrake.common.yaml import yaml_dump_typed

        dispersions = yaml_dump_typed(CampaignConfig(dispersions=self.config.dispersions))
        return f"preset: {self.scenario_name}\n{dispersions.split('scenario:')[0]}scenario:\n" + "".join(
            f"  {line}\n" for line in self.scenario_yaml.splitlines())

    def prepare(self):
        """Create the folders; refuse a folder made for another scenario or dispersions; rewrite
        results.csv without a torn last line (a killed writer)."""
        manifest_path = self.out / "campaign.yaml"
        if manifest_path.exists() and manifest_path.read_text() != self.manifest():
            raise ScenarioError(f"--out {self.out}: its runs come from another scenario or other "
                                "dispersions (see its campaign.yaml); use another folder")
        if not manifest_path.exists() and self.csv_path.exists():
            raise ScenarioError(f"--out {self.out}: results.csv without campaign.yaml; use another folder")
        (self.out / "series").mkdir(parents=True, exist_ok=True)
        (self.out / "runs").mkdir(exist_ok=True)
        if not manifest_path.exists():
            manifest_path.write_text(self.manifest())
        rows = self.read_rows()
        if self.csv_path.exists():
            self._rewrite(rows)

    def read_rows(self):
        """The complete rows of results.csv (a row is complete when it ends with a newline)."""
        if not self.csv_path.exists():
            return []
        text = self.csv_path.read_text()
        if not text.endswith("\n"):
            text = text[:text.rfind("\n") + 1]
        return list(csv.DictReader(text.splitlines()))

    def _rewrite(self, rows):
        tmp = self.csv_path.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fieldnames())
            writer.writeheader()
            writer.writerows(rows)
        os.replace(tmp, self.csv_path)

    def fieldnames(self):
        keys = ["run", "controller", "seed", "status", "breached", "breach_t_s", "breach_axis",
                "steady_max_abs_error_m"]
        keys += [f"steady_max_abs_error_{a}_m" for a in self.base.axis_names()]
        keys += ["max_bound_ratio", "steady_max_bound_ratio", "total_impulse_n_s", "sim_time_s",
                 "wall_time_s"]
        keys += [f"drawn:{k}" for k in sorted(self.config.dispersions)] + ["message"]
        return keys

    def append(self, task, row):
        """Append one finished run, flushed to disk before the next is taken."""
        row = {**row, **{f"drawn:{a.split('=')[0]}": a.split("=", 1)[1] for a in task.assignments
                         if a.split("=")[0] in self.config.dispersions}}
        new = not self.csv_path.exists()
        with open(self.csv_path, "a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fieldnames(), extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)
            f.flush()
            os.fsync(f.fileno())
        run_file = self.out / "runs" / f"{task.index}.yaml"
        if row.get("status") != "invalid" and not run_file.exists():
            scenario = load_scenario(task.scenario_name, (), task.assignments, task.scenario_yaml)
            tmp = run_file.with_suffix(".yaml.tmp")
            tmp.write_text(dump_scenario(scenario))
            os.replace(tmp, run_file)


def map_tasks(tasks, on_result, executor="process", workers=None, scheduler=None, function=None):
    """Run tasks in parallel with `function` (default run_task, for RunTasks; any picklable
    module-level function of one task), calling on_result(task, row) in the parent as each
    finishes.

    Results are a function of the task alone, so they do not depend on the executor, the number
    of workers or the order of completion.
    """
    function = function or run_task
    if executor == "process":
        from concurrent.futures import ProcessPoolExecutor, as_completed
        import multiprocessing

        # Fresh spawned workers every RUNS_PER_WORKER runs each: pydrake 1.51 never frees a
        # Diagram holding a Python system (drake #22515), so a long-lived worker would grow
        # with every run. (max_tasks_per_child would do this, but it deadlocks in Python 3.11.)
        workers = workers or os.cpu_count()
        batch = workers * RUNS_PER_WORKER
        for first in range(0, len(tasks), batch):
            with ProcessPoolExecutor(max_workers=workers,
                                     mp_context=multiprocessing.get_context("spawn")) as pool:
                futures = {pool.submit(function, t): t for t in tasks[first:first + batch]}
                for future in as_completed(futures):
                    on_result(futures[future], future.result())
    elif executor == "dask":
        try:
            from dask.distributed import Client, LocalCluster, as_completed
        except ImportError:
            raise ScenarioError("--executor dask: dask.distributed is not installed "
                                "(pip install 'ppc-drake[cluster]')") from None
        cluster = None if scheduler else LocalCluster(n_workers=workers or os.cpu_count(),
                                                      threads_per_worker=1, processes=True)
        with Client(scheduler or cluster) as client:
            futures = {client.submit(function, t, pure=False): t for t in tasks}
            for future in as_completed(list(futures)):
                on_result(futures[future], future.result())
        if cluster is not None:
            cluster.close()
    else:
        raise ScenarioError(f"--executor: unknown {executor!r}; known: process, dask")


def execute(campaign, executor="process", workers=None, scheduler=None, log=None):
    """Run the campaign's pending tasks; rows are appended as they finish."""
    tasks = list(campaign.tasks())
    total = campaign.runs * len(campaign.controllers)
    count = {"done": total - len(tasks), "breaches": 0}
    start = time.perf_counter()
    log = log or _progress_printer(total)

    def record(task, row):
        campaign.append(task, row)
        count["done"] += 1
        count["breaches"] += row.get("status") == "breached"
        log(count["done"], count["breaches"], time.perf_counter() - start, len(tasks))

    if tasks:
        map_tasks(tasks, record, executor, workers, scheduler)


def _progress_printer(total):
    tty = sys.stderr.isatty()
    last = [0.0]

    def report(done, breaches, elapsed, pending):
        finished_now = done - (total - pending)
        left = elapsed / finished_now * (total - done) if finished_now else float("nan")
        line = f"  {done}/{total} runs, {breaches} breaches so far, {left:.0f} s left"
        if tty:
            print("\r" + line, end="" if done < total else "\n", file=sys.stderr, flush=True)
        elif done == total or done / total >= last[0] + 0.1:
            last[0] = done / total
            print(line, file=sys.stderr, flush=True)
    return report


def summarize(campaign):
    """Per controller: breach rate with its 95 % interval, steady error percentiles (m)."""
    from ppc_drake.metrics import versions

    # Only this campaign's runs: a folder may hold more runs from an earlier, larger command.
    rows = [r for r in campaign.read_rows() if int(r["run"]) < campaign.runs]

    summary = {"scenario": campaign.scenario_name, "runs": campaign.runs, "versions": versions(),
               "controllers": {}}
    for controller in campaign.controllers:
        mine = [r for r in rows if r["controller"] == controller]
        valid = [r for r in mine if r["status"] != "invalid"]
        breached = sum(r["status"] == "breached" for r in valid)
        stopped = sum(r["status"] == "stopped" for r in valid)
        errors = np.array([float(r["steady_max_abs_error_m"]) for r in valid
                           if r["steady_max_abs_error_m"] not in ("", None)])
        low, high = wilson_interval(breached, len(valid))
        summary["controllers"][controller] = {
            "runs": len(mine), "invalid": len(mine) - len(valid), "breached": breached,
            "stopped_other": stopped, "breach_rate": breached / len(valid) if valid else None,
            "breach_rate_95ci": [low, high],
            "steady_max_abs_error_m": None if not errors.size else {
                "p5": float(np.percentile(errors, 5)), "p50": float(np.percentile(errors, 50)),
                "p95": float(np.percentile(errors, 95)), "max": float(errors.max()),
                "runs": int(errors.size)},
            "mean_wall_time_s": float(np.mean([float(r["wall_time_s"]) for r in valid])) if valid else None,
        }
    return summary


def format_summary(summary):
    """The summary as a plain-text table."""
    lines = [f"{summary['scenario']}: {summary['runs']} runs",
             f"{'controller':11} {'breaches':>9} {'rate (95% CI)':>22} {'steady max|e| p5 / p50 / p95 (m)':>36}"]
    for name, c in summary["controllers"].items():
        low, high = c["breach_rate_95ci"]
        rate = f"{c['breach_rate']:.3f} [{low:.3f}, {high:.3f}]" if c["breach_rate"] is not None else "n/a"
        e = c["steady_max_abs_error_m"]
        err = f"{e['p5']:.4f} / {e['p50']:.4f} / {e['p95']:.4f}" if e else "n/a"
        lines.append(f"{name:11} {c['breached']:>4}/{c['runs'] - c['invalid']:<4} {rate:>22} {err:>36}")
    return "\n".join(lines)


def write_summary(campaign, summary):
    """summary.json and envelopes.png (envelopes over time, steady-error histograms)."""
    from ppc_drake.plots import plot_campaign

    tmp = campaign.out / "summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2) + "\n")
    os.replace(tmp, campaign.out / "summary.json")
    plot_campaign(campaign, summary)
