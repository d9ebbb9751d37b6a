"""How a run ended.

The one vocabulary that metrics, tables, campaign rows, summaries and verdicts read.

A run is `ok` only if it flew its whole duration inside the corridor. For the corridor claim of
the PPC family, `stalled` and `failed` count as failures like `breached`: the law did not keep the
error inside by finite control for the whole run (a stall is the paper's "broke down numerically").
"""

OK = "ok"  # flew the whole duration and never left the corridor
BREACHED = "breached"  # left the corridor (its first crossing is recorded); a result, not an error
STALLED = "stalled"  # the integrator's steps collapsed (RunGuard ended the run before its end)
FAILED = "failed"  # the integrator gave up, a state turned non-finite, or the run ended otherwise
INVALID = "invalid"  # a campaign draw that the scenario's validation refused: never simulated

RUN_STATUSES = (OK, BREACHED, STALLED, FAILED)
ALL_STATUSES = RUN_STATUSES + (INVALID,)
# Statuses that are a failure of the corridor promise (everything flown that is not ok).
NOT_KEPT = (BREACHED, STALLED, FAILED)
# Statuses of runs that ended before their duration without a breach: no result, only a cause.
INCOMPLETE = (STALLED, FAILED)


def status_counts(statuses):
    """{status: count} for every status in ALL_STATUSES (zeros included).

    From an iterable of words.
    """
    counts = dict.fromkeys(ALL_STATUSES, 0)
    for status in statuses:
        if status not in counts:
            raise ValueError(f"unknown run status {status!r}; known: {', '.join(ALL_STATUSES)}")
        counts[status] += 1
    return counts
