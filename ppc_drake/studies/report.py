"""`ppc-drake report`: the paper's claims, the runs that test them, measured verdicts.

Every number on the page is computed here from simulations run (or a campaign resumed) by this
command; every verdict is a comparison of those numbers, so the page changes when the code does.
"""

import hashlib
import json
import subprocess
from pathlib import Path

import numpy as np

from ppc_drake.output.files import write_json, write_text
from ppc_drake.output.markdown import table_lines
from ppc_drake.output.plots import plot_planar_path, plot_tracking_error
from ppc_drake.output.provenance import source_hash, versions
from ppc_drake.scenario import dump_scenario, load_scenario, package_file
from ppc_drake.simulation.assumptions import table_entries
from ppc_drake.simulation.batch import BATCH_CONTROLLERS
from ppc_drake.simulation.controllers import (
    CONTROLLERS,
    FILTERED,
    PluginError,
    resolve_controller,
)
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.simulation.run_status import OK
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.alternatives import (
    COMPARE_HEADER,
    COMPARE_SCENARIOS,
    COMPARED,
    comparison_rows,
    recommendation,
)
from ppc_drake.studies.campaign import Campaign, format_summary, load_campaign_config, run_campaign
from ppc_drake.studies.design_choices import (
    TUNED_SEEDS,
    drive_markdown,
    drive_table,
    rbf_json,
    rbf_markdown,
    rbf_table,
    run_studies,
)
from ppc_drake.studies.executors import CodeChanged, Executor
from ppc_drake.studies.towing import truss_scenarios
from ppc_drake.studies.verdicts import (
    TABLE_ERROR_M,
    ablation_verdict,
    about_verdict,
    accuracy_verdict,
    corridor_verdict,
    outcome,
    outside_assumptions,
    partial_campaigns,
    same_as_full_law_verdict,
    single_run_corridor_verdict,
    steady_runs,
    transient_verdict,
    unflown_campaigns,
)

CAMPAIGN_FILE = package_file("campaigns", "paper-orbit.yaml")
# The example plug-in (docs/plugins.md), selected as a user would, from the repository root:
# the report runs from a checkout (it writes report/ and README.md there).
EXAMPLE_PLUGIN = "examples/lqr_controller.py:make"
EXAMPLE_FILE = Path(__file__).resolve().parents[2] / "examples" / "lqr_controller.py"
TUNED_FILES = [
    package_file("tuned", "paper-orbit-ppc-ff.yaml"),
    package_file("tuned", "paper-orbit-pid.yaml"),
]
# ppc-ff-bias and the PID, each with its own tuned gains (docs/ppc-ff.md), per scenario.
BIAS_TUNED_FILES = {
    "paper-orbit": [
        package_file("tuned", "paper-orbit-ppc-ff-bias.yaml"),
        package_file("tuned", "paper-orbit-pid.yaml"),
    ],
    "air-bearing": [
        package_file("tuned", "air-bearing-ppc-ff-bias.yaml"),
        package_file("tuned", "air-bearing-pid.yaml"),
    ],
    # The PPC family flies the preset's gains here; only the PID's are tuned.
    "orbit-pwm": [package_file("tuned", "orbit-pwm-pid.yaml")],
}
# orbit-pwm's runs (4000 s of PWM) are the slowest, half a minute or more each on a 2-core
# machine (the README's report-cost table): 100 runs of three would add well over an hour.
ORBIT_PWM_RUNS = 30


def _runs(name, controllers, log, *, truss=None):
    """(scenario, results, metrics) of the preset's seed-0 run with each controller (specs;
    keyed by name); `truss`: fly that truss of the preset's spread."""
    scenario = load_scenario(name)
    if truss is not None:
        scenario = truss_scenarios(scenario)[truss]
    results, metrics = {}, {}
    for controller in controllers:
        log(f"  {name} / {controller}")
        result = simulate(scenario, controller)
        results[result.controller] = result
        metrics[result.controller] = run_metrics(result, scenario)
    return scenario, results, metrics


def _mm(values):
    return " / ".join(f"{1000 * v:.1f}" for v in values)


def _window_max(result, t0, t1):
    t = result.series["t"]
    mask = (t >= t0) & (t < t1)
    return float(np.abs(result.series["error"][mask]).max()) if mask.any() else float("nan")


# The table preset re-tunes the law and feeds the commanded force to the Kalman filter; without
# that filter input the best tuning held 13-18 mm (README): every table verdict rests on both.
TABLE_RESTS_ON = (
    "; rests on our table tuning (K11 0.5, eps 1e-5 / 1e-6) and the force-fed Kalman filter"
    " (the README's estimator table flies five others)"
)


ASSUMPTION_HEADER = (
    "run",
    "mass (m phi_low_2 <= 1)",
    "saturation (fraction)",
    "rbf1 outside",
    "rbf2 outside",
    "sensing (share of e_h)",
    "hold (max lam T < 1)",
)


def _assumption_row(label, metrics):
    """One run's assumptions as table cells: "held", the broken measure, or "-"."""

    def cell(entry, digits=3):
        if entry is None:
            return "-"
        return "held" if entry["held"] else f"**{entry['measure']:.{digits}g}**"

    return (label, *(cell(entry) for entry in table_entries(metrics["assumptions"])))


