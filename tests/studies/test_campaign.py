"""Campaigns: reproducible rows, resumption after a kill, executors that agree, the summary."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from statistics import NormalDist

import numpy as np
import pytest

from ppc_drake.cli import main
from ppc_drake.scenario import load_scenario
from ppc_drake.studies.campaign import (
    Campaign,
    CampaignConfig,
    format_summary,
    summarize,
    wilson_interval,
)
from ppc_drake.studies.verdicts import corridor_verdict
from tests.cases import STATE_TOL_M

CAMPAIGN_FILE = """\
scenario:
  duration_s: 30.0
dispersions:
  orbit.mass_kg: !Uniform {min: 250.0, max: 400.0}
  orbit.disturbance_std_n: !Gaussian {mean: 0.1, stddev: 0.02}
"""
# Columns that depend on the machine's speed, not on the simulation.
TIMING = {"wall_time_s"}


def _rows(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return sorted(
        ({k: v for k, v in r.items() if k not in TIMING} for r in rows),
        key=lambda r: (int(r["run"]), r["controller"]),
    )


@pytest.fixture
def campaign_file(tmp_path):
    path = tmp_path / "campaign.yaml"
    path.write_text(CAMPAIGN_FILE)
    return path


def test_wilson_interval_hand_values():
    # 0 of 100: [0, z^2/(n+z^2)] = [0, 3.8415/103.8415]; 50 of 100: 0.5 +- 0.0962 (textbook).
    assert wilson_interval(0, 100) == pytest.approx((0.0, 0.036994), abs=1e-6)
    assert wilson_interval(50, 100) == pytest.approx((0.403832, 0.596168), abs=1e-6)


def test_campaign_rows_rerun_alone_and_resume(tmp_path, campaign_file, capsys):
    out = tmp_path / "c"
    argv = [
        "campaign",
        "--runs",
        "4",
        "--controllers",
        "ppc",
        "pid",
        "--config",
        str(campaign_file),
        "--out",
        str(out),
        "--workers",
        "2",
    ]
    assert main(argv) == 0
    rows = _rows(out / "results.csv")
    assert len(rows) == 8 and {r["status"] for r in rows} == {"ok"}
    masses = {r["drawn:orbit.mass_kg"] for r in rows}
    assert len(masses) == 4  # a draw per run, shared by its controllers
    assert all(250.0 <= float(m) <= 400.0 for m in masses)
    # A run reruns alone from its resolved scenario with the same result.
    row = next(r for r in rows if r["run"] == "2" and r["controller"] == "ppc")
    alone = tmp_path / "alone"
    assert (
        main(
            [
                "simulate",
                "--config",
                str(out / "runs" / "2.yaml"),
                "--controller",
                "ppc",
                "--out",
                str(alone),
            ]
        )
        == 0
    )
    import json

    metrics = json.loads((alone / "metrics.json").read_text())["runs"]["ppc"]
    # The four runs flew as one batch (simulation/batch.py): alone, the same to the integrator's
    # accuracy (tests/simulation/test_batch.py derives the tolerance).
    assert float(row["steady_max_abs_error_m"]) == pytest.approx(
        max(metrics["steady_max_abs_error_m"]), abs=STATE_TOL_M
    )
    # Rerunning the same command skips finished runs: nothing is repeated.
    before = (out / "results.csv").read_text()
    assert main(argv) == 0
    assert (out / "results.csv").read_text() == before
    summary = json.loads((out / "summary.json").read_text())
    assert (
        summary["controllers"]["ppc"]["breached"] == 0 and summary["controllers"]["ppc"]["ok"] == 4
    )
    assert summary["controllers"]["ppc"]["breach_rate_95ci"][1] == pytest.approx(
        wilson_interval(0, 4)[1]
    )
    # Every run kept the corridor: the worst robustness is the least free share of it.
    for name in ("ppc", "pid"):
        ratios = [float(r["max_bound_ratio"]) for r in rows if r["controller"] == name]
        assert summary["controllers"][name]["worst_robustness"] == 1.0 - max(ratios)
    assert (out / "envelopes.png").exists()


def _campaign_args(out, campaign_file, workers, runs=12):
    """A 12-run (or `runs`), 2-controller campaign's `ppc-drake` arguments."""
    return [
        "campaign",
        "--runs",
        str(runs),
        "--controllers",
        "ppc",
        "pid",
        "--config",
        str(campaign_file),
        "--out",
        str(out),
        "--workers",
        str(workers),
    ]


