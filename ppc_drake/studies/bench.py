"""`ppc-drake bench`: closed-loop speed and memory, against a floor and a peer measured alike.

Absolute times drift on shared machines, so the figures to quote are ratios between runs made
in the same process minutes apart: ppc-drake / floor (a Drake loop of C++ systems only) and
peer / ppc-drake (a plain numpy fixed-step script of the same law and plant).
"""

import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LinearSystem, LogVectorOutput, MatrixGain, ZeroOrderHold

from ppc_drake.models.clohessy_wiltshire import clohessy_wiltshire_matrices
from ppc_drake.models.paths import sinusoid_at
from ppc_drake.models.ppc_law import PpcRbfnnLaw, adaptive_law_leakage
from ppc_drake.models.ppc_law_compiled import CompiledPpcLaw
from ppc_drake.models.prescribed_performance import prescribed_bound, prescribed_bound_rate
from ppc_drake.output.files import write_json
from ppc_drake.output.provenance import machine, source_hash
from ppc_drake.scenario import load_scenario, preset_names
from ppc_drake.simulation.closed_loop import (
    DIAGRAM_CONTROLLERS,
    barrier,
    build_closed_loop,
    mpc_program,
    planned_acceleration,
)
from ppc_drake.simulation.controllers import resolve_controllers
from ppc_drake.simulation.metrics import controller_events
from ppc_drake.simulation.run_status import FAILED, OK, status_counts
from ppc_drake.simulation.simulator import make_simulator, simulate
from ppc_drake.studies.towing import truss_scenarios

TARGET_RTF_PPC = 1000.0  # paper-orbit with PPC, simulated s per wall s
TARGET_FLOOR_RATIO = 5.0  # ppc-drake wall time / floor wall time, at most
TARGET_PEER_RATIO = 1.0  # peer wall time / ppc-drake wall time, at least
TARGET_RTF_SENSED = 300.0  # presets with actuators, camera noise and estimator, at least
TARGET_CAMPAIGN_SPEEDUP = 10.0  # batched / one-run-per-task campaign throughput, at least
TARGET_CAMPAIGN_FLOOR_RATIO = 3.0  # batched campaign CPU per run / floor run CPU, at most
# The controllers timed per preset: the two Diagrams and ppc-ff-bias (its bias filter is the
# one extra system), except where the paper's law cannot fly the preset (towing: it stalls at
# the corridor, README) and ppc-ff is the one flown.
BENCH_CONTROLLERS = {"towing": ("ppc-ff", "ppc-ff-bias", "pid")}
# The controllers whose one update the bench times: the paper's two laws.
UNIT_COST_CONTROLLERS = ("ppc", "pid")
# The MPC's cost is its solver's: timed per sample by qp_costs, not as a loop.
LOOP_CONTROLLERS = tuple(c for c in DIAGRAM_CONTROLLERS if c != "mpc")
# The flight computer the QP's time is scaled to: a space-grade processor (LEON3/4 or a
# radiation-tolerant ARM at 100-400 MHz, no vector unit) is about 20x slower than this machine
# per core on such code; the 0.1 s control period is the budget the worst sample must fit.
FLIGHT_SLOWDOWN = 20.0


def bench_controllers(name):
    """The controllers whose loops the bench times on preset `name`."""
    return BENCH_CONTROLLERS.get(name, LOOP_CONTROLLERS)


def _best_of(repeats, run):
    """Run `run()` (which returns a dict with wall_s) `repeats` times; keep the fastest."""
    results = [run() for _ in range(repeats)]
    return min(results, key=lambda r: r["wall_s"])


def time_closed_loop(scenario, controller):
    """Wall and CPU time (s), real-time factor and integrator work of one simulated run."""
    cpu = time.process_time()
    result = simulate(scenario, controller)
    return {
        "wall_s": result.wall_time_s,
        "cpu_s": time.process_time() - cpu,
        "sim_s": result.sim_time_s,
        "rtf": result.sim_time_s / result.wall_time_s,
        "steps": result.integrator_steps,
        "derivatives": result.derivative_evaluations,
        "status": result.status,
        "breached": result.breach is not None,
    }


