"""The numbers of the project README, generated from the files the commands wrote.

Each generated block sits between two marker comments,

    <!-- begin generated: NAME -->
    ...
    <!-- end generated: NAME -->

and is rendered from report/report.json (written by `ppc-drake report`), report/bench.json
(`ppc-drake bench --out report/bench.json`), report/towing/summary.json
(`ppc-drake simulate towing --out report/towing`) and the tuned PID's towing study and the walk
studies (the commands are in the README beside their blocks). `ppc-drake report --readme`
rewrites the blocks; a test checks that the committed README equals what the committed files
give.
"""

import csv
import json
import re
from pathlib import Path

from ppc_drake.output.markdown import table
from ppc_drake.simulation.run_status import INVALID, NOT_KEPT, OK
from ppc_drake.studies.alternatives import (
    COMPARE_HEADER,
    COMPARED,
    comparison_rows,
    event_words,
    towing_recommendation,
)
from ppc_drake.studies.design_choices import row_outcome
from ppc_drake.studies.verdicts import (
    TABLE_ERROR_M,
    about_verdict,
    outcome,
    outside_assumptions,
    same_as_full_law_verdict,
    single_run_corridor_verdict,
)

BLOCK = re.compile(
    r"(<!-- begin generated: (?P<name>[\w-]+) -->\n)"
    r"(?P<body>.*?)(<!-- end generated: (?P=name) -->)",
    re.S,
)


def _mm(value):
    return f"{1000 * value:.1f}" if value is not None else "none"


def _axes_mm(values):
    """Per-axis values (m) as "x / y / z" in mm, or "none" for a run without them."""
    return " / ".join(_mm(v) for v in values) if values else "none"


def headline(report):
    """The README's headline bullets."""
    h = report["headline"]
    c, t, lit, ab = h["campaign"], h["tuned_campaign"], h["literal"], h["air_bearing"]
    ppc, pid = c["ppc"], c["pid"]
    low, high = ppc["breach_or_stall_rate_95ci"]
    lines = [
        f"- In a {h['campaign_runs']}-run paper-orbit campaign (dispersions in "
        "`ppc_drake/scenario/campaigns/paper-orbit.yaml`), the tuned PPC: "
        f"{ppc['ok']} of {ppc['simulated']} runs ok, {ppc['breached']} breached, "
        f"{ppc['stalled']} stalled, "
        f"{ppc['failed']} failed; the breach-or-stall rate's 95 % Wilson interval is "
        f"{100 * low:.1f}–{100 * high:.1f} %.",
        f"- Its median steady max|e| is {_mm(ppc['median_steady_max_abs_error_m'])} mm "
        "against PID's "
        f"{_mm(pid['median_steady_max_abs_error_m'])} mm "
        f"({pid['median_steady_max_abs_error_m'] / ppc['median_steady_max_abs_error_m']:.1f}x).",
        f"- The paper's printed gains: {outcome(lit['ppc'], digits=2)}.",
        f"- Ablations with the paper's gains: PPC only {outcome(lit['ppc-only'], digits=2)}, "
        f"RBFNN only {outcome(lit['rbfnn-only'], digits=2)}, "
        f"the full law {outcome(lit['ppc'], digits=2)}. With ours, "
        "campaign medians: "
        f"PPC only {_mm(c['ppc-only']['median_steady_max_abs_error_m'])} mm, RBFNN only "
        f"{_mm(c['rbfnn-only']['median_steady_max_abs_error_m'])} mm, full law "
        f"{_mm(ppc['median_steady_max_abs_error_m'])} mm.",
        f"- On the air-bearing table, over t ≥ {ab['ppc']['steady_from_s']:g} s: PPC "
        f"{_axes_mm(ab['ppc']['steady_max_abs_error_m'])} mm on x / y "
        f"(the paper: about 5 mm); the same PID with the same camera "
        f"{_axes_mm(ab['pid']['steady_max_abs_error_m'])} mm. "
        "Both with our Kalman filter fed the commanded force: under other estimators, see "
        "[the estimator table](#air-bearing-paper-section-6).",
        f"- ppc-ff (ours, tuned): median {_mm(t['ppc-ff']['median_steady_max_abs_error_m'])} mm "
        f"(p95 {_mm(t['ppc-ff']['p95_steady_max_abs_error_m'])} mm), {t['ppc-ff']['ok']} of "
        f"{t['ppc-ff']['simulated']} ok; "
        f"the tuned PID {_mm(t['pid']['median_steady_max_abs_error_m'])} mm.",
    ]
    return "\n".join(lines)


def claims(report):
    """The report's claims table, as the report has it."""
    return table(
        ("claim", "tested by", "measured", "verdict"),
        [(r["claim"], r["tested_by"], r["measured"], r["verdict"]) for r in report["claims"]],
    )


def beyond(report):
    """The report's beyond-the-paper targets."""
    return table(
        ("target", "tested by", "measured", "result"),
        [
            (r["target"], r["tested_by"], r["measured"], r["result"])
            for r in report["beyond_the_paper"]
        ],
    )


def rbf_design(report):
    """How the ablation verdicts fare over the RBF grid, and the literal breach per design."""
    grid = report["rbf_design"]
    lines = []
    for key, name in (("ppc_only_verdict", "PPC only"), ("rbfnn_only_verdict", "RBFNN only")):
        counts = {}
        for d in grid:
            counts[d[key]] = counts.get(d[key], 0) + 1
        lines.append(
            f"- {name}, over {len(grid)} designs: "
            + "; ".join(f"{v} ({k})" for v, k in counts.items())
            + "."
        )
    times = [
        d["literal"]["ppc"]["breach_t_s"]
        for d in grid
        if d["literal"]["ppc"]["breach_t_s"] is not None
    ]
    ends = {}
    for d in grid:
        ends[d["literal"]["ppc"]["status"]] = ends.get(d["literal"]["ppc"]["status"], 0) + 1
    how = (
        f"{next(iter(ends))} in every design"
        if len(ends) == 1
        else ", ".join(f"{status} in {k}" for status, k in ends.items())
        + f" of {len(grid)} designs"
    )
    lines.append(
        f"- The literal full law ends {how}"
        + (f"; its breach comes between {min(times):.1f} and {max(times):.1f} s." if times else ".")
    )
    return "\n".join(lines)