def _campaign_cli(out, campaign_file, *extra, runs=12):
    """The same campaign, single-worker, as a separate process's command line."""
    args = _campaign_args(out, campaign_file, 1, runs)
    return [sys.executable, "-m", "ppc_drake.cli", *args, *extra]


def _signal_after_rows(argv, csv_path, rows, signum):
    """Start argv in its own process group; send signum to the group once csv_path holds rows."""
    # The child starts with SIGINT as from a terminal: an ignored SIGINT is inherited across
    # exec, and Python then installs no KeyboardInterrupt (in the full suite something left the
    # test process ignoring it, and the campaign ran through the Ctrl-C), while a caught one
    # is reset to the default.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        proc = subprocess.Popen(
            argv,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
    finally:
        signal.signal(signal.SIGINT, previous)
    deadline = time.time() + 120
    while time.time() < deadline:
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= rows + 1:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signum)
    return proc


def test_killed_campaign_loses_and_repeats_nothing(tmp_path, campaign_file):
    """SIGKILL mid-campaign, then start again: every run once, each row identical to a clean run."""
    out = tmp_path / "killed"
    argv = _campaign_cli(out, campaign_file)
    proc = _signal_after_rows(argv, out / "results.csv", 3, signal.SIGKILL)
    proc.wait()
    csv_path = out / "results.csv"
    partial = len(csv_path.read_text().splitlines()) - 1
    assert 3 <= partial < 24, partial  # killed mid-way
    assert subprocess.run(argv, capture_output=True, timeout=300).returncode == 0
    rows = _rows(csv_path)
    keys = [(r["run"], r["controller"]) for r in rows]
    assert len(keys) == len(set(keys)) == 24
    clean = tmp_path / "clean"
    # Another worker count, the same rows.
    assert main(_campaign_args(clean, campaign_file, 2)) == 0
    assert rows == _rows(clean / "results.csv")


def test_process_and_dask_executors_give_identical_rows(tmp_path, campaign_file):
    pytest.importorskip("dask.distributed")
    rows = {}
    for executor in ("process", "dask"):
        out = tmp_path / executor
        assert (
            main(
                [
                    "campaign",
                    "--runs",
                    "3",
                    "--controllers",
                    "ppc",
                    "rbfnn-only",
                    "--config",
                    str(campaign_file),
                    "--out",
                    str(out),
                    "--workers",
                    "2",
                    "--executor",
                    executor,
                ]
            )
            == 0
        )
        rows[executor] = _rows(out / "results.csv")
    assert len(rows["process"]) == 6
    assert rows["process"] == rows["dask"]


@pytest.mark.parametrize(
    "argv, field",
    [
        (["--runs", "0"], "--runs"),
        (["--controllers", "lqr"], "--controllers"),
        (["--workers", "0"], "--workers"),
        (["--set", "orbit.mass_kg=-1"], "orbit.mass_kg"),
    ],
)
def test_campaign_bad_input(tmp_path, capsys, argv, field):
    out = tmp_path / "bad"
    runs = [] if "--runs" in argv else ["--runs", "2"]
    assert main(["campaign", *runs, *argv, "--out", str(out)]) == 2
    assert field in capsys.readouterr().err
    assert not out.exists()