# The Python callbacks at every integrator step, taken out one at a time and together: the
# corridor's witness (evaluated twice per step) and the run guard (once). Such a run sees a
# breach only at the sample the law refuses and no stall, so it is a timing only.
CALLBACK_ABLATIONS = {
    "everything": (True, True),
    "no run guard": (False, True),
    "no corridor witness": (True, False),
    "neither": (False, False),
}
PROFILED_LOOPS = ("paper-orbit/ppc", "orbit-pwm/ppc")


def callback_costs(scenario, controller, repeats, loop=None):
    """Wall time (s, best of `repeats`, the variants interleaved) of one loop (built here unless
    given) with and without its per-step Python callbacks, each variant's share of the whole,
    and the real-time factor the loop would have with neither. The witness is on again after."""
    loop = loop or build_closed_loop(scenario, controller)
    monitor = loop.systems["corridor"]
    walls = {name: [] for name in CALLBACK_ABLATIONS}
    simulate(scenario, controller, loop=loop)  # untimed: the law's first call loads its code
    try:
        for _ in range(repeats):
            for name, (guard, witness) in CALLBACK_ABLATIONS.items():
                monitor.locates_breach = witness
                run = simulate(scenario, controller, loop=loop, guard=guard)
                walls[name].append(run.wall_time_s)
    finally:
        monitor.locates_breach = True
    best = {name: min(w) for name, w in walls.items()}
    return {
        "wall_s": best,
        "saved_share": {
            name: 1.0 - wall / best["everything"]
            for name, wall in best.items()
            if name != "everything"
        },
        "rtf_with_neither": scenario.duration_s / best["neither"],
    }


def floor_loop(scenario):
    """The floor: CW LinearSystem, a MatrixGain PD and a ZeroOrderHold, the same period, duration
    and integrator as the scenario; no Python anywhere on the simulated path."""
    A, B = clohessy_wiltshire_matrices(scenario.orbit.mean_motion_rad_s(), scenario.orbit.mass_kg)
    g = scenario.pid
    gain = -g.nominal_mass_kg * np.hstack([g.kp * np.eye(3), g.kd * np.eye(3)])
    builder = DiagramBuilder()
    plant = builder.AddSystem(LinearSystem(A, B, np.eye(6), np.zeros((6, 3))))
    control = builder.AddSystem(MatrixGain(gain))
    hold = builder.AddSystem(ZeroOrderHold(scenario.control_period_s, 3))
    builder.Connect(plant.get_output_port(), control.get_input_port())
    builder.Connect(control.get_output_port(), hold.get_input_port())
    builder.Connect(hold.get_output_port(), plant.get_input_port())
    LogVectorOutput(plant.get_output_port(), builder, scenario.control_period_s)
    diagram = builder.Build()

    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    simulator.get_mutable_context().SetContinuousState([1.0, 2.0, 3.0, 0.0, 0.0, 0.0])
    start, cpu = time.perf_counter(), time.process_time()
    simulator.Initialize()
    simulator.AdvanceTo(scenario.duration_s)
    wall = time.perf_counter() - start
    return {
        "wall_s": wall,
        "cpu_s": time.process_time() - cpu,
        "rtf": scenario.duration_s / wall,
        "steps": simulator.get_integrator().get_num_steps_taken(),
    }


