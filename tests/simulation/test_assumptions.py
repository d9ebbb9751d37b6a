"""The guarantee's assumptions: a run that breaks each one (and only it), one that breaks none,
the hold rule against a hand derivative, and what the table, stdout and verdicts say."""

import dataclasses as dc
import json
import math

import numpy as np
import pytest

from ppc_drake.cli import main
from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.assumptions import describe, hold_rates
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.verdicts import outside_assumptions

# paper-orbit started on its path at the path's speed, with K11 = 2 (the preset's 5 rides the
# hold's edge, see README): ideal force, true state, no transient. 100 s.
ON_PATH = [
    "duration_s=100",
    "orbit.initial_position_m=[0, 10, 0]",
    "orbit.initial_velocity_m_s=[0.6283185307179586, 0, 0.6283185307179586]",
    "ppc.K11=2",
]
TINY_BOXES = [
    "ppc.rbf1_low=[-1, -1, -0.1]",
    "ppc.rbf1_high=[1, 1, 0.1]",
    "ppc.rbf2_low=[-1, -0.1, -1, -0.1, 1, 0]",
    "ppc.rbf2_high=[1, 0.1, 1, 0.1, 2, 0.3]",
]


def _metrics(extra=(), controller="ppc", name="paper-orbit", base=ON_PATH):
    scenario = load_scenario(name, assignments=[*base, *extra])
    return run_metrics(simulate(scenario, controller), scenario)


def test_a_run_inside_every_assumption_breaks_none():
    m = _metrics()
    assert m["status"] == "ok" and m["assumptions_broken"] == []
    assert set(m["assumptions"]) == {
        "mass",
        "rbf_boxes",
        "sensing",
        "hold",
    }  # ideal force: no saturation
    assert m["assumptions"]["hold"]["measure"] < 1.0


@pytest.mark.parametrize(
    "extra, broken, also",
    [
        (["orbit.mass_kg=600"], ["mass"], []),  # twice the law's mass bound
        (TINY_BOXES, ["rbf_boxes.rbf1", "rbf_boxes.rbf2"], []),
        # A 1 mm camera and the Kalman estimate: the estimate's noise also takes x2 out of its box.
        (["camera={}"], ["sensing"], ["rbf_boxes.rbf2"]),
        # Three times the hold: the loop rings, and x2 leaves its box too.
        (["control_period_s=0.3"], ["hold"], ["rbf_boxes.rbf2"]),
    ],
)
def test_a_run_that_breaks_one_assumption_reports_it(extra, broken, also):
    """Each change breaks its assumption; the others stay held but for the stated knock-ons."""
    m = _metrics(extra)
    assert set(broken) <= set(m["assumptions_broken"]) <= set(broken + also)
    for assumption in broken:
        group, _, net = assumption.partition(".")
        entry = m["assumptions"][group][net] if net else m["assumptions"][group]
        assert not entry["held"] and entry["first_t_s"] is not None
    if broken == ["mass"]:
        assert m["assumptions"]["mass"]["measure"] == pytest.approx(2.0, rel=1e-12)  # 600 / 300


def test_saturation_is_an_assumption_of_every_controller_with_limited_actuators():
    """Servo fans of 0.5 N on the table: both controllers' commands exceed them at the start."""
    for controller in ("ppc", "pid"):
        m = _metrics(controller=controller, name="air-bearing", base=["duration_s=20"])
        entry = m["assumptions"]["saturation"]
        assert not entry["held"] and 0 < entry["measure"] < 1 and entry["first_t_s"] < 5.0
        assert "saturation" in m["assumptions_broken"]
    assert set(m["assumptions"]) == {"saturation", "sensing"}  # the PID: no mass, boxes or hold


