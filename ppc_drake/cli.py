"""The `ppc-drake` command line: simulate, animate, diagram, campaign, tune, report and bench."""

import argparse
import math
import os
import shutil
import sys
import tempfile
from pathlib import Path

from ppc_drake import (
    CONTROLLERS,
    Campaign,
    Executor,
    PluginError,
    ScenarioError,
    animation_html,
    apply_assignments,
    build_closed_loop,
    format_summary,
    load_campaign_config,
    load_scenario,
    preset_names,
    run_campaign,
    run_search,
    run_study,
    simulate,
    truss_scenarios,
)
from ppc_drake.output.files import write_text
from ppc_drake.output.graphviz import write_graphviz
from ppc_drake.scenario import package_file
from ppc_drake.simulation.assumptions import describe
from ppc_drake.simulation.closed_loop import DIAGRAM_CONTROLLERS
from ppc_drake.simulation.controllers import RESERVED, resolve_controllers
from ppc_drake.simulation.metrics import EVENTS, breach_line
from ppc_drake.simulation.run_status import BREACHED, INCOMPLETE, OK, RUN_STATUSES, status_counts
from ppc_drake.studies.alternatives import event_words
from ppc_drake.studies.bench import format_report, run_bench, write_report
from ppc_drake.studies.executors import EXECUTORS, CodeChanged, WorkerDied
from ppc_drake.studies.falsify import (
    METHODS,
    Falsification,
    load_search_config,
    run_falsification,
)
from ppc_drake.studies.readme import block_files, missing_searches, render
from ppc_drake.studies.report import build_report, check, stale_result_files
from ppc_drake.studies.run_folder import fly, write_run_folder
from ppc_drake.studies.towing import TOWING_CONTROLLERS, format_study, summarize_study, write_study
from ppc_drake.studies.tune import TUNABLE_CONTROLLERS, load_tune_config

EXIT_BAD_INPUT = 2
EXIT_INCOMPLETE = 3  # simulate: a run stalled or failed (its results are written and marked)
EXIT_INTERRUPTED = 130  # the shell's convention for SIGINT


class BadInput(Exception):
    """Input the user must fix; reported as one line with exit code 2."""


def _scenario_from_args(args):
    assignments = list(args.set or [])
    for option, field in (("seed", "random_seed"), ("duration", "duration_s")):
        value = getattr(args, option, None)
        if value is None:
            continue
        if any(a.partition("=")[0].strip() == field for a in assignments):
            raise BadInput(f"--{option} and --set {field}=...: give one")
        assignments.append(f"{field}={value}")
    try:
        return load_scenario(args.scenario, args.config or (), assignments)
    except ScenarioError as err:
        raise BadInput(str(err)) from None


def _check_writable(out_dir):
    """Refuse an output folder that cannot be created or written, before any work is done."""
    path = Path(out_dir).absolute()
    probe = path
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise BadInput(f"--out {out_dir}: {probe} is not a folder")
    # os.access says yes to root whatever the file system (a read-only mount, /proc): try it,
    # with a file that has no name and is gone when closed.
    try:
        with tempfile.TemporaryFile(dir=probe):
            pass
    except OSError as err:
        raise BadInput(f"--out {out_dir}: {probe} is not writable ({err.strerror})") from None


def _executor(args):
    """The --executor, --workers, --scheduler and --batch options as one Executor; a Dask
    scheduler is reached here, before anything is written."""
    for option in ("workers", "batch"):
        value = getattr(args, option, None)
        if value is not None and value < 1:
            raise BadInput(f"--{option}: must be >= 1, got {value}")
    scheduler = getattr(args, "scheduler", None)
    if scheduler is not None:
        if getattr(args, "executor", "process") != "dask":
            raise BadInput(f"--scheduler {scheduler}: only with --executor dask")
        _check_scheduler(scheduler)
    return Executor(
        getattr(args, "executor", "process"),
        args.workers,
        getattr(args, "scheduler", None),
        getattr(args, "batch", None),
    )


def _check_scheduler(address):
    """BadInput unless a Dask scheduler answers at `address`."""
    try:
        import dask
        from dask.distributed import Client
    except ImportError:
        raise BadInput(
            "--executor dask: dask.distributed is not installed (pip install 'ppc-drake[cluster]')"
        ) from None
    try:  # within the connect timeout the run's own Client would wait (distributed's config)
        with Client(address, timeout=dask.config.get("distributed.comm.timeouts.connect")):
            pass
    except (OSError, ValueError, TypeError) as err:
        raise BadInput(f"--scheduler {address}: no Dask scheduler there ({err})") from None