def numpy_peer(scenario, step_s=0.01):
    """The peer: the same PPC law and CW plant in a plain numpy script, fixed-step RK4 (step_s)
    between 0.1 s samples, the way a MATLAB-style implementation runs it.

    Returns its timing and its steady max|e| per axis, to show it did the same work.
    """
    p, c, b = scenario.orbit, scenario.resolved_ppc(), scenario.bound
    A, B = clohessy_wiltshire_matrices(p.mean_motion_rad_s(), p.mass_kg)
    law = PpcRbfnnLaw(c)
    sigma, cubic = adaptive_law_leakage(c, 3)
    rng = np.random.default_rng(scenario.random_seed)
    period = scenario.control_period_s
    substeps = max(1, round(period / step_s))
    h = period / substeps
    x = np.concatenate([p.initial_position_m, p.initial_velocity_m_s])
    theta = np.repeat(c.theta_hat0, 3)
    samples = round(scenario.duration_s / period)
    errors = np.empty((samples, 3))

    def rates(x, theta, force, drive):
        return A @ x + B @ force, drive - sigma * theta - cubic * theta**3

    start, cpu = time.perf_counter(), time.process_time()
    for k in range(samples):
        t = k * period
        y_r, y_r_dot, _ = sinusoid_at(scenario.reference, t)
        errors[k] = x[:3] - y_r
        sample = law.evaluate(
            x1=x[:3],
            x2=x[3:],
            y_r=y_r,
            y_r_dot=y_r_dot,
            e_h=prescribed_bound(t, b),
            e_h_dot=prescribed_bound_rate(t, b),
            theta1_hat=theta[:3],
            theta2_hat=theta[3:],
        )
        if not np.all(np.isfinite(sample.force_n)):
            errors = errors[:k]
            break
        force = sample.force_n + p.disturbance_std_n * rng.standard_normal(3)
        drive = np.concatenate([sample.theta1_drive, sample.theta2_drive])
        for _ in range(substeps):
            k1x, k1t = rates(x, theta, force, drive)
            k2x, k2t = rates(x + h / 2 * k1x, theta + h / 2 * k1t, force, drive)
            k3x, k3t = rates(x + h / 2 * k2x, theta + h / 2 * k2t, force, drive)
            k4x, k4t = rates(x + h * k3x, theta + h * k3t, force, drive)
            x = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
            theta = theta + h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t)
    wall = time.perf_counter() - start
    t = np.arange(len(errors)) * period
    # Only a peer that flew the whole run has a steady error; one that stopped has none.
    complete = len(errors) == samples
    steady = np.abs(errors[t >= scenario.steady_from()]).max(axis=0) if complete else None
    return {
        "wall_s": wall,
        "cpu_s": time.process_time() - cpu,
        "rtf": scenario.duration_s / wall,
        "step_s": h,
        "status": OK if complete else FAILED,
        "steady_max_abs_error_m": None if steady is None else steady.tolist(),
    }


def _mean_time_us(call, repeats=2000):
    call()
    start = time.perf_counter()
    for _ in range(repeats):
        call()
    return (time.perf_counter() - start) / repeats * 1e6


def _law_costs(scenario, sampler, context):
    """Microseconds of the law's arithmetic alone at the sampler's inputs in `context`: the
    numpy reference and the compiled copy the sampler calls (the gain numba is there for)."""
    n = len(scenario.axis_names())
    x = sampler.GetInputPort("state").Eval(context)
    ref = sampler.GetInputPort("reference").Eval(context)
    theta = sampler.GetInputPort("theta_hat").Eval(context)
    t = context.get_time()
    e_h, e_h_dot = prescribed_bound(t, scenario.bound), prescribed_bound_rate(t, scenario.bound)
    law = PpcRbfnnLaw(scenario.resolved_ppc())
    compiled = CompiledPpcLaw(law)
    force, drive = np.empty(n), np.empty(2 * n)
    return {
        "ppc_law_numpy_us": _mean_time_us(
            lambda: law.evaluate(
                x1=x[:n],
                x2=x[n:],
                y_r=ref[:n],
                y_r_dot=ref[n : 2 * n],
                e_h=e_h,
                e_h_dot=e_h_dot,
                theta1_hat=theta[:n],
                theta2_hat=theta[n:],
            )
        ),
        "ppc_law_compiled_us": _mean_time_us(
            lambda: compiled.sample(x, ref, theta, None, e_h, e_h_dot, force, drive)
        ),
    }


def unit_costs(scenario):
    """Microseconds of one controller update (all axes, through Drake's event path, with the
    inputs it reads recomputed) and of one plant derivative evaluation."""
    costs = {}
    for controller in UNIT_COST_CONTROLLERS:
        loop = build_closed_loop(scenario, controller)
        simulator = make_simulator(scenario, loop)
        simulator.Initialize()
        simulator.AdvanceTo(50.0)  # a state away from t = 0
        context = simulator.get_mutable_context()
        system = loop.systems["controller"]
        if controller == "ppc":
            system = system.GetSubsystemByName("ppc_rbfnn_law")
        sub_context = system.GetMyContextFromRoot(context)
        clock = iter(range(10**9))

        def update():
            # A new time invalidates the cached update and the inputs it reads, as a new sample
            # does.
            context.SetTime(50.0 + 1e-9 * next(clock))
            system.EvalUniquePeriodicDiscreteUpdate(sub_context)

        costs[f"{controller}_update_us"] = _mean_time_us(update)
        if controller == "ppc":
            costs.update(_law_costs(scenario, system, sub_context))
    plant = loop.systems["plant"]
    plant_context = plant.GetMyContextFromRoot(context)
    derivatives = plant.AllocateTimeDerivatives()
    costs["plant_derivative_us"] = _mean_time_us(
        lambda: plant.CalcTimeDerivatives(plant_context, derivatives)
    )
    return costs


