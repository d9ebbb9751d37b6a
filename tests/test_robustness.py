"""Bad input is refused cleanly, numerical faults end runs with a message, results rerun."""

import json
from importlib import metadata

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ppc_drake.cli import main
from ppc_drake.output.provenance import source_hash
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.closed_loop import build_closed_loop
from ppc_drake.simulation.simulator import RunGuard, make_simulator


def test_non_finite_state_ends_the_run_naming_the_system():
    scenario = load_scenario("paper-orbit", assignments=["duration_s=5"])
    loop = build_closed_loop(scenario, "ppc")
    simulator = make_simulator(scenario, loop)
    simulator.Initialize()
    simulator.AdvanceTo(1.0)
    guard = RunGuard(simulator, loop.diagram, period_s=scenario.control_period_s, max_steps=5000)
    context = simulator.get_mutable_context()
    assert guard(context).severity() == guard(context).Severity.kDidNothing
    plant = loop.systems["plant"]
    state = plant.GetMyMutableContextFromRoot(context).get_mutable_continuous_state_vector()
    state.SetAtIndex(4, np.nan)
    context.SetTime(1.15)  # the guard checks the state once per control period: enter the next
    status = guard(context)
    assert status.severity() == status.Severity.kReachedTermination
    assert (
        "non-finite continuous state in ::closed_loop_ppc::plant::clohessy_wiltshire"
        in status.message()
    )


def test_results_record_the_versions(tmp_path):
    out = tmp_path / "v"
    assert main(["simulate", "--duration", "2", "--controller", "pid", "--out", str(out)]) == 0
    versions = json.loads((out / "metrics.json").read_text())["versions"]
    assert set(versions) == {
        "python",
        "drake",
        "numpy",
        "numba",
        "ppc_drake",
        "ppc_drake_source",
        "ppc_drake_producer",
    }
    # The sources of the module that flew and wrote the folder, not the command line's.
    assert versions["ppc_drake_producer"] == "ppc_drake.studies.run_folder"
    assert versions["ppc_drake_source"] == source_hash("ppc_drake.studies.run_folder")
    assert versions["numpy"] == np.__version__
    assert versions["numba"] == metadata.version("numba")


# Fields and the values a user might type: valid ones, and signs, zeros, NaN, inf, absurd sizes.
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32),
    st.sampled_from([0.0, -1.0, 1e-9, 1e12, float("nan"), float("inf")]),
)
FIELDS = [
    "duration_s",
    "control_period_s",
    "orbit.mass_kg",
    "orbit.disturbance_std_n",
    "bound.a",
    "bound.T",
    "bound.b",
    "ppc.K11",
    "ppc.eps1",
    "ppc.phi_low_2",
    "ppc.rbf_width",
    "pid.kp",
    "simulator_config.accuracy",
    "simulator_config.max_step_size",
]


def _yaml(value):
    if np.isnan(value):
        return ".nan"
    if np.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    return repr(float(value))


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(st.dictionaries(st.sampled_from(FIELDS), NUMBERS, max_size=3))
def test_any_scenario_is_simulated_or_refused_cleanly(tmp_path_factory, capsys, changes):
    """Exit 0 with finite, complete results, exit 3 with results marked stalled or failed, or
    exit 2 with one line and nothing written; never a traceback. Runs are capped at 3 s so that
    the property stays fast."""
    out = tmp_path_factory.mktemp("h") / "out"
    sets = [f"{k}={_yaml(v)}" for k, v in changes.items()]
    if "duration_s" in changes and np.isfinite(changes["duration_s"]) and changes["duration_s"] > 3:
        sets = [s for s in sets if not s.startswith("duration_s=")]
    argv = ["simulate", "--controller", "ppc", "--out", str(out)]
    for s in sets:
        argv += ["--set", s]
    if not any(s.startswith("duration_s=") for s in sets):
        argv += ["--duration", "3"]
    code = main(argv)
    err = capsys.readouterr().err
    assert code in (0, 2, 3)
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and not out.exists(), err
    else:
        run = json.loads((out / "metrics.json").read_text())["runs"]["ppc"]
        with np.load(out / "ppc.npz") as data:
            assert all(np.all(np.isfinite(data[k])) for k in data.files if k != "axes")
        scenario_yaml = (out / "scenario.yaml").read_text()
        duration = float(
            next(
                line.split(":")[1]
                for line in scenario_yaml.splitlines()
                if line.startswith("duration_s:")
            )
        )
        assert run["stopped_early"] or run["sim_time_s"] == duration
        assert run["stopped_early"] == (run["sim_time_s"] < duration)
        # A run that ended early says why; a complete one is ok or breached.
        assert run["status"] in (
            ("breached", "stalled", "failed") if run["stopped_early"] else ("ok", "breached")
        )
        assert (code == 3) == (run["status"] in ("stalled", "failed"))


def test_an_integrator_failure_ends_the_run_with_its_message(monkeypatch):
    """Drake's integrator throws when error control needs a step below its minimum: the run
    ends, says so, and keeps finite logs up to then (a 0.05 s minimum at accuracy 1e-12)."""
    import ppc_drake.simulation.simulator as simulation

    original = simulation.make_simulator

    def strict(scenario, loop):
        simulator = original(scenario, loop)
        integrator = simulator.get_mutable_integrator()
        integrator.set_requested_minimum_step_size(0.05)
        integrator.set_throw_on_minimum_step_size_violation(True)
        return simulator

    monkeypatch.setattr(simulation, "make_simulator", strict)
    scenario = load_scenario(
        "paper-orbit", assignments=["duration_s=20", "simulator_config.accuracy=1e-12"]
    )
    result = simulation.simulate(scenario, "ppc")
    assert result.stopped_early and result.breach is None and result.status == "failed"
    assert result.status_message.startswith("simulation failed at t=")
    assert "minimum" in result.status_message
    assert all(np.all(np.isfinite(v)) for v in result.series.values())


@pytest.mark.parametrize(
    "command",
    [["report", "--campaign-runs", "0"], ["report", "--deep-runs", "0"], ["bench"], ["report"]],
)
def test_other_commands_refuse_bad_input_before_work(tmp_path, capsys, command):
    blocker = tmp_path / "file"
    blocker.write_text("")
    out = blocker / "sub" / ("bench.json" if command == ["bench"] else "report")
    assert main([*command, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    option = next((c for c in command if c.startswith("--")), "--out")
    assert option in err


@pytest.mark.parametrize("given", ["folder", "folder/"])
def test_bench_out_an_existing_folder_writes_bench_json_into_it(tmp_path, monkeypatch, given):
    """The measurement itself is replaced by a stub: what is tested is where the report goes."""
    import ppc_drake.cli as cli

    (tmp_path / "folder").mkdir()
    monkeypatch.setattr(cli, "run_bench", lambda quick, log, plugins: {"stub": True})
    monkeypatch.setattr(cli, "format_report", lambda report: "stub report")
    assert main(["bench", "--out", str(tmp_path / given)]) == 0
    assert json.loads((tmp_path / "folder" / "bench.json").read_text()) == {"stub": True}
