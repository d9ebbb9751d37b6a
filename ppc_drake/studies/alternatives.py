"""The controllers an engineer would pick instead (docs/mpc-cbf.md): the comparison table of
every scenario's campaign, and the recommendation it supports, in words made from its numbers."""

from ppc_drake.simulation.controllers import FILTERED

# Compared on each scenario, with the preset's gains: the PPC family's two best, the PID, and
# the methods that handle saturation and the corridor explicitly.
COMPARED = ("ppc-ff", "ppc-ff-bias", "pid", "mpc", "pid-cbf", "ppc-ff-cbf")
COMPARE_SCENARIOS = ("paper-orbit", "air-bearing", "orbit-pwm")
COMPARE_HEADER = (
    "scenario",
    "controller",
    "corridor kept",
    "breach or stall rate (95 % CI)",
    "steady max|e| median / max (mm)",
    "median impulse (N s)",
    "saturated fraction (median)",
    "slack or infeasible samples",
    "compute per sample",
)


def kept_everywhere(entry):
    """Whether every run of a complete campaign kept the corridor to its end."""
    not_kept = entry["breached"] + entry["stalled"] + entry["failed"]
    return entry["complete"] and entry["simulated"] > 0 and not_kept == 0


def event_words(controller, entry):
    """A summary entry's slack and failed solves, or infeasible filter samples, of its samples;
    "-" for a controller that records neither, "not recorded" for one whose study kept none."""
    events = entry.get("controller_events", {})
    of = f" of {events.get('controller_samples')}"
    if "slack_samples" in events:
        return f"{events['slack_samples']} slack, {events['qp_failed_samples']} failed solves" + of
    if "filter_infeasible_samples" in events:
        return f"{events['filter_infeasible_samples']} infeasible" + of
    return "not recorded" if controller == "mpc" or controller in FILTERED else "-"


def _saturated(controller, entry):
    """The median share of samples the actuator cut; for a filtered controller, which clips to
    the limits itself, the pooled share whose nominal force was beyond them; none for the MPC,
    whose plans keep the limits (a 0 would read as never at them)."""
    saturated = entry.get("median_saturated_fraction")
    if controller == "mpc" and saturated == 0.0:
        return "none (plans within the limits)"
    events = entry.get("controller_events", {})
    if "filter_saturated_samples" in events and events.get("controller_samples"):
        share = events["filter_saturated_samples"] / events["controller_samples"]
        return f"{share:.2f} (nominal)"
    return f"{saturated:.2f}" if saturated is not None else "-"


def _compute(controller, qp_cost):
    if controller in FILTERED:
        timed = (qp_cost or {}).get("barrier_filter")
        if timed is None:
            return "law + closed-form filter"
        return (
            f"law + filter {timed['median_us']:.0f} µs median, {timed['worst_us']:.0f} µs worst "
            "(closed form)"
        )
    if controller != "mpc":
        return "law"
    if qp_cost is None:
        return "not timed here (`ppc-drake bench`)"
    q = qp_cost["qp"]
    return f"QP {q['median_ms']:.2f} ms median, {q['worst_ms']:.2f} ms worst"


def _not_kept_words(entry):
    """ " (2 breached, 1 stalled)": how the runs that did not keep the corridor ended."""
    lost = [f"{entry[s]} {s}" for s in ("breached", "stalled", "failed") if entry[s]]
    return f" ({', '.join(lost)})" if lost else ""


def comparison_rows(summaries, qp_costs):
    """One row per scenario and controller (COMPARE_HEADER). summaries: {scenario: campaign
    summary}; qp_costs: bench.json's qp_costs ({scenario: ...}), or {} if not benched."""
    rows = []
    for scenario, summary in summaries.items():
        for controller in COMPARED:
            e = summary["controllers"][controller]
            steady = e["steady_max_abs_error_m"]
            low, high = e["breach_or_stall_rate_95ci"]
            kept = e["simulated"] - e["breached"] - e["stalled"] - e["failed"]
            impulse = e["median_delivered_impulse_n_s"]
            rows.append(
                (
                    scenario,
                    controller,
                    f"{kept} of {e['simulated']}"
                    + _not_kept_words(e)
                    + ("" if e["complete"] else " (partial)"),
                    f"{100 * low:.1f}-{100 * high:.1f} %",
                    f"{1000 * steady['p50']:.2f} / {1000 * steady['max']:.2f}" if steady else "-",
                    f"{impulse:.0f}" if impulse is not None else "-",
                    _saturated(controller, e),
                    event_words(controller, e),
                    _compute(controller, qp_costs.get(scenario)),
                )
            )
    return rows


