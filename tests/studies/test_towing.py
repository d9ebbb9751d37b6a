"""The towing study (studies/towing.py): the clearance map in closed loop and where it is tight,
the study's summary, and the `simulate towing` command line."""

import csv
import dataclasses as dc
import json
import math
import types

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.cli import main
from ppc_drake.models.clearance import (
    Site,
    SiteBox,
    clearance_lower_bound,
)
from ppc_drake.models.truss import (
    towed_truss,
)
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.towing import clearance_series, deflection_bound
from tests.cases import one_newton_thrusters, single_mode_tip_bound_m


@pytest.fixture(scope="module")
def towing_run():
    """The nominal truss (no spread) flown by ppc-ff for 300 s: the lining-up segment."""
    scenario = load_scenario("towing", assignments=["truss_spread=null", "duration_s=300"])
    return scenario, simulate(scenario, "ppc-ff")


def test_clearance_map_holds_in_closed_loop(towing_run):
    """At every logged instant of a real run: (a) the tug is inside its corridor (the map's
    premise); (b) |clearance - nominal| <= |e| + deflection, the 1-Lipschitz distance bound with
    the true error; (c) clearance >= nominal - sqrt(3) e_h - max deflection (the map); (d) the
    a-priori deflection bound covers the flown deflection. All exact inequalities: slack 1e-12 m
    of round-off only."""
    scenario, result = towing_run
    assert result.breach is None and result.sim_time_s == 300.0
    c = clearance_series(scenario, result)
    s = result.series
    error = s["state"][:, :3] - s["reference"][:, :3]
    e_h = s["bound"][:, 0]
    assert np.all(np.abs(error).max(axis=1) < e_h)  # (a)
    # The logged truss root is the tug: the two outputs select the same state.
    size = s["truss_state"].shape[1] // 2
    assert_allclose(s["truss_state"][:, :3], s["state"][:, :3], rtol=0, atol=1e-12)
    assert_allclose(s["truss_state"][:, size : size + 3], s["state"][:, 3:], rtol=0, atol=1e-15)
    assert c["deflection_m"].max() > 0  # the truss does bend under the thrust
    slack = np.linalg.norm(error, axis=1) + c["deflection_m"]
    assert np.all(np.abs(c["clearance_m"] - c["nominal_clearance_m"]) <= slack + 1e-12)  # (b)
    lower = clearance_lower_bound(
        c["nominal_clearance_m"], bound_m=e_h, n_axes=3, deflection_bound_m=c["deflection_m"].max()
    )
    assert np.all(c["clearance_m"] >= lower - 1e-12)  # (c)
    # The boxes' map: at least the sphere's (it is exact in the corridor term), and it holds.
    box_map = c["corridor_clearance_m"] - c["deflection_m"].max()
    assert np.all(box_map >= lower - 1e-9)
    assert np.all(c["clearance_m"] >= box_map - 1e-9)
    assert deflection_bound(scenario) >= c["deflection_m"].max()  # (d)
    # The first 300 s line the truss up 8 m short of the slot: it clears the site throughout.
    assert c["clearance_m"].min() > 0


def fake_result(scenario, reference, truss_state):
    """A RunResult stand-in with the four series clearance_series reads (e_h = 0.3 m)."""
    t = np.arange(len(reference), dtype=float)
    reference = np.hstack([reference, np.zeros((len(reference), 6))])
    return types.SimpleNamespace(
        series={
            "t": t,
            "reference": reference,
            "truss_state": truss_state,
            "bound": np.full((len(t), 1), 0.3),
        }
    )