def adaptive_drive(report):
    """Held against continuous drives, per run of the comparison."""
    drives = report["adaptive_drive"]
    continuous = {(r["scenario"], r["controller"]): r for r in drives["continuous"]}
    rows = [
        (
            f"{r['scenario']} / {r['controller']}",
            row_outcome(r),
            row_outcome(continuous[(r["scenario"], r["controller"])]),
        )
        for r in drives["held"]
    ]
    return table(("run", "held drives (default)", "continuous drives"), rows)


def _records(rows, first_column):
    """A table of JSON records (dicts with the same keys, in column order)."""
    header = tuple(rows[0]) if rows else (first_column,)
    return table(header, [tuple(r[h] for h in header) for r in rows])


def assumptions(report):
    """The report's per-run assumptions table."""
    return _records(report["assumptions"], "run")


def _law_cost_line(u):
    """The law's arithmetic in numpy against its compiled copy, where the bench timed both (a
    bench.json older than the compiled law has neither)."""
    if "ppc_law_compiled_us" not in u:
        return ""
    return (
        f" The PPC law's arithmetic alone, at the same state: {u['ppc_law_numpy_us']:.0f} µs "
        f"in numpy (the reference), {u['ppc_law_compiled_us']:.1f} µs compiled with numba "
        f"({u['ppc_law_numpy_us'] / u['ppc_law_compiled_us']:.0f}x)."
    )


def _callback_cost_line(callbacks):
    """The per-step Python callbacks taken out in the bench's run (a bench.json older than the
    ablation has none)."""
    if not callbacks:
        return ""
    parts = [
        f"{name} {c['wall_s']['everything']:.2f} s, "
        f"{c['wall_s']['no corridor witness']:.2f} s without the witness, "
        f"{c['wall_s']['no run guard']:.2f} s without the guard, "
        f"{c['wall_s']['neither']:.2f} s without both ({c['rtf_with_neither']:,.0f}x real time)"
        for name, c in callbacks.items()
    ]
    return (
        "\n\nThe per-step Python callbacks (the corridor's witness, twice per step; the run "
        "guard, once), taken out in the same run (a timing only: such a run sees a breach only "
        f"at the sample the law refuses, and no stall): {'; '.join(parts)}."
    )


def bench(data):
    """The bench table, from bench.json."""
    rows = [
        (
            name,
            f"{r['wall_s']:.2f}",
            f"{r['rtf']:,.0f}",
            f"{r.get('steps', ''):,}" if r.get("steps") else "",
            r.get("status", ""),
        )
        for name, r in data["loops"].items()
    ]
    rows.append(
        (
            "floor (C++ systems only)",
            f"{data['floor']['wall_s']:.3f}",
            f"{data['floor']['rtf']:,.0f}",
            f"{data['floor'].get('steps', 0):,}",
            "",
        )
    )
    rows.append(
        (
            "peer (numpy RK4)",
            f"{data['peer']['wall_s']:.2f}",
            f"{data['peer']['rtf']:,.0f}",
            "",
            data["peer"].get("status", ""),
        )
    )
    m = data["machine"]
    head = (
        f"{m['cpu']}, Python {m['python']}, drake {m['drake']}, "
        f"{data['duration_s']:g} s simulated per "
        f"loop, best of {data['repeats']}.\n\n"
    )
    targets = "\n".join(
        f"- {'met' if ok else '**missed**'}: {name}" for name, ok in data["targets"].items()
    )
    r, u, mem = data["ratios"], data["unit_costs_us"], data["memory"]
    ratios = (
        f"\n\nRatios in the same run: paper-orbit PPC / floor {r['ppc_over_floor']:.1f}, "
        f"peer / paper-orbit PPC {r['peer_over_ppc']:.2f}. One update through Drake's event path: "
        f"PPC {u['ppc_update_us']:.0f} µs, PID {u['pid_update_us']:.0f} µs; one plant derivative "
        f"{u['plant_derivative_us']:.1f} µs.{_law_cost_line(u)} "
        f"Peak RSS: {mem['one_run']['after_first_mib']:.0f} MiB "
        f"after one {mem['one_run']['duration_s']:g} s run; "
        f"{mem['campaign']['after_first_mib']:.0f} → "
        f"{mem['campaign']['after_last_mib']:.0f} MiB over {mem['campaign']['runs']} runs on one "
        "Diagram."
    ) + _callback_cost_line(data.get("callbacks"))
    c = data["campaign"]
    one, batched = c["one_run_per_task"], c["batched"]
    ratios += (
        f"\n\nThe paper-orbit campaign ({c['runs']} {c['controller']} runs, "
        f"{c['duration_s']:g} s each, all cores): {one['runs_per_minute']:.0f} runs per minute "
        f"one run per task, {batched['runs_per_minute']:.0f} in batches of {batched['batch']} "
        f"({c['speedup']:.1f}x); CPU per batched run {batched['worker_cpu_s_per_run']:.3f} s, "
        f"{r['campaign_cpu_per_run_over_floor']:.2f}x the floor run's.\n\nTargets:\n\n"
    )
    return (
        head
        + table(("loop", "wall (s)", "x real time", "integrator steps", "status"), rows)
        + ratios
        + targets
    )


# The campaigns `ppc-drake report` flies, one folder each (studies/report.py names them; a
# test checks that the committed report has no other).
REPORT_CAMPAIGNS = tuple(
    f"campaign-{name}"
    for name in (
        "paper-orbit",
        "paper-orbit-deep",
        "paper-orbit-tuned",
        "paper-orbit-bias",
        "air-bearing",
        "air-bearing-tuned",
        "orbit-pwm",
        "paper-orbit-compare",
        "air-bearing-compare",
        "orbit-pwm-compare",
    )
)
CAMPAIGN_FILES = tuple(f"{c}/summary.json" for c in REPORT_CAMPAIGNS)
# What the report's time is measured against: 1000 runs per controller in every campaign, on
# the 2 cores of the machines it is developed on, within 5 minutes.
TARGET_RUNS, TARGET_CORES, TARGET_WALL_S = 1000, 2, 300.0