def _worst_mm(metrics):
    steady = metrics["steady_max_abs_error_m"]
    return max(steady) if steady else float("inf")  # a run that did not fly its steady window


def _campaign(folder, config, controllers, runs, executor, log, scenario_name="paper-orbit"):
    """Run (or resume) one of the report's campaigns and summarise it. The report owns these
    folders: one made by other code or settings is replaced, and the log says so."""
    campaign = Campaign(
        folder, scenario_name=scenario_name, runs=runs, controllers=controllers, config=config
    )

    def announce(replaced):
        if replaced:
            log(f"  {folder.name}: made with other {', '.join(replaced)}; its runs are redone")

    summary, _ = run_campaign(campaign, executor, replace_stale=True, announce=announce)
    return summary


def _dispersion_words(config):
    """The campaign's dispersions in words, from its file (e.g. "orbit.mass_kg 200–300")."""
    words = []
    for key, d in sorted(config.dispersions.items()):
        if hasattr(d, "min") and np.ndim(d.min):
            words.append(f"{key} {min(d.min):g}–{max(d.max):g} per axis")
        elif hasattr(d, "min"):
            words.append(f"{key} {d.min:g}–{d.max:g}")
        elif hasattr(d, "stddev"):
            words.append(f"{key} {d.mean:g} ± {d.stddev:g} (1 sigma)")
        else:
            words.append(f"{key} {getattr(d, 'values', getattr(d, 'value', d))}")
    return ", ".join(words)


def _ci(c, name):
    """A campaign controller's statuses and its breach-or-stall rate interval, in words."""
    low, high = c[name]["breach_or_stall_rate_95ci"]
    e = c[name]
    return (
        f"{e['breached']} breached, {e['stalled']} stalled, {e['failed']} failed of "
        f"{e['simulated']} (95 % CI of the breach-or-stall rate {100 * low:.1f}–{100 * high:.1f} %)"
    )


def _steady_percentile(entry, key):
    """A campaign controller's steady max |e| percentile (m), None if no run flew the window."""
    e = entry["steady_max_abs_error_m"]
    return e[key] if e else None


def _p50(c, name, key="p50"):
    """As _steady_percentile, NaN if absent (for arithmetic in the page's sentences)."""
    value = _steady_percentile(c[name], key)
    return float("nan") if value is None else value


# The deep campaign's controllers: those the batched engine flies (simulation/batch.py).
DEEP_CONTROLLERS = BATCH_CONTROLLERS

REPORTED_SCENARIOS = ("paper-orbit", "paper-orbit-literal", "air-bearing", "orbit-pwm")


def provenance():
    """What made a report: the git commit (and whether the tree had changes), the package's
    source hash, and a hash of each scenario it flew, resolved (tuned overlays included)."""

    def git(*args):
        try:
            return (
                subprocess.run(
                    ["git", *args],
                    cwd=Path(__file__).resolve().parents[1],  # the package: -- . is all of it
                    capture_output=True,
                    text=True,
                    timeout=10,
                ).stdout.strip()
                or None
            )
        except OSError:
            return None

    scenarios = {name: load_scenario(name) for name in REPORTED_SCENARIOS}
    scenarios["paper-orbit (tuned overlays)"] = load_scenario("paper-orbit", TUNED_FILES)
    for name, files in BIAS_TUNED_FILES.items():
        scenarios[f"{name} (ppc-ff-bias tuned overlays)"] = load_scenario(name, files)
    return {
        "commit": git("rev-parse", "HEAD"),
        "uncommitted_changes": bool(git("status", "--porcelain", "--", ".")),
        "source": source_hash(),
        "example_plugin": hashlib.sha256(EXAMPLE_FILE.read_bytes()).hexdigest()[:16],
        "scenarios": {
            name: hashlib.sha256(dump_scenario(s).encode()).hexdigest()[:16]
            for name, s in scenarios.items()
        },
    }


# The libraries whose versions can move a result's last digits (numba compiles the law).
COMPARED_VERSIONS = ("python", "drake", "numpy", "numba")


def version_differences(recorded, where=""):
    """Lines for each library a result was made with at another version than this one's."""
    now = versions()
    return [
        f"{where}made with {name} {recorded[name]}, this is {now[name]}"
        for name in COMPARED_VERSIONS
        if name in recorded and recorded[name] != now[name]
    ]


def _folder_differences(report_dir, made):
    """Lines for the campaign folders whose summary is not the copy report.json holds (a folder
    grown or flown again after the report): the README reads both."""
    copies = {
        "campaign-paper-orbit": made.get("campaign"),
        "campaign-paper-orbit-tuned": made.get("campaign_tuned"),
        "campaign-paper-orbit-deep": made.get("campaign_deep"),
    }
    copies |= {f"campaign-{n}-compare": c for n, c in made.get("compare_campaigns", {}).items()}
    problems = []
    for folder, copy in copies.items():
        path = Path(report_dir) / folder / "summary.json"
        if copy is None or not path.exists():
            continue
        if json.loads(path.read_text()).get("controllers") != copy.get("controllers"):
            problems.append(f"{path}: not the summary report.json holds (changed after the report)")
    return problems


