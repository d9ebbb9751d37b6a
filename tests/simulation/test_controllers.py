"""Plug-in controllers (docs/plugins.md): a good one flies like the built-in law it copies and
sees the documented inputs at the documented instants; each kind of bad one is one clear line,
exit code 2 or a failed run, never a traceback."""

import csv
import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ppc_drake as pd
from ppc_drake.cli import main
from ppc_drake.simulation.controllers import resolve_controller, resolve_controllers

PLUGINS = Path(__file__).resolve().parents[1] / "plugins"
GOOD, BAD = f"{PLUGINS / 'good.py'}", f"{PLUGINS / 'bad.py'}"


def _scenario(preset="paper-orbit", *assignments):
    return pd.load_scenario(preset, assignments=["duration_s=20", *assignments])


@pytest.mark.parametrize("preset", ["paper-orbit", "air-bearing", "orbit-pwm"])
def test_a_pd_plugin_flies_exactly_as_the_builtin_pid_without_integral(preset):
    # The same law through the plug-in's hold and through DiscretePid: the wiring (estimate,
    # reference, command to the estimator, actuators) and the sampling instants must agree.
    scenario = _scenario(preset, "pid.ki=0")
    plugin = pd.simulate(scenario, f"{GOOD}:make_pd")
    builtin = pd.simulate(scenario, "pid")
    assert plugin.controller == "pd" and plugin.status == builtin.status == "ok"
    for name in ("state", "force", "error"):
        np.testing.assert_array_equal(plugin.series[name], builtin.series[name])
    assert plugin.integrator_steps == builtin.integrator_steps