def report_cost(files):
    """What each of the report's campaigns cost in run time (each summary's runs and their
    mean wall time) and what 1000 runs per controller would cost on 2 cores at that rate."""
    rows, total_s, target_s = [], 0.0, 0.0
    for name, path in zip(REPORT_CAMPAIGNS, CAMPAIGN_FILES):
        summary = files[path]
        flown = [
            (c["simulated"], c["mean_wall_time_s"])
            for c in summary["controllers"].values()
            if c["simulated"] and c["mean_wall_time_s"] is not None
        ]
        spent = sum(n * wall for n, wall in flown)
        at_target = sum(TARGET_RUNS * wall for _, wall in flown)
        total_s, target_s = total_s + spent, target_s + at_target
        walls = [wall for _, wall in flown]
        rows.append(
            (
                name,
                f"{len(summary['controllers'])} x {summary['runs']}",
                f"{spent / 60:,.1f}",
                f"{min(walls):.2f}-{max(walls):.2f}" if walls else "-",
                f"{at_target / TARGET_CORES / 3600:,.1f}",
            )
        )
    header = (
        "campaign",
        "controllers x runs",
        "run time (min, summed)",
        "wall per run (s, mean per controller)",
        f"at {TARGET_RUNS} runs per controller on {TARGET_CORES} cores (h)",
    )
    wall_s, target_wall_s = total_s / TARGET_CORES, target_s / TARGET_CORES
    return "\n".join(
        [
            table(header, rows),
            "",
            f"In all, {total_s / 3600:.1f} h of runs, about {wall_s / 3600:.1f} h of wall time on "
            f"{TARGET_CORES} cores; at {TARGET_RUNS} runs per controller, "
            f"{target_wall_s / 3600:,.1f} h, {target_wall_s / TARGET_WALL_S:,.0f}x the target of "
            f"{TARGET_WALL_S / 60:.0f} minutes. A batched run's wall time is its batch's shared "
            "out (docs/batch.md); the others are each run's own, two at a time.",
        ]
    )


# The towing study flies every controller with the preset's gains; the tuned PID is the same
# spread flown again with its overlay (ppc_drake/scenario/tuned/towing-pid.yaml), and the
# barrier-filtered controllers and the MPC each fly it on their own (report/studies.sh).
TOWING_ALTERNATIVES = ("pid-cbf", "ppc-ff-cbf", "mpc")
TOWING_PRESET, TOWING_TUNED_PID = "towing/summary.json", "towing-pid-tuned/summary.json"
ALTERNATIVE_FILES = {c: f"towing-{c}/summary.json" for c in TOWING_ALTERNATIVES}
TOWING_FILES = (TOWING_PRESET, TOWING_TUNED_PID, *ALTERNATIVE_FILES.values())


def _towing_controllers(files):
    """(the preset study's, the tuned PID's) per-controller summaries."""
    return files[TOWING_PRESET]["controllers"], files[TOWING_TUNED_PID]["controllers"]


def _towing_entries(files):
    """{controller: summary}: the towing study's with the preset's gains, the tuned PID's
    ("pid (tuned)") and the alternatives', in the towing table's order."""
    preset, tuned = _towing_controllers(files)
    alternatives = {c: files[f]["controllers"][c] for c, f in ALTERNATIVE_FILES.items()}
    return {**preset, "pid (tuned)": tuned["pid"], **alternatives}


def towing(files):
    """The towing study's per-controller summary, then the tuned PID's and the alternatives'."""
    rows = []
    for name, s in _towing_entries(files).items():
        clearance = (
            f"{s['min_clearance_m']:.3f} m"
            if s["min_clearance_m"] is not None
            else "none flew to the end"
        )
        steady = (
            _mm(s["median_steady_max_abs_error_m"]) + " mm"
            if s["median_steady_max_abs_error_m"]
            else "none"
        )
        rows.append(
            (
                name,
                s["trusses"],
                s["ok"],
                s["breached"],
                s["stalled"],
                s["failed"],
                clearance,
                steady,
                _grams(s.get("median_propellant_kg")),
                event_words(name, s),
            )
        )
    return table(
        (
            "controller",
            "trusses",
            "ok",
            "breached",
            "stalled",
            "failed",
            "worst clearance (runs that flew to the end)",
            "median steady max|e|",
            "median propellant (same runs)",
            "QP or filter samples",
        ),
        rows,
    )


def _towing_bias_rows(preset, tuned, header):
    """The towing spread's rows of the bias table, in its columns: ppc-ff-bias and ppc-ff with
    the preset's gains, and the PID tuned on towing. Target: the spread kept, as ppc-ff."""
    entries = (
        ("ppc-ff-bias (preset)", preset["ppc-ff-bias"]),
        ("ppc-ff (preset)", preset["ppc-ff"]),
        ("pid (tuned)", tuned["pid"]),
    )
    rows = []
    for words, s in entries:
        target = result = "-"
        if words.startswith("ppc-ff-bias"):
            target = "every truss kept, as ppc-ff; error and propellant against ppc-ff's"
            result = "met" if s["ok"] == s["trusses"] else "**missed**"
        steady = s["median_steady_max_abs_error_m"]
        cells = (
            f"towing spread, {s['trusses']} trusses",
            words,
            f"{s['breached']} breached, {s['stalled']} stalled, {s['failed']} failed of "
            f"{s['trusses']}",
            f"{1000 * steady:.2f} / - (median of the runs that flew the hold)" if steady else "-",
            _grams(s.get("median_propellant_kg"), " of propellant (median, whole transfers)"),
            target,
            result,
        )
        rows.append(dict(zip(header, cells)))
    return rows


BIAS_FILES = ("report.json", *TOWING_FILES)


def bias(files):
    """ppc-ff-bias against the tuned PID and ppc-ff (report.json "bias"), and on the towing
    spread (the towing study and the tuned PID's spread)."""
    rows = files["report.json"]["bias"]
    preset, tuned = _towing_controllers(files)
    return _records([*rows, *_towing_bias_rows(preset, tuned, tuple(rows[0]))], "")