def check(report_dir):
    """Lines saying how the committed report differs from what this code makes (none: current)."""
    path = Path(report_dir) / "report.json"
    if not path.exists():
        return [f"{path}: missing (run ppc-drake report)"]
    report = json.loads(path.read_text())
    made, now = report.get("provenance"), provenance()
    if made is None:
        return [f"{path}: records no provenance (made by an older ppc-drake)"]
    problems = []
    if made["source"] != now["source"]:
        problems.append(f"made by other code: source {made['source']}, this code {now['source']}")
    problems += version_differences(report.get("versions", {}))
    problems += _folder_differences(report_dir, report)
    if made.get("example_plugin") != now["example_plugin"]:
        problems.append(f"made with another {EXAMPLE_FILE.name} than this one")
    for name, digest in now["scenarios"].items():
        if made["scenarios"].get(name) != digest:
            problems.append(f"scenario {name} differs from the one the report flew")
    return problems


def stale_result_files(report_dir, filenames):
    """Lines for the result files (JSON, relative to report_dir) that another code made: each
    records its source hash under versions (runs, campaigns, searches) or machine (bench), of
    the sources its producer can import where it names one (output/provenance.py), else of the
    whole package."""
    problems = []
    for name in filenames:
        path = Path(report_dir) / name
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError) as err:
            problems.append(f"{path}: unreadable ({err})")
            continue
        if not isinstance(data, dict):
            problems.append(f"{path}: not a result file (a JSON object)")
            continue
        recorded = data.get("versions") or data.get("machine") or {}
        made = recorded.get("ppc_drake_source")
        try:
            now = source_hash(recorded.get("ppc_drake_producer"))
        except (ValueError, TypeError) as err:  # a producer this package has not (any more)
            problems.append(f"{path}: made by other code: {err}")
            continue
        if made is None:
            problems.append(f"{path}: records no source hash (made by an older ppc-drake)")
        elif made != now:
            problems.append(f"{path}: made by other code: source {made}, this code {now}")
        problems += version_differences(recorded, f"{path}: ")
    return problems


def _headline(summary, tuned_summary, literal_m, table_m):
    """The numbers the project README quotes, each from this report's own runs."""
    c, t = summary["controllers"], tuned_summary["controllers"]

    return {
        "campaign_runs": summary["runs"],
        "campaign": {
            k: {
                "ok": v["ok"],
                "breached": v["breached"],
                "stalled": v["stalled"],
                "failed": v["failed"],
                "simulated": v["simulated"],
                "breach_or_stall_rate_95ci": v["breach_or_stall_rate_95ci"],
                "median_steady_max_abs_error_m": _steady_percentile(v, "p50"),
            }
            for k, v in c.items()
        },
        "tuned_campaign": {
            k: {
                "ok": v["ok"],
                "simulated": v["simulated"],
                "median_steady_max_abs_error_m": _steady_percentile(v, "p50"),
                "p95_steady_max_abs_error_m": _steady_percentile(v, "p95"),
            }
            for k, v in t.items()
        },
        "literal": {
            k: {"status": m["status"], "breach": m["breach"], "completed_s": m["completed_s"]}
            for k, m in literal_m.items()
        },
        "air_bearing": {
            k: {
                "status": m["status"],
                "steady_max_abs_error_m": m["steady_max_abs_error_m"],
                "steady_from_s": m["steady_from_s"],
            }
            for k, m in table_m.items()
        },
    }