def _progress(controller):
    """A progress line on a terminal; nothing (and no control characters) in a log file."""
    if not sys.stderr.isatty():
        return None

    def report(t, duration):
        print(
            f"\r  {controller}: t = {t:8.1f} / {duration:g} s", end="", file=sys.stderr, flush=True
        )

    return report


def _table(runs, axis_names):
    """The simulate table: one row per controller, every column named with what it holds."""
    columns = [
        ("controller", "", 10),
        ("status", "", 8),
        ("flown", "of (s)", 13),
        (f"steady max|e| {'/'.join(axis_names)}", "(m)", 22),
        ("max|e|/e_h", "whole run", 10),
        ("max|e|/e_h", "steady", 10),
        ("commanded", "impulse (N s)", 13),
        ("delivered", "impulse (N s)", 13),
        ("wall", "(s)", 7),
        ("assumptions", "broken", 12),
    ]
    lines = [
        " ".join(
            f"{head:>{width}}" if i else f"{head:<{width}}"
            for i, (head, _, width) in enumerate(columns)
        ),
        " ".join(f"{unit:>{width}}" for _, unit, width in columns),
    ]
    for name, m in runs.items():
        if m["steady_max_abs_error_m"] is not None:
            steady = " ".join(f"{v:.4f}" for v in m["steady_max_abs_error_m"])
        else:  # never a number over part of the window
            steady = "not flown" if m["completed_s"] <= m["steady_from_s"] else "partial: none"
        ratio = m["steady_max_bound_ratio"]
        cells = [
            name,
            m["status"],
            f"{m['completed_s']:g}/{m['duration_s']:g}",
            steady,
            f"{m['max_bound_ratio']:.3f}",
            f"{ratio:.3f}" if ratio is not None else "-",
            f"{m['commanded_impulse_n_s']:.1f}",
            f"{m['delivered_impulse_n_s']:.1f}",
            f"{m['wall_time_s']:.2f}",
            " ".join(m["assumptions_broken"]) or "none",
        ]
        lines.append(
            " ".join(
                f"{c:>{w}}" if i else f"{c:<{w}}"
                for i, (c, (_, _, w)) in enumerate(zip(cells, columns))
            )
        )
    return "\n".join(lines)


CONTROLLER_HELP = (
    f"{', '.join(CONTROLLERS)}, or your own: package.module:factory or path/to/file.py:factory "
    "(docs/plugins.md)"
)


class _Once(argparse.Action):
    """An option given at most once: argparse keeps the last of repeats, so `--controller mpc
    --controller pid` flew pid alone, without a word."""

    def __call__(self, parser, namespace, values, option_string=None):
        given = namespace.__dict__.setdefault("_given_once", set())
        if self.dest in given:
            takes = "all its values after one" if self.nargs else "one value"
            parser.error(f"{option_string}: given more than once; it takes {takes}")
        given.add(self.dest)
        setattr(namespace, self.dest, values)


class _Parser(argparse.ArgumentParser):
    """Every option that takes one value takes it once (_Once); the repeatable ones say so with
    action="append". The subcommands' parsers are of this class too."""

    def add_argument(self, *names, **kwargs):
        if names and names[0].startswith("-") and kwargs.get("action", "store") == "store":
            kwargs["action"] = _Once
        return super().add_argument(*names, **kwargs)


def _controllers(choice, default):
    """The controllers --controller names (one, both (ppc, pid), all, or None for `default`),
    resolved: [Controller]. BadInput if a plug-in cannot be used."""
    specs = {None: default, "both": ["ppc", "pid"], "all": list(CONTROLLERS)}.get(choice, [choice])
    return _resolved(specs, "--controller")


def _one_controller(choice):
    """The one controller --controller names, resolved; BadInput for both or all (a command
    that flies one)."""
    if choice in RESERVED:
        raise BadInput(f"--controller: this command flies one controller, got {choice}")
    return _controllers(choice, None)[0]


def _resolved(specs, option):
    try:
        return resolve_controllers(specs)
    except PluginError as err:
        raise BadInput(f"{option}: {err}") from None


