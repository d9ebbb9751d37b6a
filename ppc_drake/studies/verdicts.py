"""The words of the report's verdicts, from run statuses and campaign summaries.

Pure functions of metrics.json entries and summary.json entries, so that each verdict word can
be tested on synthetic results (tests/studies/test_verdicts.py).
"""

import math

from ppc_drake.simulation.run_status import BREACHED, NOT_KEPT, OK


def outcome(metrics, digits=1):
    """How one run ended, in words: "no breach", "breach at 231.2 s on x", "stalled at 267.3 s"."""
    if metrics["status"] == OK:
        return "no breach"
    if metrics["status"] == BREACHED:
        axis = metrics["breach"].get("axis")
        return f"breach at {metrics['breach']['t_s']:.{digits}f} s" + (
            f" on {axis}" if axis else ""
        )
    return f"{metrics['status']} at {metrics['completed_s']:.{digits}f} s"


def not_flown(*named_metrics):
    """An "inconclusive" verdict naming the runs that did not fly their steady window (stalled,
    failed, or stopped at a breach before it), or None when all did. Accuracy claims read it:
    a run with no steady error is neither more nor less accurate."""
    missing = [
        f"{name} {outcome(m)}" for name, m in named_metrics if m["steady_max_abs_error_m"] is None
    ]
    return (
        f"**inconclusive**: {', '.join(missing)}, before the end of its steady window"
        if missing
        else None
    )


def corridor_verdict(summary_entry, expected_runs):
    """The PPC family's corridor claim over a campaign: reproduced only if every run of a
    complete campaign flew to its end inside the corridor; a stall or failure refutes it like a
    breach (the law did not keep the error inside by finite control)."""
    c = summary_entry
    if c["runs"] < expected_runs or c["simulated"] == 0:
        return (
            f"**inconclusive**: {c['runs']} of {expected_runs} runs present, "
            f"{c['simulated']} simulated"
        )
    if c["breached"] + c["stalled"] + c["failed"] == 0:
        return "**reproduced**"
    return (
        f"**refuted**: {c['breached']} breached, {c['stalled']} stalled, {c['failed']} failed "
        f"of {c['simulated']}"
    )


def single_run_corridor_verdict(metrics):
    """The corridor claim on one run: reproduced only if it is ok; a stall refutes it too."""
    if metrics["status"] == OK:
        return "**reproduced**"
    return f"**refuted** ({metrics['status']})"


def partial_campaigns(**entries):
    """An "inconclusive" verdict naming the campaigns (summary entries, by name) that are not
    complete or simulated nothing, or None when all are: a claim over a campaign rests on all
    of its runs, and the missing ones could change it."""
    partial = [
        f"{name} has {e['simulated']} of its runs simulated"
        + ("" if e["complete"] else ", the campaign incomplete")
        for name, e in entries.items()
        if not e["complete"] or e["simulated"] == 0
    ]
    return f"**inconclusive**: {'; '.join(partial)}" if partial else None


def unflown_campaigns(**entries):
    """An "inconclusive" verdict naming the campaigns (summary entries, by name) some of whose
    simulated runs did not fly their steady window, with how many, or None: a median over the
    others would compare the survivors."""
    unflown = [
        f"{name} {e['simulated'] - steady_runs(e)} of {e['simulated']}"
        for name, e in entries.items()
        if steady_runs(e) < e["simulated"]
    ]
    if unflown:
        return f"**inconclusive**: campaign runs without their steady window: {', '.join(unflown)}"
    return None


def steady_runs(entry):
    """The runs behind a campaign entry's steady percentiles (breached PID runs fly on and
    count), 0 if none."""
    return (entry["steady_max_abs_error_m"] or {}).get("runs", 0)


def ablation_verdict(*, ablation_literal, full_literal, ablation_tuned, full_tuned):
    """The claim is that the ablation fails where the full law does not. A run "fails" if it
    breached, stalled or failed (statuses of the literal runs; counts of the tuned campaign).
    Inconclusive while either tuned campaign is partial: "never fails" needs all its runs."""

    def fails(metrics):
        return metrics["status"] in NOT_KEPT

    def failures(entry):
        return entry["breached"] + entry["stalled"] + entry["failed"]

    partial = partial_campaigns(ablation=ablation_tuned, **{"full law": full_tuned})
    if partial:
        return partial
    if failures(ablation_tuned) > 0 and failures(full_tuned) == 0:
        return "**reproduced**"
    if failures(ablation_tuned) > 0:
        return "**not supported**: the full PPC fails too"
    if fails(ablation_literal) and fails(full_literal):
        return (
            "**not supported**: with the paper's gains the full PPC fails too; "
            "with ours the ablation never fails"
        )
    if fails(ablation_literal):
        return "**reproduced** with the paper's gains only"
    return "**refuted**"