def test_campaign_bad_dispersion_key(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("dispersions:\n  orbit.mass: !Uniform {min: 1.0, max: 2.0}\n")
    out = tmp_path / "bad"
    assert main(["campaign", "--runs", "2", "--config", str(bad), "--out", str(out)]) == 2
    assert "mass" in capsys.readouterr().err
    assert not out.exists()


def test_a_campaign_whose_every_draw_is_invalid_still_ends_with_its_summary(tmp_path, capsys):
    """Nothing to simulate is a result too: every run counted invalid, the table printed, the
    figure says why it is empty (it used to raise inside the envelope plot)."""
    never = tmp_path / "never.yaml"
    never.write_text("dispersions:\n  orbit.mass_kg: !Uniform {min: -2.0, max: -1.0}\n")
    out = tmp_path / "never"
    assert (
        main(
            ["campaign", "--runs", "2", "--config", str(never), "--out", str(out), "--workers", "1"]
        )
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    for controller in ("ppc", "pid"):
        entry = summary["controllers"][controller]
        assert (entry["invalid"], entry["simulated"], entry["breach_rate"]) == (2, 0, None)
    assert (out / "envelopes.png").stat().st_size > 0
    assert "invalid" in capsys.readouterr().out


def test_an_out_of_range_draw_is_an_invalid_run_not_an_abort(tmp_path, capsys):
    wide = tmp_path / "wide.yaml"
    wide.write_text(
        "scenario: {duration_s: 10.0}\n"
        "dispersions:\n  orbit.mass_kg: !Uniform {min: -300.0, max: 300.0}\n"
    )
    out = tmp_path / "wide"
    assert (
        main(
            [
                "campaign",
                "--runs",
                "8",
                "--controllers",
                "pid",
                "--config",
                str(wide),
                "--out",
                str(out),
                "--workers",
                "2",
            ]
        )
        == 0
    )
    rows = _rows(out / "results.csv")
    invalid = [r for r in rows if r["status"] == "invalid"]
    assert 0 < len(invalid) < 8 and all("orbit.mass_kg" in r["message"] for r in invalid)
    assert all(float(r["drawn:orbit.mass_kg"]) <= 0 for r in invalid)


def test_interrupted_campaign_says_so_and_resumes(tmp_path, campaign_file):
    """Ctrl-C (SIGINT to the process group): exit 130, no traceback, and the rerun completes."""
    out = tmp_path / "int"
    # One run per task, and more of them, so that the signal lands with runs still to do (a
    # batch writes its rows at once; 24 single runs can finish before the signal arrives).
    argv = _campaign_cli(out, campaign_file, "--batch", "1", runs=40)
    proc = _signal_after_rows(argv, out / "results.csv", 2, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    csv_path = out / "results.csv"
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    assert subprocess.run(argv, capture_output=True, timeout=300).returncode == 0
    keys = [(r["run"], r["controller"]) for r in _rows(csv_path)]
    assert len(keys) == len(set(keys)) == 80


OTHER_DISPERSIONS = CAMPAIGN_FILE.replace("mean: 0.1, stddev: 0.02", "mean: 0.55, stddev: 0.02")


@pytest.mark.parametrize(
    "change, differs",
    [
        (["--config", "other"], "dispersions"),  # the same scenario, a disturbance of 0.5-0.6 N
        ([], "dispersions, scenario"),  # no campaign file: no dispersions, and 1000 s runs
        (["--controllers", "ppc", "pid"], "controllers"),
        (["--set", "ppc.K11=4"], "scenario"),
    ],
)
def test_a_campaign_folder_reused_with_anything_different_is_refused(
    tmp_path, campaign_file, capsys, change, differs
):
    """One identity per folder: any section of campaign.yaml that differs is named in one line,
    exit 2, and nothing is appended or rewritten."""
    other = tmp_path / "other.yaml"
    other.write_text(OTHER_DISPERSIONS)
    out = tmp_path / "c"
    base = ["campaign", "--runs", "1", "--out", str(out), "--workers", "1"]
    assert main([*base, "--controllers", "ppc", "--config", str(campaign_file)]) == 0
    before = {p.name: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    capsys.readouterr()
    change = [str(other) if a == "other" else a for a in change]
    if "--config" not in change:
        change += [] if change == [] else ["--config", str(campaign_file)]
    if "--controllers" not in change:
        change += ["--controllers", "ppc"]
    assert main([*base[:2], "2", *base[3:], *change]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"made with other {differs}" in err, err
    assert {p.name: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def test_a_half_written_batch_flies_again_whole_and_writes_the_same_rows(tmp_path, campaign_file):
    """A kill while a batch's rows are being appended leaves part of them: the resumed
    campaign flies that batch again with its whole company and writes the missing rows as an
    uninterrupted campaign wrote them (alone, a run differs in its last digits)."""
    out = tmp_path / "c"
    argv = ["campaign", "--runs", "4", "--controllers", "ppc", "--config", str(campaign_file)]
    argv += ["--out", str(out), "--workers", "1"]
    assert main(argv) == 0
    csv_path = out / "results.csv"
    clean = _rows(csv_path)
    lines = csv_path.read_text().splitlines(keepends=True)
    csv_path.write_text("".join(lines[:3]))  # the header and two of the batch's four rows
    assert main(argv) == 0
    assert _rows(csv_path) == clean


def test_a_campaign_folder_grows_with_more_runs_of_the_same_campaign(tmp_path, campaign_file):
    out = tmp_path / "c"
    argv = [
        "campaign",
        "--controllers",
        "pid",
        "--config",
        str(campaign_file),
        "--out",
        str(out),
        "--workers",
        "1",
        "--runs",
    ]
    assert main([*argv, "1"]) == 0
    assert main([*argv, "2"]) == 0
    assert [r["run"] for r in _rows(out / "results.csv")] == ["0", "1"]


def test_campaign_needs_runs(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["campaign"])
    assert exit_info.value.code == 2 and "--runs" in capsys.readouterr().err


def test_a_finished_campaign_without_its_series_keeps_its_figure(tmp_path, campaign_file, capsys):
    """The per-run series are not committed: resuming a finished folder without them must not
    redraw the envelopes from none of the runs."""
    out = tmp_path / "c"
    argv = [
        "campaign",
        "--runs",
        "2",
        "--controllers",
        "pid",
        "--config",
        str(campaign_file),
        "--out",
        str(out),
        "--workers",
        "1",
    ]
    assert main(argv) == 0
    figure = (out / "envelopes.png").read_bytes()
    for path in (out / "series").iterdir():
        path.unlink()
    capsys.readouterr()
    assert main(argv) == 0
    assert (out / "envelopes.png").read_bytes() == figure
    assert "envelopes.png kept" in capsys.readouterr().err


def test_a_list_field_takes_a_vector_dispersion_and_each_run_reruns(tmp_path):
    """The table's per-axis slope drawn from !UniformVector: each run's scenario holds the drawn
    vector to its last bit, within the range, different per run; a size that is not the
    field's is refused before anything is written."""
    from ppc_drake.scenario import load_scenario
    from ppc_drake.studies.campaign import Campaign, load_campaign_config

    spec = tmp_path / "table.yaml"
    spec.write_text(
        "dispersions:\n  table.slope_rad: !UniformVector {min: [-2.0e-5, 1.0e-5], "
        "max: [-1.0e-5, 2.0e-5]}\n"
    )
    config = load_campaign_config(spec, load_scenario("air-bearing"))
    campaign = Campaign(
        tmp_path / "out", scenario_name="air-bearing", runs=3, controllers=["pid"], config=config
    )
    campaign.check_dispersion_keys()
    slopes = []
    for task in campaign.tasks():
        scenario = load_scenario(
            task.scenario_name, (), task.assignments, overlay_text=task.scenario_yaml
        )
        slopes.append(scenario.table.slope_rad)
        (drawn,) = [a for a in task.assignments if a.startswith("table.slope_rad=")]
        assert drawn == f"table.slope_rad=[{slopes[-1][0]!r}, {slopes[-1][1]!r}]"
    assert all(-2e-5 <= x <= -1e-5 and 1e-5 <= y <= 2e-5 for x, y in slopes)
    assert len({tuple(s) for s in slopes}) == 3

    spec.write_text(
        "dispersions:\n  table.slope_rad: !UniformVector {min: [0, 0, 0], max: [1, 1, 1]}\n"
    )
    config = load_campaign_config(spec, load_scenario("air-bearing"))
    campaign = Campaign(
        tmp_path / "bad", scenario_name="air-bearing", runs=1, controllers=["pid"], config=config
    )
    with pytest.raises(ValueError, match="needs a list of 3 numbers"):
        campaign.check_dispersion_keys()
    assert not (tmp_path / "bad").exists()


def test_the_filtered_and_mpc_runs_count_their_samples_in_rows_and_summary(tmp_path):
    """orbit-pwm's 10 mN thrusters, its corridor shrunk in 10 s instead of 300 s so that within
    these 20 s it closes on the 0.3 m initial error faster than 10 mN can follow: the MPC needs
    its QP (the plans tried first break the corridor). The rows carry each run's filter and QP
    counts, a run alone gives the same counts, and the summary's totals are the rows' sums."""
    config = tmp_path / "pwm.yaml"
    config.write_text(
        "scenario:\n  duration_s: 20.0\n  bound: {a: 1.0, T: 10.0, b: 0.1}\n"
        "dispersions:\n  orbit.mass_kg: !Uniform {min: 250.0, max: 350.0}\n"
    )
    out = tmp_path / "c"
    argv = ["campaign", "orbit-pwm", "--runs", "2", "--controllers", "pid-cbf", "mpc"]
    assert main([*argv, "--config", str(config), "--out", str(out), "--workers", "2"]) == 0
    rows = _rows(out / "results.csv")
    summary = json.loads((out / "summary.json").read_text())["controllers"]
    for controller, keys in (
        ("pid-cbf", ("filter_active_samples", "filter_infeasible_samples")),
        ("mpc", ("qp_samples", "qp_failed_samples", "slack_samples")),
    ):
        mine = [r for r in rows if r["controller"] == controller]
        for key in keys:
            assert summary[controller]["controller_events"][key] == sum(int(r[key]) for r in mine)
        assert (
            main(
                [
                    "simulate",
                    "--config",
                    str(out / "runs" / "1.yaml"),
                    "--controller",
                    controller,
                    "--out",
                    str(tmp_path / controller),
                ]
            )
            == 0
        )
        alone = json.loads((tmp_path / controller / "metrics.json").read_text())["runs"]
        for key in keys:
            assert int(mine[1][key]) == alone[controller][key]
    assert summary["mpc"]["controller_events"]["qp_samples"] > 0


# The summary and the resume, on results.csv files written by hand (no simulation): each number
# below is worked out in the comments, so that a count, a rate, an interval or a missing run that
# summarize or the resume got wrong fails here.
def _hand_campaign(tmp_path, runs, controllers=("ppc", "pid")):
    config = CampaignConfig(scenario=load_scenario("paper-orbit"))
    return Campaign(
        tmp_path / "c",
        scenario_name="paper-orbit",
        runs=runs,
        controllers=list(controllers),
        config=config,
    )


def _write_rows(campaign, rows, torn=""):
    """results.csv as Campaign writes it (csv's own line ends), then `torn`, a line cut short."""
    campaign.out.mkdir(parents=True, exist_ok=True)
    with open(campaign.csv_path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=campaign.fieldnames())
        writer.writeheader()
        writer.writerows(rows)
        f.write(torn)


def _hand_row(run, controller, status, **values):
    base = {"run": run, "controller": controller, "status": status, "duration_s": 1000.0}
    if status != "invalid":
        base.update(seed=run, completed_s=1000.0, wall_time_s=1.0)
    return {**base, **values}


def _wilson_by_quadratic(k, n):
    """The 95 % Wilson interval as the two roots in p of (k/n - p)^2 = z^2 p (1 - p) / n, i.e.
    (1 + z^2/n) p^2 - (2 k/n + z^2/n) p + (k/n)^2 = 0, with z the normal 0.975 quantile."""
    z, p = NormalDist().inv_cdf(0.975), k / n
    roots = np.roots([1 + z**2 / n, -(2 * p + z**2 / n), p**2])
    return sorted(float(r.real) for r in roots)


def test_summary_counts_rates_intervals_and_an_incomplete_controller_from_hand_rows(tmp_path):
    """A 6-run campaign whose folder also holds run 6 of an earlier, larger command.

    ppc, runs 0-5: ok, breached at 250 s, stalled at 600 s, ok, failed at 800 s, invalid:
    simulated 5 (the invalid draw is not), breach rate 1/5, breach-or-stall rate 3/5 (stalled
    and failed count: the corridor was not kept to the end). Run 6 (breached at 100 s) is not
    this campaign's and must change nothing. Steady errors of the runs that flew their window:
    0.010, 0.020 -> numpy's linear percentiles p5 = 0.010 + 0.05 x 0.010 = 0.0105, p50 = 0.015,
    p95 = 0.0195. Robustness (metrics.robustness): ok 1 - 0.4 = 0.6 and 1 - 0.5 = 0.5, breached
    -(1000 - 250)/1000 = -0.75, stalled -0.4, failed -0.2 -> worst -0.75 (run 6 would make it
    -0.9). Median delivered impulse over the ok runs only: (10 + 30)/2 = 20 N s (the others'
    5, 7, 8 would make it 8). Mean wall time of the runs that flew: (1+2+3+4+5)/5 = 3 s.
    pid: runs 0-2 only (3 of 6 missing): incomplete, a PID breach at 400 s that flew on keeps
    its steady error (0.080): sorted 0.03, 0.04, 0.08 -> p50 0.04, p95 0.04 + 0.9 x 0.04."""
    campaign = _hand_campaign(tmp_path, runs=6)
    _write_rows(
        campaign,
        [
            _hand_row(
                0,
                "ppc",
                "ok",
                steady_max_abs_error_m=0.010,
                max_bound_ratio=0.4,
                delivered_impulse_n_s=10.0,
                wall_time_s=1.0,
            ),
            _hand_row(
                1,
                "ppc",
                "breached",
                breached=1,
                breach_t_s=250.0,
                completed_s=250.0,
                max_bound_ratio=1.0,
                delivered_impulse_n_s=5.0,
                wall_time_s=2.0,
            ),
            _hand_row(
                2,
                "ppc",
                "stalled",
                completed_s=600.0,
                max_bound_ratio=0.7,
                delivered_impulse_n_s=7.0,
                wall_time_s=3.0,
                message="integrator stalled",
            ),
            _hand_row(
                3,
                "ppc",
                "ok",
                steady_max_abs_error_m=0.020,
                max_bound_ratio=0.5,
                delivered_impulse_n_s=30.0,
                wall_time_s=4.0,
            ),
            _hand_row(
                4,
                "ppc",
                "failed",
                completed_s=800.0,
                max_bound_ratio=0.9,
                delivered_impulse_n_s=8.0,
                wall_time_s=5.0,
                message="simulation failed",
            ),
            _hand_row(5, "ppc", "invalid", message="orbit.mass_kg: must be > 0"),
            _hand_row(
                6,
                "ppc",
                "breached",
                breached=1,
                breach_t_s=100.0,
                completed_s=100.0,
                max_bound_ratio=1.0,
                delivered_impulse_n_s=1.0,
                wall_time_s=9.0,
            ),
            _hand_row(0, "pid", "ok", steady_max_abs_error_m=0.030, max_bound_ratio=0.3),
            _hand_row(
                1,
                "pid",
                "breached",
                breached=1,
                breach_t_s=400.0,
                steady_max_abs_error_m=0.080,
                max_bound_ratio=1.2,
            ),
            _hand_row(2, "pid", "ok", steady_max_abs_error_m=0.040, max_bound_ratio=0.4),
        ],
    )
    summary = summarize(campaign)
    ppc, pid = summary["controllers"]["ppc"], summary["controllers"]["pid"]
    assert summary["runs"] == 6
    counts = ("runs", "complete", "simulated", "ok", "breached", "stalled", "failed", "invalid")
    assert [ppc[k] for k in counts] == [6, True, 5, 2, 1, 1, 1, 1]
    assert [pid[k] for k in counts] == [3, False, 3, 2, 1, 0, 0, 0]
    # Exact ratios of small integers; the intervals against the quadratic's roots, whose z
    # (1.95996398...) the code rounds to 1.959964: 2e-8 in z moves the bounds by less than that.
    assert ppc["breach_rate"] == 1 / 5 and ppc["breach_or_stall_rate"] == 3 / 5
    assert ppc["breach_rate_95ci"] == pytest.approx(_wilson_by_quadratic(1, 5), abs=1e-7)
    assert ppc["breach_or_stall_rate_95ci"] == pytest.approx(_wilson_by_quadratic(3, 5), abs=1e-7)
    assert pid["breach_rate"] == pid["breach_or_stall_rate"] == 1 / 3
    assert pid["breach_or_stall_rate_95ci"] == pytest.approx(_wilson_by_quadratic(1, 3), abs=1e-7)
    # Sums and products of short decimals: a few ulps.
    assert ppc["steady_max_abs_error_m"] == pytest.approx(
        {"p5": 0.0105, "p50": 0.015, "p95": 0.0195, "max": 0.020, "runs": 2}, rel=1e-12
    )
    assert pid["steady_max_abs_error_m"] == pytest.approx(
        {"p5": 0.031, "p50": 0.04, "p95": 0.076, "max": 0.080, "runs": 3}, rel=1e-12
    )
    assert ppc["worst_robustness"] == pytest.approx(-0.75, rel=1e-12)
    assert pid["worst_robustness"] == pytest.approx(-0.6, rel=1e-12)
    assert ppc["median_delivered_impulse_n_s"] == 20.0
    assert ppc["mean_wall_time_s"] == pytest.approx(3.0, rel=1e-12)
    # What a reader sees: the missing PID runs named, the PPC's claim refuted by all three.
    text = format_summary(summary)
    assert "INCOMPLETE: runs missing: pid 3 " in text and "ppc 0" not in text
    assert corridor_verdict(ppc, expected_runs=6) == (
        "**refuted**: 1 breached, 1 stalled, 1 failed of 5"
    )
    assert corridor_verdict(pid, expected_runs=6).startswith("**inconclusive**: 3 of 6 runs")


def test_a_row_torn_by_a_kill_is_flown_again_once_and_no_finished_run_is_repeated(
    tmp_path, monkeypatch
):
    """A kill in the middle of writing run 1's pid row leaves '1,pid,1,o' with no line end.
    Resuming must drop that fragment (rewriting results.csv as its complete rows, byte for
    byte), take (1, pid) as pending with (2, ppc) and (2, pid), fly every run of their blocks
    (their company) and write each pending row once, after the three kept rows. The flights are
    faked (map_runs), so the statuses written are known: the progress line then counts
    1 breached and 2 stalled or failed of 6, 3 of them pending at the start."""
    from ppc_drake.studies import campaign as campaign_module

    campaign = _hand_campaign(tmp_path, runs=3)
    assert campaign.prepare() == []  # a new folder: its campaign.yaml is written
    kept = [_hand_row(0, "ppc", "ok"), _hand_row(0, "pid", "ok"), _hand_row(1, "ppc", "ok")]
    _write_rows(campaign, kept)
    complete_text = campaign.csv_path.read_text()
    _write_rows(campaign, kept, torn="1,pid,1,o")
    assert campaign.prepare() == []  # the same campaign: accepted
    assert campaign.csv_path.read_text() == complete_text
    pending = [(t.index, t.controller) for t in campaign.tasks()]
    assert pending == [(1, "pid"), (2, "ppc"), (2, "pid")]

    statuses = {(1, "pid"): "breached", (2, "ppc"): "failed", (2, "pid"): "stalled"}
    flown = []

    def fake_map_runs(tasks, on_result, executor, *, wanted):
        flown.append([(t.index, t.controller) for t in tasks])
        for task in tasks:
            if wanted(task):
                on_result(
                    task,
                    _hand_row(task.index, task.controller, statuses[task.index, task.controller]),
                )

    monkeypatch.setattr(campaign_module, "map_runs", fake_map_runs)
    progress = []
    campaign_module.execute(campaign, log=lambda *a: progress.append(a))
    assert flown == [[(i, c) for i in range(3) for c in ("ppc", "pid")]]
    rows = campaign.read_rows()
    assert [(int(r["run"]), r["controller"], r["status"]) for r in rows] == [
        (0, "ppc", "ok"),
        (0, "pid", "ok"),
        (1, "ppc", "ok"),
        (1, "pid", "breached"),
        (2, "ppc", "failed"),
        (2, "pid", "stalled"),
    ]
    assert campaign.csv_path.read_text().startswith(complete_text)
    assert [p[:3] for p in progress] == [(4, 1, 0), (5, 1, 1), (6, 1, 2)]
    assert {p[4] for p in progress} == {3}
    assert list(campaign.tasks()) == []  # nothing left: a third start flies nothing


def test_a_run_written_twice_counts_once_and_a_missing_one_keeps_the_campaign_incomplete(
    tmp_path,
):
    """Two commands on one folder write every run twice: runs 0, 0 and 1 of a 3-run campaign
    (two writers, one of them killed) are 2 distinct runs, not 3: incomplete, rates over 2."""
    campaign = _hand_campaign(tmp_path, runs=3, controllers=("ppc",))
    _write_rows(
        campaign,
        [
            _hand_row(0, "ppc", "ok", steady_max_abs_error_m=0.01, max_bound_ratio=0.4),
            _hand_row(
                0, "ppc", "ok", steady_max_abs_error_m=0.01, max_bound_ratio=0.4, wall_time_s=2.0
            ),
            _hand_row(1, "ppc", "breached", breached=1, completed_s=250.0, max_bound_ratio=1.0),
        ],
    )
    ppc = summarize(campaign)["controllers"]["ppc"]
    assert [ppc[k] for k in ("runs", "complete", "simulated", "ok", "breached")] == [
        2,
        False,
        2,
        1,
        1,
    ]
    assert ppc["breach_rate"] == 1 / 2 and ppc["mean_wall_time_s"] == 1.0  # the first row's


def test_a_worker_with_other_sources_refuses_its_runs(monkeypatch):
    """A group carries the study's source hash; a worker whose package differs (edited while
    the study ran) raises CodeChanged instead of writing another code's rows."""
    from ppc_drake.studies import campaign as c
    from ppc_drake.studies.executors import CodeChanged

    group = c.RunGroup((), (), source="0000000000000000")
    with pytest.raises(CodeChanged, match="the package changed while the study ran"):
        c.run_group(group)
    assert c.run_group(c.RunGroup((), (), source=c.source_hash(c.__name__))) == []


def test_the_folders_identity_names_the_libraries_that_move_the_last_digits(tmp_path):
    from ppc_drake.output.provenance import versions

    v, manifest = versions(), _hand_campaign(tmp_path, runs=1).manifest()
    for library in ("drake", "numpy", "numba", "python"):
        assert f"{library}: {v[library]}" in manifest


def test_the_command_line_says_the_code_changed_in_one_line(tmp_path, monkeypatch, capsys):
    import ppc_drake.cli as cli
    from ppc_drake.studies.executors import CodeChanged

    def changed(*args, **kwargs):
        raise CodeChanged("a worker runs ppc-drake sources x, the study y: the package changed")

    monkeypatch.setattr(cli, "run_campaign", changed)
    assert main(["campaign", "--runs", "1", "--out", str(tmp_path / "c")]) == 1
    err = capsys.readouterr().err
    assert "ppc-drake: a worker runs ppc-drake sources x" in err and "Traceback" not in err
