"""Drives the Simulator over one run: initial state, the PWM's exact switching, the stall and
non-finite guard, and the RunResult with the status that says how the run ended."""

import dataclasses as dc
import time

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorStatus
from pydrake.systems.framework import EventStatus

from ppc_drake.simulation import run_status
from ppc_drake.simulation.closed_loop import PPC_FAMILY, build_closed_loop
from ppc_drake.systems.plugin_controller import PluginError
from ppc_drake.systems.thruster_pwm import ThrusterPwm


@dc.dataclass
class RunResult:
    """The logged time series of one run and how it ended."""

    controller: str
    series: dict  # name -> array (n_samples, width); series["t"] is (n_samples,)
    breach: dict | None  # {"t_s", "axis", "error_m", "bound_m"} of the first breach
    stopped_early: bool
    status_message: str
    status: str  # ok | breached | stalled | failed (see run_status)
    wall_time_s: float
    sim_time_s: float
    integrator_steps: int
    derivative_evaluations: int
    extras: dict = dc.field(default_factory=dict)  # actuator totals, e.g. propellant_kg


def _checkpoints(scenario, count=20):
    """Times at which a long run reports progress: multiples of the control period."""
    period = scenario.control_period_s
    step = max(1, round(scenario.duration_s / count / period)) * period
    times = list(np.arange(step, scenario.duration_s, step))
    return times + [scenario.duration_s]