def accuracy_verdict(ppc, pid, *, ppc_campaign, pid_campaign):
    """Verdict of "PPC more accurate than PID": on every axis of the two runs and in the campaign
    medians (summary entries). Inconclusive when a run has no steady window, a campaign is
    partial, or a campaign run did not fly its window (a median without it is biased)."""
    campaigns = {"PPC": ppc_campaign, "PID": pid_campaign}
    missing = (
        not_flown(("PPC", ppc), ("PID", pid))
        or partial_campaigns(**campaigns)
        or unflown_campaigns(**campaigns)
    )
    if missing:
        return missing
    ppc_median_m = ppc_campaign["steady_max_abs_error_m"]["p50"]
    pid_median_m = pid_campaign["steady_max_abs_error_m"]["p50"]
    better = (
        all(a < b for a, b in zip(ppc["steady_max_abs_error_m"], pid["steady_max_abs_error_m"]))
        and ppc_median_m < pid_median_m
    )
    return (
        "**reproduced**" if better else "**refuted**"
    ) + f" ({pid_median_m / ppc_median_m:.1f}x)"


def transient_verdict(ppc, pid, *, early_m, later_m, pid_early_m):
    """Verdict of "large error before 200 s while the network learns": a large early error (more
    than 3x the later one) is the transient; if PID has one at least half as large, learning is not
    its cause."""
    missing = not_flown(("PPC", ppc), ("PID", pid))
    if missing:
        return missing
    if not all(math.isfinite(v) for v in (early_m, later_m, pid_early_m)):
        return "**inconclusive**: a window has no samples"
    if early_m <= 3 * later_m:
        return "**refuted** (no large early error)"
    if pid_early_m >= 0.5 * early_m:
        return "transient reproduced; its cause, learning: **not supported** (PID has it too)"
    return "**reproduced**"


# "About 5 mm" (paper 6, read off its Fig. 12): within 40 % either way, 3 to 7 mm. A plot read
# by eye gives no better than a millimetre; an error below 3 mm is not "about 5" either.
TABLE_ERROR_M = 0.005
ABOUT_TOLERANCE = 0.4


def about_verdict(metrics, target_m, tolerance=ABOUT_TOLERANCE):
    """Verdict of "about target on every axis": each steady max |e| within target (1 -+
    tolerance)."""
    missing = not_flown(("PPC", metrics))
    if missing:
        return missing
    low, high = target_m * (1 - tolerance), target_m * (1 + tolerance)
    slack = 1e-12 * target_m  # the edges themselves count as inside
    steady = metrics["steady_max_abs_error_m"]
    band = f"{1000 * low:.0f}–{1000 * high:.0f} mm"
    if all(low - slack <= v <= high + slack for v in steady):
        return f"**reproduced** (within {band})"
    where = "below" if max(steady) < low else "above" if min(steady) > high else "partly outside"
    return f"**refuted**: {where} {band}"


def same_as_full_law_verdict(named_metrics, full="ppc", tolerance=0.05):
    """An ablation claim on one scenario (paper 5: without either half the law "breaks down" or
    "does not converge safely"): reproduced only if an ablation breached, stalled or failed
    while the full law did not, as ablation_verdict has it. When none failed, the steady errors
    say how much the halves matter: within `tolerance` of the full law's, or worse by more."""
    # The statuses decide first: a PPC run that breached stopped there, without a steady window.
    if named_metrics[full]["status"] in NOT_KEPT:
        return "**not supported**: the full law fails too"
    ablations = {k: m for k, m in named_metrics.items() if k != full}
    if any(m["status"] in NOT_KEPT for m in ablations.values()):
        return "**reproduced**"
    missing = not_flown(*named_metrics.items())
    if missing:
        return missing
    worst = {k: max(m["steady_max_abs_error_m"]) for k, m in named_metrics.items()}
    if max(worst[k] for k in ablations) <= (1 + tolerance) * worst[full]:
        return "**refuted**: no ablation fails, and each does as well as the full law"
    return (
        "**refuted**: no ablation fails, though one is worse by more than "
        f"{100 * tolerance:.0f} % in its steady error"
    )


def outside_assumptions(runs=(), campaigns=()):
    """The note "; tested outside the law's assumptions: hold (1 run), ..." for the runs
    (metrics.json entries) and campaign summary entries behind a verdict, or "" when all held
    them."""
    counts = {}
    for m in runs:
        for name in m.get("assumptions_broken", []):
            counts[name] = counts.get(name, 0) + 1
    for entry in campaigns:
        for name, k in entry.get("assumptions_broken", {}).items():
            counts[name] = counts.get(name, 0) + k
    if not counts:
        return ""
    return "; tested outside the law's assumptions: " + ", ".join(
        f"{name} ({k} run{'s' if k > 1 else ''})" for name, k in sorted(counts.items())
    )