def plugin_example(report):
    """The example plug-in's table (report.json "plugin_example")."""
    return _records(report["plugin_example"], "scenario")


# ppc-ff-bias's walk at a tenth, the rule's value and ten times it: (label, folder suffix). The
# folders are the ones the README's commands write; the rule's towing spread is the towing study.
WALKS = (("0.1x", "0.1x"), ("1x (the rule)", "1x"), ("10x", "10x"))


def _walk_file(scenario, suffix):
    if scenario == "towing":
        return "towing/summary.json" if suffix == "1x" else f"walk/towing-{suffix}/summary.json"
    return f"walk/{scenario}-{suffix}/metrics.json"


WALK_FILES = tuple(_walk_file(s, x) for s in ("towing", "air-bearing") for _, x in WALKS)


# The MPC's weights report/studies.sh flies on orbit-pwm, seed 0: (effort weight R, fuel
# weight c in 1/N, the run's folder); the first is the preset's. And the same run by
# ppc-ff-bias, the comparison's most frugal on orbit-pwm, to set the MPC's beside.
MPC_WEIGHTS = (
    ("1e5", "0", "fuel/orbit-pwm-0"),
    ("1e5", "0.03", "fuel/orbit-pwm-0.03"),
    ("1e5", "0.3", "fuel/orbit-pwm-0.3"),
    ("1e4", "0", "fuel/orbit-pwm-effort-1e4"),
    ("1e6", "0", "fuel/orbit-pwm-effort-1e6"),
)
FUEL_PPC = "fuel/orbit-pwm-ppc-ff-bias/metrics.json"
FUEL_FILES = (*(f"{folder}/metrics.json" for _, _, folder in MPC_WEIGHTS), FUEL_PPC)


def _worst_mm(m):
    return 1000 * max(m["steady_max_abs_error_m"])


def fuel(files):
    """The MPC on orbit-pwm, seed 0, at each of MPC_WEIGHTS: what the corridor, the error and
    the propellant do, and how many samples took the QP (its time is bench's: these runs' wall
    times share the machine); then the trade against the preset's weights and ppc-ff-bias on
    the same run, in words."""
    rows = []
    for (effort, c, folder), name in zip(MPC_WEIGHTS, FUEL_FILES):
        m = files[name]["runs"]["mpc"]
        steady = m["steady_max_abs_error_m"]
        rows.append(
            (
                effort,
                c,
                outcome(m),
                _axes_mm(steady),
                f"{m['max_bound_ratio']:.3f}",
                f"{m['delivered_impulse_n_s']:.1f} N s",
                _grams(m.get("propellant_kg")),
                f"{m['qp_samples']} of {m['controller_samples']}",
                f"{m['slack_samples']} / {m['qp_failed_samples']}",
            )
        )
    header = (
        "effort weight R",
        "fuel weight (1/N)",
        "outcome",
        "steady max|e| x / y / z (mm)",
        "max |e|/e_h",
        "delivered impulse",
        "propellant",
        "samples solved by the QP",
        "slack / failed solves",
    )
    return "\n".join([table(header, rows), "", _fuel_trade(files)])


def _fuel_trade(files):
    """Each setting against the preset's, in words (the change of the delivered impulse and of
    the worst axis's steady max|e|), then the settings that kept the corridor against
    ppc-ff-bias on the same run."""
    runs = [files[name]["runs"]["mpc"] for name in FUEL_FILES[:-1]]
    ppc = files[FUEL_PPC]["runs"]["ppc-ff-bias"]
    if not all(m["steady_max_abs_error_m"] for m in (*runs, ppc)):
        return "A run did not fly its steady window: the trade is not measured."
    preset = runs[0]
    words = []
    for (effort, c, _), m in zip(MPC_WEIGHTS[1:], runs[1:]):
        impulse = m["delivered_impulse_n_s"] / preset["delivered_impulse_n_s"] - 1
        error = _worst_mm(m) / _worst_mm(preset) - 1
        text = (
            f"at R = {effort}, c = {c} the impulse changes by {100 * impulse:+.0f} % and the "
            f"worst axis's steady max|e| by {100 * error:+.0f} %"
        )
        if m["status"] != OK:
            # An MPC flies on after a breach; its saving was bought with the corridor.
            text += f", but the run did not keep the corridor ({outcome(m)})"
        words.append(text)
    kept = [m for m in runs if m["status"] == OK]
    least = min(m["delivered_impulse_n_s"] for m in kept)
    finest = min(_worst_mm(m) for m in kept)
    against = (
        f"On the same run ppc-ff-bias ({outcome(ppc)}) spent "
        f"{ppc['delivered_impulse_n_s']:.1f} N s with a worst steady max|e| of "
        f"{_worst_mm(ppc):.1f} mm; the MPC's settings that kept the corridor spent at least "
        f"{least:.1f} N s, and their best worst steady max|e| was {finest:.1f} mm."
    )
    return "Against the preset's weights, " + "; ".join(words) + ". " + against


# The estimators report/studies.sh estimator flies the air-bearing claims with, seed 0: (words,
# the runs' folder prefix). The first is the preset's, the one the claims table's verdicts rest
# on (docs/model.md §7.2); the others are the choices a user could have made instead.
ESTIMATORS = (
    ("Kalman filter fed the commanded force (the preset's)", "known-command"),
    ("the same filter, the force as process noise", "process-noise"),
    ("the force as process noise, process noise ten times", "process-noise-10x"),
    ("fed the force, process noise a tenth", "process-0.1x"),
    ("fed the force, process noise ten times", "process-10x"),
    ("the true state (no camera)", "true-state"),
)
ESTIMATOR_CONTROLLERS = ("ppc", "ppc-only", "rbfnn-only", "pid")
ABLATION_RUNS = ("ppc", "ppc-only", "rbfnn-only")


def _estimator_file(folder, controller):
    return f"estimator/{folder}-{controller}/metrics.json"