def cmd_simulate(args):
    """Simulate the scenario with the chosen controllers and write results into --out."""
    scenario = _scenario_from_args(args)
    out = Path(args.out or f"results/{scenario.name}")
    _check_writable(out)
    if scenario.truss is not None and scenario.site is not None:
        return _simulate_towing(args, scenario, out)
    controllers = _controllers(args.controller, ["ppc", "pid"])

    def flown(name, result, progress):
        print(
            ""
            if progress
            else f"  {name}: simulated {result.sim_time_s:g} s in {result.wall_time_s:.2f} s",
            file=sys.stderr,
        )

    results, runs = fly(scenario, controllers, progress_for=_progress, flown=flown)
    write_run_folder(out, scenario, results, runs)
    print(
        f"{scenario.name}: {scenario.duration_s:g} s, seed {scenario.random_seed}, steady window "
        f"t >= {scenario.steady_from():g} s"
    )
    print(_table(runs, scenario.axis_names()))

    for name, m in runs.items():
        print(_status_line(name, m))
        for assumption in m["assumptions_broken"]:
            print(
                f"{name}: assumption broken: {assumption}: {describe(assumption, m['assumptions'])}"
            )
        if "propellant_kg" in m:
            print(
                f"{name}: thrusters delivered {m['delivered_impulse_n_s']:.2f} N s of the "
                f"{m['commanded_impulse_n_s']:.2f} N s commanded, propellant "
                f"{m['propellant_kg'] * 1000:.1f} g"
            )
        events = {k: m[k] for k in EVENTS if m.get(k) is not None}
        if events:
            print(f"{name}: {event_words(name, {'controller_events': events})} samples")
    print(f"results in {out}/")
    if any(m["status"] in INCOMPLETE for m in runs.values()):
        print(
            f"ppc-drake: "
            f"{', '.join(n for n, m in runs.items() if m['status'] in INCOMPLETE)} did not "
            f"complete (exit code {EXIT_INCOMPLETE})",
            file=sys.stderr,
        )
        return EXIT_INCOMPLETE
    return 0


def _status_line(name, m):
    """What happened to one run, in words: completed, breached (where), stalled or failed (why)."""

    flown = f"flew {m['completed_s']:g} of {m['duration_s']:g} s"
    if m["status"] == OK:
        return f"{name}: ok: {flown}, inside the corridor throughout"
    if m["status"] == BREACHED:
        stopped = "" if m["completed_s"] >= m["duration_s"] else " (the run stops at a PPC breach)"
        return f"{name}: BREACHED: {breach_line(m['breach'])}; {flown}{stopped}"
    window = (
        "its steady statistics are absent (the window t >= "
        f"{m['steady_from_s']:g} s was not flown to its end)"
    )
    return f"{name}: {m['status'].upper()}: {m['message']}; {flown}; {window}"


def _simulate_towing(args, scenario, out):
    """simulate for a scenario with a truss spread: every truss with every controller."""

    controllers = _controllers(args.controller, list(TOWING_CONTROLLERS))
    for controller in controllers:
        _check_buildable(scenario, controller)
    count = scenario.truss_spread.count if scenario.truss_spread is not None else 1
    print(
        f"{scenario.name}: {count} trusses x {len(controllers)} controllers "
        f"({', '.join(c.name for c in controllers)})",
        file=sys.stderr,
    )
    out.mkdir(parents=True, exist_ok=True)
    series = out / "series"
    series.mkdir(exist_ok=True)
    rows = run_study(
        scenario,
        [c.spec for c in controllers],
        series,
        log=lambda line: print(line, file=sys.stderr),
    )
    summary = summarize_study(rows)
    write_study(out, scenario=scenario, rows=rows, summary=summary)
    print(format_study(rows))
    for controller, s in summary.items():
        worst = (
            f"worst clearance {s['min_clearance_m']:.3f} m over the "
            f"{s['flew_whole_transfer']} runs "
            f"that flew to the end ({scenario.duration_s:g} s)"
            if s["min_clearance_m"] is not None
            else "no run flew to the end"
        )
        counts = ", ".join(f"{s[status]} {status}" for status in RUN_STATUSES)
        print(f"{controller}: {s['trusses']} trusses: {counts}; {worst}")
        if "controller_events" in s:
            print(f"{controller}: {event_words(controller, s)} samples")
    print(f"results in {out}/")
    return 0  # a study: its stalls are counted results, as in a campaign


def _check_buildable(scenario, controller):
    """PluginError (exit 2, main) if a plug-in cannot be built for the scenario: before workers
    are started and before any file is written, rather than as a failed row per run."""
    if controller.is_plugin:
        build_closed_loop(scenario, controller.spec)