def _paper_orbit_claims(orbit_m, literal_m, summary, campaign_runs, dispersions, deep):
    """The claims of paper section 5: the corridor (over the campaign and the deep one), the
    accuracy against PID, the ablations."""
    c = summary["controllers"]
    d = deep["controllers"]
    ppc, pid = orbit_m["ppc"], orbit_m["pid"]
    lit = literal_m["ppc"]
    only, rb = literal_m["ppc-only"], literal_m["rbfnn-only"]
    rb_literal = outcome(rb) + (
        f", then max |e|/e_h = {rb['max_bound_ratio']:.0f}" if rb["breached"] else ""
    )
    return [
        (
            "PPC-RBFNN always within e_h (paper 5, Fig. 9)",
            f"paper-orbit campaign, {campaign_runs} runs ({dispersions})",
            _ci(c, "ppc"),
            corridor_verdict(c["ppc"], campaign_runs)
            + " with our tuning"
            + outside_assumptions(campaigns=[c["ppc"]]),
        ),
        (
            "... over ten times the runs",
            f"paper-orbit campaign, {deep['runs']} runs, the same draws' rule, batched "
            "(docs/batch.md)",
            _ci(d, "ppc"),
            corridor_verdict(d["ppc"], deep["runs"])
            + " with our tuning"
            + outside_assumptions(campaigns=[d["ppc"]]),
        ),
        (
            "... with the paper's printed gains",
            "paper-orbit-literal",
            outcome(lit, digits=2) + " (its time depends on the RBF design: see below)",
            single_run_corridor_verdict(lit) + outside_assumptions([lit]),
        ),
        (
            "PPC more accurate than PID (Fig. 9)",
            "paper-orbit, seed 0, and the campaign",
            (
                f"steady max |e| x/y/z: PPC {_mm(ppc['steady_max_abs_error_m'] or [])} mm, PID "
                f"{_mm(pid['steady_max_abs_error_m'] or [])} mm; "
                f"campaign medians {1000 * _p50(c, 'ppc'):.1f} vs "
                f"{1000 * _p50(c, 'pid'):.1f} mm "
                f"(over the {steady_runs(c['ppc'])} and {steady_runs(c['pid'])} runs that "
                "flew their steady window)"
            ),
            accuracy_verdict(ppc, pid, ppc_campaign=c["ppc"], pid_campaign=c["pid"])
            + " with our tuning"
            + outside_assumptions([ppc, pid], [c["ppc"], c["pid"]]),
        ),
        (
            "Ablation: PPC only reaches the bound and breaks down (paper 5)",
            "paper-orbit-literal; campaign (tuned gains)",
            f"literal gains: {outcome(only)} (full PPC: {outcome(lit)}); "
            f"tuned: {_ci(c, 'ppc-only')}, "
            f"median {1000 * _p50(c, 'ppc-only'):.1f} mm "
            f"vs full PPC {1000 * _p50(c, 'ppc'):.1f} mm",
            ablation_verdict(
                ablation_literal=only,
                full_literal=lit,
                ablation_tuned=c["ppc-only"],
                full_tuned=c["ppc"],
            )
            + outside_assumptions([only, lit], [c["ppc-only"], c["ppc"]]),
        ),
        (
            "Ablation: RBFNN only does not converge safely (paper 5)",
            "paper-orbit-literal; campaign (tuned gains)",
            f"literal gains: {rb_literal}; tuned: {_ci(c, 'rbfnn-only')}, "
            f"median {1000 * _p50(c, 'rbfnn-only'):.1f} mm",
            ablation_verdict(
                ablation_literal=rb,
                full_literal=lit,
                ablation_tuned=c["rbfnn-only"],
                full_tuned=c["ppc"],
            )
            + outside_assumptions([rb, lit], [c["rbfnn-only"], c["ppc"]]),
        ),
    ]


def _air_bearing_claims(table_results, table_m):
    """The claims of paper section 6 on the air-bearing table."""
    tp = table_m["ppc"]
    early = _window_max(table_results["ppc"], 0, 200)
    later = _window_max(table_results["ppc"], 200, 2001)
    pid_early = _window_max(table_results["pid"], 0, 200)
    worst = {k: _worst_mm(table_m[k]) for k in ("ppc", "ppc-only", "rbfnn-only")}
    return [
        (
            "Air-bearing: within e_h throughout (paper 6, Fig. 12)",
            "air-bearing, seed 0",
            f"{outcome(tp)}; max |e|/e_h = {tp['max_bound_ratio']:.3f}",
            single_run_corridor_verdict(tp) + TABLE_RESTS_ON + outside_assumptions([tp]),
        ),
        (
            "Air-bearing: large error before 200 s while the network learns",
            "air-bearing, seed 0",
            f"max |e| {1000 * early:.0f} mm before 200 s, {1000 * later:.1f} mm after; PID "
            f"{1000 * pid_early:.0f} mm before 200 s",
            transient_verdict(
                tp, table_m["pid"], early_m=early, later_m=later, pid_early_m=pid_early
            )
            + TABLE_RESTS_ON
            + outside_assumptions([tp, table_m["pid"]]),
        ),
        (
            "Air-bearing: about 5 mm on both axes after 1000 s (Fig. 12)",
            f"air-bearing, seed 0, t >= {tp['steady_from_s']:g} s",
            f"PPC {_mm(tp['steady_max_abs_error_m'] or [])} mm "
            f"(PID {_mm(table_m['pid']['steady_max_abs_error_m'] or [])} mm)",
            about_verdict(tp, TABLE_ERROR_M) + TABLE_RESTS_ON + outside_assumptions([tp]),
        ),
        (
            "Air-bearing: the ablations (paper 5's claim, on the table)",
            "air-bearing, seed 0",
            "steady max |e|: "
            + ", ".join(f"{k} {1000 * v:.2f} mm" for k, v in worst.items())
            + "; "
            + ", ".join(f"{k} {outcome(table_m[k])}" for k in worst),
            same_as_full_law_verdict({k: table_m[k] for k in worst})
            + TABLE_RESTS_ON
            + outside_assumptions([table_m[k] for k in worst]),
        ),
    ]


def _orbit_pwm_rows(pwm_m):
    """Ours: the orbit with the paper's own thrusters (not simulated in the paper)."""
    rows = []
    for name in ("ppc", "pid"):
        m = pwm_m[name]
        steady = m["steady_max_abs_error_m"]
        rows.append(
            (
                f"(ours) orbit with the 0.01 N thrusters, PWM, 1 cm camera: {name}",
                "orbit-pwm, seed 0",
                f"{outcome(m)}; "
                + (f"steady max |e| {_mm(steady)} mm; " if steady else "")
                + f"{m['propellant_kg'] * 1000:.0f} g of propellant in {m['completed_s']:.0f} s",
                "not a claim of the paper" + outside_assumptions([m]),
            )
        )
    return rows


