"""`ppc-drake report`: the paper's claims (SPEC 6), the runs that test them, measured verdicts.

Every number on the page is computed here from simulations run (or a campaign resumed) by this
command; every verdict is a comparison of those numbers, so the page changes when the code does.
"""

import json
from pathlib import Path

import numpy as np

from ppc_drake.campaign import (Campaign, execute, format_summary, load_campaign_config,
                                summarize, write_summary)
from ppc_drake.metrics import run_metrics, versions
from ppc_drake.plots import plot_planar_path, plot_tracking_error
from ppc_drake.run_status import BREACHED, NOT_KEPT, OK
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation import CONTROLLERS, simulate

CAMPAIGN_FILE = Path(__file__).parent / "campaigns" / "paper-orbit.yaml"
TUNED = Path(__file__).parent / "tuned"


def _runs(name, controllers, log):
    scenario = load_scenario(name)
    results, metrics = {}, {}
    for controller in controllers:
        log(f"  {name} / {controller}")
        results[controller] = simulate(scenario, controller)
        metrics[controller] = run_metrics(results[controller], scenario)
    return scenario, results, metrics


def _mm(values):
    return " / ".join(f"{1000 * v:.1f}" for v in values)


def _window_max(result, t0, t1):
    t = result.series["t"]
    mask = (t >= t0) & (t < t1)
    return float(np.abs(result.series["error"][mask]).max()) if mask.any() else float("nan")


def _markdown_table(header, rows):
    """Markdown table lines; a pipe inside a cell would end it, so it is escaped."""
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + [
        "| " + " | ".join(x.replace("|", "\\|") for x in row) + " |" for row in rows]


def _outcome(metrics):
    """How one run ended, in words: "no breach", "breach at 231.2 s", "stalled at 267.3 s"."""
    if metrics["status"] == OK:
        return "no breach"
    if metrics["status"] == BREACHED:
        return f"breach at {metrics['breach']['t_s']:.1f} s"
    return f"{metrics['status']} at {metrics['completed_s']:.1f} s"


def _worst_mm(metrics):
    steady = metrics["steady_max_abs_error_m"]
    return max(steady) if steady else float("inf")  # a run that did not fly its steady window


def _verdict(ok):
    return "**reproduced**" if ok else "**refuted**"


def not_flown(*named_metrics):
    """An "inconclusive" verdict naming the runs that did not fly their steady window (stalled,
    failed, or stopped at a breach before it), or None when all did. Accuracy claims read it:
    a run with no steady error is neither more nor less accurate."""
    missing = [f"{name} {_outcome(m)}" for name, m in named_metrics if m["steady_max_abs_error_m"] is None]
    return f"**inconclusive**: {', '.join(missing)}, before the end of its steady window" if missing else None


def corridor_verdict(summary_entry, expected_runs):
    """The PPC family's corridor claim over a campaign: reproduced only if every run of a
    complete campaign flew to its end inside the corridor; a stall or failure refutes it like a
    breach (the law did not keep the error inside by finite control)."""
    c = summary_entry
    if c["runs"] < expected_runs or c["simulated"] == 0:
        return f"**inconclusive**: {c['runs']} of {expected_runs} runs present, {c['simulated']} simulated"
    if c["breached"] + c["stalled"] + c["failed"] == 0:
        return "**reproduced**"
    return (f"**refuted**: {c['breached']} breached, {c['stalled']} stalled, {c['failed']} failed "
            f"of {c['simulated']}")


def single_run_corridor_verdict(metrics):
    """The corridor claim on one run: reproduced only if it is ok; a stall refutes it too."""
    if metrics["status"] == OK:
        return "**reproduced**"
    return f"**refuted** ({metrics['status']})"


def ablation_verdict(ablation_literal, full_literal, ablation_tuned, full_tuned):
    """The claim is that the ablation fails where the full law does not. A run "fails" if it
    breached, stalled or failed (statuses of the literal runs; counts of the tuned campaign)."""
    def fails(metrics):
        return metrics["status"] in NOT_KEPT

    def failures(entry):
        return entry["breached"] + entry["stalled"] + entry["failed"]

    if failures(ablation_tuned) > 0 and failures(full_tuned) == 0:
        return "**reproduced**"
    if failures(ablation_tuned) > 0:
        return "**not supported**: the full PPC fails too"
    if fails(ablation_literal) and fails(full_literal):
        return ("**not supported**: with the paper's gains the full PPC fails too; "
                "with ours the ablation never fails")
    if fails(ablation_literal):
        return "**reproduced** with the paper's gains only"
    return "**refuted**"


