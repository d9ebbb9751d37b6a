"""Builds the closed-loop Diagram of a scenario and simulates it with Drake's Simulator."""

import dataclasses as dc
import time

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import Gain, LogVectorOutput, RandomSource

from ppc_drake import run_status
from ppc_drake.systems.camera_sensor import make_camera_sensor
from ppc_drake.systems.corridor_monitor import (AXIS, BOUND_M, BREACHED, ERROR_M, T_S,
                                                CorridorMonitor, make_tracking_error)
from ppc_drake.systems.cw_plant import make_cw_plant, set_initial_state
from ppc_drake.systems.pid_controller import DiscretePid
from ppc_drake.systems.ppc_rbfnn_controller import make_ppc_rbfnn_controller, set_initial_estimates
from ppc_drake.systems.reference import make_path_reference, make_sinusoid_reference
from ppc_drake.systems.table_plant import make_table_plant
from ppc_drake.systems.truss_plant import make_towed_truss_plant
from ppc_drake.systems.thruster_pwm import ServoFanActuator, ThrusterPwm, advance_exactly
from ppc_drake.systems.velocity_estimator import make_velocity_estimator

# The paper's controller, its two ablations (SPEC 6), our feed-forward variant, the PID baseline.
CONTROLLERS = ("ppc", "ppc-only", "rbfnn-only", "ppc-ff", "pid")
PPC_FAMILY = ("ppc", "ppc-only", "rbfnn-only", "ppc-ff")
# The distinct Diagrams: the ablations have the PPC's structure.
DIAGRAM_CONTROLLERS = ("ppc", "pid")

# The loggers and what they record: name -> (system, output port).
LOGGED = {
    "state": ("plant", "state"),
    "reference": ("reference", "reference"),
    "error": ("error", "error"),
    "bound": ("corridor", "bound"),
    "force": ("controller", "force"),
}


@dc.dataclass
class ClosedLoop:
    """A built closed loop and the handles needed to initialise and read it."""

    diagram: object
    controller_name: str
    systems: dict
    loggers: dict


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


def _make_plant(scenario):
    if scenario.truss is not None:
        return make_towed_truss_plant(scenario.orbit, scenario.truss)
    if scenario.orbit is not None:
        return make_cw_plant(scenario.orbit)
    return make_table_plant(scenario.table)


def _make_actuator(scenario, n_axes):
    """The thruster PWM, the servo fans, or None for the ideal force of paper section 5."""
    if scenario.thrusters is not None:
        pwm = ThrusterPwm(scenario.thrusters, switch_by_witness=False)  # see simulate()
        pwm.set_name("thruster_pwm")
        return pwm
    if scenario.servo_fans is not None:
        return ServoFanActuator(scenario.servo_fans, n_axes)
    return None


