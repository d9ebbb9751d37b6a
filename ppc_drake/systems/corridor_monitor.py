"""The safety corridor as a fact of the run: the bound e_h(t) and the exact first breach
(docs/model.md §3, §10)."""

import math

import numpy as np
from pydrake.common.containers import namedview
from pydrake.systems.framework import (
    BasicVector,
    EventStatus,
    LeafSystem,
    UnrestrictedUpdateEvent,
    WitnessFunctionDirection,
)

from ppc_drake.models.prescribed_performance import prescribed_bound_rate

# The `breach` discrete state: breached (0/1), its time (s), the axis index, |e| and e_h (m).
BreachRecord = namedview("BreachRecord", ["breached", "t_s", "axis", "error_m", "bound_m"])


class CorridorMonitor(LeafSystem):
    """The corridor e_h(t) = a exp(-t/T) + b and the first instant |e_j| reaches it, for one run
    or for each of `runs` runs simulated side by side (simulation/batch.py).

    Ports:
        in  `error` (runs n, m), run after run
        out `bound` e_h(t) (1, m); `corridor` [e_h (m), e_h' (m/s)], what a plug-in
            controller may read; `breach` the BreachRecord of each run's first crossing
            [breached (0/1), t (s), axis index, |e| (m), e_h (m)], run after run
    State: the BreachRecords (discrete, each written once by the witness's event).
    Assumptions and limitations: the crossing is located to the integrator's witness isolation
        tolerance; an excursion that leaves and re-enters within one step is not seen here
        (the simulator checks the sample the law refused).

    A witness function, e_h - max_j |e_j| over the runs not yet breached, lets the integrator
    locate the crossing in time (to its isolation tolerance) rather than at the next logged
    sample. One witness over all axes and runs rather than one per axis: it is evaluated in
    Python at every step, and the maximum is continuous, which is all the crossing search needs;
    a breached run leaves it, so the others' crossings are still seen. With `stop_on_breach`
    the simulation terminates once every run has breached: past the corridor the PPC law is
    undefined, and stopping there also ends the stiff approach to the bound that otherwise
    stalls the integrator (docs/model.md §10).
    """

    def __init__(self, bound_config, n_axes, stop_on_breach, runs=1):
        super().__init__()
        self._bound = bound_config
        self._a, self._T, self._b = bound_config.a, bound_config.T, bound_config.b
        self._stop = stop_on_breach
        self._n, self._runs = n_axes, runs
        self._width = len(BreachRecord.get_fields())
        self._error_port = self.DeclareVectorInputPort("error", runs * n_axes)
        self._breach_index = self.DeclareDiscreteState(runs * self._width)
        self.DeclareVectorOutputPort("bound", BasicVector(1), self._calc_bound)
        self.DeclareVectorOutputPort("corridor", BasicVector(2), self._calc_corridor)
        self.DeclareStateOutputPort("breach", self._breach_index)
        self._witness = self.MakeWitnessFunction(
            "corridor_margin",
            WitnessFunctionDirection.kPositiveThenNonPositive,
            self._margin,
            UnrestrictedUpdateEvent(lambda context, event, state: self._on_breach(context, state)),
        )

    # The bench's ablation only (studies/bench.callback_costs): without its witness a breach
    # is seen only at the sample the law refuses, late, so a run flown so is a timing only.
    locates_breach = True

    def DoGetWitnessFunctions(self, context):
        return [self._witness] if self.locates_breach else []

    def _e_h(self, context):
        # math.exp: this runs at every integrator step, where numpy's scalar overhead shows.
        return self._a * math.exp(-context.get_time() / self._T) + self._b

    def _margin(self, context):
        if self._runs == 1:
            # Builtins on a 2-3 element list: numpy's per-call overhead is most of this
            # function's cost, and it runs at every integrator step.
            if context.get_discrete_state(self._breach_index).GetAtIndex(0):
                return self._e_h(context)  # breached once: no later crossing is recorded
            return self._e_h(context) - max(map(abs, self._error_port.Eval(context).tolist()))
        watched = self._run_errors(context)[self._records(context)[:, 0] == 0.0]
        return self._e_h(context) - (watched.max() if watched.size else 0.0)

    def _run_errors(self, context):
        """max_j |e_j| of each run (m)."""
        return np.abs(self._error_port.Eval(context)).reshape(self._runs, self._n).max(axis=1)

    def _records(self, context):
        return context.get_discrete_state(self._breach_index).get_value().reshape(self._runs, -1)

    def _calc_bound(self, context, output):
        output.SetAtIndex(0, self._e_h(context))

    def _calc_corridor(self, context, output):
        rate = prescribed_bound_rate(context.get_time(), self._bound)
        output.SetFromVector([self._e_h(context), rate])

    def breach_record(self, context, run=0):
        """The BreachRecord of one run held in this system's context (a copy)."""
        return BreachRecord(self._records(context)[run].copy())

    def _on_breach(self, context, state):
        records = self._records(context).copy()
        e_h, run_errors = self._e_h(context), self._run_errors(context)
        error = np.abs(self._error_port.Eval(context)).reshape(self._runs, self._n)
        fresh = records[:, 0] == 0.0
        # The run the crossing was isolated on (its margin is 0 to the isolation tolerance,
        # either side), and any other that is past the bound at the same instant.
        crossed = fresh & (run_errors >= e_h)
        if fresh.any():
            crossed[np.flatnonzero(fresh)[np.argmax(run_errors[fresh])]] = True
        for run in np.flatnonzero(crossed):
            axis = int(np.argmax(error[run]))
            records[run] = [1.0, context.get_time(), axis, error[run, axis], e_h]
        state.get_mutable_discrete_state(self._breach_index).SetFromVector(records.ravel())
        if self._stop and records[:, 0].all():
            return EventStatus.ReachedTermination(self, "corridor breached")
        return EventStatus.Succeeded()