def _beyond_rows(summary, tuned_summary, table_m, campaign_runs):
    """Beyond the paper (docs/ppc-ff.md): ppc-ff against the paper's and the tuned PID."""
    c, t = summary["controllers"], tuned_summary["controllers"]
    ff_p50, ff_p95, pid_t50 = _p50(t, "ppc-ff"), _p50(t, "ppc-ff", "p95"), _p50(t, "pid")
    pid_p50 = _p50(c, "pid")
    ff, table_ff = t["ppc-ff"], table_m["ppc-ff"]
    corridor = corridor_verdict(ff, campaign_runs)

    def below(times, mine, theirs, **entries):
        """The target "mine at least `times` x below theirs" over complete campaigns whose runs
        all flew their steady window; else inconclusive, saying why."""
        missing = partial_campaigns(**entries) or unflown_campaigns(**entries)
        if missing:
            return missing
        return "met" if theirs >= times * mine else "**missed**"

    return [
        (
            "ppc-ff (tuned) keeps the corridor",
            f"paper-orbit campaign, {campaign_runs} runs",
            f"{ff['breached']} breached, {ff['stalled']} stalled, "
            f"{ff['failed']} failed of {ff['simulated']}",
            "met"
            if corridor == "**reproduced**"
            else corridor
            if corridor.startswith("**inconclusive**")
            else "**missed**",
        ),
        (
            "ppc-ff at least 10x below the paper's PID",
            "the two campaigns",
            f"median {1000 * ff_p50:.2f} mm (p95 {1000 * ff_p95:.2f}) vs {1000 * pid_p50:.1f} mm: "
            f"{pid_p50 / ff_p50:.0f}x",
            below(10, ff_p50, pid_p50, **{"ppc-ff (tuned)": ff, "PID": c["pid"]}),
        ),
        (
            "ppc-ff at least 3x below the tuned PID",
            "paper-orbit campaign with tuned gains",
            f"median {1000 * ff_p50:.2f} mm vs {1000 * pid_t50:.2f} mm: {pid_t50 / ff_p50:.1f}x",
            below(3, ff_p50, pid_t50, **{"ppc-ff (tuned)": ff, "PID (tuned)": t["pid"]}),
        ),
        (
            "air-bearing: ppc-ff no worse than PID, inside the corridor",
            "air-bearing, seed 0 (preset gains; PID with the paper's gains, not tuned)",
            f"ppc-ff {_mm(table_ff['steady_max_abs_error_m'] or [])} mm ({outcome(table_ff)}), "
            f"PID {_mm(table_m['pid']['steady_max_abs_error_m'] or [])} mm",
            "met"
            if table_ff["status"] == OK and _worst_mm(table_ff) <= _worst_mm(table_m["pid"])
            else "**missed**",
        ),
    ]


BIAS_HEADER = (
    "scenario, campaign",
    "controller (gains)",
    "kept the corridor",
    "steady max |e|, worst axis: median / max (mm)",
    "median impulse of the ok runs (N s), or propellant where the cell says so",
    "target",
    "result",
)


def _kept(entry):
    return entry["breached"] + entry["stalled"] + entry["failed"] == 0 and entry["complete"]


def _bias_rows(campaigns):
    """Beyond the paper, part two: ppc-ff-bias against the tuned PID and ppc-ff, per scenario.
    `campaigns`: {label: (summary, {controller: gains words}, target)}, target (controller,
    rival, words, compare max too) or None."""
    rows = []
    for label, (summary, gains, target) in campaigns.items():
        c = summary["controllers"]
        for name, words in gains.items():
            e = c[name]
            steady = e["steady_max_abs_error_m"]
            impulse = e["median_delivered_impulse_n_s"]
            result, goal = "-", "-"
            if target is not None and target[0] == name:
                _, rival, goal, with_max = target
                r = c[rival]["steady_max_abs_error_m"]
                # Against a rival's partial campaign nothing is met: its percentiles are not
                # those of the same runs.
                ok = _kept(e) and c[rival]["complete"] and steady is not None and r is not None
                ok = (
                    ok and steady["p50"] <= r["p50"] and (not with_max or steady["max"] <= r["max"])
                )
                result = "met" if ok else "**missed**"
            rows.append(
                (
                    f"{label}, {summary['runs']} runs",
                    f"{name} ({words})",
                    f"{e['breached']} breached, {e['stalled']} stalled, {e['failed']} failed of "
                    f"{e['simulated']}",
                    f"{1000 * steady['p50']:.2f} / {1000 * steady['max']:.2f}" if steady else "-",
                    f"{impulse:.0f}" if impulse is not None else "-",
                    goal,
                    result,
                )
            )
    return rows


def _plugin_rows(example, runs_by_preset, summary, campaign_runs):
    """The example plug-in beside the PID on every preset (seed 0), and in the campaign."""

    def cells(m):
        steady = m["steady_max_abs_error_m"]
        spent = (
            f"{m['propellant_kg'] * 1000:.0f} g"
            if "propellant_kg" in m
            else f"{m['delivered_impulse_n_s']:.0f} N s"
        )
        return (
            outcome(m),
            _mm(steady) if steady else "not flown",
            f"{m['steady_max_bound_ratio']:.3f}" if steady else "-",
            spent,
            " ".join(m["assumptions_broken"]) or "none",
        )

    rows = []
    for preset, runs in runs_by_preset.items():
        for controller in (example, "pid"):
            rows.append((preset, controller, *cells(runs[controller])))
    c = summary["controllers"]
    for controller in (example, "pid"):
        s = c[controller]
        p50 = s["steady_max_abs_error_m"]
        rows.append(
            (
                f"paper-orbit campaign, {campaign_runs} runs",
                controller,
                f"{s['breached']} breached, {s['stalled']} stalled, {s['failed']} failed "
                f"of {s['simulated']}",
                f"worst axis: median {1000 * p50['p50']:.1f}, p95 {1000 * p50['p95']:.1f}"
                if p50
                else "-",
                "-",
                "-",
                "-",
            )
        )
    return rows