# Values this close are one value: a filter that never acted leaves its nominal law's numbers
# equal but for the last bits (pid-cbf and pid on the table: 4e-16 m apart).
TIE_RTOL = 1e-6


def _leaders(controllers, value):
    """(the controllers tied for the least value, the first one behind them or None)."""
    ranked = sorted(controllers, key=value)
    best = value(ranked[0])
    tied = [k for k in ranked if value(k) <= best + TIE_RTOL * abs(best)]
    return tied, ranked[len(tied)] if len(tied) < len(ranked) else None


def _named(tied):
    return tied[0] if len(tied) == 1 else f"{', '.join(tied[:-1])} and {tied[-1]}, tied"


def _choice(controllers, value, words, show):
    """ "X (words <value>, against Y's <value>)": the controllers tied for the least value and
    the first behind them; show formats a value with its unit."""
    tied, behind = _leaders(controllers, value)
    text = f"{_named(tied)} ({words} {show(value(tied[0]))}"
    return text + (f", against {behind}'s {show(value(behind))})" if behind else ")")


def _answer(where, kept, precision, propellant, lost, lost_words):
    """ "- where: for precision, ...; for propellant, .... lost_words: lost.": precision and
    propellant are (value of a controller, words, format of a value with its unit); the
    propellant choice is among the kept with a figure."""
    text = f"- {where}: for precision, " + _choice(kept, *precision)
    frugal = [k for k in kept if propellant[0](k) is not None]
    if frugal:
        text += "; for propellant, " + _choice(frugal, *propellant)
    if lost:
        text += f". {lost_words}: {', '.join(lost)}"
    return text + "."


def recommendation(summaries):
    """Per scenario, the plain answer the table supports: among the controllers that kept the
    corridor in every run, the most precise and the most frugal (every one tied for it, within
    TIE_RTOL), each against the first behind them."""
    lines = []
    for scenario, summary in summaries.items():
        c = summary["controllers"]
        # Few runs bound little (0 breaches of 10: up to 31 %), so the count leads the line.
        where = f"**{scenario}** ({summary['runs']} runs per controller)"
        kept = [k for k in COMPARED if kept_everywhere(c[k]) and c[k]["steady_max_abs_error_m"]]
        if not kept:
            # Only a finished campaign's rate ranks: one that flew no run, or not all of its
            # runs, has no rate or one its missing runs could still raise.
            done = [k for k in COMPARED if c[k]["complete"] and c[k]["simulated"] > 0]
            line = f"- {where}: no controller kept the corridor in every run"
            if done:
                tied, _ = _leaders(done, lambda k: c[k]["breach_or_stall_rate"])
                rate = 100 * c[tied[0]]["breach_or_stall_rate"]
                line += f"; the fewest failures: {_named(tied)} ({rate:.0f} % of runs)"
            else:
                line += ", and no campaign is complete"
            lines.append(line + ".")
            continue

        def worst(k):
            return c[k]["steady_max_abs_error_m"]["max"]

        def spent(k):
            return c[k]["median_delivered_impulse_n_s"]

        lines.append(
            _answer(
                where,
                kept,
                (worst, "worst steady max|e|", lambda v: f"{1000 * v:.2f} mm"),
                (spent, "median impulse", lambda v: f"{v:.0f} N s"),
                [k for k in COMPARED if k not in kept],
                "Not kept in every run",
            )
        )
    return lines


def towing_recommendation(entries):
    """The towing study's plain answer ({controller: its summary}): among the controllers that
    flew every truss ok, the most precise (median steady max|e|) and the most frugal (median
    propellant), each against the first behind them, as `recommendation`."""
    trusses = max(s["trusses"] for s in entries.values())
    where = f"**towing** ({trusses} trusses of the spread, each unknown to every controller)"
    # Every truss of the spread: a study flown on fewer would race on an easier job.
    kept = [
        k
        for k, s in entries.items()
        if s["trusses"] == trusses == s["ok"] and s["median_steady_max_abs_error_m"] is not None
    ]
    if not kept:
        return f"- {where}: no controller flew every truss without a breach, stall or failure."

    return _answer(
        where,
        kept,
        (
            lambda k: entries[k]["median_steady_max_abs_error_m"],
            "median steady max|e|",
            lambda v: f"{1000 * v:.1f} mm",
        ),
        (
            lambda k: entries[k].get("median_propellant_kg"),
            "median propellant",
            lambda v: f"{1000 * v:.0f} g",
        ),
        [k for k in entries if k not in kept],
        "Not every truss kept",
    )


__all__ = [
    "COMPARED",
    "COMPARE_HEADER",
    "COMPARE_SCENARIOS",
    "comparison_rows",
    "event_words",
    "kept_everywhere",
    "recommendation",
    "towing_recommendation",
]