def build_closed_loop(scenario, controller):
    """The Diagram of plant, disturbance, reference, corridor monitor, sensor, controller,
    actuator and loggers."""
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    n = len(scenario.axis_names())
    period = scenario.control_period_s
    plant_config = scenario.plant()
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", _make_plant(scenario))
    noise = builder.AddNamedSystem(
        "disturbance_noise",
        RandomSource(RandomDistribution.kGaussian, n, plant_config.disturbance_period_s))
    scale = builder.AddNamedSystem("disturbance_std", Gain(plant_config.disturbance_std_n, n))
    reference = builder.AddSystem(make_path_reference(scenario.path) if scenario.path is not None
                                  else make_sinusoid_reference(scenario.reference))
    error = builder.AddSystem(make_tracking_error(n))
    corridor = builder.AddNamedSystem(
        # Past the corridor the transformed laws are undefined; rbfnn-only and PID are not.
        "corridor", CorridorMonitor(scenario.bound, n,
                                    stop_on_breach=controller != "rbfnn-only" and controller != "pid"))
    if controller in PPC_FAMILY:
        control = make_ppc_rbfnn_controller(scenario.resolved_ppc(), scenario.bound, n, period,
                                            controller)
    else:
        control = DiscretePid(scenario.pid, n, period)
        control.set_name("pid_controller")
    control = builder.AddSystem(control)
    systems = {"plant": plant, "reference": reference, "error": error, "corridor": corridor,
               "controller": control}

    builder.Connect(noise.get_output_port(), scale.get_input_port())
    builder.Connect(scale.get_output_port(), plant.GetInputPort("disturbance_force"))
    actuator = _make_actuator(scenario, n)
    if actuator is None:
        builder.Connect(control.GetOutputPort("force"), plant.GetInputPort("thrust_force"))
    else:
        systems["actuator"] = builder.AddSystem(actuator)
        builder.Connect(control.GetOutputPort("force"), actuator.GetInputPort("force_command"))
        builder.Connect(actuator.GetOutputPort("force"), plant.GetInputPort("thrust_force"))
    # The controller sees the camera's Kalman estimate, or the true state; the corridor is a
    # physical fact, so the error is always that of the true state.
    measured = plant.GetOutputPort("state")
    if scenario.camera is not None:
        c = scenario.camera
        camera = systems["camera"] = builder.AddSystem(
            make_camera_sensor(c.noise_std_m, c.period_s, c.latency_s, n))
        estimator = systems["estimator"] = builder.AddSystem(make_velocity_estimator(
            c.noise_std_m, c.acceleration_std_m_s2, c.period_s, n, c.prediction_periods,
            c.model_mass_kg))
        if c.model_mass_kg is not None:
            builder.Connect(control.GetOutputPort("force"), estimator.GetInputPort("force_command"))
        builder.Connect(plant.GetOutputPort("state"), camera.GetInputPort("state"))
        builder.Connect(camera.GetOutputPort("measured_position"),
                        estimator.GetInputPort("measured_position"))
        measured = estimator.GetOutputPort("estimated_state")
    builder.Connect(measured, control.GetInputPort("state"))
    builder.Connect(plant.GetOutputPort("state"), error.GetInputPort("state"))
    for consumer in (control, error):
        builder.Connect(reference.get_output_port(), consumer.GetInputPort("reference"))
    builder.Connect(error.get_output_port(), corridor.GetInputPort("error"))

    logged = dict(LOGGED)
    if controller in PPC_FAMILY:
        logged["theta_hat"] = ("controller", "theta_hat")
    if scenario.camera is not None:
        logged["estimated_state"] = ("estimator", "estimated_state")
    if actuator is not None:
        logged["applied_force"] = ("actuator", "force")
    if scenario.truss is not None:
        logged["truss_state"] = ("plant", "truss_state")
    loggers = {}
    for name, (system, port) in logged.items():
        loggers[name] = LogVectorOutput(systems[system].GetOutputPort(port), builder, period)
        loggers[name].set_name(f"log_{name}")
    diagram = builder.Build()
    diagram.set_name(f"closed_loop_{controller}")
    return ClosedLoop(diagram, controller, systems, loggers)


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
    set_initial_state(plant, plant.GetMyMutableContextFromRoot(context), plant_config)
    if "camera" in loop.systems:
        # The frames held before the first one is latched are the initial position, not 0: a
        # frame of 0 would tell the filter the tug jumped by its whole distance from the origin.
        loop.systems["camera"].set_frames_before_first(context, plant_config.initial_position_m)
    if "estimator" in loop.systems:
        # As if initialised from the first frames: the estimate starts at the true initial state.
        estimator = loop.systems["estimator"]
        estimator.GetMyMutableContextFromRoot(context).SetDiscreteState(
            np.concatenate([plant_config.initial_position_m, plant_config.initial_velocity_m_s]))
    if loop.controller_name in PPC_FAMILY:
        control = loop.systems["controller"]
        set_initial_estimates(control, control.GetMyMutableContextFromRoot(context),
                              scenario.ppc, len(scenario.axis_names()),
                              held_at_zero=loop.controller_name == "ppc-only")
    return simulator


class RunGuard:
    """A Simulator monitor that ends a run, with a message saying where, when its integrator
    takes more than `max_steps` steps within one control period (a stall) or when a continuous
    state becomes NaN or infinite (naming the system that holds it)."""

    def __init__(self, simulator, diagram, period_s, max_steps):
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
            # Once per control period, not per step: this runs in Python at every step.
            if not np.all(np.isfinite(root_context.get_continuous_state_vector().CopyToVector())):
                return self._end(run_status.FAILED, f"non-finite continuous state in "
                                 f"{self._non_finite_system(root_context)} at t={t:.6g} s")
        elif steps - self._steps_at_start > self._max_steps:
            return self._end(run_status.STALLED, f"integrator stalled: more than {self._max_steps} "
                             f"steps within the control period starting at t={index * self._period:.6g} s")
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