PLAYBACK_SPEED = 30.0  # the animation plays 30 simulated seconds per second


def cmd_animate(args):
    """Simulate one truss of a towing scenario and write its Meshcat recording as one HTML file."""
    scenario = _scenario_from_args(args)
    if scenario.truss is None or scenario.site is None or scenario.path is None:
        raise BadInput(
            f"{scenario.name}: animate needs a scenario with a truss, a site and a path (towing)"
        )

    trusses = truss_scenarios(scenario)
    if not 0 <= args.truss < len(trusses):
        raise BadInput(f"--truss: must be in 0..{len(trusses) - 1}, got {args.truss}")
    if not (math.isfinite(args.deflection_scale) and args.deflection_scale > 0):
        raise BadInput(f"--deflection-scale: must be finite and > 0, got {args.deflection_scale}")
    out = Path(args.out)
    if out.is_dir():
        raise BadInput(f"--out {out}: is a folder; give the HTML file's name")
    _check_writable(out.parent)

    scenario = trusses[args.truss]
    controller = _one_controller(args.controller)
    name = controller.name
    result = simulate(scenario, controller.spec, progress=_progress(name))
    print(
        f"  {name}: simulated {result.sim_time_s:g} s in {result.wall_time_s:.2f} s",
        file=sys.stderr,
    )
    if result.status != OK:
        print(
            f"{name}: {result.status.upper()}: {result.status_message}; the recording "
            f"shows the {result.sim_time_s:g} s flown of {scenario.duration_s:g} s"
        )
    html = animation_html(
        scenario, result, deflection_scale=args.deflection_scale, playback_speed=PLAYBACK_SPEED
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text(out, html)
    print(
        f"written {out} ({len(html) / 1e6:.1f} MB; truss {args.truss}, {name}, "
        f"bending drawn x{args.deflection_scale:g}, {result.sim_time_s:g} s played "
        f"{PLAYBACK_SPEED:g}x real time)"
    )
    return 0


def cmd_diagram(args):
    """Write the Graphviz renderings of the scenario's closed loops."""
    scenario = _scenario_from_args(args)
    _check_writable(args.out)

    diagrams = {
        f"{scenario.name}-{controller}": build_closed_loop(scenario, controller).diagram
        for controller in DIAGRAM_CONTROLLERS
    }
    for path in write_graphviz(diagrams, args.out):
        print(path)
    if shutil.which("dot") is None:
        print(
            "diagram: the Graphviz `dot` program is not installed: wrote .dot only, no .svg "
            "(apt-get install graphviz)",
            file=sys.stderr,
        )
    return 0


def cmd_bench(args):
    """Measure the speed and memory of the closed loops against the floor and the peer."""
    out = Path(args.out)
    if out.is_dir() or args.out.endswith(("/", os.sep)):
        out = out / "bench.json"  # a folder: the report goes into it
    _check_writable(out.parent)
    controllers = _resolved(args.controller or [], "--controller")
    for name in preset_names() if controllers else ():  # exit 2 before minutes of timing
        scenario = load_scenario(name)
        for controller in controllers:
            _check_buildable(scenario, controller)
    plugins = [c.spec for c in controllers]
    print(
        "ppc-drake bench" + (" --quick" if args.quick else "") + ": measuring...", file=sys.stderr
    )
    report = run_bench(
        quick=args.quick, log=lambda line: print(line, file=sys.stderr), plugins=plugins
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    write_report(report, out)
    print(format_report(report))
    print(f"written {out}")
    return 0


def cmd_campaign(args):
    """Run many dispersed runs of a scenario, streamed to results.csv; resume where it stopped."""

    if args.runs < 1 or args.runs > 100000:
        raise BadInput(f"--runs: must be in 1..100000, got {args.runs}")
    controllers = _resolved(args.controllers, "--controllers")
    out = Path(args.out or f"results/campaign-{args.scenario}")
    _check_writable(out)

    def announce(
        _replaced,
    ):  # always empty here: without replace_stale a differing folder is refused
        dispersed = (
            f"dispersions of {', '.join(sorted(config.dispersions))}"
            if config.dispersions
            else "NO dispersions (no --config file, or none in it): runs differ only by "
            "their noise seed"
        )
        print(
            f"campaign {args.scenario}: {args.runs} runs x {len(args.controllers)} controllers, "
            f"{dispersed}; {args.executor} executor, results in {out}/",
            file=sys.stderr,
        )

    try:
        # --set applies last, over the file's scenario block, as in simulate.
        config = load_campaign_config(args.config, load_scenario(args.scenario))
        config.scenario = apply_assignments(config.scenario, args.set or ())
        for controller in controllers:
            _check_buildable(config.scenario, controller)
        campaign = Campaign(
            out,
            scenario_name=args.scenario,
            runs=args.runs,
            controllers=args.controllers,
            config=config,
        )
        # The last check (it may wait for a Dask scheduler), before anything is written.
        summary, _ = run_campaign(campaign, _executor(args), announce=announce)
    except ScenarioError as err:
        raise BadInput(str(err)) from None
    print(format_summary(summary))
    return 0


def cmd_report(args):
    """Run the claims' scenarios and campaign; write one markdown page with the verdicts.
    --check: say whether the committed report (and the README's generated numbers) is what this
    code makes; --readme: only rewrite the README's generated blocks from the report's files."""
    # The README whose generated blocks this report renders: the repository's, beside its
    # report/ folder (not the working folder's: from elsewhere it would be skipped or wrong).
    readme = Path(args.out).resolve().parent / "README.md"
    if args.check and args.readme:
        raise BadInput("--check and --readme: give one (--check only reads, --readme writes)")
    if Path(args.out).exists() and not Path(args.out).is_dir():
        raise BadInput(f"--out {args.out}: is not a folder")
    has_blocks = readme.exists() and "begin generated" in readme.read_text()
    if args.readme and not has_blocks:
        raise BadInput(f"--readme: no README.md with generated blocks beside {args.out}/")
    if args.check:
        problems = check(args.out)
        text = readme.read_text() if readme.exists() else ""
        if "begin generated" not in text:
            print(
                f"report --check: no README.md with generated blocks beside {args.out}/: only "
                "report.json checked, not the files a README's blocks would read"
            )
        elif (Path(args.out) / "report.json").exists():
            try:
                stale = render(text, args.out) != text
            except (OSError, ValueError, KeyError) as err:
                problems.append(f"README.md: cannot render its generated blocks ({err})")
            else:
                if stale:
                    problems.append(
                        "README.md: its generated numbers differ from the report's files "
                        "(ppc-drake report --readme)"
                    )
                # report.json's provenance covers the report; the studies' and the bench's files
                # the README reads record their own source.
                names = [n for n in block_files(text, args.out) if n != "report.json"]
                problems += stale_result_files(args.out, names)
                problems += [
                    f"{Path(args.out) / n}: missing (report/falsify.sh): the README's words beside "
                    "its block were written from it"
                    for n in missing_searches(text, args.out)
                ]
        for line in problems:
            print(f"report --check: {line}")
        print(
            "report --check: " + ("stale" if problems else f"{args.out}/ is what this code makes")
        )
        return 1 if problems else 0
    if args.campaign_runs < 1:
        raise BadInput(f"--campaign-runs: must be >= 1, got {args.campaign_runs}")
    if args.compare_runs is not None and args.compare_runs < 1:
        raise BadInput(f"--compare-runs: must be >= 1, got {args.compare_runs}")
    if args.deep_runs < 1:
        raise BadInput(f"--deep-runs: must be >= 1, got {args.deep_runs}")
    _check_writable(args.out)
    if not args.readme:
        page = build_report(
            args.out,
            campaign_runs=args.campaign_runs,
            compare_runs=args.compare_runs or args.campaign_runs,
            deep_runs=args.deep_runs,
            executor=_executor(args),
            log=lambda line: print(line, file=sys.stderr),
        )
        print(page.read_text())
        print(f"written {page}")
    if has_blocks:
        try:
            text = render(readme.read_text(), args.out)
        except (OSError, ValueError, KeyError) as err:
            raise BadInput(
                f"README.md: cannot render its generated blocks from {args.out}/ ({err})"
            ) from None
        write_text(readme, text)
        print(f"written the generated blocks of {readme}")
    return 0


def cmd_falsify(args):
    """Search the admissible set for the lowest corridor robustness; write evaluations.csv,
    worst.yaml (reruns the worst case), summary.json and convergence.png."""
    if not 1 <= args.budget <= 100000:
        raise BadInput(f"--budget: must be in 1..100000, got {args.budget}")
    if args.scenario not in preset_names():
        raise BadInput(f"{args.scenario}: no such preset; the presets: {', '.join(preset_names())}")
    controller = _one_controller(args.controller)
    out = Path(args.out or f"results/falsify-{args.scenario}-{controller.name}")
    _check_writable(out)
    path = args.config
    if path is None:
        path = package_file("search", f"{args.scenario}.yaml")
        if not path.exists():
            raise BadInput(
                f"--config: {args.scenario} has no default search file; give one "
                "(docs/falsify.md: scenario, parameters, search_seed, population)"
            )
    try:
        config = load_search_config(path, load_scenario(args.scenario), args.set or ())
        _check_buildable(config.scenario, controller)
        search = Falsification(
            out,
            scenario_name=args.scenario,
            controller=controller.spec,
            config=config,
            budget=args.budget,
            methods=METHODS if args.optimizer == "cma" else ("random",),
        )
        executor = _executor(args)  # the last check (it may wait for a Dask scheduler)
        summary = run_falsification(search, executor, log=lambda line: print(line, file=sys.stderr))
    except ScenarioError as err:
        raise BadInput(str(err)) from None
    for method, m in summary["methods"].items():
        best = m["best_robustness"]
        print(
            f"falsify {args.scenario} {controller.name} {method}: {m['evaluations']} "
            f"evaluations, {m['violations']} violated the corridor"
            + (f" (first at evaluation {m['first_violation']})" if m["violations"] else "")
            + (f", {m['invalid']} invalid" if m["invalid"] else "")
            + (
                f"; lowest robustness {best:.6g} (evaluation {m['best_evaluation']})"
                if best is not None
                else ""
            )
        )
    worst = summary["worst"]
    if worst is not None:
        edges = "; at the edge: " + ", ".join(worst["at_edge"]) if worst["at_edge"] else ""
        print(f"  worst: {worst['status']}, robustness {worst['robustness']:.6g}{edges}")
        print(f"  rerun: {worst['rerun']}")
    written = "evaluations.csv, summary.json, convergence.png"
    print(f"written {out}/{written}" + (", worst.yaml" if worst is not None else ""))
    return 0


def cmd_tune(args):
    """Search the controller's gains; write history.csv, best.yaml (an overlay) and tune.png."""

    if not 1 <= args.budget <= 10000:
        raise BadInput(f"--budget: must be in 1..10000, got {args.budget}")
    controller = _one_controller(args.controller)
    out = Path(args.out or f"results/tune-{args.scenario}-{controller.name}")
    _check_writable(out)
    try:
        config = load_tune_config(args.config, load_scenario(args.scenario), controller.name)
        config.scenario = apply_assignments(config.scenario, args.set or ())  # last, as in simulate
        _check_buildable(config.scenario, controller)
        executor = _executor(args)  # the last check (it may wait for a Dask scheduler)
        history, best = run_search(
            scenario_name=args.scenario,
            controller=controller.spec,
            config=config,
            budget=args.budget,
            out_dir=out,
            executor=executor,
            log=lambda line: print(line, file=sys.stderr),
        )
    except ScenarioError as err:
        raise BadInput(str(err)) from None
    counts = status_counts(status for h in history for status in h["statuses"].split())
    if best is None:
        print(
            f"tune: no candidate of {len(history)} was ok on every seed (runs: "
            + ", ".join(f"{k} {v}" for k, v in counts.items())
            + f"); no best.yaml written (see {out}/history.csv)",
            file=sys.stderr,
        )
        return 1
    own = history[0]
    print(
        f"tune {args.scenario} {controller.name}: {args.budget} drawn candidates "
        f"and the own gains x {len(config.seeds)} seeds; feasible (every seed ok) "
        f"{sum(h['feasible'] for h in history)}; runs "
        + ", ".join(f"{k} {v}" for k, v in counts.items())
    )
    print(f"  own gains: worst steady max|e| {own['objective_m']:.6g} m")
    print(
        f"  best (candidate {best['candidate']}): {best['objective_m']:.6g} m, "
        + ", ".join(f"{k}={best[k]:.4g}" for k in sorted(config.ranges))
    )
    print(f"written {out}/best.yaml (use with --config), history.csv, tune.png")
    return 0


def _parser():
    parser = _Parser(prog="ppc-drake", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    def scenario_options(p, default="paper-orbit"):
        p.add_argument(
            "scenario",
            nargs="?",
            default=default,
            help=f"preset: {', '.join(preset_names())} (default {default})",
        )
        p.add_argument(
            "--config",
            action="append",
            metavar="FILE",
            help="YAML overlay on the preset (repeatable, applied in order)",
        )
        p.add_argument(
            "--set",
            action="append",
            metavar="KEY=VALUE",
            help="override one field, e.g. ppc.K11=5 (repeatable, applied last)",
        )

    sim = commands.add_parser("simulate", help="simulate PPC-RBFNN and/or PID on a scenario")
    scenario_options(sim)
    sim.add_argument(
        "--controller",
        metavar="CONTROLLER",
        help=f"{CONTROLLER_HELP}; both (the default): ppc and pid; all: the built-in ones; a "
        "towing spread defaults to ppc, ppc-ff, ppc-ff-bias and pid",
    )
    sim.add_argument("--seed", type=int, help="random_seed of the disturbance")
    sim.add_argument("--duration", type=float, help="duration_s of the run")
    sim.add_argument("--out", help="output folder (default results/<scenario>/)")
    sim.set_defaults(run=cmd_simulate)

    ani = commands.add_parser(
        "animate", help="a towing run as a Meshcat recording in one HTML file"
    )
    scenario_options(ani, default="towing")
    ani.add_argument("--out", default="towing.html", help="HTML file (default towing.html)")
    ani.add_argument("--truss", type=int, default=0, help="which truss of the spread (default 0)")
    ani.add_argument(
        "--controller",
        metavar="CONTROLLER",
        default="ppc-ff",
        help=f"{CONTROLLER_HELP} (default ppc-ff)",
    )
    ani.add_argument(
        "--deflection-scale",
        type=float,
        default=10.0,
        help="bending drawn this many times larger (default 10: it is centimetres)",
    )
    ani.add_argument("--duration", type=float, help="duration_s of the run")
    ani.set_defaults(run=cmd_animate)

    dia = commands.add_parser("diagram", help="write the closed-loop diagrams as Graphviz")
    scenario_options(dia)
    dia.add_argument("--out", default="diagrams", help="output folder (default diagrams/)")
    dia.set_defaults(run=cmd_diagram)

    camp = commands.add_parser("campaign", help="Monte Carlo runs with dispersions, resumable")
    camp.add_argument(
        "scenario",
        nargs="?",
        default="paper-orbit",
        help=f"preset: {', '.join(preset_names())} (default paper-orbit)",
    )
    camp.add_argument("--runs", type=int, required=True, help="runs per controller")
    camp.add_argument(
        "--controllers",
        nargs="+",
        default=["ppc", "pid"],
        metavar="CONTROLLER",
        help=f"any of {CONTROLLER_HELP} (default: ppc pid)",
    )
    camp.add_argument(
        "--config", metavar="FILE", help="campaign file: scenario overlay and dispersions"
    )
    camp.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one field")
    camp.add_argument("--executor", choices=EXECUTORS, default="process")
    camp.add_argument("--workers", type=int, help="worker processes (default: all cores)")
    camp.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a Dask scheduler (--executor dask; default: a local cluster)",
    )
    camp.add_argument(
        "--batch",
        type=int,
        metavar="N",
        help="runs per batch of the batched engine, for the runs it can fly (paper-orbit's "
        "presets; default 25; 1: every run alone)",
    )
    camp.add_argument("--out", help="output folder (default results/campaign-<scenario>/)")
    camp.set_defaults(run=cmd_campaign)

    fal = commands.add_parser(
        "falsify", help="search for the corridor's breach: CMA-ES against random search"
    )
    fal.add_argument(
        "scenario",
        nargs="?",
        default="paper-orbit",
        help=f"preset: {', '.join(preset_names())} (default paper-orbit)",
    )
    fal.add_argument(
        "--controller", metavar="CONTROLLER", default="ppc", help=f"{CONTROLLER_HELP} (default ppc)"
    )
    fal.add_argument(
        "--budget", type=int, default=40, help="evaluations per search method (default 40)"
    )
    fal.add_argument(
        "--config",
        metavar="FILE",
        help="search file: scenario, parameters (the admissible box), search_seed, population, "
        "initial_step (default: ppc_drake/scenario/search/<scenario>.yaml)",
    )
    fal.add_argument(
        "--optimizer",
        choices=("cma", "random"),
        default="cma",
        help="cma: CMA-ES, with the random search beside it (default); random: the random "
        "search alone",
    )
    fal.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one field")
    fal.add_argument("--executor", choices=EXECUTORS, default="process")
    fal.add_argument("--workers", type=int, help="worker processes (default: all cores)")
    fal.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (--executor dask)")
    fal.add_argument(
        "--out", help="output folder (default results/falsify-<scenario>-<controller>/)"
    )
    fal.set_defaults(run=cmd_falsify)

    tune = commands.add_parser("tune", help="seeded random search of a controller's gains")
    tune.add_argument(
        "scenario",
        nargs="?",
        default="paper-orbit",
        help=f"preset: {', '.join(preset_names())} (default paper-orbit)",
    )
    tune.add_argument(
        "--controller",
        metavar="CONTROLLER",
        default="ppc",
        help=f"{', '.join(TUNABLE_CONTROLLERS)} (default ppc; they have default ranges), or any "
        "other whose fields the tune file's ranges name (a plug-in's: controller_gains.<gain>)",
    )
    tune.add_argument("--budget", type=int, default=40, help="candidates drawn (default 40)")
    tune.add_argument(
        "--config", metavar="FILE", help="tune file: scenario, seeds, dispersions, ranges"
    )
    tune.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one field")
    tune.add_argument("--executor", choices=EXECUTORS, default="process")
    tune.add_argument("--workers", type=int, help="worker processes (default: all cores)")
    tune.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (--executor dask)")
    tune.add_argument(
        "--batch",
        type=int,
        metavar="N",
        help="runs per batch of the batched engine, for the runs it can fly (paper-orbit's "
        "presets; default 25; 1: every run alone)",
    )
    tune.add_argument("--out", help="output folder (default results/tune-<scenario>-<controller>/)")
    tune.set_defaults(run=cmd_tune)

    rep = commands.add_parser(
        "report", help="the paper's claims, the runs that test them, verdicts"
    )
    rep.add_argument("--out", default="report", help="output folder (default report/)")
    rep.add_argument(
        "--campaign-runs",
        type=int,
        default=100,
        help="runs of the paper-orbit campaign (resumed if the folder has some)",
    )
    rep.add_argument(
        "--compare-runs",
        type=int,
        metavar="N",
        help="runs of each comparison campaign (mpc, the safety filters and the others; "
        "default: --campaign-runs; orbit-pwm's are the slowest runs, the README's "
        "report-cost table says by how much), resumed if the folder has some",
    )
    rep.add_argument(
        "--deep-runs",
        type=int,
        default=1000,
        metavar="N",
        help="runs of the batched paper-orbit campaign of the corridor claim (default 1000, "
        "about half an hour on 2 cores), resumed if the folder has some",
    )
    rep.add_argument("--workers", type=int, help="worker processes (default: all cores)")
    rep.add_argument(
        "--batch",
        type=int,
        metavar="N",
        help="runs per batch of the batched engine, for the runs it can fly (paper-orbit's "
        "presets; default 25; 1: every run alone)",
    )
    rep.add_argument(
        "--check",
        action="store_true",
        help="only say whether the committed report was made by this code (exit 1 if not)",
    )
    rep.add_argument(
        "--readme",
        action="store_true",
        help="only rewrite README.md's generated blocks from the report's files",
    )
    rep.set_defaults(run=cmd_report)

    bench = commands.add_parser(
        "bench", help="speed and memory against a C++ floor and a numpy peer"
    )
    bench.add_argument("--quick", action="store_true", help="200 s runs, one repeat (about 15 s)")
    bench.add_argument(
        "--controller",
        action="append",
        metavar="PLUGIN",
        help="also time this plug-in controller on every preset (repeatable)",
    )
    bench.add_argument(
        "--out",
        default="results/bench.json",
        help="JSON report, or a folder to write bench.json into (default results/bench.json)",
    )
    bench.set_defaults(run=cmd_bench)
    return parser


def main(argv=None):
    """Entry point of `ppc-drake`; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        return args.run(args)
    except (BadInput, PluginError) as err:
        print(f"ppc-drake: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RuntimeError as err:
        if isinstance(err, CodeChanged):
            print(f"ppc-drake: {err}", file=sys.stderr)
            return 1
        if not isinstance(err, WorkerDied):
            raise
        print(f"ppc-drake: {err}; the same command resumes a campaign", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        # Results are written atomically and campaigns append each finished run, so nothing
        # finished is lost: say so instead of a traceback.
        print(
            "\nppc-drake: interrupted; finished results are kept (a campaign resumes when the "
            "same command is run again)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED


def console_main():
    """Console-script wrapper: exit with main()'s code."""
    sys.exit(main())


if __name__ == "__main__":
    console_main()