def _spread(times_s, unit, scale):
    """Median, p95 and worst of timings (s), in `unit` (scale per second)."""
    times = scale * np.asarray(times_s)
    return {
        f"median_{unit}": float(np.median(times)),
        f"p95_{unit}": float(np.percentile(times, 95)),
        f"worst_{unit}": float(times.max()),
    }


def qp_targets(costs):
    """{target: met} of qp_costs' entries: the worst QP, and the worst sample of the default
    path the controller runs, each scaled to the flight computer, within half the period."""
    targets = {}
    for name, q in costs.items():
        period = load_scenario(name).control_period_s
        budget_ms = 0.5e3 * period
        targets[
            f"mpc on {name}: worst QP x {FLIGHT_SLOWDOWN:g} (flight computer) within half the "
            f"{period:g} s period"
        ] = q["flight_worst_ms"] <= budget_ms
        targets[
            f"mpc on {name}: worst sample of the default path x {FLIGHT_SLOWDOWN:g} within half "
            f"the {period:g} s period"
        ] = q["flight_default_worst_ms"] <= budget_ms
    return targets


def replayed_samples(scenario, series, every=5):
    """What the MPC saw at every `every`-th sample of a run's series, as CorridorMpc.move's
    arguments (t s, e m, e_dot m/s, the path's acceleration over the horizon m/s^2), and the
    force (N) it then held: the one logged a period later (metrics.controller_events)."""
    n, T = len(scenario.axis_names()), scenario.control_period_s
    seen = series.get("estimated_state", series["state"][:, : 2 * n])
    ref, t = series["reference"], series["t"]
    path_ddot = planned_acceleration(scenario)
    horizon = T * np.arange(scenario.mpc.horizon_steps)
    rows = range(0, len(t) - 1, every)  # every fifth: 2000 samples per 1000 s
    inputs = [
        (t[k], seen[k, :n] - ref[k, :n], seen[k, n:] - ref[k, n : 2 * n], path_ddot(t[k] + horizon))
        for k in rows
    ]
    return inputs, [series["force"][k + 1] for k in rows]


def qp_costs(duration_s, presets=("paper-orbit", "air-bearing", "orbit-pwm", "towing")):
    """Per preset, the MPC's compute per sample (ms) over one run's samples, solved again from
    what the controller saw: the QP every time (median, p95, worst, failed solves) and with the
    LQR plan and the plan under the thrust limits tried first (the controller's default); how
    many samples needed the QP; the barrier filter's (us) on the same samples, the MPC's force
    as its nominal command. Each sample's time is this thread's CPU time: on a shared machine a
    sample's wall time takes in whatever preempted it (a 5 ms worst for a 50 us filter), and the
    process's would add its other threads' (BLAS's); Clarabel and box_qp run in this one."""
    costs = {}
    for name in presets:
        scenario = load_scenario(name, assignments=[f"duration_s={duration_s}"])
        if scenario.truss_spread is not None:
            scenario = truss_scenarios(scenario)[0]  # the spread's first truss, as a study's
        result = simulate(scenario, "mpc")
        n, s = len(scenario.axis_names()), result.series
        inputs, held = replayed_samples(scenario, s)
        timed = {}
        for label, shortcut in (("qp", False), ("with_shortcut", True)):
            program = mpc_program(scenario, n, shortcut=shortcut)
            times, active, failed = [], None, 0
            for args in inputs:
                start = time.thread_time()
                move = program.move(*args, active)  # the bounds kept as MpcController keeps them
                times.append(time.thread_time() - start)
                active, failed = move.active, failed + (not move.solved)
            timed[label] = {**_spread(times, "ms", 1e3), "failed_samples": failed}
        filtering, filter_times = barrier(scenario), []
        for (t_k, e, e_dot, path_ddot), force in zip(inputs, held):
            start = time.thread_time()
            filtering.apply(t_k, force, e, e_dot, path_ddot[0])
            filter_times.append(time.thread_time() - start)
        events = controller_events(s)
        costs[name] = {
            **timed,
            "samples": events["controller_samples"],
            "qp_samples": events["qp_samples"],
            "replayed_samples": len(inputs),
            "barrier_filter": _spread(filter_times, "us", 1e6),
            "clock": "thread CPU time",
            "flight_worst_ms": FLIGHT_SLOWDOWN * timed["qp"]["worst_ms"],
            # What the controller runs: the cheaper plans first, the QP where they fail.
            "flight_default_worst_ms": FLIGHT_SLOWDOWN * timed["with_shortcut"]["worst_ms"],
        }
    return costs