def make_simulator(scenario, loop):
    """A Simulator of the loop with the scenario's integrator, seed, initial state and estimates."""
    simulator = Simulator(loop.diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    context = simulator.get_mutable_context()
    # Witness functions isolate a corridor crossing in time to a tolerance set by this accuracy.
    context.SetAccuracy(scenario.simulator_config.accuracy)
    loop.diagram.SetRandomContext(context, RandomGenerator(scenario.random_seed))
    plant, plant_config = loop.systems["plant"], scenario.plant()
    plant.set_initial_state(
        plant.GetMyMutableContextFromRoot(context),
        plant_config.initial_position_m,
        plant_config.initial_velocity_m_s,
    )
    if "camera" in loop.systems:
        # The frames held before the first one is latched are the initial position, not 0: a
        # frame of 0 would tell the filter the tug jumped by its whole distance from the origin.
        loop.systems["camera"].set_frames_before_first(context, plant_config.initial_position_m)
    for name in ("estimator", "bias_filter"):
        if name in loop.systems:
            # As if initialised from the first frames: the estimate starts at the true initial
            # state (and no bias).
            estimator = loop.systems[name]
            estimator.GetMyMutableContextFromRoot(context).SetDiscreteState(
                estimator.initial_estimate(
                    plant_config.initial_position_m, plant_config.initial_velocity_m_s
                )
            )
    if loop.controller.is_plugin:
        try:
            loop.systems["controller"].latch_initial_force(context)
        except Exception as err:  # the user's code, at t = 0: a plug-in that cannot fly at all
            raise PluginError(
                f"controller {loop.controller.spec}: its force at t = 0 raised "
                f"{type(err).__name__}: {' '.join(str(err).split())}"
            ) from None
    if loop.controller_name in PPC_FAMILY:
        control = loop.systems["controller"]
        # ppc-only has no adaptation: its estimates are held at 0.
        theta0 = np.zeros(2) if loop.controller_name == "ppc-only" else scenario.ppc.theta_hat0
        control.set_initial_estimates(
            control.GetMyMutableContextFromRoot(context), theta0, len(scenario.axis_names())
        )
    return simulator


class RunGuard:
    """A Simulator monitor that ends a run, with a message saying where, when its integrator
    takes more than `max_steps` steps within one control period (a stall) or when a continuous
    state becomes NaN or infinite (naming the system that holds it)."""

    def __init__(self, simulator, diagram, *, period_s, max_steps):
        self._integrator = simulator.get_integrator()
        self._diagram = diagram
        self._period = period_s
        self._max_steps = max_steps
        self._period_index, self._steps_at_start = -1, 0
        self.status = self.message = None  # STALLED or FAILED, and why, once it ended the run

    def _non_finite_system(self, root_context):
        for system in _leaf_systems(self._diagram):
            state = system.GetMyContextFromRoot(root_context).get_continuous_state_vector()
            if state.size() and not np.all(np.isfinite(state.CopyToVector())):
                return system.GetSystemPathname()
        return "?"

    def __call__(self, root_context):
        t = root_context.get_time()
        index = int(t / self._period)
        steps = self._integrator.get_num_steps_taken()
        if index != self._period_index:
            self._period_index, self._steps_at_start = index, steps
            # Once per control period, not per step: this runs in Python at every step (and
            # the array's own .all(): np.all's dispatch costs more than the check).
            state = root_context.get_continuous_state_vector().CopyToVector()
            if not np.isfinite(state).all():
                return self._end(
                    run_status.FAILED,
                    f"non-finite continuous state in "
                    f"{self._non_finite_system(root_context)} at t={t:.6g} s",
                )
        elif steps - self._steps_at_start > self._max_steps:
            return self._end(
                run_status.STALLED,
                f"integrator stalled: more than {self._max_steps} "
                f"steps within the control period starting at t={index * self._period:.6g} s",
            )
        return EventStatus.DidNothing()

    def _end(self, status, message):
        self.status, self.message = status, message
        return EventStatus.ReachedTermination(self._diagram, message)


def _leaf_systems(diagram):
    for system in diagram.GetSystems():
        if hasattr(system, "GetSystems"):
            yield from _leaf_systems(system)
        else:
            yield system


def advance_exactly(simulator, pwm_systems, boundary_time):
    """simulator.AdvanceTo(boundary_time), stopping at every off instant and switching there.

    AdvanceTo ends its last step exactly at its boundary, so each off instant becomes a step
    boundary, exact to the bit, for one step; the witness alone needs several, because its
    bisection approaches the zero from below. A period's off instants are predicted from the
    command held before it starts; only a period that fires no short pulse needs a stop just
    after its start. Call simulator.Initialize() first (else the first period is left to the
    witness). Returns the last SimulatorStatus.
    """
    root = simulator.get_mutable_context()
    while True:
        contexts = [pwm.GetMyMutableContextFromRoot(root) for pwm in pwm_systems]
        stops = [boundary_time]
        for pwm, c in zip(pwm_systems, contexts):
            off = pwm.next_off_time_s(c)
            if np.isfinite(off):
                stops.append(off)
                continue
            # No pulse left to close in this period: go straight to the next period's first
            # off instant when it can be predicted (one AdvanceTo instead of two), else stop
            # just after the period start to read it.
            predicted = pwm.predicted_next_off_time_s(c)
            stops.append(predicted if np.isfinite(predicted) else pwm.next_period_start_s(c))
        stop, t_before = min(stops), root.get_time()
        status = simulator.AdvanceTo(max(stop, t_before))
        closed = [pwm.switch_off_due(c) for pwm, c in zip(pwm_systems, contexts)]
        if not status.succeeded() or stop >= boundary_time:
            return status
        if root.get_time() == t_before and not any(closed):
            # The same stop again would repeat forever: an off instant that is not due there.
            raise RuntimeError(f"thruster PWM: no pulse due at its off instant t={stop!r} s")


def advance(simulator, scenario, pwm, progress, *, errors=RuntimeError):
    """Advance to the duration (through the progress checkpoints); (status, failure message).
    `errors`: the exceptions that end the run as failed (a plug-in's code may raise any)."""
    context = simulator.get_mutable_context()
    status = simulator.Initialize()
    stops = _checkpoints(scenario) if progress else [scenario.duration_s]
    if status.reason() != SimulatorStatus.ReturnReason.kReachedBoundaryTime:
        stops = []  # an initialization event already ended the run (e.g. outside the corridor)
    for t_stop in stops:
        try:
            # With thrusters, stop at every off instant so that each switch is a step boundary.
            status = advance_exactly(simulator, pwm, t_stop) if pwm else simulator.AdvanceTo(t_stop)
        except errors as err:  # e.g. the integrator gave up (step size below its minimum)
            kind = "" if type(err) is RuntimeError else f"{type(err).__name__}: "
            return status, (
                f"simulation failed at t={context.get_time():.6g} s: "
                f"{kind}{' '.join(str(err).split())}"
            )
        if progress:
            progress(context.get_time(), scenario.duration_s)
        if context.get_time() < t_stop:
            break  # terminated early: the status says why
    return status, None


def _breach_entry(t_s, axis_name, error_m, bound_m):
    return {
        "t_s": float(t_s),
        "axis": axis_name,
        "error_m": float(error_m),
        "bound_m": float(bound_m),
    }


def _first_breach(loop, context, scenario, stopped_early):
    """The first breach, or None; and, for a run stopped otherwise, how close it was (words)."""
    corridor = loop.systems["corridor"]
    corridor_context = corridor.GetMyContextFromRoot(context)
    record = corridor.breach_record(corridor_context)
    axes = scenario.axis_names()
    if record.breached:
        return _breach_entry(record.t_s, axes[int(record.axis)], record.error_m, record.bound_m), ""
    if not stopped_early:
        return None, ""
    # The law refused a sample outside the corridor that the witness did not see (an excursion
    # that left and re-entered within one integrator step): still a breach.
    error = np.abs(corridor.GetInputPort("error").Eval(corridor_context))
    bound = corridor.GetOutputPort("bound").Eval(corridor_context)[0]
    axis = int(np.argmax(error))
    if error[axis] >= bound:
        return _breach_entry(context.get_time(), axes[axis], error[axis], bound), ""
    return None, f" (|e|/e_h = {error[axis] / bound:.6g} on {axes[axis]})"  # e.g. a stall


def _series(loop, context):
    series = {}
    for name, logger in loop.loggers.items():
        log = logger.FindLog(context)
        series["t"] = log.sample_times()
        series[name] = log.data().T.copy()
    return series


def _pwm_totals(pwm, context):
    if not pwm:
        return {}
    pwm_context = pwm[0].GetMyContextFromRoot(context)
    return {
        "delivered_impulse_n_s": float(pwm[0].GetOutputPort("impulse_n_s").Eval(pwm_context).sum()),
        "propellant_kg": float(pwm[0].GetOutputPort("propellant_kg").Eval(pwm_context)[0]),
    }


def simulate(scenario, controller, *, loop=None, progress=None, guard=True):
    """Simulate one controller on the scenario; stops at a PPC corridor breach (see CorridorMonitor)
    or when the integrator stalls (more than scenario.max_steps_per_period steps in one period)
    or a state turns non-finite (RunGuard). The result's status says which (run_status).

    progress, if given, is called as progress(t_s, duration_s) about 20 times during the run.
    guard=False leaves the RunGuard out, for the bench's ablation only: a stall then runs on.
    """
    loop = loop or build_closed_loop(scenario, controller)
    simulator = make_simulator(scenario, loop)
    context = simulator.get_mutable_context()
    monitor = RunGuard(
        simulator,
        loop.diagram,
        period_s=scenario.control_period_s,
        max_steps=scenario.max_steps_per_period,
    )
    if guard:
        simulator.set_monitor(monitor)
    pwm = (
        [loop.systems["actuator"]] if isinstance(loop.systems.get("actuator"), ThrusterPwm) else []
    )

    start = time.perf_counter()
    status, failure = advance(
        simulator,
        scenario,
        pwm,
        progress,
        errors=Exception if loop.controller.is_plugin else RuntimeError,
    )
    wall = time.perf_counter() - start
    simulator.clear_monitor()  # the guard refers to the simulator: a cycle Python cannot collect
    stopped_early = context.get_time() < scenario.duration_s
    last_logged = loop.loggers["state"].FindLog(context).sample_times()
    if stopped_early and (last_logged.size == 0 or last_logged[-1] < context.get_time()):
        loop.diagram.ForcedPublish(context)  # log the state at the instant the run ended

    breach, closeness = _first_breach(loop, context, scenario, stopped_early)
    message = (failure or monitor.message or status.FormatMessage()) + closeness
    if breach is not None:
        ended = run_status.BREACHED  # a PID run goes on after it: sim_time_s says how far it flew
    elif not stopped_early:
        ended = run_status.OK
    elif failure is None and monitor.status is not None:
        ended = monitor.status
    else:  # the integrator threw, or the run ended for a reason nothing here foresaw
        ended = run_status.FAILED
    integrator = simulator.get_integrator()
    return RunResult(
        controller=loop.controller_name,
        series=_series(loop, context),
        breach=breach,
        stopped_early=stopped_early,
        status_message=message,
        status=ended,
        wall_time_s=wall,
        sim_time_s=context.get_time(),
        integrator_steps=integrator.get_num_steps_taken(),
        derivative_evaluations=integrator.get_num_derivative_evaluations(),
        extras=_pwm_totals(pwm, context),
    )
