"""The report's verdict words, fed synthetic results: breaches, stalls, failures, NaN, partial
windows and the edges of every tolerance. A verdict word changed by hand fails here."""

import math

import pytest

from ppc_drake.simulation.run_status import status_counts
from ppc_drake.studies.verdicts import (
    ABOUT_TOLERANCE,
    ablation_verdict,
    about_verdict,
    accuracy_verdict,
    corridor_verdict,
    not_flown,
    outcome,
    same_as_full_law_verdict,
    single_run_corridor_verdict,
    transient_verdict,
)


def _entry(complete=True, **counts):
    """A summary entry with the given status counts (the rest 0)."""
    c = status_counts([])
    c.update(counts)
    simulated = sum(v for k, v in c.items() if k != "invalid")
    return {**c, "runs": simulated + c["invalid"], "simulated": simulated, "complete": complete}


def _campaign(median_m, flown=100, complete=True):
    """A 100-run campaign entry, all ok, whose steady median is median_m over `flown` runs
    (None: no run flew its window)."""
    steady = None if median_m is None else {"p50": median_m, "runs": flown}
    return {**_entry(complete=complete, ok=100), "steady_max_abs_error_m": steady}


def _run(status, steady=(0.05, 0.05, 0.05), t=1000.0):
    return {
        "status": status,
        "completed_s": t,
        "steady_max_abs_error_m": list(steady) if steady else None,
        "breach": {"t_s": t, "axis": "x", "error_m": 1.0, "bound_m": 1.0}
        if status == "breached"
        else None,
    }


@pytest.mark.parametrize(
    "counts, expected",
    [
        ({"ok": 100}, "**reproduced**"),
        ({"ok": 99, "breached": 1}, "**refuted**: 1 breached, 0 stalled, 0 failed of 100"),
        ({"ok": 99, "stalled": 1}, "**refuted**: 0 breached, 1 stalled, 0 failed of 100"),
        ({"ok": 99, "failed": 1}, "**refuted**: 0 breached, 0 stalled, 1 failed of 100"),
        ({"invalid": 100}, "**inconclusive**: 100 of 100 runs present, 0 simulated"),
        ({"ok": 60}, "**inconclusive**: 60 of 100 runs present, 60 simulated"),
    ],
)
def test_corridor_verdict_words(counts, expected):
    assert corridor_verdict(_entry(**counts), expected_runs=100) == expected


@pytest.mark.parametrize(
    "status, expected",
    [
        ("ok", "**reproduced**"),
        ("breached", "**refuted** (breached)"),
        ("stalled", "**refuted** (stalled)"),
        ("failed", "**refuted** (failed)"),
    ],
)
def test_single_run_corridor_verdict_reads_the_status(status, expected):
    assert single_run_corridor_verdict(_run(status)) == expected


def test_an_accuracy_claim_is_inconclusive_when_a_run_did_not_fly_its_window():
    assert not_flown(("PPC", _run("ok")), ("PID", _run("ok"))) is None
    words = not_flown(("PPC", _run("stalled", steady=None, t=267.3)), ("PID", _run("ok")))
    assert words == "**inconclusive**: PPC stalled at 267.3 s, before the end of its steady window"


@pytest.mark.parametrize(
    "ablation, full, ablation_tuned, full_tuned, expected",
    [
        # The paper's claim holds where the ablation fails and the full law does not; a stall of
        # the ablation is a failure ("broke down numerically"), and so is one of the full law.
        ("ok", "ok", {"stalled": 3, "ok": 97}, {"ok": 100}, "**reproduced**"),
        (
            "ok",
            "ok",
            {"breached": 3, "ok": 97},
            {"stalled": 1, "ok": 99},
            "**not supported**: the full PPC fails too",
        ),
        (
            "stalled",
            "breached",
            {"ok": 100},
            {"ok": 100},
            "**not supported**: with the paper's gains the full PPC fails too; "
            "with ours the ablation never fails",
        ),
        ("stalled", "ok", {"ok": 100}, {"ok": 100}, "**reproduced** with the paper's gains only"),
        ("ok", "ok", {"ok": 100}, {"ok": 100}, "**refuted**"),
        # With our gains the ablation never fails (the full law stalls once): that supports
        # nothing, so the paper's gains decide, where only the ablation fails.
        (
            "stalled",
            "ok",
            {"ok": 100},
            {"stalled": 1, "ok": 99},
            "**reproduced** with the paper's gains only",
        ),
        # A failed run of the tuned ablation is a failure as a breach or a stall is.
        ("ok", "ok", {"failed": 2, "ok": 98}, {"ok": 100}, "**reproduced**"),
        ("failed", "ok", {"ok": 100}, {"ok": 100}, "**reproduced** with the paper's gains only"),
    ],
)
def test_ablation_verdict_counts_stalls_as_failures(
    ablation, full, ablation_tuned, full_tuned, expected
):
    assert (
        ablation_verdict(
            ablation_literal=_run(ablation),
            full_literal=_run(full),
            ablation_tuned=_entry(**ablation_tuned),
            full_tuned=_entry(**full_tuned),
        )
        == expected
    )