def test_the_held_force_is_sampled_at_multiples_of_the_period_from_t_0():
    # force = 1 + t: the log at t_k shows the sample taken at t_(k-1), held over the period;
    # at t = 0 the first sample is already held (not Drake's hold's initial 0).
    result = pd.simulate(_scenario(), f"{GOOD}:make_clock")
    t, force = result.series["t"], result.series["force"]
    assert force[0, 0] == 1.0
    np.testing.assert_allclose(force[1:, 0], 1.0 + t[:-1], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(force[:, 0], force[:, 2])


def test_the_corridor_input_is_e_h_and_its_rate():
    scenario = _scenario()
    result = pd.simulate(scenario, f"{GOOD}:make_corridor_echo")
    a, T, b = scenario.bound.a, scenario.bound.T, scenario.bound.b
    sampled = result.series["t"][:-1]
    np.testing.assert_allclose(
        result.series["force"][1:, 0], a * np.exp(-sampled / T) + b, rtol=1e-14
    )
    np.testing.assert_allclose(
        result.series["force"][1:, 1], -(a / T) * np.exp(-sampled / T), rtol=1e-14
    )


def test_a_plugin_keeps_flying_after_a_breach_like_the_pid():
    # A zero force on paper-orbit leaves the corridor (the path moves); the run is breached
    # at its first crossing and flies on (the plug-in's law is not the PPC's, undefined there).
    result = pd.simulate(_scenario("paper-orbit", "duration_s=200"), f"{GOOD}:make_heavy_only")
    assert result.status == "breached" and not result.stopped_early
    assert 0 < result.breach["t_s"] < 200 and result.sim_time_s == 200


def test_names_specs_and_the_source_hash():
    good = resolve_controller(f"{GOOD}:make_pd")
    assert (good.name, good.is_plugin) == ("pd", True)
    assert good.source_sha256 == hashlib.sha256(Path(GOOD).read_bytes()).hexdigest()[:16]
    assert resolve_controller("pid") == pd.Controller(name="pid", spec="pid")
    # No name given: the module's stem.
    assert resolve_controller("tests.plugins.bad:returns_number").name == "bad"


@pytest.mark.parametrize(
    "spec, words",
    [
        (
            "lqr",
            "not one of ppc, ppc-only, rbfnn-only, ppc-ff, ppc-ff-bias, ppc-ff-cbf, pid, "
            "pid-cbf, mpc",
        ),
        ("no_such_package.law:make", "cannot import no_such_package.law (ModuleNotFoundError"),
        ("missing/law.py:make", "no file missing/law.py"),
        (f"{PLUGINS / 'broken_import.py'}:make", "raised ImportError: needs a package"),
        (f"{BAD}:nothing", "has no callable 'nothing'"),
        (f"{BAD}:NOT_CALLABLE", "has no callable 'NOT_CALLABLE'"),
        (f"{BAD}:named_pid", "its name 'pid' is a built-in controller's"),
        (f"{BAD}:badly_named", "its name 'My Law/2' must be lower-case letters"),
        (f"{BAD}:slash_named", "its name 'law/2' must be lower-case letters"),
        (f"{BAD}:named_all", "its name 'all' is a word of the command line"),
    ],
)
def test_a_plugin_that_cannot_be_resolved_says_why(spec, words):
    with pytest.raises(pd.PluginError) as err:
        resolve_controller(spec)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_two_plugins_of_one_name_are_refused():
    with pytest.raises(pd.PluginError, match="share the name 'pd'"):
        resolve_controllers([f"{GOOD}:make_pd", "tests.plugins.good:make_pd"])


@pytest.mark.parametrize(
    "factory, words",
    [
        ("returns_number", "the factory returned int, not a Drake System"),
        ("raises", "the factory raised RuntimeError: no gains for this scenario"),
        ("force_too_wide", "output port 'force' has size 4, expected 3 for 3 axes"),
        ("no_force", "no output port 'force' (it has ['y0'])"),
        ("state_too_narrow", "input port 'state' has size 3, expected 6 for 3 axes"),
        ("unknown_input", "input port 'wind' is not one of state, reference, corridor"),
        ("abstract_state", "input port 'state' must be vector-valued"),
        ("raises_at_start", "its force at t = 0 raised KeyError: 'missing table'"),
    ],
)
def test_a_plugin_that_cannot_fly_says_why(factory, words):
    with pytest.raises(pd.PluginError) as err:
        pd.simulate(_scenario(), f"{BAD}:{factory}")
    assert words in str(err.value) and "\n" not in str(err.value)
    # The user's exception is in the words, not chained below them as a second traceback.
    chained = err.value.__context__ is not None and not err.value.__suppress_context__
    assert err.value.__cause__ is None and not chained


@pytest.mark.parametrize("factory, shown", [("nan_after_5_s", "nan"), ("inf_after_5_s", "inf")])
def test_a_non_finite_force_fails_the_run_and_names_the_controller(factory, shown):
    # Past the hold, a NaN or an infinity in the plant's input makes the error-controlled
    # integrator retry its step without end, in C++: the hold must refuse it at the sample. The
    # run is in a subprocess with a deadline, so that a regression fails instead of hanging.
    code = (
        "import json, ppc_drake as pd\n"
        "s = pd.load_scenario('paper-orbit', assignments=['duration_s=20'])\n"
        f"r = pd.simulate(s, {f'{BAD}:{factory}'!r})\n"
        "print(json.dumps([r.status, r.status_message, r.sim_time_s, r.breach]))"
    )
    run = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True
    )
    status, message, sim_time_s, breach = json.loads(run.stdout.splitlines()[-1])
    assert status == "failed" and breach is None
    assert (
        f"NonFiniteForce: controller {BAD}:{factory} commanded a non-finite force "
        f"[{shown} {shown} {shown}] at t=5 s"
    ) in message
    assert sim_time_s == 5.0


