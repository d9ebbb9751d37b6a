"""Many runs of one scenario in one Diagram: the batched engine of campaigns (docs/batch.md).

K runs that differ only in what a paper-orbit campaign disperses (the seed, the spacecraft's
mass, the disturbance level) fly side by side: their states stacked run after run, one sampler
evaluating the law for all of them in one compiled call, one integrator over the whole batch. Each
run ends where its single run would (its breach, its law's first undefined sample); its force
and adaptive-law drives are then held at 0 while the others go on (it drifts unforced, and its
series end where it ended); a batch that stalls or fails is split in halves and each
half flown again, down to single runs (simulation/simulator.simulate), so that one bad run
never decides the others' results.

A batched run is its single run to the integrator's accuracy, not to the bit: the error-controlled
steps are chosen for the whole batch. tests/simulation/test_batch.py states the tolerances.
"""

import dataclasses as dc
import time

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Gain, Multiplexer, RandomSource

from ppc_drake.models.ppc_law import PPC_FAMILY
from ppc_drake.simulation import run_status
from ppc_drake.simulation.closed_loop import (
    ClosedLoop,
    add_loggers,
    build_closed_loop,
    make_controller,
)
from ppc_drake.simulation.controllers import resolve_controller
from ppc_drake.simulation.simulator import RunGuard, RunResult, advance, simulate
from ppc_drake.systems.corridor_monitor import CorridorMonitor
from ppc_drake.systems.cw_plant import ClohessyWiltshirePlant
from ppc_drake.systems.sinusoid_reference import SinusoidReferenceSource
from ppc_drake.systems.tracking_error import TrackingError

# The controllers the engine flies: ppc-ff-bias's filter and the plug-ins are per run.
BATCH_CONTROLLERS = ("ppc", "ppc-only", "rbfnn-only", "ppc-ff", "pid")
AXES = 3
# The runs per batch of a study (Executor.batch, --batch, overrides it). A constant, not a
# function of the workers: a run's result depends on its company (the integrator's steps are
# the batch's), and studies/campaign.batch_groups fixes that company by run index alone.
# 25 was the cheapest per run of 10, 25, 50 and 100 (docs/batch.md); bench compares it with
# one run per task.
BATCH_SIZE = 25


def batch_key(scenario, controller):
    """The text shared by every run that may fly in one batch with this one, or None if it
    cannot be batched: the CW orbit with ideal forces, the true state and the sinusoid path
    (the paper-orbit presets), held adaptive-law drives, a built-in controller other than
    ppc-ff-bias."""
    if resolve_controller(controller).name not in BATCH_CONTROLLERS:
        return None
    if scenario.orbit is None or scenario.path is not None:
        return None
    if scenario.ppc.adaptive_drive != "held":  # ContinuousAdaptiveLaw freezes no run
        return None
    if any(
        getattr(scenario, f) is not None
        for f in ("truss", "truss_spread", "camera", "thrusters", "servo_fans", "perturbation")
    ):
        return None
    shared = dc.replace(
        scenario,
        random_seed=0,
        orbit=dc.replace(scenario.orbit, mass_kg=1.0, disturbance_std_n=0.0),
    )
    return f"{controller}\n{shared!r}"  # a dataclass's repr: every field, floats to the bit


def _tiled(reference, runs):
    return dc.replace(
        reference,
        **{
            f: list(getattr(reference, f)) * runs
            for f in ("amplitude_m", "period_s", "phase_deg", "offset_m")
        },
    )