def test_hold_rate_against_the_hand_derivative():
    """With K12 = K22 = 0, theta = 0, a constant corridor (Psi = 0) and eps -> 0, the law is
    alpha1 = -K11 2^(-3/4) sig(z1) / lam and u = -K21 2^(-3/4) sig(z2) / phi_low_2. At
    |e| << e_h (z1 = e, lam = 1): lam1 = |d alpha1/de| = K11 2^(-3/4) / (2 sqrt|e|), and
    lam2 = |du/dx2| / m = K21 2^(-3/4) / (2 sqrt|z2| phi_low_2 m)."""
    scenario = load_scenario(
        "paper-orbit",
        assignments=[
            "ppc.K11=1.5",
            "ppc.K21=0.4",
            "ppc.eps1=1e-9",
            "ppc.eps2=1e-9",
            "ppc.theta_hat0=[0, 0]",
            "bound.a=0",
            "bound.b=100",
        ],
    )
    scenario.ppc = dc.replace(scenario.ppc, K12=0.0, K22=0.0)  # validation asks > 0 of a flown law
    ppc = scenario.resolved_ppc()
    e, speed = np.array([0.01, -0.04, 0.09]), np.array([0.2, -0.1, 0.05])
    alpha1 = -1.5 * 2**-0.75 * np.copysign(np.sqrt(np.abs(e)), e)  # lam = 1 + O(e^2/e_h^2)
    x2 = alpha1 + speed  # z2 = speed
    series = {
        "t": np.array([0.0]),
        "state": np.concatenate([e, x2])[None, :],
        "reference": np.zeros((1, 9)),
        "bound": np.array([[100.0]]),
        "theta_hat": np.zeros((1, 6)),
    }
    _, ratio = hold_rates(series, scenario, "ppc", ppc=ppc)
    lam1 = 1.5 * 2**-0.75 / (2 * np.sqrt(np.abs(e)))
    lam2 = 0.4 * 2**-0.75 / (2 * np.sqrt(np.abs(speed)) * ppc.phi_low_2 * 300.0)
    # e/e_h <= 1e-3: lam and z1 differ from 1 and e by 1e-6 relative; central differences 1e-8.
    assert ratio[0] == pytest.approx(max(lam1.max(), lam2.max()) * 0.1, rel=1e-5)


