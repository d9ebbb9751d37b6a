"""The closed-loop Diagram of a scenario: plant, disturbance, planned path, corridor, sensing,
controller, actuator and loggers, wired in one DiagramBuilder."""

import dataclasses as dc

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Gain,
    LogVectorOutput,
    RandomSource,
    Sine,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from ppc_drake.models.mpc import corridor_margin_m
from ppc_drake.models.paths import peak_acceleration_m_s2, sinusoid_peak_acceleration_m_s2
from ppc_drake.models.ppc_law import PPC_FAMILY, feedforward_mass_kg
from ppc_drake.models.safety_filter import CorridorBarrier
from ppc_drake.simulation.controllers import CONTROLLERS, FILTERED, resolve_controller
from ppc_drake.systems.actuator_errors import ActuatorErrors
from ppc_drake.systems.bias_filter import TrueStateBiasFilter
from ppc_drake.systems.camera_sensor import CameraSensor
from ppc_drake.systems.corridor_monitor import CorridorMonitor
from ppc_drake.systems.corridor_mpc import CorridorMpc
from ppc_drake.systems.cw_plant import ClohessyWiltshirePlant
from ppc_drake.systems.mpc_controller import MpcController
from ppc_drake.systems.pid_controller import DiscretePid
from ppc_drake.systems.ppc_rbfnn_controller import PpcRbfnnController
from ppc_drake.systems.servo_fans import ServoFanActuator
from ppc_drake.systems.sinusoid_reference import SinusoidReferenceSource
from ppc_drake.systems.table_plant import AirBearingTablePlant
from ppc_drake.systems.thruster_pwm import ThrusterPwm
from ppc_drake.systems.tracking_error import TrackingError
from ppc_drake.systems.transfer_path_reference import TransferPathSource
from ppc_drake.systems.truss_plant import TowedTrussPlant
from ppc_drake.systems.velocity_estimator import VelocityEstimator

__all__ = ["CONTROLLERS", "DIAGRAM_CONTROLLERS", "ClosedLoop", "build_closed_loop"]
# The distinct Diagrams: the ablations and ppc-ff have the PPC's structure; ppc-ff-bias adds
# its bias estimate; a filtered controller has its nominal one's, plus the filter's record.
DIAGRAM_CONTROLLERS = ("ppc", "ppc-ff-bias", "pid", "mpc")

# The loggers every loop has: name -> (system, output port).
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
    controller: object  # the Controller (simulation/controllers.py)
    systems: dict
    loggers: dict

    @property
    def controller_name(self):
        """What rows, files and plots call the controller (Controller.name)."""
        return self.controller.name


def _plant(scenario):
    if scenario.truss is not None:
        return TowedTrussPlant(scenario.orbit, scenario.truss)
    if scenario.orbit is not None:
        return ClohessyWiltshirePlant(scenario.orbit)
    return AirBearingTablePlant(scenario.table)


def _actuator(scenario, n_axes):
    """The thruster PWM, the servo fans, or None for the ideal force of paper section 5."""
    if scenario.thrusters is not None:
        # simulator.advance_exactly switches the pulses off at their instants: no witness.
        pwm = ThrusterPwm(scenario.thrusters, switch_by_witness=False)
        pwm.set_name("thruster_pwm")
        return pwm
    if scenario.servo_fans is not None:
        return ServoFanActuator(scenario.servo_fans, n_axes)
    return None


def barrier(scenario):
    """The corridor's barrier filter (models/safety_filter.py) over the cbf group's mass range,
    or the PID's nominal mass as if known."""
    masses = scenario.cbf.mass_range_kg or [scenario.pid.nominal_mass_kg] * 2
    if scenario.path is not None:
        peak = peak_acceleration_m_s2(scenario.path)
    else:
        peak = sinusoid_peak_acceleration_m_s2(scenario.reference)
    return CorridorBarrier(
        scenario.cbf,
        bound=scenario.bound,
        masses_kg=masses,
        force_limits_n=scenario.force_limits_n(),
        disturbance_std_n=scenario.plant().disturbance_std_n,
        path_acceleration=float(np.max(peak)),
    )


