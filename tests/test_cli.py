"""The command line as a user meets it: outputs, reruns from scenario.yaml, and bad input."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest

from ppc_drake.cli import main


def _simulate(tmp_path, *extra):
    out = tmp_path / "out"
    code = main(["simulate", "--duration", "30", "--out", str(out), *extra])
    return code, out


def test_simulate_writes_results_that_rerun_identically(tmp_path, capsys):
    code, out = _simulate(tmp_path, "--seed", "3")
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "metrics.json",
        "pid.npz",
        "ppc.npz",
        "scenario.yaml",
        "tracking_error.png",
    ]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["scenario"] == "paper-orbit"
    for name in ("ppc", "pid"):
        run = metrics["runs"][name]
        assert run["seed"] == 3 and run["sim_time_s"] == 30.0 and run["breached"] is False
        assert len(run["steady_max_abs_error_m"]) == 3 and run["steady_from_s"] == 15.0
        assert 0 < run["max_bound_ratio"] < 1 and run["commanded_impulse_n_s"] > 0
        assert run["status"] == "ok" and run["completed_s"] == 30.0
        # An ideal force: what was delivered is what was commanded.
        assert run["delivered_impulse_n_s"] == run["commanded_impulse_n_s"]
    with np.load(out / "ppc.npz") as data:
        assert data["t"].shape == (301,) and data["theta_hat"].shape == (301, 6)
        first = {k: data[k] for k in data.files}
    assert "ppc" in capsys.readouterr().out

    # The resolved scenario reproduces the run, whatever preset it is laid over.
    again = tmp_path / "again"
    assert (
        main(
            [
                "simulate",
                "paper-orbit-literal",
                "--config",
                str(out / "scenario.yaml"),
                "--controller",
                "ppc",
                "--out",
                str(again),
            ]
        )
        == 0
    )
    with np.load(again / "ppc.npz") as data:
        for key, value in first.items():
            assert np.array_equal(data[key], value), key


def test_simulate_says_how_the_mpcs_and_the_filters_samples_went(tmp_path, capsys):
    """2 s at the 0.1 s period: each solving controller's 20 samples counted on the console."""
    for controller, words in (
        ("mpc", r"QP on \d+, \d+ slack, \d+ failed solves"),
        ("pid-cbf", r"changed \d+, \d+ infeasible"),
    ):
        out = tmp_path / controller
        argv = ["simulate", "orbit-pwm", "--duration", "2", "--out", str(out)]
        assert main([*argv, "--controller", controller]) == 0
        text = capsys.readouterr().out
        assert re.search(rf"^{controller}: {words} of 20 samples$", text, re.M), text


@pytest.mark.parametrize("command", ["simulate", "tune", "falsify", "animate"])
def test_a_repeated_controller_is_refused_not_the_last_one_flown(tmp_path, capsys, command):
    """argparse keeps the last of repeats: `--controller mpc --controller pid` flew pid alone."""
    out = tmp_path / "out"
    argv = [command, "--controller", "mpc", "--controller", "pid", "--out", str(out)]
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2 and not out.exists()
    assert "--controller: given more than once" in capsys.readouterr().err


def test_breach_is_a_result_not_an_error(tmp_path, capsys):
    out = tmp_path / "lit"
    assert main(["simulate", "paper-orbit-literal", "--controller", "ppc", "--out", str(out)]) == 0
    run = json.loads((out / "metrics.json").read_text())["runs"]["ppc"]
    assert (
        run["breached"] and run["breach"]["axis"] in "xyz" and run["steady_max_abs_error_m"] is None
    )
    assert run["status"] == "breached" and run["completed_s"] == run["breach"]["t_s"] < 1000
    out_text = capsys.readouterr().out
    assert "ppc: BREACHED: corridor breached at t=" in out_text
    row = next(line for line in out_text.splitlines() if line.startswith("ppc "))
    assert row.split()[1] == "breached" and "not flown" in row