def simulate(scenario, controller, loop=None, progress=None):
    """Simulate one controller on the scenario; stops at a PPC corridor breach (see CorridorMonitor)
    or when the integrator stalls (more than scenario.max_steps_per_period steps in one period)
    or a state turns non-finite (RunGuard). The result's status says which (run_status).

    progress, if given, is called as progress(t_s, duration_s) about 20 times during the run.
    """
    loop = loop or build_closed_loop(scenario, controller)
    simulator = make_simulator(scenario, loop)
    context = simulator.get_mutable_context()
    guard = RunGuard(simulator, loop.diagram, scenario.control_period_s,
                     scenario.max_steps_per_period)
    simulator.set_monitor(guard)

    start = time.perf_counter()
    status = simulator.Initialize()
    stops = _checkpoints(scenario) if progress else [scenario.duration_s]
    if status.reason() != SimulatorStatus.ReturnReason.kReachedBoundaryTime:
        stops = []  # an initialization event already ended the run (e.g. outside the corridor)
    pwm = [loop.systems["actuator"]] if isinstance(loop.systems.get("actuator"), ThrusterPwm) else []
    failure = None
    for t_stop in stops:
        try:
            # With thrusters, stop at every off instant so that each switch is a step boundary.
            status = advance_exactly(simulator, pwm, t_stop) if pwm else simulator.AdvanceTo(t_stop)
        except RuntimeError as err:  # e.g. the integrator gave up (step size below its minimum)
            failure = f"simulation failed at t={context.get_time():.6g} s: {' '.join(str(err).split())}"
            break
        if progress:
            progress(context.get_time(), scenario.duration_s)
        if context.get_time() < t_stop:
            break  # terminated early: the status says why
    wall = time.perf_counter() - start
    simulator.clear_monitor()  # the guard refers to the simulator: a cycle Python cannot collect
    stopped_early = context.get_time() < scenario.duration_s
    message = failure or guard.message or status.FormatMessage()
    last_logged = loop.loggers["state"].FindLog(context).sample_times()
    if stopped_early and (last_logged.size == 0 or last_logged[-1] < context.get_time()):
        loop.diagram.ForcedPublish(context)  # log the state at the instant the run ended

    series = {}
    for name, logger in loop.loggers.items():
        log = logger.FindLog(context)
        series["t"] = log.sample_times()
        series[name] = log.data().T.copy()
    corridor = loop.systems["corridor"]
    corridor_context = corridor.GetMyContextFromRoot(context)
    record = corridor_context.get_discrete_state(0).get_value()
    breach = None
    if record[BREACHED]:
        breach = {"t_s": float(record[T_S]), "axis": scenario.axis_names()[int(record[AXIS])],
                  "error_m": float(record[ERROR_M]), "bound_m": float(record[BOUND_M])}
    elif stopped_early:
        # The law refused a sample outside the corridor that the witness did not see (an
        # excursion that left and re-entered within one integrator step): still a breach.
        error = np.abs(corridor.GetInputPort("error").Eval(corridor_context))
        bound = corridor.GetOutputPort("bound").Eval(corridor_context)[0]
        axis = int(np.argmax(error))
        if error[axis] >= bound:
            breach = {"t_s": float(context.get_time()), "axis": scenario.axis_names()[axis],
                      "error_m": float(error[axis]), "bound_m": float(bound)}
        else:  # stopped for another reason (a stall): say how close to the corridor it was
            message += f" (|e|/e_h = {error[axis] / bound:.6g} on {scenario.axis_names()[axis]})"
    if breach is not None:
        status = run_status.BREACHED  # a PID run goes on after it: sim_time_s says how far it flew
    elif not stopped_early:
        status = run_status.OK
    elif failure is None and guard.status is not None:
        status = guard.status
    else:  # the integrator threw, or the run ended for a reason nothing here foresaw
        status = run_status.FAILED
    extras = {}
    if pwm:
        pwm_context = pwm[0].GetMyContextFromRoot(context)
        extras["delivered_impulse_n_s"] = float(pwm[0].GetOutputPort("impulse_n_s").Eval(pwm_context).sum())
        extras["propellant_kg"] = float(pwm[0].GetOutputPort("propellant_kg").Eval(pwm_context)[0])
    integrator = simulator.get_integrator()
    return RunResult(controller=controller, series=series, breach=breach,
                     stopped_early=stopped_early, status_message=message, status=status,
                     wall_time_s=wall, sim_time_s=context.get_time(),
                     integrator_steps=integrator.get_num_steps_taken(),
                     derivative_evaluations=integrator.get_num_derivative_evaluations(),
                     extras=extras)