def build_batch(scenarios, controller):
    """The Diagram of len(scenarios) runs side by side (see the module's docstring); their
    batch_key must agree. Returns a ClosedLoop whose ports hold all runs, run after run."""
    controller = resolve_controller(controller)
    base, runs = scenarios[0], len(scenarios)
    keys = {batch_key(s, controller.spec) for s in scenarios}
    if None in keys or len(keys) != 1:
        raise ValueError("build_batch: the runs differ in more than seed, mass and disturbance")
    n = AXES * runs
    builder = DiagramBuilder()
    systems = {
        "plant": builder.AddNamedSystem(
            "plant", ClohessyWiltshirePlant(base.orbit, [s.orbit.mass_kg for s in scenarios])
        )
    }
    # One source per run, so that each run draws its own seed's sequence, as it does alone.
    noise = builder.AddNamedSystem("disturbance_noise", Multiplexer([AXES] * runs))
    for k in range(runs):
        source = systems[f"disturbance_noise_{k}"] = builder.AddNamedSystem(
            f"disturbance_noise_{k}",
            _noise_source(base),
        )
        builder.Connect(source.get_output_port(), noise.get_input_port(k))
    scale = builder.AddNamedSystem(
        "disturbance_std", Gain(np.repeat([s.orbit.disturbance_std_n for s in scenarios], AXES))
    )
    builder.Connect(noise.get_output_port(), scale.get_input_port())
    builder.Connect(scale.get_output_port(), systems["plant"].GetInputPort("disturbance_force"))
    systems["reference"] = builder.AddSystem(SinusoidReferenceSource(_tiled(base.reference, runs)))
    systems["error"] = builder.AddSystem(TrackingError(n))
    systems["corridor"] = builder.AddNamedSystem(
        "corridor",
        CorridorMonitor(
            base.bound,
            AXES,
            stop_on_breach=controller.name in PPC_FAMILY and controller.name != "rbfnn-only",
            runs=runs,
        ),
    )
    control = systems["controller"] = builder.AddSystem(
        make_controller(base, controller, n, runs=runs)
    )
    plant, reference = systems["plant"], systems["reference"].get_output_port()
    builder.Connect(control.GetOutputPort("force"), plant.GetInputPort("thrust_force"))
    builder.Connect(plant.GetOutputPort("state"), control.GetInputPort("state"))
    builder.Connect(reference, control.GetInputPort("reference"))
    builder.Connect(plant.GetOutputPort("state"), systems["error"].GetInputPort("state"))
    builder.Connect(reference, systems["error"].GetInputPort("reference"))
    builder.Connect(systems["error"].get_output_port(), systems["corridor"].GetInputPort("error"))
    loggers = add_loggers(builder, systems, base, controller.name)
    diagram = builder.Build()
    diagram.set_name(f"batch_{runs}_{controller.name}")
    return ClosedLoop(diagram, controller, systems, loggers)


def _noise_source(scenario):
    return RandomSource(RandomDistribution.kGaussian, AXES, scenario.orbit.disturbance_period_s)


_SEEDING = {}  # batch key -> (a single run's Diagram, its context), see _seeded_noise


def _seeded_noise(scenario, controller):
    """seed -> the context a single run's disturbance source gets from its Diagram's
    SetRandomContext(context, RandomGenerator(seed)): the Diagram's other systems draw from
    the generator too, so it is taken from a single run's own Diagram (one per batch key:
    pydrake never frees a Diagram that holds a Python system)."""
    key = batch_key(scenario, controller)
    if key not in _SEEDING:
        single = build_closed_loop(scenario, controller).diagram
        _SEEDING[key] = (single, single.CreateDefaultContext())
    single, context = _SEEDING[key]
    source = single.GetSubsystemByName("disturbance_noise")

    def seeded(seed):
        single.SetRandomContext(context, RandomGenerator(seed))
        return source.GetMyContextFromRoot(context)

    return seeded


def _make_simulator(scenarios, loop):
    base, runs = scenarios[0], len(scenarios)
    simulator = Simulator(loop.diagram)
    ApplySimulatorConfig(base.simulator_config, simulator)
    context = simulator.get_mutable_context()
    context.SetAccuracy(base.simulator_config.accuracy)
    seeded = _seeded_noise(base, loop.controller.spec)
    for k, scenario in enumerate(scenarios):
        source = loop.systems[f"disturbance_noise_{k}"]
        source.GetMyMutableContextFromRoot(context).SetStateAndParametersFrom(
            seeded(scenario.random_seed)
        )
    plant = loop.systems["plant"]
    plant.set_initial_state(
        plant.GetMyMutableContextFromRoot(context),
        np.tile(base.orbit.initial_position_m, runs),
        np.tile(base.orbit.initial_velocity_m_s, runs),
    )
    if loop.controller_name in PPC_FAMILY:
        control = loop.systems["controller"]
        theta0 = np.zeros(2) if loop.controller_name == "ppc-only" else base.ppc.theta_hat0
        control.set_initial_estimates(
            control.GetMyMutableContextFromRoot(context), theta0, AXES * runs
        )
    return simulator


def _columns(name, run, runs):
    """The columns of run `run` in a logged series of the batch."""
    if name == "bound":
        return [0]
    # Every logged vector is a stack of blocks of AXES entries per run ([r, v], [y_r, y_r',
    # y_r''], [theta1, theta2], or one block).
    blocks = {"state": 2, "reference": 3, "theta_hat": 2}.get(name, 1)
    return [b * AXES * runs + AXES * run + j for b in range(blocks) for j in range(AXES)]