BAD_INPUT = [
    (["simulate", "no-such-scenario"], "scenario"),
    (["simulate", "--set", "ppc.K99=1"], "K99"),
    (["simulate", "--set", "ppc.l1=abc"], "l1"),
    (["simulate", "--set", "orbit.mass_kg=-300"], "orbit.mass_kg"),
    (["simulate", "--set", "bound.b=0"], "bound.b"),
    (["simulate", "--set", "control_period_s=0"], "control_period_s"),
    (["simulate", "--set", "ppc.K11=.nan"], "ppc.K11"),
    (["simulate", "--set", "orbit.initial_position_m=[0, 50, 0]"], "orbit.initial_position_m"),
    (["simulate", "--set", "reference.amplitude_m=[1, 2]"], "reference.amplitude_m"),
    (["simulate", "--set", "ppc.l2=1000000"], "ppc.l2"),
    (["simulate", "--duration", "1e12"], "duration_s"),
    (["simulate", "--seed", "-1"], "random_seed"),
    (["simulate", "--set", "noequals"], "KEY=VALUE"),
    (["simulate", "--config", "/no/such/file.yaml"], "/no/such/file.yaml"),
    (["simulate", "--set", "orbit=3"], "orbit"),
    (["simulate", "--set", "simulator_config.integration_scheme=foo"], "integration_scheme"),
    (["simulate", "--set", "simulator_config.accuracy=-1"], "simulator_config.accuracy"),
    (["simulate", "--set", "steady_from_s=2000"], "steady_from_s"),
    (["diagram", "--set", "bound.T=0"], "bound.T"),
    (["simulate", "--set", "control_period_s=1e-7"], "control_period_s"),
    (["simulate", "--set", "simulator_config.max_step_size=1e-9"], "max_step_size"),
    (["simulate", "--set", "orbit=null", "--set", "table={}"], "reference.amplitude_m"),
    (["simulate", "--set", "thrusters={thrusters: []}"], "thrusters.thrusters"),
    (["simulate", "--set", "camera={noise_std_m: 0}"], "camera.noise_std_m"),
    (["simulate", "--set", "camera={period_s: 0.15}"], "camera.period_s"),
]


@pytest.mark.parametrize("argv, field", BAD_INPUT, ids=[" ".join(a[1:]) for a, _ in BAD_INPUT])
def test_bad_input_exits_2_naming_the_field_and_writes_nothing(tmp_path, capsys, argv, field):
    out = tmp_path / "out"
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and field in err, err
    assert not out.exists()