# The true state again with the fans' lag cut from 0.2 s to 0.01 s: whether the lag, not the
# estimator, is what the law's error with the true state comes from.
FAST_FANS = "estimator/true-state-fast-fans-ppc/metrics.json"
ESTIMATOR_FILES = (
    *(_estimator_file(folder, c) for _, folder in ESTIMATORS for c in ESTIMATOR_CONTROLLERS),
    FAST_FANS,
)
ESTIMATOR_CLAIMS = ("within e_h throughout", "about 5 mm after 1000 s", "the ablations")


def _saturated(m):
    entry = m["assumptions"].get("saturation")
    return f"{100 * entry['measure']:.0f} %" if entry else "-"


def estimator(files):
    """The air-bearing claims' verdicts (the corridor, about 5 mm, the ablations; as the claims
    table decides them) under each of ESTIMATORS, seed 0, with PID's error beside; then, per
    claim, the estimators whose verdict differs from the preset's, the assumptions the PPC runs
    broke, PID against PPC, and the true state with fans of a twentieth of the lag."""
    rows, verdicts, ppc_runs, pid_runs = [], [], [], []
    for words, folder in ESTIMATORS:
        m = {c: files[_estimator_file(folder, c)]["runs"][c] for c in ESTIMATOR_CONTROLLERS}
        ppc, pid = m["ppc"], m["pid"]
        ppc_runs.append(ppc)
        pid_runs.append(pid)
        found = (
            single_run_corridor_verdict(ppc),
            about_verdict(ppc, TABLE_ERROR_M),
            same_as_full_law_verdict({k: m[k] for k in ABLATION_RUNS}),
        )
        verdicts.append(found)
        rows.append(
            (
                words,
                f"{outcome(ppc)}; {ppc['max_bound_ratio']:.3f}",
                _axes_mm(ppc["steady_max_abs_error_m"]),
                _saturated(ppc),
                ", ".join(_ablation_cell(k, m[k]) for k in ABLATION_RUNS[1:]),
                *found,
                _axes_mm(pid["steady_max_abs_error_m"]) + f" ({outcome(pid)})",
            )
        )
    header = (
        "estimator",
        "PPC: outcome; max |e|/e_h",
        "PPC steady max|e| x / y (mm)",
        "PPC samples saturating the fans",
        "ablations: worst axis's steady max|e| (mm)",
        *(f"verdict: {c}" for c in ESTIMATOR_CLAIMS),
        "PID steady max|e| x / y (mm)",
    )
    words = []
    for i, claim in enumerate(ESTIMATOR_CLAIMS):
        preset = verdicts[0][i]
        other = [f"{ESTIMATORS[k][0]}: {v[i]}" for k, v in enumerate(verdicts) if v[i] != preset]
        words.append(
            f"- {claim}: with the preset's estimator {preset}; "
            + ("the same under every other estimator flown" if not other else "; ".join(other))
            + "."
        )
    broken = outside_assumptions(ppc_runs).removeprefix("; ")
    words.append(f"- The PPC runs were {broken}." if broken else "- Every PPC run held them.")
    words.append(_pid_against_ppc(ppc_runs, pid_runs))
    fast = files[FAST_FANS]["runs"]["ppc"]
    words.append(
        "- The true state with the fans' lag cut to 0.01 s: PPC "
        f"{outcome(fast)}, steady max|e| "
        f"{_axes_mm(fast['steady_max_abs_error_m'])} mm, "
        f"{_saturated(fast)} of its samples saturating the fans."
    )
    return "\n".join([table(header, rows), "", *words])


# The table's comparison campaign's rows (report/campaign-air-bearing-compare/results.csv), split
# by whether a controller's command exceeded the fans on more than half of the run's samples:
# whether keeping the corridor depends on the drawn mass through that saturation. For the
# controllers whose command the fans clip (the filtered ones and the MPC clip their own).
SATURATION_ROWS = "campaign-air-bearing-compare/results.csv"
SATURATION_CONTROLLERS = ("ppc-ff", "ppc-ff-bias", "pid")
SATURATING = 0.5


def _mass_group(rows):
    if not rows:
        return "none"
    masses = [float(r["drawn:table.mass_kg"]) for r in rows]
    lost = sum(r["status"] in NOT_KEPT for r in rows)
    return f"{len(rows)}: {min(masses):.1f}-{max(masses):.1f} kg, {lost} not kept"


def mass_saturation(rows):
    """Per controller of SATURATION_CONTROLLERS: its runs that saturated the fans on more than
    half of their samples and the others, each with its drawn masses and how many did not keep
    the corridor (runs without a recorded fraction are counted apart)."""
    table_rows = []
    for controller in SATURATION_CONTROLLERS:
        mine = [r for r in rows if r["controller"] == controller and r["status"] != INVALID]
        if not mine:
            continue
        known = [r for r in mine if r["saturated_fraction"] not in ("", None)]
        saturating = [r for r in known if float(r["saturated_fraction"]) > SATURATING]
        others = [r for r in known if float(r["saturated_fraction"]) <= SATURATING]
        unknown = len(mine) - len(known)
        table_rows.append(
            (
                controller,
                str(len(mine)) + (f" ({unknown} without a recorded fraction)" if unknown else ""),
                _mass_group(saturating),
                _mass_group(others),
            )
        )
    header = (
        "controller",
        "runs",
        "saturating the fans on more than half the samples: runs, masses, not kept",
        "the others: runs, masses, not kept",
    )
    return table(header, table_rows)


def _ablation_cell(name, m):
    steady = m["steady_max_abs_error_m"]
    kept = "" if m["status"] == OK else f" ({outcome(m)})"
    return f"{name} {_mm(max(steady))}{kept}" if steady else f"{name} {outcome(m)}"


def _pid_against_ppc(ppc_runs, pid_runs):
    """In words: under how many estimators PID's worst axis is below PPC's, of those where both
    kept the corridor (and so flew their steady window); one run of each per estimator."""
    both = [
        max(pid["steady_max_abs_error_m"]) < max(ppc["steady_max_abs_error_m"])
        for ppc, pid in zip(ppc_runs, pid_runs)
        if ppc["status"] == pid["status"] == OK
    ]
    return (
        f"- PID against PPC: PID's worst axis is below PPC's under {sum(both)} of the "
        f"{len(both)} estimators where both kept the corridor."
    )