def _campaign(folder, config, controllers, runs, workers, log):
    """Run (or resume) one of the report's campaigns and summarise it. The report owns these
    folders: one made by other code or settings is replaced, and the log says so."""
    campaign = Campaign(folder, "paper-orbit", runs, controllers, config)
    replaced = campaign.prepare(replace_stale=True)
    if replaced:
        log(f"  {folder.name}: made with other {', '.join(replaced)}; its runs are redone")
    execute(campaign, "process", workers)
    summary = summarize(campaign)
    write_summary(campaign, summary)
    return summary


def build_report(out_dir, campaign_runs=100, workers=None, log=print):
    """Run what the report needs and write out_dir/README.md with its figures."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = []

    # Paper section 5, the tuned and the literal gains, with the ablations.
    orbit, orbit_results, orbit_m = _runs("paper-orbit", CONTROLLERS, log)
    plot_tracking_error({k: orbit_results[k] for k in ("ppc", "pid")}, out / "paper-orbit.png",
                        orbit, "paper-orbit, seed 0")
    literal, literal_results, literal_m = _runs("paper-orbit-literal", CONTROLLERS, log)
    plot_tracking_error({k: literal_results[k] for k in ("ppc", "pid")},
                        out / "paper-orbit-literal.png", literal, "paper-orbit-literal, seed 0")

    log(f"  campaign paper-orbit, {campaign_runs} runs x {len(CONTROLLERS)} controllers")
    config = load_campaign_config(CAMPAIGN_FILE, load_scenario("paper-orbit"))
    summary = _campaign(out / "campaign-paper-orbit", config, CONTROLLERS, campaign_runs, workers, log)
    c = summary["controllers"]

    def ci(name):
        low, high = c[name]["breach_or_stall_rate_95ci"]
        e = c[name]
        return (f"{e['breached']} breached, {e['stalled']} stalled, {e['failed']} failed of "
                f"{e['simulated']} (95 % CI of the breach-or-stall rate {100 * low:.1f}–{100 * high:.1f} %)")

    def p50(name):
        e = c[name]["steady_max_abs_error_m"]
        return e["p50"] if e else float("nan")

    ppc, pid = orbit_m["ppc"], orbit_m["pid"]
    rows.append((
        "PPC-RBFNN always within e_h (paper 5, Fig. 9)",
        f"paper-orbit campaign, {campaign_runs} runs (mass 200–300 kg, disturbance 0.05–0.2 N)",
        ci("ppc"),
        corridor_verdict(c["ppc"], campaign_runs) + " with our tuning"))
    lit = literal_m["ppc"]
    rows.append((
        "... with the paper's printed gains",
        "paper-orbit-literal",
        (f"breach at t = {lit['breach']['t_s']:.2f} s on {lit['breach']['axis']}" if lit["breached"]
         else _outcome(lit)),
        single_run_corridor_verdict(lit)))
    accuracy = not_flown(("PPC", ppc), ("PID", pid))
    if accuracy is None:
        accuracy = (_verdict(all(a < b for a, b in zip(ppc["steady_max_abs_error_m"],
                                                       pid["steady_max_abs_error_m"]))
                             and p50("ppc") < p50("pid")) + f" ({p50('pid') / p50('ppc'):.1f}x)")
    rows.append((
        "PPC more accurate than PID (Fig. 9)",
        "paper-orbit, seed 0, and the campaign",
        (f"steady max |e| x/y/z: PPC {_mm(ppc['steady_max_abs_error_m'] or [])} mm, PID "
         f"{_mm(pid['steady_max_abs_error_m'] or [])} mm; campaign medians {1000 * p50('ppc'):.1f} vs "
         f"{1000 * p50('pid'):.1f} mm (over {c['ppc']['ok']} and {c['pid']['ok']} ok runs)"),
        accuracy))
    only = literal_m["ppc-only"]
    rows.append((
        "Ablation: PPC only reaches the bound and breaks down (paper 5)",
        "paper-orbit-literal; campaign (tuned gains)",
        f"literal gains: {_outcome(only)} (full PPC: {_outcome(literal_m['ppc'])}); "
        f"tuned: {ci('ppc-only')}, "
        f"median {1000 * p50('ppc-only'):.1f} mm vs full PPC {1000 * p50('ppc'):.1f} mm",
        ablation_verdict(only, literal_m["ppc"], c["ppc-only"], c["ppc"])))
    rb = literal_m["rbfnn-only"]
    rb_literal = (f"breach at {rb['breach']['t_s']:.1f} s, then max |e|/e_h = {rb['max_bound_ratio']:.0f}"
                  if rb["breached"] else _outcome(rb))
    rows.append((
        "Ablation: RBFNN only does not converge safely (paper 5)",
        "paper-orbit-literal; campaign (tuned gains)",
        f"literal gains: {rb_literal}; tuned: {ci('rbfnn-only')}, "
        f"median {1000 * p50('rbfnn-only'):.1f} mm",
        ablation_verdict(rb, literal_m["ppc"], c["rbfnn-only"], c["ppc"])))

    # Paper section 6, the air-bearing table.
    table, table_results, table_m = _runs("air-bearing", CONTROLLERS, log)
    shown = {k: table_results[k] for k in ("ppc", "pid")}
    plot_tracking_error(shown, out / "air-bearing-error.png", table, "air-bearing, seed 0")
    plot_planar_path(shown, out / "air-bearing-path.png", "air-bearing, seed 0")
    tp = table_m["ppc"]
    rows.append(("Air-bearing: within e_h throughout (paper 6, Fig. 12)", "air-bearing, seed 0",
                 f"{_outcome(tp)}; max |e|/e_h = {tp['max_bound_ratio']:.3f}",
                 single_run_corridor_verdict(tp)))
    early, later = _window_max(table_results["ppc"], 0, 200), _window_max(table_results["ppc"], 200, 2001)
    pid_early = _window_max(table_results["pid"], 0, 200)
    transient = not_flown(("PPC", tp), ("PID", table_m["pid"]))
    if transient is not None:
        pass
    elif early <= 3 * later:
        transient = "**refuted** (no large early error)"
    elif pid_early > 0.5 * early:
        transient = "transient reproduced; its cause, learning: **not supported** (PID has it too)"
    else:
        transient = "**reproduced**"
    rows.append(("Air-bearing: large error before 200 s while the network learns",
                 "air-bearing, seed 0",
                 f"max |e| {1000 * early:.0f} mm before 200 s, {1000 * later:.1f} mm after; PID "
                 f"{1000 * pid_early:.0f} mm before 200 s", transient))
    rows.append(("Air-bearing: about 5 mm on both axes after 1000 s (Fig. 12)",
                 f"air-bearing, seed 0, t >= {tp['steady_from_s']:g} s",
                 f"PPC {_mm(tp['steady_max_abs_error_m'] or [])} mm "
                 f"(PID {_mm(table_m['pid']['steady_max_abs_error_m'] or [])} mm)",
                 not_flown(("PPC", tp)) or _verdict(_worst_mm(tp) <= 0.005)))

    worst = {k: _worst_mm(table_m[k]) for k in ("ppc", "ppc-only", "rbfnn-only")}
    ablations = not_flown(*((k, table_m[k]) for k in worst))
    if ablations is None:
        ablations = ("**not supported**: the ablations do as well as the full law"
                     if all(table_m[k]["status"] == OK for k in worst)
                     and max(worst.values()) <= 1.05 * worst["ppc"] else "see the numbers")
    rows.append(("Air-bearing: the ablations (paper 5's claim, on the table)", "air-bearing, seed 0",
                 "steady max |e|: " + ", ".join(f"{k} {1000 * v:.2f} mm" for k, v in worst.items())
                 + "; " + ", ".join(f"{k} {_outcome(table_m[k])}" for k in worst), ablations))

    # Ours: the orbit with the paper's own thrusters (not simulated in the paper).
    _, _, pwm_m = _runs("orbit-pwm", ("ppc", "pid"), log)
    for name in ("ppc", "pid"):
        m = pwm_m[name]
        steady = m["steady_max_abs_error_m"]
        rows.append((f"(ours) orbit with the 0.01 N thrusters, PWM, 1 cm camera: {name}",
                     "orbit-pwm, seed 0",
                     f"{_outcome(m)}; "
                     + (f"steady max |e| {_mm(steady)} mm; " if steady else "")
                     + f"{m['propellant_kg'] * 1000:.0f} g of propellant in {m['completed_s']:.0f} s",
                     "not a claim of the paper"))

    # Beyond the paper (docs/ppc-ff.md): ppc-ff and PID, each tuned by the same search.
    tuned_files = [TUNED / "paper-orbit-ppc-ff.yaml", TUNED / "paper-orbit-pid.yaml"]
    log(f"  campaign paper-orbit with tuned gains, {campaign_runs} runs x 2 controllers")
    tuned_config = load_campaign_config(CAMPAIGN_FILE, load_scenario("paper-orbit", tuned_files))
    tuned_summary = _campaign(out / "campaign-paper-orbit-tuned", tuned_config, ["ppc-ff", "pid"],
                              campaign_runs, workers, log)
    t = tuned_summary["controllers"]

    def tuned_p50(name, key="p50"):
        e = t[name]["steady_max_abs_error_m"]
        return e[key] if e else float("nan")

    ff_p50, ff_p95, pid_t50 = tuned_p50("ppc-ff"), tuned_p50("ppc-ff", "p95"), tuned_p50("pid")
    ff = t["ppc-ff"]
    beyond = [
        ("ppc-ff (tuned) keeps the corridor", f"paper-orbit campaign, {campaign_runs} runs",
         f"{ff['breached']} breached, {ff['stalled']} stalled, {ff['failed']} failed of {ff['simulated']}",
         "met" if corridor_verdict(ff, campaign_runs) == "**reproduced**" else "**missed**"),
        ("ppc-ff at least 10x below the paper's PID", "the two campaigns",
         f"median {1000 * ff_p50:.2f} mm (p95 {1000 * ff_p95:.2f}) vs {1000 * p50('pid'):.1f} mm: "
         f"{p50('pid') / ff_p50:.0f}x", "met" if p50("pid") >= 10 * ff_p50 else "**missed**"),
        ("ppc-ff at least 3x below the tuned PID", "paper-orbit campaign with tuned gains",
         f"median {1000 * ff_p50:.2f} mm vs {1000 * pid_t50:.2f} mm: {pid_t50 / ff_p50:.1f}x",
         "met" if pid_t50 >= 3 * ff_p50 else "**missed**"),
    ]
    table_ff = table_m["ppc-ff"]
    beyond.append(("air-bearing: ppc-ff no worse than PID, inside the corridor",
                   "air-bearing, seed 0 (preset gains; PID with the paper's gains, not tuned)",
                   f"ppc-ff {_mm(table_ff['steady_max_abs_error_m'] or [])} mm ({_outcome(table_ff)}), "
                   f"PID {_mm(table_m['pid']['steady_max_abs_error_m'] or [])} mm",
                   "met" if table_ff["status"] == OK and _worst_mm(table_ff) <= _worst_mm(table_m["pid"])
                   else "**missed**"))

    lines = [
        "# ppc-drake report: the paper's claims, measured",
        "",
        "Xie et al., Sensors 2026, 26(1), 108. Generated by `ppc-drake report` from runs made by "
        "that command; see the project README for the decisions behind each scenario.",
        "",
        *_markdown_table(("claim", "tested by", "measured", "verdict"), rows),
        "",
        "## Beyond the paper: ppc-ff and a fair PID",
        "",
        "Gains from `ppc-drake tune`, the same seeded search for both (budget 20 for ppc-ff, "
        "30 for PID; overlays in `ppc_drake/tuned/`). The law is described in `docs/ppc-ff.md`.",
        "",
        *_markdown_table(("target", "tested by", "measured", "result"), beyond),
        "",
        "```",
        format_summary(tuned_summary),
        "```",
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
    (out / "README.md").write_text("\n".join(lines))
    (out / "report.json").write_text(json.dumps(
        {"versions": versions(), "claims": [dict(zip(("claim", "tested_by", "measured", "verdict"), r)) for r in rows],
         "beyond_the_paper": [dict(zip(("target", "tested_by", "measured", "result"), r)) for r in beyond],
         "campaign": summary, "campaign_tuned": tuned_summary}, indent=2) + "\n")
    return out / "README.md"