def test_clearance_of_an_undeformed_truss_on_its_path_is_the_nominal_and_the_map_is_tight():
    """Constructed cases (truss along +Y, 30 m, first bending direction +X):
    (0) on the planned path undeformed: clearance == nominal exactly, zero deflection;
    (1) corner case: a cube whose corner is on the diagonal from the tip and the tug off by
        e = e_h (1, 1, 1): the tip closes exactly sqrt(3) e_h, so clearance equals the map
        nominal - sqrt(3) e_h (no deflection) -- the sqrt(3) cannot be smaller;
    (2) face case: a slab parallel to the truss and the tip bent 0.2 m toward it, the tug off
        0.1 m toward it: clearance == nominal - |e| - max|w|, the map's first line, tight.
    Round-off only: 1e-12 m."""
    base = load_scenario("towing", assignments=["truss_spread=null"])
    truss = dc.replace(base.truss, radius_m=0.5)
    model = towed_truss(truss, base.orbit.mass_kg, base.orbit.mean_motion_rad_s())
    size, r = model.mass.shape[0], truss.modes
    assert_allclose(model.directions[0], [1.0, 0.0, 0.0], atol=1e-15)
    root = np.array([0.0, -30.0, 0.0])  # the tip is at the origin

    corner = dc.replace(
        base,
        truss=truss,
        site=Site(
            boxes=[SiteBox(name="cube", center_m=[1.5, 1.5, 1.5], size_m=[1.0, 1.0, 1.0])],
            truss_points=31,
        ),
    )
    e_h = 0.1
    states = np.zeros((2, 2 * size))
    states[0, :3] = root
    states[1, :3] = root + e_h
    c = clearance_series(corner, fake_result(corner, np.array([root, root]), states))
    assert_allclose(c["nominal_clearance_m"], math.sqrt(3.0) - 0.5, rtol=0, atol=1e-12)
    assert c["clearance_m"][0] == c["nominal_clearance_m"][0]
    assert_allclose(c["deflection_m"], 0.0, atol=1e-15)
    assert_allclose(
        c["clearance_m"][1],
        clearance_lower_bound(
            c["nominal_clearance_m"][1], bound_m=e_h, n_axes=3, deflection_bound_m=0.0
        ),
        rtol=0,
        atol=1e-12,
    )

    slab = dc.replace(
        corner,
        site=Site(
            boxes=[SiteBox(name="slab", center_m=[1.5, -15.0, 0.0], size_m=[1.0, 40.0, 2.0])],
            truss_points=31,
        ),
    )
    tip_shape = model.modal.shapes([truss.length_m])[0, 0]
    states = np.zeros((2, 2 * size))
    states[:, :3] = root
    states[1, 0] += 0.1
    states[1, 3] = 0.2 / tip_shape  # first mode only: the tip deflects +0.2 m along +X
    c = clearance_series(slab, fake_result(slab, np.array([root, root]), states))
    assert_allclose(c["nominal_clearance_m"], 1.0 - 0.5, rtol=0, atol=1e-12)
    assert c["clearance_m"][0] == c["nominal_clearance_m"][0]
    assert_allclose(c["deflection_m"], [0.0, 0.2], rtol=0, atol=1e-12)
    assert_allclose(c["clearance_m"][1], 0.5 - 0.1 - 0.2, rtol=0, atol=1e-12)
    assert r == 3 and c["nearest_box"].tolist() == [0, 0]