def _grams(kg, words=""):
    return f"{1000 * kg:.0f} g{words}" if kg is not None else "-"


def walk(files):
    """ppc-ff-bias with its bias walk varied: the towing spread and the tuned table, seed 0."""
    rows = []
    for label, x in WALKS:
        s = files[_walk_file("towing", x)]["controllers"]["ppc-ff-bias"]
        rows.append(
            (
                "towing spread",
                label,
                f"{s['ok']} of {s['trusses']} ok, {s['breached']} breached, "
                f"{s['stalled']} stalled, {s['failed']} failed",
                _mm(s["median_steady_max_abs_error_m"])
                + " (median of the runs that flew the hold)",
                _grams(s.get("median_propellant_kg"), " (median, whole transfers)"),
            )
        )
    for label, x in WALKS:
        m = files[_walk_file("air-bearing", x)]["runs"]["ppc-ff-bias"]
        steady = m["steady_max_abs_error_m"]
        rows.append(
            (
                "air-bearing, tuned, seed 0",
                label,
                outcome(m),
                _axes_mm(steady),
                f"{m['delivered_impulse_n_s']:.0f} N s",
            )
        )
    return table(("scenario", "walk", "outcome", "steady max|e| (mm)", "spent"), rows)


def _failed_solves(cost):
    """The bench's replayed solves that failed, in words ("" from a bench that did not count)."""
    if "failed_samples" not in cost["qp"]:
        return ""
    return (
        f" Of its {cost['replayed_samples']} samples solved again, the QP failed on "
        f"{cost['qp']['failed_samples']}, the default path on "
        f"{cost['with_shortcut']['failed_samples']}."
    )


def alternatives(files):
    """The comparison of every controller per scenario (report.json's campaigns, bench.json's
    compute per sample) and the recommendation the report made from the same campaigns."""
    report, bench_data = files["report.json"], files["bench.json"]
    costs = bench_data.get("qp_costs", {})
    rows = comparison_rows(report["compare_campaigns"], costs)
    # A bench before the clock was recorded timed wall time.
    clocks = sorted({c.get("clock", "wall time") for c in costs.values()}) or ["-"]
    note = [
        "The MPC's compute column is the QP solved at every sample of a bench run "
        f"(`report/bench.json`, in {' and '.join(clocks)}); the filtered controllers' is the "
        "barrier filter's alone, on the same samples. The controller itself solves the QP only "
        "where the unconstrained "
        "(LQR) plan would break a constraint and, with thrust limits, so would the plan under "
        "the limits alone (docs/mpc-cbf.md), its default:"
    ] + [
        f"- {scenario}: the QP was needed on {c['qp_samples']} of {c['samples']} samples; "
        f"with that shortcut a sample takes {c['with_shortcut']['median_ms']:.2f} ms median, "
        f"{c['with_shortcut']['worst_ms']:.2f} ms worst." + _failed_solves(c)
        for scenario, c in costs.items()
    ]
    recommended = [*report["recommendation"], towing_recommendation(_towing_entries(files))]
    return "\n".join([table(COMPARE_HEADER, rows), "", *note, "", *recommended])


# The falsification study (report/falsify.sh): every compared controller and the paper's law,
# on each scenario with a search file, one folder each. A search not run is a row that says so
# (OPTIONAL), so the table shows which are missing rather than failing.
FALSIFIED = ("ppc", *COMPARED)
FALSIFIED_SCENARIOS = ("paper-orbit", "air-bearing", "orbit-pwm")
FALSIFY_FILES = tuple(
    f"falsify/{s}-{c}/summary.json" for s in FALSIFIED_SCENARIOS for c in FALSIFIED
)

OPTIONAL = frozenset(FALSIFY_FILES)
# A search writes its summary.json when it ends: a folder without one was not searched, or its
# search did not finish (a rerun of report/falsify.sh resumes it).
NO_SEARCH = "no summary: not searched, or not finished"


def _monte_carlo(report, scenario, controller):
    """(runs, not kept, worst robustness) of the controller's Monte Carlo on the scenario: the
    comparison's campaign, or for the paper's law the paper-orbit campaign; None if none."""
    compare = report["compare_campaigns"].get(scenario, {})
    entry = compare.get("controllers", {}).get(controller)
    if entry is None and scenario == "paper-orbit":
        entry = report["campaign"]["controllers"].get(controller)
    if entry is None:
        return None
    return (
        entry["simulated"],
        entry["breached"] + entry["stalled"] + entry["failed"],
        entry.get("worst_robustness"),
    )


def _mc_text(mc):
    """A Monte Carlo's cell: its runs, those not kept and its worst robustness."""
    if mc is None:
        return "no campaign"
    worst = "-" if mc[2] is None else f"{mc[2]:.3f}"
    return f"{mc[0]} runs, {mc[1]} not kept, worst {worst}"


def _lowest(m):
    """A search method's lowest robustness, with the evaluation and the first violation."""
    if m["best_robustness"] is None:
        return "none scored"
    text = f"{m['best_robustness']:.3f} (evaluation {m['best_evaluation']})"
    if m["first_violation"] is not None:
        text += f"; {m['violations']} violations, the first at evaluation {m['first_violation']}"
    return text + ("" if m["complete"] else " (partial)")


def falsification(files):
    """Per scenario and controller: the Monte Carlo's worst robustness beside the lowest that
    CMA-ES and the random search found at the same budget, and the worst case."""
    report = files["report.json"]
    rows = []
    for scenario in FALSIFIED_SCENARIOS:
        for controller in FALSIFIED:
            summary = files[f"falsify/{scenario}-{controller}/summary.json"]
            mc = _monte_carlo(report, scenario, controller)
            if summary is None:
                rows.append((scenario, controller, _mc_text(mc), "-", NO_SEARCH, "-", "-"))
                continue
            worst = summary["worst"]
            case = "-"
            if worst is not None:
                case = f"{worst['status']} ({worst['method']} {worst['evaluation']})"
                if worst["status"] == "ok" and worst.get("max_bound_ratio_t_s") is not None:
                    case += f", largest |e|/e_h at t = {worst['max_bound_ratio_t_s']:g} s"
                if worst["at_edge"]:
                    case += f"; {len(worst['at_edge'])} of its values at a range's end"
            rows.append(
                (
                    scenario,
                    controller,
                    _mc_text(mc),
                    summary["budget"],
                    _lowest(summary["methods"]["cma"]),
                    _lowest(summary["methods"]["random"]),
                    case,
                )
            )
    return table(
        (
            "scenario",
            "controller",
            "Monte Carlo (campaign)",
            "budget per method",
            "CMA-ES: lowest robustness",
            "random search: lowest robustness",
            "worst case found",
        ),
        rows,
    )


