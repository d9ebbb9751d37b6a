"""The PPC-RBFNN law sampled every control period (paper 3, docs/model.md §4.1)."""

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from ppc_drake.models.ppc_law import PpcRbfnnLaw
from ppc_drake.models.ppc_law_compiled import CompiledPpcLaw
from ppc_drake.models.prescribed_performance import prescribed_bound, prescribed_bound_rate
from ppc_drake.systems.safety_filter_state import SafetyFilterState


class PpcRbfnnSampler(LeafSystem):
    """Samples the measurement every period and holds the force u and the adaptive-law drives.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)], `reference` [y_r, y_r', y_r''] (3n, m, m/s,
            m/s^2), `theta_hat` [theta1_hat, theta2_hat] (2n); ppc-ff-bias also
            `bias_acceleration` (n, m/s^2), the estimate it cancels
        out `force` (n, N); `theta_drive` (2n, 1/s), the drives of the adaptive laws; with a
            safety filter (ppc-ff-cbf) also `safety_filter` (systems/safety_filter_state.py)
    State (discrete): the force and the drives, so the force is a zero-order hold and no output
        feeds through to an input; in a batch, per run, the time of its first sample outside
        the corridor (-1 while there is none).
    Assumptions and limitations: the law is defined only strictly inside the corridor; a sample
        outside it ends the run (the corridor monitor normally stops it first, at the crossing).
        With `runs` runs side by side (simulation/batch.py, the n axes run after run), such a
        run's force and drives are held at 0 from then on, and the simulation ends when every
        run's law has been undefined (the corridor monitor ends it when every run has
        breached).

    The drives r1/(2 l1)(z1 lam)^2 S1'S1 and r2/(2 l2) z2^2 S2'S2 depend only on the sample, as
    in a digital controller; the adaptive laws then integrate them in continuous time.
    """

    def __init__(
        self,
        *,
        ppc_config,
        bound_config,
        n_axes,
        period_s,
        variant="ppc",
        runs=1,
        safety_filter=None,
    ):
        super().__init__()
        # The compiled copy of the numpy law: the same arithmetic, about a tenth of its cost.
        self._law = CompiledPpcLaw(PpcRbfnnLaw(ppc_config, variant))
        self._bound = bound_config
        self._n, self._runs = n_axes, runs
        self._state_port = self.DeclareVectorInputPort("state", 2 * n_axes)
        self._reference_port = self.DeclareVectorInputPort("reference", 3 * n_axes)
        self._theta_port = self.DeclareVectorInputPort("theta_hat", 2 * n_axes)
        self._bias_port = (
            self.DeclareVectorInputPort("bias_acceleration", n_axes)
            if variant == "ppc-ff-bias"
            else None
        )
        self._force_index = self.DeclareDiscreteState(n_axes)
        self._drive_index = self.DeclareDiscreteState(2 * n_axes)
        self._undefined_index = self.DeclareDiscreteState(-np.ones(runs))
        # The periodic grid starts at 0, like the loggers', so that both fire at bit-identical
        # times; the initialization event makes the force right at t = 0 (loggers publish before
        # the t = 0 periodic update), which then repeats the same sample.
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._sample)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample)
        self.DeclareStateOutputPort("force", self._force_index)
        self.DeclareStateOutputPort("theta_drive", self._drive_index)
        self._filter = (
            None if safety_filter is None else SafetyFilterState(self, safety_filter, n_axes)
        )

    def _undefined(self, t):
        return EventStatus.ReachedTermination(
            self, f"PPC law undefined at t={t:.6g} s: sampled error outside the corridor"
        )

    def undefined_times(self, context):
        """Each run's first sample time outside the corridor (s), -1 where there is none."""
        return context.get_discrete_state(self._undefined_index).get_value().copy()

    def _sample(self, context, discrete_state):
        n, t, bound = self._n, context.get_time(), self._bound
        x, ref = self._state_port.Eval(context), self._reference_port.Eval(context)
        force, drive = np.empty(n), np.empty(2 * n)
        finite = self._law.sample(
            x,
            ref,
            self._theta_port.Eval(context),
            None if self._bias_port is None else self._bias_port.Eval(context),
            prescribed_bound(t, bound),
            prescribed_bound_rate(t, bound),
            force,
            drive,
        )
        if self._runs == 1:
            if not finite:
                return self._undefined(t)
            if self._filter is not None:  # the law's drives are those of its own force
                force = self._filter.apply(discrete_state, t, force, x, ref)
        else:
            undefined = self.undefined_times(context)
            # [theta1 drives, theta2 drives] of n axes each: (2, runs, axes per run).
            run_finite = np.isfinite(force).reshape(self._runs, -1).all(axis=1) & np.isfinite(
                drive
            ).reshape(2, self._runs, -1).all(axis=(0, 2))
            undefined[(undefined < 0) & ~run_finite] = t
            if (undefined >= 0).all():
                return self._undefined(t)
            ended = np.repeat(undefined >= 0, n // self._runs)
            force, drive = np.where(ended, 0.0, force), np.where(np.tile(ended, 2), 0.0, drive)
            discrete_state.set_value(self._undefined_index, undefined)
        discrete_state.set_value(self._force_index, force)
        discrete_state.set_value(self._drive_index, drive)
        return EventStatus.Succeeded()