def test_cli_simulate_towing_writes_the_study(tmp_path):
    """One drawn truss, ppc-ff, 60 s: exit 0, the table, summary and figure, one row."""
    out = tmp_path / "towing"
    code = main(
        [
            "simulate",
            "towing",
            "--set",
            "truss_spread.count=1",
            "--duration",
            "60",
            "--controller",
            "ppc-ff",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    for name in ("towing.csv", "summary.json", "towing.png", "scenario.yaml"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "towing.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with open(out / "towing.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1 and rows[0]["controller"] == "ppc-ff" and rows[0]["status"] == "ok"
    assert rows[0]["map_holds"] == "True" and float(rows[0]["sim_time_s"]) == 60.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "towing"
    assert summary["controllers"]["ppc-ff"]["trusses"] == 1
    assert (out / "series" / "truss0-ppc-ff.npz").exists()


def test_a_towing_study_of_the_mpc_accounts_for_every_sample(tmp_path, capsys):
    """One drawn truss, mpc, 2 s at the 0.1 s period: 20 samples, each a plan taken or a QP
    solved or failed; the row and the summary count them (the study dropped them)."""
    out = tmp_path / "towing"
    args = ["simulate", "towing", "--set", "truss_spread.count=1", "--duration", "2"]
    assert main([*args, "--controller", "mpc", "--out", str(out)]) == 0
    with open(out / "towing.csv") as f:
        (row,) = list(csv.DictReader(f))
    assert int(row["controller_samples"]) == 20
    assert int(row["qp_failed_samples"]) <= int(row["qp_samples"]) <= 20
    assert row["filter_infeasible_samples"] == ""  # the MPC has no filter
    events = json.loads((out / "summary.json").read_text())["controllers"]["mpc"]
    counts = ("controller_samples", "qp_samples", "qp_failed_samples", "slack_samples")
    assert events["controller_events"] == {k: int(row[k]) for k in counts}
    words = (
        f"mpc: QP on {row['qp_samples']}, {row['slack_samples']} slack, "
        f"{row['qp_failed_samples']} failed solves of 20"
    )
    assert words + " samples\n" in capsys.readouterr().out


def test_study_summary_sums_the_controllers_samples_over_the_trusses():
    """Two filtered runs of 100 samples, 3 and 2 infeasible: 5 of 200; a PID records none."""
    from ppc_drake.studies.towing import summarize_study

    def row(controller, infeasible, samples):
        r = summary_row(controller, "ok", 1200.0, 1.0, 0.1, True, 0.01)
        keys = ("filter_active_samples", "filter_infeasible_samples", "filter_saturated_samples")
        r.update(dict.fromkeys(keys, infeasible), controller_samples=samples)
        return r

    rows = [row("pid-cbf", 3, 100), row("pid-cbf", 2, 100), row("pid", None, None)]
    summary = summarize_study(rows)
    assert summary["pid-cbf"]["controller_events"] == {
        "filter_active_samples": 5,
        "filter_infeasible_samples": 5,
        "filter_saturated_samples": 5,
        "controller_samples": 200,
    }
    assert "controller_events" not in summary["pid"]


def test_study_summary_has_no_verdicts_without_a_finished_run():
    """A controller none of whose runs flew the whole path has no worst clearance and no map
    verdict (an empty all() would say the map held)."""
    from ppc_drake.studies.towing import summarize_study

    stalled = {
        "controller": "ppc",
        "status": "stalled",
        "min_clearance_m": 9.3,
        "completed_s": 400.0,
        "duration_s": 1200.0,
        "steady_max_abs_error_m": None,
        "map_holds": True,
    }
    summary = summarize_study([stalled])["ppc"]
    assert summary["stalled"] == 1 and summary["ok"] == 0 and summary["flew_whole_transfer"] == 0
    assert summary["min_clearance_m"] is None and summary["map_holds"] is None


def test_a_ppc_run_stopped_at_its_breach_did_not_fly_the_whole_transfer():
    """A PPC run ends at its breach: its clearance minimum is of part of the path, so the worst
    clearance is over the runs that flew to the end (a PID run that breached and went on)."""
    from ppc_drake.studies.towing import summarize_study

    rows = [
        {
            "controller": "ppc",
            "status": "breached",
            "min_clearance_m": 0.1,
            "completed_s": 300.0,
            "duration_s": 1200.0,
            "steady_max_abs_error_m": None,
            "map_holds": True,
        },
        {
            "controller": "ppc",
            "status": "breached",
            "min_clearance_m": 0.7,
            "completed_s": 1200.0,
            "duration_s": 1200.0,
            "steady_max_abs_error_m": 0.02,
            "map_holds": True,
        },
    ]
    summary = summarize_study(rows)["ppc"]
    assert summary["breached"] == 2 and summary["flew_whole_transfer"] == 1
    assert summary["min_clearance_m"] == 0.7


def test_cli_bad_truss_value_exits_2_and_writes_nothing(tmp_path, capsys):
    """A truss without modes is refused before any work: exit 2, no output folder, the field."""
    out = tmp_path / "towing"
    code = main(
        [
            "simulate",
            "towing",
            "--set",
            "truss.modes=0",
            "--duration",
            "60",
            "--controller",
            "ppc-ff",
            "--out",
            str(out),
        ]
    )
    assert code == 2
    assert not out.exists()
    assert "truss.modes" in capsys.readouterr().err


def tip_bound_m(scenario, force_n):
    """The exact one-mode tip bound by beam theory (tests/cases.py)."""
    truss = scenario.truss
    return single_mode_tip_bound_m(
        tug_kg=scenario.orbit.mass_kg,
        rho=truss.mass_per_length_kg_m,
        length=truss.length_m,
        ei=truss.bending_stiffness_n_m2,
        zeta=truss.damping_ratio,
        force_n=force_n,
    )


def test_the_a_priori_deflection_bound_takes_the_stronger_side_plus_four_sigma():
    """Truss along +Y: it bends along x and z. Thrust per side [-, +]: x 1 and 2 N, z 3 and
    1 N; disturbance sigma 0.05 N. A force history may push with the stronger side, so the
    force per bending direction is 2 + 4 x 0.05 = 2.2 N on x and 3 + 0.2 = 3.2 N on z, the
    bound the one-mode beam's for hypot(2.2, 3.2) N at its tip. That exact value is approached
    from above within the rectangle rule's raise, (pi / 100)^2 (test_truss.py)."""
    scenario = load_scenario(
        "towing",
        assignments=[
            "truss_spread=null",
            "truss.modes=1",
            "orbit.disturbance_std_n=0.05",
            one_newton_thrusters([(1, 2), (1, 1), (3, 1)]),
        ],
    )
    assert_allclose(scenario.force_limits_n(), [[1.0, 2.0], [1.0, 1.0], [3.0, 1.0]], atol=0)
    exact = tip_bound_m(scenario, math.hypot(2.2, 3.2))
    assert exact <= deflection_bound(scenario) <= exact * (1.0 + (math.pi / 100) ** 2)


def summary_row(controller, status, completed_s, clearance, propellant, map_holds, steady):
    return {
        "controller": controller,
        "status": status,
        "completed_s": completed_s,
        "duration_s": 1200.0,
        "min_clearance_m": clearance,
        "propellant_kg": propellant,
        "map_holds": map_holds,
        "steady_max_abs_error_m": steady,
    }


def test_study_summary_counts_statuses_and_takes_each_figure_over_its_own_runs():
    """pid: one ok run (1.1 m, 0.2 kg, map held), one that breached and flew on to the end
    (0.4 m, 0.6 kg, map not held: outside its corridor the map promises nothing) and one that
    stalled at 400 s (0.05 m, 0.01 kg). Worst clearance and median propellant are over the two
    whole transfers (0.4 m; median of 0.2 and 0.6 = 0.4 kg), the map verdict over the ok run
    (held), the steady error over the runs that have one (median of 0.02 and 0.05). ppc-ff: a
    whole transfer without a propellant figure (ideal force) has no median propellant."""
    from ppc_drake.studies.towing import summarize_study

    rows = [
        summary_row("pid", "ok", 1200.0, 1.1, 0.2, True, 0.02),
        summary_row("pid", "breached", 1200.0, 0.4, 0.6, False, 0.05),
        summary_row("pid", "stalled", 400.0, 0.05, 0.01, False, None),
        summary_row("ppc-ff", "ok", 1200.0, 0.9, None, True, 0.01),
    ]
    summary = summarize_study(rows)
    assert list(summary) == ["pid", "ppc-ff"]
    pid = summary["pid"]
    counts = {k: pid[k] for k in ("trusses", "ok", "breached", "stalled", "failed")}
    assert counts == {"trusses": 3, "ok": 1, "breached": 1, "stalled": 1, "failed": 0}
    assert pid["flew_whole_transfer"] == 2 and pid["min_clearance_m"] == 0.4
    assert pid["median_propellant_kg"] == pytest.approx(0.4, rel=1e-15)
    assert pid["median_steady_max_abs_error_m"] == pytest.approx(0.035, rel=1e-15)
    assert pid["map_holds"] is True
    assert summary["ppc-ff"]["median_propellant_kg"] is None
    assert summary["ppc-ff"]["min_clearance_m"] == 0.9 and summary["ppc-ff"]["map_holds"] is True


def test_a_study_row_reports_the_map_less_the_a_priori_bound(tmp_path):
    """One truss (one mode), a wall beside it, PID for 2 s. The truss runs along +Y at
    x = -12 m; the wall's face is at x = -14 m and spans the truss in y and z, so the undeformed
    truss on the plan is 2 - 0.5 = 1.5 m from it, and against the wall grown by
    e_h(0) = 0.5 + 0.3 m, 2 - 0.8 - 0.5 = 0.7 m; the plan then moves away (+x) and e_h shrinks,
    so the map's minimum over the plan is at t = 0: 0.7 m less the a-priori bound, the exact
    one-mode value for the preset's 2 N per side + 4 x 0.01 N on x and z, within its raise."""
    from ppc_drake.scenario import dump_scenario
    from ppc_drake.studies.towing import TowingTask, run_towing_task

    scenario = load_scenario(
        "towing",
        assignments=[
            "truss_spread=null",
            "truss.modes=1",
            "duration_s=2",
            "site.boxes=[{name: wall, center_m: [-15.0, -30.0, 4.0], size_m: [2.0, 40.0, 8.0]}]",
        ],
    )
    task = TowingTask(dump_scenario(scenario), 0, "pid", str(tmp_path / "truss0-pid.npz"))
    row = run_towing_task(task)
    exact = tip_bound_m(scenario, math.hypot(2.04, 2.04))
    raised = exact * (1.0 + (math.pi / 100) ** 2)
    assert row["status"] == "ok" and row["completed_s"] == 2.0 and row["nearest_box"] == "wall"
    assert exact <= row["deflection_bound_m"] <= raised
    assert 0.7 - raised - 1e-12 <= row["min_clearance_map_m"] <= 0.7 - exact + 1e-12
    assert row["min_nominal_clearance_m"] == pytest.approx(1.5, abs=1e-12)
    # The flown truss keeps the map; at t = 0 it is at the plan's start, undeformed: 1.5 m.
    assert row["map_holds"] is True
    assert row["min_clearance_map_m"] <= row["min_clearance_m"] <= 1.5 + 1e-12