def _worst_text(worst):
    """What a search's worst case did: kept the corridor (and where it came closest) or not."""
    if worst["status"] == "ok":
        return f"kept, largest |e|/e_h at t = {worst['max_bound_ratio_t_s']:g} s"
    if worst["breach_t_s"] is not None:
        return f"{worst['status']} at t = {worst['breach_t_s']:g} s"
    return worst["status"]


def falsification_worst(files):
    """Which searches found a violation, and each search's worst case: what it did, the values
    it sits at a range's end of, and the command that reruns it."""
    searched, violated, rows = 0, [], []
    for scenario in FALSIFIED_SCENARIOS:
        for controller in FALSIFIED:
            summary = files[f"falsify/{scenario}-{controller}/summary.json"]
            if summary is None:
                continue
            searched += 1
            methods = summary["methods"]
            if any(m["violations"] for m in methods.values()):
                violated.append(
                    f"{scenario} {controller} ("
                    + ", ".join(
                        f"{name} {m['violations']} of {m['evaluations']}"
                        for name, m in methods.items()
                    )
                    + ")"
                )
            worst = summary["worst"]
            if worst is None:
                rows.append((scenario, controller, "none scored", "-", "-", "-"))
                continue
            rows.append(
                (
                    scenario,
                    controller,
                    _worst_text(worst),
                    f"{worst['robustness']:.3f}",
                    "; ".join(worst["at_edge"]) or "none",
                    f"`{worst['rerun']}`",
                )
            )
    lines = [
        f"Searches run: {searched} of {len(FALSIFIED_SCENARIOS) * len(FALSIFIED)}. "
        + (
            "A violation (breach, stall or failure) was found in: " + "; ".join(violated) + "."
            if violated
            else "None found a violation."
        ),
        "",
        table(
            (
                "scenario",
                "controller",
                "worst case",
                "robustness",
                "its values at a range's end",
                "rerun",
            ),
            rows,
        ),
    ]
    return "\n".join(lines)


# The barrier filter's masses (report/studies.sh cbf-mass): (draw, case) per controller, the
# draw the lightest or the heaviest run of the paper-orbit comparison campaign, the case the
# masses and rate it holds for.
CBF_MASS_DRAWS = "campaign-paper-orbit-compare/results.csv"
CBF_MASS_CASES = (
    ("lightest", "300-slow"),
    ("lightest", "200-slow"),
    ("lightest", "range-slow"),
    ("lightest", "200"),
    ("lightest", "range"),
    ("heaviest", "200"),
    ("heaviest", "range"),
)
CBF_MASS_RUNS = tuple(
    (c, draw, case) for c in ("pid-cbf", "ppc-ff-cbf") for draw, case in CBF_MASS_CASES
)
CBF_MASS_FILES = tuple(
    f"cbf-mass/{draw}-{c}-{case}/metrics.json" for c, draw, case in CBF_MASS_RUNS
)


def cbf_mass_draws(rows):
    """The comparison campaign's lightest and heaviest draws: {"lightest": (run, kg, seed),
    "heaviest": (...)}, from its results.csv rows (every controller flies the same draws)."""
    draws = sorted({(float(r["drawn:orbit.mass_kg"]), int(r["run"]), int(r["seed"])) for r in rows})
    if not draws:
        raise ValueError(f"{CBF_MASS_DRAWS}: no runs")
    return {
        name: (run, kg, seed)
        for name, (kg, run, seed) in (("lightest", draws[0]), ("heaviest", draws[-1]))
    }


def cbf_mass(files):
    """Comparison draws flown with the barrier filter holding for each mass range and rate."""
    draws = cbf_mass_draws(files[CBF_MASS_DRAWS])
    rows = []
    for (controller, draw, _), name in zip(CBF_MASS_RUNS, CBF_MASS_FILES):
        m = files[name]["runs"][controller]
        steady = m["steady_max_abs_error_m"]  # None for a run that did not fly its window
        low, high = m["barrier"]["mass_range_kg"]
        run, kg, seed = draws[draw]
        if m["seed"] != seed:  # flown on another campaign's draw: its label would be false
            raise ValueError(
                f"{name}: flew seed {m['seed']}, but the comparison's {draw} draw is run {run} "
                f"(seed {seed}): run report/studies.sh cbf-mass again"
            )
        rows.append(
            (
                controller,
                f"{draw}: run {run}, {kg:.1f} kg",
                f"{low:g} kg" if low == high else f"{low:g}-{high:g} kg",
                f"{m['barrier']['rate_1_s']:.3f} (least {m['barrier']['least_rate_1_s']:.3f})",
                m["status"],
                _mm(max(steady) if steady else None),
                "-"
                if m["steady_max_bound_ratio"] is None
                else f"{m['steady_max_bound_ratio']:.3f}",
                f"{m['filter_active_samples']} of {m['controller_samples']}",
                str(m["filter_infeasible_samples"]),
            )
        )
    return table(
        (
            "controller",
            "draw",
            "the filter holds for",
            "barrier rate (1/s)",
            "status",
            "steady max|e| (mm)",
            "steady max|e|/e_h",
            "samples the filter changed",
            "infeasible samples",
        ),
        rows,
    )