def planned_acceleration(scenario):
    """times (s, on the control grid) -> y_r'' there (len, n: m/s^2), tabulated once over the run
    and a horizon past its end (the MPC looks that far ahead)."""
    T = scenario.control_period_s
    count = int(round(scenario.duration_s / T)) + scenario.mpc.horizon_steps + 2
    grid = T * np.arange(count)
    if scenario.path is None:
        table = scenario.planned_path_at(grid[:, None])[2]
    else:
        table = np.array([scenario.planned_path_at(t)[2] for t in grid])
    last = count - 1
    return lambda times: table[np.minimum(np.rint(np.asarray(times) / T).astype(int), last)]


def mpc_program(scenario, n_axes, *, shortcut=True):
    """The MPC's program for `scenario` (systems/corridor_mpc.py): the PID's nominal mass unless
    the mpc group names one, the actuator's limits, the corridor tightened by the rule."""
    mass = scenario.mpc.mass_kg or scenario.pid.nominal_mass_kg
    return CorridorMpc(
        scenario.mpc,
        n_axes=n_axes,
        period_s=scenario.control_period_s,
        mass_kg=mass,
        force_limits_n=scenario.force_limits_n(),
        bound=scenario.bound,
        margin_m=corridor_margin_m(scenario.mpc, scenario, mass),
        shortcut=shortcut,
    )


def _mpc(scenario, n_axes):
    mpc = MpcController(
        mpc_program(scenario, n_axes),
        n_axes=n_axes,
        period_s=scenario.control_period_s,
        horizon_steps=scenario.mpc.horizon_steps,
        path_ddot=planned_acceleration(scenario),
    )
    mpc.set_name("mpc_controller")
    return mpc


def make_controller(scenario, controller, n_axes, runs=1):
    """The controller's system for n_axes axes (those of `runs` runs side by side, for the
    PPC family and the PID: simulation/batch.py); controller a resolved Controller."""
    if controller.is_plugin:
        return controller.make_system(scenario)
    controller = controller.name
    safety_filter = barrier(scenario) if controller in FILTERED else None
    if controller in PPC_FAMILY:
        return PpcRbfnnController(
            ppc_config=scenario.resolved_ppc(),
            bound_config=scenario.bound,
            n_axes=n_axes,
            period_s=scenario.control_period_s,
            variant=controller,
            runs=runs,
            safety_filter=safety_filter,
        )
    if controller == "mpc":
        return _mpc(scenario, n_axes)
    pid = DiscretePid(scenario.pid, n_axes, scenario.control_period_s, safety_filter=safety_filter)
    pid.set_name("pid_controller")
    return pid


def _add_plant_and_disturbance(builder, scenario, n_axes):
    plant_config = scenario.plant()
    plant = builder.AddNamedSystem("plant", _plant(scenario))
    noise = builder.AddNamedSystem(
        "disturbance_noise",
        RandomSource(RandomDistribution.kGaussian, n_axes, plant_config.disturbance_period_s),
    )
    scale = builder.AddNamedSystem("disturbance_std", Gain(plant_config.disturbance_std_n, n_axes))
    builder.Connect(noise.get_output_port(), scale.get_input_port())
    forces = [scale.get_output_port()]
    p = scenario.perturbation
    if p is not None and p.has_forces():
        forces += _perturbation_forces(builder, p, n_axes, scenario.duration_s)
        total = builder.AddNamedSystem("disturbance_total", Adder(len(forces), n_axes))
        for i, port in enumerate(forces):
            builder.Connect(port, total.get_input_port(i))
        forces = [total.get_output_port()]
    builder.Connect(forces[0], plant.GetInputPort("disturbance_force"))
    return plant