PLUGIN_HEADER = (
    "scenario (seed 0)",
    "controller",
    "outcome",
    "steady max |e| (mm, per axis)",
    "steady max |e|/e_h",
    "impulse or propellant",
    "assumptions broken",
)


def _page(rows, beyond, assumption_rows, rbf, drives, summary, tuned, plugin_rows, bias_rows):
    """The report's Markdown page."""
    lines = [
        "# ppc-drake report: the paper's claims, measured",
        "",
        "Xie et al., Sensors 2026, 26(1), 108. Generated by `ppc-drake report` from runs made by "
        "that command; see the project README for the decisions behind each scenario.",
        "",
        *table_lines(("claim", "tested by", "measured", "verdict"), rows),
        "",
        "## Beyond the paper: ppc-ff and a fair PID",
        "",
        "Gains from `ppc-drake tune`, the same seeded search for both (budget 20 for ppc-ff, "
        "30 for PID; overlays in `ppc_drake/scenario/tuned/`). "
        "The law is described in `docs/ppc-ff.md`.",
        "",
        *table_lines(("target", "tested by", "measured", "result"), beyond),
        "",
        "```",
        format_summary(tuned),
        "```",
        "",
        "## Beyond the paper, part two: ppc-ff-bias against a tuned PID",
        "",
        "`ppc-ff-bias` is ppc-ff that cancels an estimated bias acceleration through the same "
        "feed-forward mass; the estimate is a bias state in the camera's Kalman filter, or a "
        "filter on the true velocity where the controller reads the true state "
        "(`docs/ppc-ff.md`). Gains: tuned by the same seeded search for it and for the PID "
        "(each overlay in `ppc_drake/scenario/tuned/` names the command that made it; "
        "air-bearing ranges in `ppc_drake/scenario/tune/`, search histories in "
        "`report/tune/`), or the preset's where marked: on orbit-pwm only the PID is tuned. "
        f"Dispersions: `ppc_drake/scenario/campaigns/`. orbit-pwm flies {ORBIT_PWM_RUNS} runs: "
        "its 4000 s PWM runs are the slowest (the project README's report-cost table gives "
        "what each campaign took).",
        "",
        *table_lines(BIAS_HEADER, bias_rows),
        "",
        "## Your own controller: the example plug-in",
        "",
        "`examples/lqr_controller.py` (docs/plugins.md), selected with `--controller "
        f"{EXAMPLE_PLUGIN}`: a discrete LQR on the nominal per-axis double integrator (the "
        "PID's 300 kg) with the path's acceleration fed forward, default weights, no integral "
        "action, not tuned. Beside it, the PID with the paper's gains on the same runs; the "
        "towing row flies the spread's first truss.",
        "",
        *table_lines(PLUGIN_HEADER, plugin_rows),
        "",
        "## The guarantee's assumptions, run by run",
        "",
        "Which of the corridor guarantee's assumptions each single run of this report broke, "
        'by how much (the rules: project README, "The guarantee\'s assumptions"). '
        '"held" or the measure '
        'against its limit; "-" where the assumption does not apply to the controller.',
        "",
        *table_lines(ASSUMPTION_HEADER, assumption_rows),
        "",
        "## RBF design: does the choice of centres decide the ablation verdicts?",
        "",
        "The paper gives no RBF centres; ours follow the rule of `docs/rbf-design.md`. Each row "
        "flies one design: the boxes reach |e| = r e_h (r = 0.95 is the presets'), the Gaussian "
        "width, the node counts. The literal runs are paper-orbit-literal, seed 0; the tuned "
        f"runs are paper-orbit, seeds {', '.join(map(str, TUNED_SEEDS))}. The verdicts use the "
        "same rule as the table above, with the tuned runs in place of the campaign. "
        "Rows: `design-choices.csv`.",
        "",
        rbf_markdown(rbf),
        "",
        "## Held or continuous adaptive-law drives",
        "",
        "The paper's adaptive laws are continuous in time. "
        "Our default computes their drives at each "
        "0.1 s sample and holds them, as a digital controller would (`ppc.adaptive_drive: held`); "
        "`continuous` evaluates them from the live state inside the integrator (the force stays a "
        "0.1 s hold in both). The same runs under both readings:",
        "",
        drive_markdown(drives),
        "",
        "## The paper-orbit campaign",
        "",
        "```",
        format_summary(summary),
        "```",
        "",
        "![envelopes](campaign-paper-orbit/envelopes.png)",
        "",
        "## Figures",
        "",
        "paper-orbit (Fig. 9): ![paper-orbit](paper-orbit.png)",
        "",
        "paper-orbit-literal: ![literal](paper-orbit-literal.png)",
        "",
        "air-bearing (Fig. 11, 12): ![path](air-bearing-path.png) ![error](air-bearing-error.png)",
        "",
    ]
    return "\n".join(lines)