def test_an_exception_inside_the_law_fails_the_run_with_its_words():
    result = pd.simulate(_scenario(), f"{BAD}:raises_after_5_s")
    assert result.status == "failed"
    assert "ZeroDivisionError: gain schedule ran out" in result.status_message
    assert math.isclose(result.sim_time_s, 5.0, abs_tol=0.1)


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--duration", "5", "--controller", f"{BAD}:raises"],
        ["simulate", "--duration", "5", "--controller", f"{BAD}:force_too_wide"],
        ["simulate", "--duration", "5", "--controller", f"{BAD}:raises_at_start"],
        ["simulate", "--duration", "5", "--controller", "missing/law.py:make"],
        ["campaign", "--runs", "2", "--controllers", "pid", f"{BAD}:no_force"],
        ["campaign", "--runs", "2", "--controllers", f"{PLUGINS / 'broken_import.py'}:make"],
        ["tune", "--budget", "1", "--controller", f"{BAD}:unknown_input"],
        ["bench", "--quick", "--controller", f"{BAD}:nothing"],
        ["simulate", "towing", "--controller", f"{BAD}:state_too_narrow"],
        ["animate", "--controller", f"{BAD}:returns_number"],
    ],
)
def test_every_command_refuses_a_bad_plugin_in_one_line_and_writes_nothing(tmp_path, capsys, argv):
    out = tmp_path / "out"
    target = ["--out", str(out / "x.html")] if argv[0] == "animate" else ["--out", str(out)]
    assert main([*argv, *target]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ppc-drake: error: ") and "controller" in err[0]
    assert not out.exists()


def test_a_plugin_in_a_campaign_has_its_rows_and_a_failed_row_where_its_factory_refuses(
    tmp_path, capsys
):
    config = tmp_path / "c.yaml"
    config.write_text(
        "scenario: {duration_s: 10.0}\n"
        "dispersions:\n  orbit.mass_kg: !Uniform {min: 290.0, max: 330.0}\n"
    )
    out = tmp_path / "c"
    argv = ["campaign", "--runs", "6", "--controllers", f"{GOOD}:make_pd"]
    argv += [f"{GOOD}:make_heavy_only", "--config", str(config), "--out", str(out)]
    assert main([*argv, "--workers", "2"]) == 0
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    by = {(r["controller"], int(r["run"])): r for r in rows}
    assert sorted({c for c, _ in by}) == ["mass-limited", "pd"] and len(rows) == 12
    for run in range(6):
        mass = float(by[("pd", run)]["drawn:orbit.mass_kg"])
        limited = by[("mass-limited", run)]
        assert by[("pd", run)]["status"] == "ok"
        assert limited["seed"] == by[("pd", run)]["seed"] == str(run)  # random_seed 0 + run
        if mass > 310.0:
            assert (
                limited["status"] == "failed" and "outside this law's range" in limited["message"]
            )
        else:
            assert limited["status"] in ("ok", "breached")
    for run in range(6):  # series under the names; none for a run that never flew
        flew = by[("mass-limited", run)]["status"] != "failed"
        assert (out / "series" / f"{run}-pd.npy").exists()
        assert (out / "series" / f"{run}-mass-limited.npy").exists() == flew
    refused = sum(by[("mass-limited", run)]["status"] == "failed" for run in range(6))
    assert 0 < refused < 6  # the draws straddle the factory's limit
    # The mean wall time is over the runs that flew: a refused draw is not a 0 s run.
    walls = [
        float(r["wall_time_s"])
        for r in rows
        if r["controller"] == "mass-limited" and r["wall_time_s"]
    ]
    summary = json.loads((out / "summary.json").read_text())["controllers"]["mass-limited"]
    assert len(walls) == 6 - refused
    assert math.isclose(summary["mean_wall_time_s"], sum(walls) / len(walls), rel_tol=1e-12)
    manifest = (out / "campaign.yaml").read_text()
    assert f"{GOOD}:make_pd" in manifest and "plug-in pd: {source_sha256: " in manifest
    assert "pd" in capsys.readouterr().out

    # Resumed with one more run: the rows done are found by name (the task carries the spec),
    # only run 6 is flown, and the figure is redrawn from every run that flew.
    figure = (out / "envelopes.png").stat().st_mtime_ns
    argv[2] = "7"
    assert main([*argv, "--workers", "2"]) == 0
    with open(out / "results.csv") as f:
        again = list(csv.DictReader(f))
    assert len(again) == 14 and len({(r["run"], r["controller"]) for r in again}) == 14
    assert "envelopes.png kept" not in capsys.readouterr().err
    assert (out / "envelopes.png").stat().st_mtime_ns != figure


def test_a_plugin_that_raises_mid_run_is_a_failed_run_written_with_exit_code_3(tmp_path, capsys):
    """README: a plug-in that raises during a run ends that run failed (not bad input); for
    simulate a failed run is exit code 3, with its results written and marked."""
    out = tmp_path / "out"
    argv = ["simulate", "--duration", "6", "--controller", f"{BAD}:raises_after_5_s"]
    assert main([*argv, "--out", str(out)]) == 3
    run = json.loads((out / "metrics.json").read_text())["runs"]["bad"]
    assert run["status"] == "failed"
    assert "ZeroDivisionError: gain schedule ran out" in run["message"]
    assert run["steady_max_abs_error_m"] is None  # the window t >= 3 s was not flown to its end
    assert (out / "bad.npz").exists() and (out / "scenario.yaml").exists()
    assert "bad did not complete (exit code 3)" in capsys.readouterr().err