# What breaks ppc-ff-bias in the air-bearing search's worst case (report/studies.sh shortfall):
# (folder, controller, what the case changes from the worst case as found).
SHORTFALL_CASES = (
    ("as-found", "ppc-ff-bias", "the worst case as found"),
    ("fans-as-asked", "ppc-ff-bias", "fans deliver what was asked (side_scale 1, no misalignment)"),
    ("no-latency", "ppc-ff-bias", "no camera latency"),
    ("no-added-forces", "ppc-ff-bias", "no added bias, sinusoid or step"),
    ("every-side-0.95", "ppc-ff-bias", "every fan side delivers 0.95 of what was asked"),
    ("every-side-0.9", "ppc-ff-bias", "every fan side delivers 0.9"),
    ("every-side-0.8", "ppc-ff-bias", "every fan side delivers 0.8"),
    ("ppc-ff-as-found", "ppc-ff", "the worst case as found, without the bias estimate"),
)
SHORTFALL_FILES = tuple(f"shortfall/{folder}/metrics.json" for folder, _, _ in SHORTFALL_CASES)


def shortfall(files):
    """The air-bearing worst case of ppc-ff-bias's search, flown with one group of its values
    changed at a time."""
    rows = []
    for (_, controller, case), name in zip(SHORTFALL_CASES, SHORTFALL_FILES):
        m = files[name]["runs"][controller]
        breach = m["breach"]
        steady = m["steady_max_abs_error_m"]
        rows.append(
            (
                case,
                controller,
                m["status"],
                "-" if breach is None else f"{breach['t_s']:.1f} s on {breach['axis']}",
                f"{m['max_bound_ratio']:.3f}",
                _mm(max(steady) if steady else None),
            )
        )
    return table(
        ("case", "controller", "status", "breach", "max |e|/e_h", "steady max|e| (mm)"), rows
    )


# The orbit-pwm search's worst case for the paper's law, flown again on radau3 (report/studies.sh
# stall) beside the search's own run on the preset's RK3.
STALL_FILES = ("falsify/orbit-pwm-ppc/summary.json", "stall/orbit-pwm-ppc-radau3/metrics.json")


def stall(files):
    """One line per integrator: how the worst case of the orbit-pwm search for ppc ended."""
    if files[STALL_FILES[0]] is None:  # the search is OPTIONAL: not run (yet) at this code
        return "- Not run: `report/falsify.sh orbit-pwm`, then `report/studies.sh stall`."
    worst = files[STALL_FILES[0]]["worst"]
    radau = files[STALL_FILES[1]]["runs"]["ppc"]
    duration = radau["duration_s"]
    rk3_t = duration * (1.0 + worst["robustness"])  # the robustness of a stop at t: -(T - t)/T
    return "\n".join(
        [
            f"- RK3 (the preset's, in the search): {worst['status']} at t = {rk3_t:.1f} s.",
            f"- radau3: {radau['status']} at t = {radau['completed_s']:.1f} s, |e|/e_h "
            f"{radau['max_bound_ratio']:.3f}; the largest force commanded "
            f"{radau['max_force_n']:.1e} N, while the thrusters delivered "
            f"{radau['delivered_impulse_n_s']:.1f} N s over the whole run.",
        ]
    )


RENDERERS = {
    "headline": ("report.json", headline),
    "claims": ("report.json", claims),
    "beyond": ("report.json", beyond),
    "rbf-design": ("report.json", rbf_design),
    "adaptive-drive": ("report.json", adaptive_drive),
    "assumptions": ("report.json", assumptions),
    "plugin-example": ("report.json", plugin_example),
    "bias": (BIAS_FILES, bias),
    "bench": ("bench.json", bench),
    "report-cost": (CAMPAIGN_FILES, report_cost),
    "towing": (TOWING_FILES, towing),
    "walk": (WALK_FILES, walk),
    "fuel": (FUEL_FILES, fuel),
    "estimator": (ESTIMATOR_FILES, estimator),
    "mass-saturation": (SATURATION_ROWS, mass_saturation),
    "alternatives": (("report.json", "bench.json", *TOWING_FILES), alternatives),
    "falsification": (("report.json", *FALSIFY_FILES), falsification),
    "falsification-worst": (FALSIFY_FILES, falsification_worst),
    "cbf-mass": ((CBF_MASS_DRAWS, *CBF_MASS_FILES), cbf_mass),
    "shortfall": (SHORTFALL_FILES, shortfall),
    "stall": (STALL_FILES, stall),
}


def _read_by_blocks(text):
    names = set()
    for match in BLOCK.finditer(text):  # names render has accepted: each is a RENDERERS key
        filenames = RENDERERS[match.group("name")][0]
        names |= {filenames} if isinstance(filenames, str) else set(filenames)
    return names


def block_files(text, report_dir):
    """The result files (relative to report_dir) the README's generated blocks read, a search
    not yet run (OPTIONAL and absent) left out; a campaign's results.csv as its summary.json,
    which records the code that made the rows."""
    names = {
        str(Path(n).with_name("summary.json")) if n.endswith(".csv") else n
        for n in _read_by_blocks(text)
    }
    return sorted(n for n in names if n not in OPTIONAL or (Path(report_dir) / n).exists())


def missing_searches(text, report_dir):
    """The OPTIONAL files the README's blocks would read that report_dir lacks: the blocks say
    "not searched", but the README's own words around them were written from the searches."""
    return sorted(
        n for n in _read_by_blocks(text) & OPTIONAL if not (Path(report_dir) / n).exists()
    )


def render(text, report_dir):
    """The README text with every generated block rendered from the files in report_dir."""
    cache = {}

    def block(match):
        name = match.group("name")
        if name not in RENDERERS:
            raise ValueError(
                f"README: unknown generated block {name!r}; known: {', '.join(RENDERERS)}"
            )
        filenames, renderer = RENDERERS[name]
        single = isinstance(filenames, str)
        for filename in (filenames,) if single else filenames:
            if filename not in cache:
                path = Path(report_dir) / filename
                missing = filename in OPTIONAL and not path.exists()
                if missing:
                    cache[filename] = None
                elif filename.endswith(".csv"):
                    with open(path, newline="") as f:
                        cache[filename] = list(csv.DictReader(f))
                else:
                    cache[filename] = json.loads(path.read_text())
        data = cache[filenames] if single else {f: cache[f] for f in filenames}
        return match.group(1) + renderer(data) + "\n" + match.group(4)

    return BLOCK.sub(block, text)