def _fly(scenarios, loop):
    """Fly one batch; (its RunResults, or None if it stalled or failed and must be split, and
    the flight's wall time in s)."""
    base, runs = scenarios[0], len(scenarios)
    simulator = _make_simulator(scenarios, loop)
    context = simulator.get_mutable_context()
    guard = RunGuard(
        simulator,
        loop.diagram,
        period_s=base.control_period_s,
        max_steps=base.max_steps_per_period,
    )
    simulator.set_monitor(guard)
    start = time.perf_counter()
    status, failure = advance(simulator, base, [], None)
    wall = time.perf_counter() - start
    simulator.clear_monitor()
    if failure is not None or guard.status is not None:
        return None, wall
    t_batch = context.get_time()
    corridor = loop.systems["corridor"]
    corridor_context = corridor.GetMyContextFromRoot(context)
    stops = loop.controller_name in PPC_FAMILY and loop.controller_name != "rbfnn-only"
    sampler = (
        loop.systems["controller"].GetSubsystemByName("ppc_rbfnn_law")
        if loop.controller_name in PPC_FAMILY
        else None
    )
    undefined = (
        sampler.undefined_times(sampler.GetMyContextFromRoot(context))
        if sampler is not None
        else -np.ones(runs)
    )
    logged = {name: logger.FindLog(context) for name, logger in loop.loggers.items()}
    t = logged["state"].sample_times()
    data = {name: log.data().T for name, log in logged.items()}
    integrator = simulator.get_integrator()
    axes = base.axis_names()
    results = []
    for k in range(runs):
        record = corridor.breach_record(corridor_context, k)
        ends = [t_batch]
        breach = None
        # A crossing recorded after the law refused a sample is the frozen run drifting: the
        # run had ended, as it does alone, at that sample.
        if record.breached and not (0 <= undefined[k] < record.t_s):
            breach = {
                "t_s": float(record.t_s),
                "axis": axes[int(record.axis)],
                "error_m": float(record.error_m),
                "bound_m": float(record.bound_m),
            }
            if stops:
                ends.append(record.t_s)
        if undefined[k] >= 0:
            ends.append(undefined[k])
        t_end = min(ends)
        keep = t <= t_end
        series = {"t": t[keep].copy()}
        for name, values in data.items():
            series[name] = values[keep][:, _columns(name, k, runs)].copy()
        message, ended = status.FormatMessage(), run_status.OK
        if breach is None and undefined[k] >= 0:
            # The law refused a sample the witness did not see cross: a breach if the sample
            # was outside, else a failure, as simulate() decides it.
            error = np.abs(series["error"][-1])
            axis, bound = int(np.argmax(error)), series["bound"][-1, 0]
            if error[axis] >= bound:
                breach = {
                    "t_s": float(undefined[k]),
                    "axis": axes[axis],
                    "error_m": float(error[axis]),
                    "bound_m": float(bound),
                }
            else:
                ended = run_status.FAILED
                message = (
                    f"PPC law undefined at t={undefined[k]:.6g} s: sampled error outside the "
                    f"corridor (|e|/e_h = {error[axis] / bound:.6g} on {axes[axis]})"
                )
        if breach is not None:
            ended = run_status.BREACHED
            message = "corridor breached"
        elif ended == run_status.OK and t_end < base.duration_s:
            return None, wall  # the batch ended early with this run still flying: unforeseen
        results.append(
            RunResult(
                controller=loop.controller_name,
                series=series,
                breach=breach,
                stopped_early=t_end < base.duration_s,
                status_message=message,
                status=ended,
                # Batch-wide: its integrator's counts; simulate_batch adds the wall time.
                wall_time_s=0.0,
                sim_time_s=float(t_end),
                integrator_steps=integrator.get_num_steps_taken(),
                derivative_evaluations=integrator.get_num_derivative_evaluations(),
            )
        )
    return results, wall


def simulate_batch(scenarios, controller):
    """Simulate every scenario (their batch_key must agree) with one controller, as one batch;
    a batch that stalls or fails is split in halves, down to single runs. RunResults, in order.

    A run that ended before the duration (breached, or its law undefined) is flown again alone
    and its single run's result taken: the batch logs its series to the last sample before the
    end, the single run to the end's instant, and the force held in between (enormous just
    inside the bound) makes the impulse of the two differ by a large factor. Each result's wall
    time includes its share of every flight it was part of, split ones too."""
    scenarios = list(scenarios)
    if len(scenarios) == 1:
        return [simulate(scenarios[0], controller)]
    results, wall = _fly(scenarios, build_batch(scenarios, controller))
    if results is None:
        half = len(scenarios) // 2
        results = simulate_batch(scenarios[:half], controller) + simulate_batch(
            scenarios[half:], controller
        )
    else:
        results = [
            simulate(scenario, controller) if result.status != run_status.OK else result
            for scenario, result in zip(scenarios, results)
        ]
    share = wall / len(scenarios)  # a split flight's too: it was spent on these runs
    return [dc.replace(r, wall_time_s=r.wall_time_s + share) for r in results]