def test_simulate_says_assumption_broken_in_the_table_and_on_stdout(tmp_path, capsys):
    out = tmp_path / "heavy"
    args = sum((["--set", a] for a in [*ON_PATH, "orbit.mass_kg=600"]), [])
    assert main(["simulate", "--controller", "ppc", *args, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    row = next(line for line in text.splitlines() if line.startswith("ppc "))
    assert row.split()[-1] == "mass"
    assert "ppc: assumption broken: mass: m phi_low_2 = 2 > 1" in text
    run = json.loads((out / "metrics.json").read_text())["runs"]["ppc"]
    assert run["assumptions_broken"] == ["mass"] and run["assumptions"]["mass"]["limit"] == 1.0


def test_a_mass_beyond_the_bound_is_warned_not_refused():
    scenario = load_scenario("towing", assignments=["ppc.phi_low_2=1e-3"])  # 1000 kg < 1200 kg
    assert scenario.ppc.phi_low_2 == 1e-3


def test_verdicts_say_when_a_claim_was_tested_outside_the_assumptions():
    runs = [{"assumptions_broken": ["hold", "sensing"]}, {"assumptions_broken": ["hold"]}]
    campaign = {"assumptions_broken": {"hold": 100}}
    assert outside_assumptions(runs, [campaign]) == (
        "; tested outside the law's assumptions: hold (102 runs), sensing (1 run)"
    )
    assert outside_assumptions([{"assumptions_broken": []}], [{"assumptions_broken": {}}]) == ""


def test_describe_names_the_measure_and_the_first_instance():
    a = {"hold": {"held": False, "measure": 1.94, "limit": 1.0, "first_t_s": 10.0, "unit": "lam T"}}
    assert describe("hold", a) == (
        "the hold is slow against the loop it closes: max lam T = 1.94 >= 1, first at t=10.0 s"
    )
    assert math.isclose(a["hold"]["measure"], 1.94)


def test_a_force_exactly_at_either_limit_is_delivered():
    """Limits [-1, +2] N on x and [-0.5, +0.5] N on y. A command exactly at a limit is what the
    actuators deliver (a clipping law logs exactly that: its saturation must read as held); one
    ulp beyond is not. Rows are the commands held before each t_k (row k+1 pairs with t_k), so
    the over-limit row 3 is first at t_2 = 0.2 s, and 1 of the 4 paired samples is over."""
    from ppc_drake.simulation.assumptions import saturation

    limits = np.array([[1.0, 2.0], [0.5, 0.5]])
    t = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    at_limits = np.array([[0.0, 0.0], [-1.0, 0.5], [2.0, -0.5], [2.0, 0.5], [-1.0, -0.5]])
    entry = saturation(at_limits, limits, t)
    assert entry["held"] is True and entry["measure"] == 0.0 and entry["first_t_s"] is None
    beyond = at_limits.copy()
    beyond[3, 0] = np.nextafter(2.0, np.inf)
    entry = saturation(beyond, limits, t)
    assert entry["held"] is False and entry["measure"] == 0.25 and entry["first_t_s"] == 0.2
    below = at_limits.copy()
    below[4, 1] = np.nextafter(-0.5, -np.inf)
    entry = saturation(below, limits, t)
    assert entry["held"] is False and entry["measure"] == 0.25 and entry["first_t_s"] == 0.3


def test_sensing_is_the_largest_position_error_of_the_estimate_over_the_corridor():
    """Four samples, e_h = 0.5, 0.4, 0.25, 0.2 m; the estimate's position errors (0, 0, 0),
    (0.02, -0.04, 0.01), (0.05, 0, -0.03), (0.01, 0.01, 0.01) m use up 0, 0.1, 0.2, 0.05 of the
    corridor: the measure is their largest, 0.2, first non-zero at t = 1 s. The velocity
    estimate is off by 1 m/s throughout: it is not a position error and must not count (it
    would read 4). Each share is one subtraction and one division: 1e-15 relative."""
    from ppc_drake.simulation.assumptions import sensing

    scenario = load_scenario("paper-orbit")
    position_error = np.array(
        [[0.0, 0.0, 0.0], [0.02, -0.04, 0.01], [0.05, 0.0, -0.03], [0.01, 0.01, 0.01]]
    )
    state = np.tile([1.0, -2.0, 3.0, 0.1, 0.2, 0.3], (4, 1))
    estimate = state + np.hstack([position_error, np.ones((4, 3))])
    series = {
        "t": np.array([0.0, 1.0, 2.0, 3.0]),
        "state": state,
        "estimated_state": estimate,
        "bound": np.array([[0.5], [0.4], [0.25], [0.2]]),
    }
    entry = sensing(series, scenario)
    assert entry["held"] is False and entry["first_t_s"] == 1.0
    assert entry["measure"] == pytest.approx(0.2, rel=1e-15)
    del series["estimated_state"]
    assert sensing(series, scenario) == {
        "held": True,
        "measure": 0.0,
        "limit": 0.0,
        "first_t_s": None,
        "unit": "share of e_h",
    }


def test_the_mass_assumption_counts_the_truss_the_tug_tows():
    """The thrust moves the tug (300 kg), the beam (30 m x 10 kg/m) and a 50 kg subsystem on it:
    650 kg. Against phi_low_2 = 1/640 that is 650/640 = 1.015625 > 1, broken from t = 0 (the
    tug alone, 300/640, or the bare truss, 600/640, would hold); against the preset's 8.333e-4
    it is 0.5416 and holds. One product: 1e-15 relative."""
    from ppc_drake.simulation.assumptions import mass

    towing = ["truss_spread=null", "truss.attached=[{at_fraction: 0.5, mass_kg: 50.0}]"]
    heavy = mass(load_scenario("towing", assignments=[*towing, f"ppc.phi_low_2={1 / 640!r}"]))
    assert heavy["held"] is False and heavy["first_t_s"] == 0.0
    assert heavy["measure"] == pytest.approx(650.0 / 640.0, rel=1e-15)
    light = mass(load_scenario("towing", assignments=towing))
    assert light["held"] is True and light["first_t_s"] is None
    assert light["measure"] == pytest.approx(650.0 * 8.333e-4, rel=1e-15)


def test_an_infinite_hold_rate_breaks_the_hold_and_an_unknown_one_is_left_out(monkeypatch):
    """Samples at 0, 100 and 200 s: lam T of 0.5, inf (the law's slope blew up there) and 0.6:
    broken at 100 s, measure inf. With NaN (not computable) at 100 s instead: held, 0.6."""
    from ppc_drake.simulation import assumptions

    t = np.array([0.0, 100.0, 200.0])
    monkeypatch.setattr(
        assumptions, "hold_rates", lambda *a, **k: (t, np.array([0.5, np.inf, 0.6]))
    )
    entry = assumptions.hold({}, None, "ppc", ppc=None)
    assert entry["held"] is False and entry["measure"] == np.inf and entry["first_t_s"] == 100.0
    monkeypatch.setattr(
        assumptions, "hold_rates", lambda *a, **k: (t, np.array([0.5, np.nan, 0.6]))
    )
    entry = assumptions.hold({}, None, "ppc", ppc=None)
    assert entry["held"] is True and entry["measure"] == 0.6