def test_outcome_words():
    assert outcome(_run("ok")) == "no breach"
    assert outcome(_run("breached", t=231.15)) == "breach at 231.2 s on x"
    assert outcome(_run("breached", t=231.151), digits=2) == "breach at 231.15 s on x"
    assert outcome(_run("stalled", t=267.34)) == "stalled at 267.3 s"


@pytest.mark.parametrize(
    "ppc, pid, medians, expected",
    [
        ((0.05, 0.05, 0.05), (0.11, 0.11, 0.11), (0.0515, 0.1004), "**reproduced** (1.9x)"),
        # One axis no better: refuted, whatever the medians say.
        ((0.05, 0.12, 0.05), (0.11, 0.11, 0.11), (0.0515, 0.1004), "**refuted** (1.9x)"),
        ((0.05, 0.05, 0.05), (0.11, 0.11, 0.11), (0.11, 0.10), "**refuted** (0.9x)"),
        (
            (0.05, 0.05, 0.05),
            (0.11, 0.11, 0.11),
            (None, 0.10),
            "**inconclusive**: campaign runs without their steady window: PPC 100 of 100",
        ),
        # A tie on one axis (0.11 and 0.11) is not "more accurate": refuted; 0.1/0.05 = 2.0x.
        ((0.05, 0.11, 0.05), (0.11, 0.11, 0.11), (0.05, 0.1), "**refuted** (2.0x)"),
        # Equal campaign medians: not more accurate either, 1.0x.
        ((0.05, 0.05, 0.05), (0.11, 0.11, 0.11), (0.1, 0.1), "**refuted** (1.0x)"),
        # PID's campaign has no median: nothing to compare with.
        (
            (0.05, 0.05, 0.05),
            (0.11, 0.11, 0.11),
            (0.05, None),
            "**inconclusive**: campaign runs without their steady window: PID 100 of 100",
        ),
    ],
)
def test_accuracy_verdict(ppc, pid, medians, expected):
    ppc_median_m, pid_median_m = medians
    verdict = accuracy_verdict(
        _run("ok", ppc),
        _run("ok", pid),
        ppc_campaign=_campaign(ppc_median_m),
        pid_campaign=_campaign(pid_median_m),
    )
    assert verdict == expected


def test_accuracy_verdict_without_a_steady_window_is_inconclusive():
    words = accuracy_verdict(
        _run("stalled", None, t=300.0),
        _run("ok"),
        ppc_campaign=_campaign(0.05),
        pid_campaign=_campaign(0.1),
    )
    assert words.startswith("**inconclusive**: PPC stalled at 300.0 s")


@pytest.mark.parametrize(
    "early, later, pid_early, expected",
    [
        (
            0.043,
            0.0041,
            0.042,
            "transient reproduced; its cause, learning: **not supported** (PID has it too)",
        ),
        (0.043, 0.0041, 0.010, "**reproduced**"),
        (
            0.0124,
            0.0041,
            0.005,
            "**reproduced**",
        ),  # just above 3x the later error; PID's below half
        # 3x to the digits shown, a hair below in binary (3 x 0.0041 = 0.012300000000000002):
        # the exact edge is test_transient_verdict_edges_and_missing_windows'.
        (0.0123, 0.0041, 0.0, "**refuted** (no large early error)"),
        (math.nan, 0.0041, 0.01, "**inconclusive**: a window has no samples"),
    ],
)
def test_transient_verdict(early, later, pid_early, expected):
    assert (
        transient_verdict(
            _run("ok"), _run("ok"), early_m=early, later_m=later, pid_early_m=pid_early
        )
        == expected
    )


@pytest.mark.parametrize(
    "steady, expected",
    [
        ((0.0040, 0.0041), "**reproduced** (within 3–7 mm)"),
        ((0.0030, 0.0070), "**reproduced** (within 3–7 mm)"),  # both edges inside
        ((0.0029, 0.0041), "**refuted**: partly outside 3–7 mm"),
        ((0.0015, 0.0017), "**refuted**: below 3–7 mm"),  # PID's numbers: not "about 5"
        ((0.0080, 0.0090), "**refuted**: above 3–7 mm"),
    ],
)
def test_about_five_mm_is_two_sided(steady, expected):
    assert ABOUT_TOLERANCE == 0.4
    assert about_verdict(_run("ok", steady), 0.005) == expected