def _perturbation_forces(builder, p, n_axes, duration_s):
    """The output ports of the perturbation's forces (models/perturbation.py): Drake sources."""
    ports = []
    if p.bias_n is not None:
        bias = builder.AddNamedSystem("perturbation_bias", ConstantVectorSource(p.bias_n))
        ports.append(bias.get_output_port())
    if p.sine_amplitude_n is not None:
        phase = p.sine_phase_rad if p.sine_phase_rad is not None else np.zeros(n_axes)
        sine = builder.AddNamedSystem(
            "perturbation_sine",
            Sine(
                np.asarray(p.sine_amplitude_n, float),
                2.0 * np.pi * np.asarray(p.sine_frequency_hz, float),
                np.asarray(phase, float),
            ),
        )
        ports.append(sine.get_output_port(0))
    if p.step_n is not None:
        # Zero before step_time_s, step_n from it on (to past the run's end).
        end = max(duration_s, p.step_time_s) + 1.0
        times = [0.0, p.step_time_s, end] if p.step_time_s > 0.0 else [0.0, end]
        values = np.column_stack(
            [np.zeros(n_axes), p.step_n, p.step_n] if p.step_time_s > 0.0 else [p.step_n] * 2
        )
        step = builder.AddNamedSystem(
            "perturbation_step", TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, values))
        )
        ports.append(step.get_output_port())
    return ports


def _add_actuation(builder, systems, scenario, n_axes):
    """The controller's force reaches the plant through the actuator, if any."""
    control, plant = systems["controller"], systems["plant"]
    actuator = _actuator(scenario, n_axes)
    received = plant.GetInputPort("thrust_force")
    p = scenario.perturbation
    if p is not None and p.has_actuator_errors():
        errors = systems["actuator_errors"] = builder.AddSystem(ActuatorErrors(p, n_axes))
        builder.Connect(errors.GetOutputPort("received_force"), received)
        received = errors.GetInputPort("force")
    if actuator is None:
        builder.Connect(control.GetOutputPort("force"), received)
        return
    systems["actuator"] = builder.AddSystem(actuator)
    builder.Connect(control.GetOutputPort("force"), actuator.GetInputPort("force_command"))
    builder.Connect(actuator.GetOutputPort("force"), received)


def _add_sensing(builder, systems, scenario, n_axes):
    """The controller sees the camera's Kalman estimate, or the true state; ppc-ff-bias also
    an estimate of the bias it cancels, from the camera's filter or from the true state."""
    control, plant = systems["controller"], systems["plant"]
    measured = plant.GetOutputPort("state")
    wants_bias = control.HasInputPort("bias_acceleration")
    bias_mass_kg = feedforward_mass_kg(scenario.ppc) if wants_bias else None
    # The bias filters take the command as the force delivered, as the camera's filter does
    # (camera.model_mass_kg): while an actuator saturates, its shortfall reads as bias.
    # Feeding them the actuator's known model instead (the fans' limit, or limit and lag) was
    # tried on the table and kept a 40-60 mm limit cycle (docs/ppc-ff.md).
    delivered = control.GetOutputPort("force")
    if wants_bias and scenario.camera is None:
        bias = systems["bias_filter"] = builder.AddSystem(
            TrueStateBiasFilter(
                scenario.bias_estimate, n_axes, scenario.control_period_s, bias_mass_kg
            )
        )
        builder.Connect(measured, bias.GetInputPort("state"))
        builder.Connect(delivered, bias.GetInputPort("force_command"))
        builder.Connect(
            bias.GetOutputPort("bias_acceleration"), control.GetInputPort("bias_acceleration")
        )
    if scenario.camera is not None:
        camera = systems["camera"] = builder.AddSystem(CameraSensor(scenario.camera, n_axes))
        estimator = systems["estimator"] = builder.AddSystem(
            VelocityEstimator(
                scenario.camera,
                n_axes,
                bias_estimate=scenario.bias_estimate if wants_bias else None,
                model_mass_kg=bias_mass_kg,
            )
        )
        if estimator.HasInputPort("force_command"):
            builder.Connect(delivered, estimator.GetInputPort("force_command"))
        if wants_bias:
            builder.Connect(
                estimator.GetOutputPort("bias_acceleration"),
                control.GetInputPort("bias_acceleration"),
            )
        builder.Connect(plant.GetOutputPort("state"), camera.GetInputPort("state"))
        builder.Connect(
            camera.GetOutputPort("measured_position"), estimator.GetInputPort("measured_position")
        )
        measured = estimator.GetOutputPort("estimated_state")
    if control.HasInputPort("state"):
        builder.Connect(measured, control.GetInputPort("state"))