def test_malformed_yaml_and_unwritable_out(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("ppc: [K11: 5\n")
    assert main(["simulate", "--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert str(bad) in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["simulate", "--out", str(blocker / "sub")]) == 2
    assert "--out" in capsys.readouterr().err


def test_console_script_bad_input_has_no_traceback(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "ppc_drake.cli",
            "simulate",
            "--set",
            "orbit.mass_kg=0",
            "--out",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "orbit.mass_kg" in proc.stderr
    assert not (tmp_path / "o").exists()


def test_dataclass_defaults_are_the_paper_orbit_preset():
    """One source of truth: a field left out of a YAML file takes the paper-orbit value."""
    from ppc_drake.scenario import Scenario, dump_scenario, load_scenario

    defaults = Scenario()
    defaults.name = "paper-orbit"  # the one field load_scenario fills in: the preset's name
    assert dump_scenario(defaults) == dump_scenario(load_scenario("paper-orbit"))


def test_one_stalled_run_of_two_makes_the_exit_code_3_with_both_written(
    tmp_path, capsys, monkeypatch
):
    """README, exit codes of simulate: 3 when a run stalled or failed, even if another
    completed. pid is flown with max_steps_per_period 1 (a forced stall, as --set does); ppc
    as given: one ok, one stalled, exit 3, and both runs' files are written and marked."""
    import dataclasses as dc

    from ppc_drake.studies import run_folder

    real = run_folder.simulate

    def pid_stalls(scenario, spec, **kwargs):
        if spec == "pid":
            scenario = dc.replace(scenario, max_steps_per_period=1)
        return real(scenario, spec, **kwargs)

    monkeypatch.setattr(run_folder, "simulate", pid_stalls)
    out = tmp_path / "out"
    assert main(["simulate", "--duration", "5", "--out", str(out)]) == 3
    runs = json.loads((out / "metrics.json").read_text())["runs"]
    assert (runs["ppc"]["status"], runs["pid"]["status"]) == ("ok", "stalled")
    assert (out / "ppc.npz").exists() and (out / "pid.npz").exists()
    err = capsys.readouterr().err
    assert "ppc-drake: pid did not complete (exit code 3)" in err


REFUSED = [
    (["animate", "--controller", "both"], "flies one controller"),
    (["falsify", "--controller", "all"], "flies one controller"),
    (["tune", "--controller", "both"], "flies one controller"),
    (["simulate", "--seed", "2", "--set", "random_seed=3"], "--seed and --set random_seed"),
    (["simulate", "--duration", "2", "--set", "duration_s = 3"], "--duration and --set"),
    (["campaign", "--runs", "1", "--scheduler", "tcp://127.0.0.1:1"], "only with --executor dask"),
    (["falsify", "no-such-preset", "--budget", "1"], "no-such-preset: no such preset"),
]


@pytest.mark.parametrize("argv, words", REFUSED, ids=[" ".join(a) for a, _ in REFUSED])
def test_what_the_command_cannot_do_as_asked_is_refused_before_anything_is_written(
    tmp_path, capsys, argv, words
):
    out = tmp_path / ("out.html" if argv[0] == "animate" else "out")
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err
    assert not out.exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--seed", "1", "--seed", "2"],
        ["campaign", "--runs", "1", "--runs", "2"],
        ["campaign", "--runs", "1", "--config", "a.yaml", "--config", "b.yaml"],
        ["tune", "--budget", "1", "--budget", "2"],
        ["diagram", "--out", "a", "--out", "b"],
    ],
)
def test_an_option_that_takes_one_value_refuses_a_second(capsys, argv):
    """argparse keeps the last of repeats: the first --config of a campaign was dropped."""
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2 and "given more than once" in capsys.readouterr().err


def test_an_out_folder_that_cannot_be_written_is_refused_before_the_run(capsys, monkeypatch):
    """os.access says yes to root on /proc (made to say yes here for any user): the run used to
    fly, then fail with a traceback. The folder is tried, and what the system said is named."""
    monkeypatch.setattr("os.access", lambda *a, **k: True)
    assert main(["simulate", "--duration", "2", "--out", "/proc/ppc-drake-test"]) == 2
    assert re.search(
        r"--out /proc/ppc-drake-test: /proc is not writable \(.+\)$", capsys.readouterr().err
    )


@pytest.mark.parametrize("command", [["campaign", "--runs", "1"], ["falsify", "--budget", "1"]])
def test_a_dask_scheduler_that_is_not_there_is_refused_before_anything_is_written(
    tmp_path, capsys, command
):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "out"
    argv = [*command, "--executor", "dask", "--scheduler", "not an address", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--scheduler not an address: no Dask scheduler" in err
    assert not out.exists()


def test_a_dask_scheduler_that_answers_passes_the_check():
    distributed = pytest.importorskip("dask.distributed")
    from ppc_drake.cli import _check_scheduler

    with distributed.LocalCluster(n_workers=0, processes=False) as cluster:
        _check_scheduler(cluster.scheduler_address)  # no BadInput


def test_the_repeatable_options_still_repeat_and_a_list_option_says_so(capsys):
    from ppc_drake.cli import _parser

    args = _parser().parse_args(
        ["simulate", "--set", "a=1", "--set", "b=2", "--config", "x.yaml", "--config", "y.yaml"]
    )
    assert args.set == ["a=1", "b=2"] and args.config == ["x.yaml", "y.yaml"]
    bench = _parser().parse_args(["bench", "--controller", "a.py:f", "--controller", "b.py:g"])
    assert bench.controller == ["a.py:f", "b.py:g"]
    with pytest.raises(SystemExit):
        _parser().parse_args(
            ["campaign", "--runs", "1", "--controllers", "ppc", "--controllers", "pid"]
        )
    assert "--controllers: given more than once; it takes all its values after one" in (
        capsys.readouterr().err
    )


def test_report_refuses_check_with_readme_and_readme_without_a_readme(tmp_path, capsys):
    assert main(["report", "--check", "--readme", "--out", str(tmp_path / "r")]) == 2
    assert "give one" in capsys.readouterr().err
    assert main(["report", "--readme", "--out", str(tmp_path / "r")]) == 2
    assert "--readme: no README.md with generated blocks" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    assert main(["report", "--check", "--out", str(tmp_path / "file")]) == 2
    assert "is not a folder" in capsys.readouterr().err


def test_bench_builds_a_plugin_on_every_preset_before_it_times_anything(tmp_path, capsys):
    plugin = tmp_path / "bad.py"
    plugin.write_text(  # fails on one preset only, not the first the bench times
        "from examples.lqr_controller import make as lqr\n"
        "def make(scenario):\n"
        "    if scenario.name == 'towing':\n"
        "        raise ValueError('no such gain')\n"
        "    return lqr(scenario)\n"
    )
    out = tmp_path / "bench.json"
    assert main(["bench", "--quick", "--controller", f"{plugin}:make", "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert "no such gain" in captured.err and "measuring" not in captured.err
    assert not out.exists()