def test_about_verdict_on_a_run_stopped_before_its_window():
    assert about_verdict(_run("breached", None, t=150.0), 0.005).startswith("**inconclusive**")


@pytest.mark.parametrize(
    "worst, statuses, expected",
    [
        (
            {"ppc": 0.00413, "ppc-only": 0.00413, "rbfnn-only": 0.00413},
            "ok",
            "**refuted**: no ablation fails, and each does as well as the full law",
        ),
        (
            {"ppc": 0.004, "ppc-only": 0.0042, "rbfnn-only": 0.004},
            "ok",
            "**refuted**: no ablation fails, and each does as well as the full law",
        ),
        # 5.25 % worse: the halves matter, but nothing "breaks down" (paper 5's claim).
        (
            {"ppc": 0.004, "ppc-only": 0.00421, "rbfnn-only": 0.004},
            "ok",
            "**refuted**: no ablation fails, though one is worse by more than 5 % in its "
            "steady error",
        ),
    ],
)
def test_ablations_on_one_scenario(worst, statuses, expected):
    runs = {k: _run(statuses, (v, v)) for k, v in worst.items()}
    assert same_as_full_law_verdict(runs) == expected


def test_an_ablation_that_breached_reproduces_the_claim_whatever_its_error():
    """rbfnn-only flies on past a breach (its law is defined outside the corridor), so a
    breached run has a steady error: equal to the full law's here, it still failed, which is
    the claim ("does not converge safely"). The full law failing too supports nothing."""
    runs = {
        "ppc": _run("ok", (0.004, 0.004)),
        "ppc-only": _run("ok", (0.004, 0.004)),
        "rbfnn-only": _run("breached", (0.004, 0.004), t=400.0),
    }
    assert same_as_full_law_verdict(runs) == "**reproduced**"
    runs["ppc"] = _run("stalled", (0.004, 0.004), t=1000.0)
    assert same_as_full_law_verdict(runs) == "**not supported**: the full law fails too"


def test_an_ablation_verdict_over_a_partial_tuned_campaign_is_inconclusive():
    """ "With ours the ablation never fails" needs every run: 3 of 100 present, or an empty
    campaign, decide nothing, whatever the literal runs did."""
    for ablation_tuned, full_tuned, expected in (
        (
            _entry(complete=False, ok=3),
            _entry(ok=100),
            "**inconclusive**: ablation has 3 of its runs simulated, the campaign incomplete",
        ),
        (
            _entry(ok=100),
            _entry(complete=False),
            "**inconclusive**: full law has 0 of its runs simulated, the campaign incomplete",
        ),
    ):
        assert (
            ablation_verdict(
                ablation_literal=_run("breached", None, t=120.0),
                full_literal=_run("ok"),
                ablation_tuned=ablation_tuned,
                full_tuned=full_tuned,
            )
            == expected
        )


def test_a_pid_transient_exactly_half_as_large_is_at_least_half():
    early, pid_early = 0.04, 0.02
    assert 0.5 * early == pid_early  # halving is exact in binary: the edge itself
    assert transient_verdict(
        _run("ok"), _run("ok"), early_m=early, later_m=0.0041, pid_early_m=pid_early
    ) == ("transient reproduced; its cause, learning: **not supported** (PID has it too)")


def test_outcome_words_without_an_axis_and_with_more_digits():
    """A breach read back from a campaign row may have no axis (""): no dangling " on ". The
    digits asked for apply to a stall's time as to a breach's: 267.345 -> 267.35 (not 267.3)."""
    no_axis = {"status": "breached", "breach": {"t_s": 12.34, "axis": ""}, "completed_s": 12.34}
    assert outcome(no_axis) == "breach at 12.3 s"
    assert outcome(_run("stalled", t=267.345), digits=2) == "stalled at 267.35 s"
    assert outcome(_run("failed", t=0.0)) == "failed at 0.0 s"


def test_a_campaign_one_run_short_is_inconclusive():
    """99 of 100 runs present, all ok: the missing run could be the breach, so not reproduced."""
    assert corridor_verdict(_entry(ok=99), expected_runs=100) == (
        "**inconclusive**: 99 of 100 runs present, 99 simulated"
    )