def add_loggers(builder, systems, scenario, controller):
    """A LogVectorOutput at the control period for each series the loop has; {name: logger}."""
    logged = dict(LOGGED)
    if controller in PPC_FAMILY:
        logged["theta_hat"] = ("controller", "theta_hat")
    if "estimator" in systems:
        logged["estimated_state"] = ("estimator", "estimated_state")
    if controller == "ppc-ff-bias":
        logged["bias_acceleration"] = (
            "bias_filter" if "bias_filter" in systems else "estimator",
            "bias_acceleration",
        )
    if "actuator" in systems:
        logged["applied_force"] = ("actuator", "force")
    for port in ("safety_filter", "mpc_status"):
        if systems["controller"].HasOutputPort(port):
            logged[port] = ("controller", port)
    if scenario.truss is not None:
        logged["truss_state"] = ("plant", "truss_state")
    loggers = {}
    for name, (system, port) in logged.items():
        loggers[name] = LogVectorOutput(
            systems[system].GetOutputPort(port), builder, scenario.control_period_s
        )
        loggers[name].set_name(f"log_{name}")
    return loggers


def build_closed_loop(scenario, controller):
    """The Diagram of plant, disturbance, reference, corridor monitor, sensor, controller,
    actuator and loggers; `controller` is a built-in name or a plug-in's spec
    (simulation/controllers.py). PluginError if a plug-in cannot be used."""
    controller = resolve_controller(controller)
    n = len(scenario.axis_names())
    builder = DiagramBuilder()
    systems = {"plant": _add_plant_and_disturbance(builder, scenario, n)}
    systems["reference"] = builder.AddSystem(
        TransferPathSource(scenario.path)
        if scenario.path is not None
        else SinusoidReferenceSource(scenario.reference)
    )
    systems["error"] = builder.AddSystem(TrackingError(n))
    # Past the corridor the transformed laws are undefined; rbfnn-only and PID are not.
    systems["corridor"] = builder.AddNamedSystem(
        "corridor",
        CorridorMonitor(
            scenario.bound,
            n,
            stop_on_breach=controller.name in PPC_FAMILY and controller.name != "rbfnn-only",
        ),
    )
    systems["controller"] = builder.AddSystem(make_controller(scenario, controller, n))
    _add_actuation(builder, systems, scenario, n)
    _add_sensing(builder, systems, scenario, n)
    # The corridor is a physical fact: the error is always that of the true state.
    builder.Connect(systems["plant"].GetOutputPort("state"), systems["error"].GetInputPort("state"))
    builder.Connect(
        systems["reference"].get_output_port(), systems["error"].GetInputPort("reference")
    )
    control = systems["controller"]
    if control.HasInputPort("reference"):  # a plug-in declares only the inputs it reads
        builder.Connect(systems["reference"].get_output_port(), control.GetInputPort("reference"))
    if control.HasInputPort("corridor"):
        builder.Connect(
            systems["corridor"].GetOutputPort("corridor"), control.GetInputPort("corridor")
        )
    builder.Connect(systems["error"].get_output_port(), systems["corridor"].GetInputPort("error"))
    loggers = add_loggers(builder, systems, scenario, controller.name)
    diagram = builder.Build()
    diagram.set_name(f"closed_loop_{controller.name}")
    return ClosedLoop(diagram, controller, systems, loggers)