def _bias_campaigns(out, orbit_tuned, campaign_runs, executor, log):
    """The campaigns of ppc-ff-bias's table: {label: (summary, {controller: gains}, target)}
    (_bias_rows); orbit_tuned: the summary of the paper-orbit campaign with tuned gains."""

    def config(name, overlays=()):
        return load_campaign_config(
            package_file("campaigns", f"{name}.yaml"), load_scenario(name, overlays)
        )

    def fly(folder, name, controllers, runs, overlays=()):
        log(f"  campaign {folder}, {runs} runs x {len(controllers)} controllers")
        return _campaign(
            out / folder, config(name, overlays), controllers, runs, executor, log, name
        )

    table_tuned = fly(
        "campaign-air-bearing-tuned",
        "air-bearing",
        ["ppc-ff-bias", "pid"],
        campaign_runs,
        BIAS_TUNED_FILES["air-bearing"],
    )
    table = fly("campaign-air-bearing", "air-bearing", ["ppc-ff"], campaign_runs)
    orbit_bias = fly(
        "campaign-paper-orbit-bias",
        "paper-orbit",
        ["ppc-ff-bias"],
        campaign_runs,
        BIAS_TUNED_FILES["paper-orbit"],
    )
    pwm = fly(
        "campaign-orbit-pwm",
        "orbit-pwm",
        ["ppc-ff-bias", "ppc-ff", "pid"],
        min(campaign_runs, ORBIT_PWM_RUNS),
        BIAS_TUNED_FILES["orbit-pwm"],
    )
    at_most = "no breach; median and max at most {}'s"
    return {
        "air-bearing (tuned)": (
            table_tuned,
            {"ppc-ff-bias": "tuned", "pid": "tuned"},
            ("ppc-ff-bias", "pid", at_most.format("the tuned PID"), True),
        ),
        "air-bearing": (table, {"ppc-ff": "preset"}, None),
        "paper-orbit (tuned)": (
            {
                **orbit_bias,
                "controllers": {**orbit_tuned["controllers"], **orbit_bias["controllers"]},
            },
            {"ppc-ff-bias": "tuned", "ppc-ff": "tuned", "pid": "tuned"},
            ("ppc-ff-bias", "ppc-ff", at_most.format("ppc-ff"), True),
        ),
        "orbit-pwm": (
            pwm,
            {"ppc-ff-bias": "preset", "ppc-ff": "preset", "pid": "tuned"},
            ("ppc-ff-bias", "ppc-ff", at_most.format("ppc-ff"), True),
        ),
    }


def _compare_section(compare):
    """The report page's comparison: the table (compute per sample is `ppc-drake bench`'s, in
    the project README) and the recommendation."""
    return "\n".join(
        [
            "",
            "## The controllers an engineer would pick instead",
            "",
            "Each scenario's campaign flies every controller with the preset's gains on the "
            "same draws (docs/mpc-cbf.md). The QP's compute per sample is measured by "
            "`ppc-drake bench`.",
            "",
            *table_lines(COMPARE_HEADER, comparison_rows(compare, {})),
            "",
            *recommendation(compare),
            "",
        ]
    )


def _compare_campaigns(out, compare_runs, executor, log):
    """{scenario: summary} of the comparison's campaigns (studies/alternatives.py): every
    compared controller with the preset's gains, on the same draws, compare_runs of them. A
    later report with more resumes them."""
    summaries = {}
    for name in COMPARE_SCENARIOS:
        log(
            f"  campaign campaign-{name}-compare, {compare_runs} runs x {len(COMPARED)} controllers"
        )
        config = load_campaign_config(
            package_file("campaigns", f"{name}.yaml"), load_scenario(name)
        )
        summaries[name] = _campaign(
            out / f"campaign-{name}-compare",
            config,
            list(COMPARED),
            compare_runs,
            executor,
            log,
            name,
        )
    return summaries


def refuse_if_code_changed(made):
    """CodeChanged if the package's sources differ from `made` (provenance() at the report's
    start), read afresh: an edit during the report's hours would mix two codes' results."""
    source_hash.cache_clear()
    now = provenance()["source"]
    if now != made["source"]:
        raise CodeChanged(
            f"the package changed while the report ran (source {made['source']} at its start, "
            f"{now} now): its results would mix two codes, so report.json and its page are not "
            "written; the figures and folders it wrote are this run's, and `report --check` "
            "says stale until the report is rerun"
        )