def test_accuracy_over_a_partial_campaign_or_one_whose_runs_missed_their_window_is_inconclusive():
    """A median over 70 of 100 runs (30 stalled before their window) or over a campaign with
    runs missing would compare the survivors: inconclusive, saying which."""
    ok = (_run("ok", (0.05, 0.05, 0.05)), _run("ok", (0.11, 0.11, 0.11)))
    assert accuracy_verdict(
        *ok, ppc_campaign=_campaign(0.05, flown=70), pid_campaign=_campaign(0.1)
    ) == ("**inconclusive**: campaign runs without their steady window: PPC 30 of 100")
    assert accuracy_verdict(
        *ok, ppc_campaign=_campaign(0.05), pid_campaign=_campaign(0.1, complete=False)
    ) == ("**inconclusive**: PID has 100 of its runs simulated, the campaign incomplete")


def test_transient_verdict_edges_and_missing_windows():
    """later 2^-8 m, early exactly 3 x 2^-8 m (both exact in binary): "more than 3x" is not
    met at 3x itself, refuted. A NaN later or PID early window, or a PID run that did not fly
    its steady window, leaves the claim inconclusive."""
    later = 2.0**-8
    assert 3 * later == 0.01171875  # exact
    assert transient_verdict(
        _run("ok"), _run("ok"), early_m=0.01171875, later_m=later, pid_early_m=0.0
    ) == ("**refuted** (no large early error)")
    for early, later_m, pid_early in ((0.043, math.nan, 0.01), (0.043, 0.0041, math.nan)):
        assert transient_verdict(
            _run("ok"), _run("ok"), early_m=early, later_m=later_m, pid_early_m=pid_early
        ) == ("**inconclusive**: a window has no samples")
    words = transient_verdict(
        _run("ok"),
        _run("stalled", None, t=150.0),
        early_m=0.043,
        later_m=0.0041,
        pid_early_m=0.01,
    )
    assert words == (
        "**inconclusive**: PID stalled at 150.0 s, before the end of its steady window"
    )


def test_about_verdict_one_axis_inside_one_above_is_partly_outside():
    """5 mm is inside 3-7 mm and 8 mm above it: partly outside, not "above"."""
    assert about_verdict(_run("ok", (0.005, 0.008)), 0.005) == "**refuted**: partly outside 3–7 mm"


def test_an_ablation_is_judged_by_its_worst_axis_and_the_tolerance_edge_is_within():
    """The full law's worst axis 2^-8 m; tolerance 25 % (exact in binary): 1.25 x 2^-8 =
    0.0048828125 m is on the edge, so within. An ablation whose best axis
    equals the full law's but whose worst axis is 1.5x it is worse by more than 5 %."""
    w = 2.0**-8
    edge = {
        "ppc": _run("ok", (w, w)),
        "ppc-only": _run("ok", (w, 0.0048828125)),
    }
    assert same_as_full_law_verdict(edge, tolerance=0.25) == (
        "**refuted**: no ablation fails, and each does as well as the full law"
    )
    one_axis = {"ppc": _run("ok", (0.004, 0.004)), "ppc-only": _run("ok", (0.004, 0.006))}
    assert same_as_full_law_verdict(one_axis) == (
        "**refuted**: no ablation fails, though one is worse by more than 5 % in its steady error"
    )


def test_the_assumptions_note_names_them_in_alphabetical_order():
    """Whatever order the runs list them in: hold before sensing (a stable report text)."""
    from ppc_drake.studies.verdicts import outside_assumptions

    runs = [{"assumptions_broken": ["sensing"]}, {"assumptions_broken": ["hold"]}]
    assert outside_assumptions(runs) == (
        "; tested outside the law's assumptions: hold (1 run), sensing (1 run)"
    )


def test_a_complete_campaign_of_invalid_draws_decides_no_ablation_claim():
    """Every draw refused (100 invalid): complete, but nothing flew, so nothing "never fails"."""
    words = ablation_verdict(
        ablation_literal=_run("ok"),
        full_literal=_run("ok"),
        ablation_tuned=_entry(invalid=100),
        full_tuned=_entry(ok=100),
    )
    assert words == "**inconclusive**: ablation has 0 of its runs simulated"


def test_an_ablation_that_stopped_at_its_breach_reproduces_the_claim():
    """A real ppc-only run stops at its breach, with no steady window (run_metrics gives None):
    that is the claim's "breaks down", not an inconclusive accuracy comparison."""
    runs = {
        "ppc": _run("ok", (0.004, 0.004)),
        "ppc-only": _run("breached", None, t=1.7),
        "rbfnn-only": _run("ok", (0.004, 0.004)),
    }
    assert same_as_full_law_verdict(runs) == "**reproduced**"
    runs["ppc"] = _run("stalled", None, t=900.0)  # as run_metrics gives a stalled run
    assert same_as_full_law_verdict(runs) == "**not supported**: the full law fails too"