# Runs over seeds share one built Diagram (a System serves many Contexts): pydrake 1.51 never
# frees a Diagram that holds a Python LeafSystem (drake issues #22515, #24162), about 1.5 MiB
# each, so a campaign that rebuilt it per run would grow with the number of runs.
_MEMORY_SCRIPT = """
import resource, sys
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.closed_loop import build_closed_loop
from ppc_drake.simulation.simulator import simulate
scenario = load_scenario("paper-orbit", assignments=["duration_s=" + sys.argv[1]])
loop = build_closed_loop(scenario, "ppc")
peaks = []
for seed in range(int(sys.argv[2])):
    scenario.random_seed = seed
    simulate(scenario, "ppc", loop=loop)
    peaks.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
print(peaks[0], peaks[-1])
"""


def peak_memory_mib(duration_s, runs):
    """Peak resident size (MiB) of a fresh process after its first and after its last of `runs`
    PPC runs over seeds: flat in the number of runs when nothing is held from run to run."""
    out = subprocess.run(
        [sys.executable, "-c", _MEMORY_SCRIPT, str(duration_s), str(runs)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return {
        "runs": runs,
        "duration_s": duration_s,
        "after_first_mib": int(out[0]) / 1024,
        "after_last_mib": int(out[1]) / 1024,
    }


def campaign_throughput(runs, duration_s, controller="ppc"):
    """The report's paper-orbit campaign (campaigns/paper-orbit.yaml) of `runs` runs, flown by
    the process executor one run per task and then in batches (simulation/batch.py): runs per
    minute of each, their ratio, and the CPU seconds per run of the workers."""
    from ppc_drake.scenario.loading import package_file
    from ppc_drake.studies.campaign import Campaign, execute, load_campaign_config
    from ppc_drake.studies.executors import Executor

    scenario = load_scenario("paper-orbit", assignments=[f"duration_s={duration_s}"])
    config = load_campaign_config(package_file("campaigns", "paper-orbit.yaml"), scenario)
    out = {"runs": runs, "duration_s": duration_s, "controller": controller}
    for label, batch in (("one_run_per_task", 1), ("batched", None)):
        with tempfile.TemporaryDirectory() as folder:
            campaign = Campaign(
                folder,
                scenario_name="paper-orbit",
                runs=runs,
                controllers=[controller],
                config=config,
            )
            executor = Executor(batch=batch)
            campaign.batch = executor.batch_size
            campaign.prepare()
            # The workers are spawned and ended per chunk: their CPU is the children's.
            cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            execute(campaign, executor, log=lambda *args: None)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            rows = campaign.read_rows()
        out[label] = {
            "batch": executor.batch_size,
            "wall_s": wall,
            "runs_per_minute": 60.0 * runs / wall,
            "worker_cpu_s_per_run": (after.ru_utime + after.ru_stime - cpu.ru_utime - cpu.ru_stime)
            / runs,
            "statuses": status_counts(r["status"] for r in rows),
        }
    out["speedup"] = out["batched"]["runs_per_minute"] / out["one_run_per_task"]["runs_per_minute"]
    return out


def timed_machine():
    """provenance.machine() with the source hash of what this module imports (the simulator,
    the systems, the bench: output/provenance.py), as a campaign records its own."""
    return {**machine(), "ppc_drake_source": source_hash(__name__), "ppc_drake_producer": __name__}


def run_bench(quick=False, log=print, *, plugins=()):
    """Measure everything; return the JSON-ready report. `plugins`: specs of plug-in
    controllers (docs/plugins.md) timed on every preset beside the built-in ones."""
    duration = 200.0 if quick else 1000.0
    repeats = 1 if quick else 3
    report = {
        "machine": timed_machine(),
        "duration_s": duration,
        "repeats": repeats,
        "loops": {},
    }
    plugins = resolve_controllers(plugins)
    for name in preset_names():
        scenario = load_scenario(name, assignments=[f"duration_s={duration}"])
        timed = [(c, c) for c in bench_controllers(name)] + [(p.name, p.spec) for p in plugins]
        for controller, spec in timed:
            row = _best_of(repeats, lambda: time_closed_loop(scenario, spec))
            report["loops"][f"{name}/{controller}"] = row
            log(f"  {name}/{controller}: {row['wall_s']:.3f} s wall, {row['rtf']:.0f}x real time")
    scenario = load_scenario("paper-orbit", assignments=[f"duration_s={duration}"])
    report["floor"] = _best_of(repeats, lambda: floor_loop(scenario))
    log(f"  floor: {report['floor']['wall_s']:.3f} s")
    report["peer"] = _best_of(1, lambda: numpy_peer(scenario))
    log(f"  peer: {report['peer']['wall_s']:.3f} s")
    report["campaign"] = campaign_throughput(20 if quick else 100, duration)
    c = report["campaign"]
    log(
        f"  campaign: {c['one_run_per_task']['runs_per_minute']:.1f} runs/min one per task, "
        f"{c['batched']['runs_per_minute']:.1f} batched ({c['speedup']:.1f}x)"
    )
    report["unit_costs_us"] = unit_costs(scenario)
    report["callbacks"] = {}
    for loop_name in PROFILED_LOOPS:
        name, controller = loop_name.split("/")
        profiled = load_scenario(name, assignments=[f"duration_s={duration}"])
        costs = report["callbacks"][loop_name] = callback_costs(profiled, controller, repeats)
        log(
            f"  {loop_name} without the per-step witness and guard: "
            f"{costs['wall_s']['everything']:.3f} -> {costs['wall_s']['neither']:.3f} s"
        )
    report["qp_costs"] = qp_costs(duration)
    for name, q in report["qp_costs"].items():
        log(
            f"  mpc on {name}: QP {q['qp']['median_ms']:.2f} ms median, "
            f"{q['qp']['worst_ms']:.2f} ms worst; {q['qp_samples']} of {q['samples']} samples "
            "needed it"
        )
    report["memory"] = {
        "one_run": peak_memory_mib(duration, 1),
        "campaign": peak_memory_mib(100.0 if quick else duration, 5 if quick else 20),
    }
    ppc = report["loops"]["paper-orbit/ppc"]
    report["ratios"] = {
        "ppc_over_floor": ppc["wall_s"] / report["floor"]["wall_s"],
        "peer_over_ppc": report["peer"]["wall_s"] / ppc["wall_s"],
        "campaign_cpu_per_run_over_floor": report["campaign"]["batched"]["worker_cpu_s_per_run"]
        / report["floor"]["cpu_s"],
    }
    mem = report["memory"]["campaign"]
    report["targets"] = {
        f"paper-orbit/ppc >= {TARGET_RTF_PPC:g}x real time": ppc["rtf"] >= TARGET_RTF_PPC,
        f"paper-orbit/ppc <= {TARGET_FLOOR_RATIO:g}x floor": report["ratios"]["ppc_over_floor"]
        <= TARGET_FLOOR_RATIO,
        "at least as fast as the numpy peer": report["ratios"]["peer_over_ppc"]
        >= TARGET_PEER_RATIO,
        "campaign memory flat (last/first <= 1.1)": mem["after_last_mib"]
        <= 1.1 * mem["after_first_mib"],
        f"paper-orbit campaign batched >= {TARGET_CAMPAIGN_SPEEDUP:g}x the runs per minute of "
        "one run per task": report["campaign"]["speedup"] >= TARGET_CAMPAIGN_SPEEDUP,
        f"paper-orbit campaign CPU per run <= {TARGET_CAMPAIGN_FLOOR_RATIO:g}x the floor run's": (
            report["ratios"]["campaign_cpu_per_run_over_floor"] <= TARGET_CAMPAIGN_FLOOR_RATIO
        ),
    }
    report["targets"].update(qp_targets(report["qp_costs"]))
    for name in preset_names():
        if load_scenario(name).camera is not None:
            for controller in bench_controllers(name):
                rtf = report["loops"][f"{name}/{controller}"]["rtf"]
                report["targets"][
                    f"{name}/{controller} (actuators, camera, estimator) >= "
                    f"{TARGET_RTF_SENSED:g}x real time"
                ] = rtf >= TARGET_RTF_SENSED
    return report


def format_report(report):
    """The benchmark as a plain-text table."""
    lines = [
        f"machine: {report['machine']['cpu']}, Python {report['machine']['python']}, "
        f"drake {report['machine']['drake']}; {report['duration_s']:g} s simulated, best of "
        f"{report['repeats']}",
        f"{'loop':32} {'wall (s)':>9} {'cpu (s)':>8} {'x real time':>11} "
        f"{'steps':>7} {'derivs':>8} status",
    ]
    rows = dict(report["loops"])
    rows["floor (C++ only)"] = report["floor"]
    rows["peer (numpy RK4 0.01 s)"] = report["peer"]
    for name, r in rows.items():
        lines.append(
            f"{name:32} {r['wall_s']:9.3f} {r['cpu_s']:8.3f} {r['rtf']:11.0f} "
            f"{r.get('steps', ''):>7} {r.get('derivatives', ''):>8} {r.get('status', '')}"
        )
    for name, q in report.get("qp_costs", {}).items():
        lines.append(
            f"mpc on {name}: QP per sample {q['qp']['median_ms']:.2f} ms median, "
            f"{q['qp']['p95_ms']:.2f} p95, {q['qp']['worst_ms']:.2f} worst; with the LQR "
            f"and limited plans first {q['with_shortcut']['median_ms']:.3f} ms median "
            f"({q['qp_samples']} of {q['samples']} samples needed the QP; "
            f"{q['qp']['failed_samples']} of {q['replayed_samples']} replayed solves failed); "
            f"barrier filter {q['barrier_filter']['median_us']:.0f} us median, "
            f"{q['barrier_filter']['worst_us']:.0f} us worst"
        )
    u = report["unit_costs_us"]
    lines.append(
        f"one update: ppc {u['ppc_update_us']:.1f} us, pid {u['pid_update_us']:.1f} us; "
        f"one plant derivative {u['plant_derivative_us']:.2f} us; the law's arithmetic "
        f"{u['ppc_law_numpy_us']:.1f} us in numpy, {u['ppc_law_compiled_us']:.1f} us compiled"
    )
    m = report["memory"]
    lines.append(
        f"peak RSS: one {m['one_run']['duration_s']:g} s run "
        f"{m['one_run']['after_first_mib']:.0f} MiB; "
        f"{m['campaign']['runs']} runs {m['campaign']['after_first_mib']:.0f} -> "
        f"{m['campaign']['after_last_mib']:.0f} MiB"
    )
    c = report["campaign"]
    for label in ("one_run_per_task", "batched"):
        k = c[label]
        lines.append(
            f"campaign paper-orbit/{c['controller']}, {c['runs']} runs, {label.replace('_', ' ')} "
            f"(batch {k['batch']}): {k['runs_per_minute']:.1f} runs/min, "
            f"{k['worker_cpu_s_per_run']:.3f} CPU s per run"
        )
    for name, costs in report.get("callbacks", {}).items():
        w = costs["wall_s"]
        lines.append(
            f"{name} per-step callbacks: {w['everything']:.3f} s; no run guard "
            f"{w['no run guard']:.3f}, no corridor witness {w['no corridor witness']:.3f}, "
            f"neither {w['neither']:.3f} ({costs['rtf_with_neither']:.0f}x real time)"
        )
    r = report["ratios"]
    lines.append(
        f"ratios: ppc-drake/floor {r['ppc_over_floor']:.1f}, "
        f"peer/ppc-drake {r['peer_over_ppc']:.2f}, campaign speedup {c['speedup']:.1f}, "
        f"campaign CPU per run/floor {r['campaign_cpu_per_run_over_floor']:.2f}"
    )
    for target, ok in report["targets"].items():
        lines.append(f"  [{'met' if ok else 'MISSED'}] {target}")
    return "\n".join(lines)


def write_report(report, path):
    """Write the report as JSON."""
    write_json(path, report)