def build_report(
    out_dir, *, campaign_runs=100, compare_runs=100, deep_runs=1000, executor=Executor(), log=print
):
    """Run what the report needs and write out_dir/README.md, report.json and the figures;
    compare_runs sizes the comparison's campaigns, deep_runs the batched corridor campaign."""
    try:
        example = resolve_controller(EXAMPLE_PLUGIN).name
    except PluginError as err:
        raise PluginError(f"{err} (run the report from the repository's root)") from None
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    # What made the report is the code at its start: an edit during its hours would otherwise
    # stamp the old code's results with the new hash (checked again at the end).
    made = provenance()
    # The paper's claims' runs; the MPC and the filtered controllers fly in the comparison's
    # campaigns below.
    flown = (*(c for c in CONTROLLERS if c != "mpc" and c not in FILTERED), EXAMPLE_PLUGIN)
    orbit, orbit_results, orbit_m = _runs("paper-orbit", flown, log)
    plot_tracking_error(
        {k: orbit_results[k] for k in ("ppc", "pid")},
        out / "paper-orbit.png",
        scenario=orbit,
        title="paper-orbit, seed 0",
    )
    literal, literal_results, literal_m = _runs("paper-orbit-literal", flown, log)
    plot_tracking_error(
        {k: literal_results[k] for k in ("ppc", "pid")},
        out / "paper-orbit-literal.png",
        scenario=literal,
        title="paper-orbit-literal, seed 0",
    )
    log(f"  campaign paper-orbit, {campaign_runs} runs x {len(flown)} controllers")
    config = load_campaign_config(CAMPAIGN_FILE, load_scenario("paper-orbit"))
    summary = _campaign(out / "campaign-paper-orbit", config, flown, campaign_runs, executor, log)
    # The corridor claim over ten times the runs, flown by the batched engine: its controllers
    # only (the plug-in and ppc-ff-bias's filter fly alone, at several times the cost).
    log(f"  campaign paper-orbit, {deep_runs} runs x {len(DEEP_CONTROLLERS)} controllers, batched")
    deep = _campaign(
        out / "campaign-paper-orbit-deep", config, DEEP_CONTROLLERS, deep_runs, executor, log
    )
    table, table_results, table_m = _runs("air-bearing", flown, log)
    shown = {k: table_results[k] for k in ("ppc", "pid")}
    plot_tracking_error(
        shown, out / "air-bearing-error.png", scenario=table, title="air-bearing, seed 0"
    )
    plot_planar_path(shown, out / "air-bearing-path.png", title="air-bearing, seed 0")
    _, _, pwm_m = _runs("orbit-pwm", ("ppc", "pid", EXAMPLE_PLUGIN), log)
    _, _, towing_m = _runs("towing", ("pid", EXAMPLE_PLUGIN), log, truss=0)
    log(f"  campaign paper-orbit with tuned gains, {campaign_runs} runs x 2 controllers")
    tuned_config = load_campaign_config(CAMPAIGN_FILE, load_scenario("paper-orbit", TUNED_FILES))
    tuned = _campaign(
        out / "campaign-paper-orbit-tuned",
        tuned_config,
        ["ppc-ff", "pid"],
        campaign_runs,
        executor,
        log,
    )
    bias_campaigns = _bias_campaigns(out, tuned, campaign_runs, executor, log)
    compare = _compare_campaigns(out, compare_runs, executor, log)
    log("  design choices: the RBF grid and the two adaptive-drive readings")
    choice_rows = run_studies(out / "design-choices.csv", executor, log)
    rbf, drives = rbf_table(choice_rows), drive_table(choice_rows)

    rows = [
        *_paper_orbit_claims(
            orbit_m, literal_m, summary, campaign_runs, _dispersion_words(config), deep
        ),
        *_air_bearing_claims(table_results, table_m),
        *_orbit_pwm_rows(pwm_m),
    ]
    beyond = _beyond_rows(summary, tuned, table_m, campaign_runs)
    by_preset = {
        "paper-orbit": orbit_m,
        "paper-orbit-literal": literal_m,
        "air-bearing": table_m,
        "orbit-pwm": pwm_m,
    }
    assumption_rows = [
        _assumption_row(f"{name} / {controller}", m)
        for name, runs in by_preset.items()
        for controller, m in runs.items()
        if controller != example  # its own table below
    ]
    plugin_rows = _plugin_rows(
        example, {**by_preset, "towing (truss 0)": towing_m}, summary, campaign_runs
    )
    bias_rows = _bias_rows(bias_campaigns)
    page = _page(rows, beyond, assumption_rows, rbf, drives, summary, tuned, plugin_rows, bias_rows)
    refuse_if_code_changed(made)
    write_text(out / "README.md", page + _compare_section(compare))
    write_json(
        out / "report.json",
        {
            "provenance": made,
            "versions": versions(),
            "headline": _headline(summary, tuned, literal_m, table_m),
            "rbf_design": rbf_json(rbf),
            "assumptions": [dict(zip(ASSUMPTION_HEADER, r)) for r in assumption_rows],
            "adaptive_drive": {d: list(r.values()) for d, r in drives.items()},
            "claims": [dict(zip(("claim", "tested_by", "measured", "verdict"), r)) for r in rows],
            "beyond_the_paper": [
                dict(zip(("target", "tested_by", "measured", "result"), r)) for r in beyond
            ],
            "campaign": summary,
            "campaign_deep": deep,
            "campaign_tuned": tuned,
            "plugin_example": [dict(zip(PLUGIN_HEADER, r)) for r in plugin_rows],
            "bias": [dict(zip(BIAS_HEADER, r)) for r in bias_rows],
            "bias_campaigns": {label: c[0] for label, c in bias_campaigns.items()},
            "compare_campaigns": compare,
            "recommendation": recommendation(compare),
        },
    )
    return out / "README.md"
