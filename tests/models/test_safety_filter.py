"""The corridor's barrier filter: untouched when safe, the QP's projection when not (checked
against Drake's QP solver), the barrier's own differential inequality, and infeasibility."""

import numpy as np
import pytest
from pydrake.solvers import ClarabelSolver, MathematicalProgram, SolverOptions

from ppc_drake.models.prescribed_performance import prescribed_bound, prescribed_bound_rate
from ppc_drake.models.safety_filter import (
    CorridorBarrier,
    SafetyFilter,
    barrier_interval,
    barrier_rate_1_s,
    filter_force,
    least_rate_1_s,
)
from ppc_drake.scenario import load_scenario, package_file
from ppc_drake.scenario.schema import Bound
from ppc_drake.studies.campaign import load_campaign_config

MASS = 300.0
BOUND = Bound(a=1.0, T=300.0, b=0.1)


MASSES = (MASS, MASS)


def _barrier(limits=None, rate=0.05, margin=0.0, masses=MASSES, path_acceleration=0.0):
    return CorridorBarrier(
        SafetyFilter(rate_1_s=rate, margin_m_s2=margin),
        bound=BOUND,
        masses_kg=masses,
        force_limits_n=limits,
        disturbance_std_n=0.0,
        path_acceleration=path_acceleration,
    )


def test_a_safe_command_is_left_untouched():
    f = _barrier().apply(10.0, np.array([0.01, -0.02]), np.zeros(2), np.zeros(2), np.zeros(2))
    np.testing.assert_array_equal(f.force_n, [0.01, -0.02])
    assert not f.active.any() and not f.infeasible.any()


def test_the_interval_ends_hold_the_barrier_condition_with_equality():
    """h'' + 2 w h' + w^2 h = 0 for h = e_h - e at the upper end, e'' = f/m - y_r'', with the
    corridor's derivatives by finite differences (not the filter's closed form)."""
    t, w, e, e_dot, y_r_ddot = 40.0, 0.05, 0.3, 0.01, 2e-4
    d = 1e-3
    e_h = prescribed_bound(t, BOUND)
    e_h_dot = prescribed_bound_rate(t, BOUND)
    e_h_ddot = (prescribed_bound_rate(t + d, BOUND) - prescribed_bound_rate(t - d, BOUND)) / (2 * d)
    low, high = barrier_interval(
        e, e_dot, y_r_ddot, e_h, e_h_dot, e_h_ddot, rate=w, margin=0.0, masses=MASSES
    )
    for sign, f in ((1.0, high), (-1.0, low)):  # h+ = e_h - e and h- = e_h + e
        h, h_dot = e_h - sign * e, e_h_dot - sign * e_dot
        h_ddot = e_h_ddot - sign * (f / MASS - y_r_ddot)
        assert h_ddot + 2 * w * h_dot + w * w * h == pytest.approx(0.0, abs=1e-12)


def _qp(nominal, low, high, limits):
    """min (f - nominal)^2 in the barrier's interval and the limits, by Drake's QP solver."""
    prog = MathematicalProgram()
    f = prog.NewContinuousVariables(1)
    prog.AddQuadraticCost([[2.0]], [-2.0 * nominal], f, is_convex=True)
    prog.AddBoundingBoxConstraint(max(low, -limits[0]), min(high, limits[1]), f)
    solver, options = ClarabelSolver(), SolverOptions()
    for name in ("tol_gap_abs", "tol_gap_rel", "tol_feas"):  # from 1e-8: ~1e-7 N off a bound
        options.SetOption(solver.solver_id(), name, 1e-12)
    result = solver.Solve(prog, None, options)
    assert result.is_success()
    return result.GetSolution(f)[0]


def test_the_closed_form_is_the_qp_solution():
    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(200):
        limits = rng.uniform(0.005, 0.05, size=(1, 2))
        low, high = np.sort(rng.uniform(-0.06, 0.06, size=2))
        nominal = rng.uniform(-0.1, 0.1)
        f = filter_force(np.array([nominal]), np.array([low]), np.array([high]), limits)
        if f.infeasible[0]:
            continue
        assert f.force_n[0] == pytest.approx(_qp(nominal, low, high, limits[0]), abs=1e-8)
        checked += 1
    assert checked > 100


def test_an_unsafe_command_is_projected_onto_the_barrier():
    """Moving towards the upper face at 1 cm/s: a push towards it is cut to the interval's end."""
    barrier = _barrier()
    t, e, e_dot = 600.0, np.array([0.1]), np.array([0.01])
    f = barrier.apply(t, np.array([1.0]), e, e_dot, np.zeros(1))
    e_h = prescribed_bound(t, BOUND)
    decay = BOUND.a * np.exp(-t / BOUND.T)
    w = 0.05
    high = MASS * (decay / BOUND.T**2 + 2 * w * (-decay / BOUND.T - 0.01) + w * w * (e_h - 0.1))
    assert f.active[0] and not f.infeasible[0]
    assert f.force_n[0] == pytest.approx(high, rel=1e-12)


def test_when_barrier_and_limit_cannot_both_hold_it_brakes_at_the_limit_and_says_so():
    barrier = _barrier(limits=np.array([[0.01, 0.01]]))
    # Rushing at the upper face: the barrier asks for more braking than 10 mN.
    f = barrier.apply(600.0, np.array([0.0]), np.array([0.15]), np.array([0.05]), np.zeros(1))
    assert f.infeasible[0]
    assert f.force_n[0] == -0.01


def test_the_margin_narrows_the_interval_by_mass_times_margin():
    args = dict(e=0.0, e_dot=0.0, y_r_ddot=0.0, e_h=0.5, e_h_dot=0.0, e_h_ddot=0.0, rate=0.1)
    low0, high0 = barrier_interval(**args, margin=0.0, masses=MASSES)
    low1, high1 = barrier_interval(**args, margin=1e-3, masses=MASSES)
    assert high0 - high1 == pytest.approx(0.3) and low1 - low0 == pytest.approx(0.3)


def test_a_force_only_clipped_to_the_limits_is_not_counted_as_the_barriers():
    f = filter_force(np.array([0.5]), np.array([-1.0]), np.array([1.0]), np.array([[0.01, 0.01]]))
    assert f.force_n[0] == 0.01 and not f.active[0] and not f.infeasible[0]
    assert f.saturated[0]  # the nominal was beyond the limit: counted as saturation instead
    f = filter_force(np.array([0.005]), np.array([-1.0]), np.array([1.0]), np.array([[0.01, 0.01]]))
    assert not f.saturated[0]


def test_an_empty_interval_takes_its_midpoint_and_is_infeasible():
    """The faces ask for opposite pushes (low > high): the compromise between them."""
    f = filter_force(np.array([0.0]), np.array([0.3]), np.array([0.1]))
    assert f.force_n[0] == pytest.approx(0.2) and f.infeasible[0]


def test_the_limits_are_per_side():
    f = filter_force(np.array([0.5]), np.array([-1.0]), np.array([1.0]), np.array([[0.01, 0.02]]))
    assert f.force_n[0] == 0.02 and not f.active[0]
    f = filter_force(np.array([-0.5]), np.array([-1.0]), np.array([1.0]), np.array([[0.01, 0.02]]))
    assert f.force_n[0] == -0.01 and not f.active[0]


def _barrier_residuals(f, m, e, e_dot, y_r_ddot, e_h, e_h_dot, e_h_ddot, w):
    """h'' + 2 w h' + w^2 h of both faces (h+ = e_h - e, h- = e_h + e) with e'' = f/m - y_r''."""
    e_ddot = f / m - y_r_ddot
    return [
        (e_h_ddot - sign * e_ddot) + 2 * w * (e_h_dot - sign * e_dot) + w * w * (e_h - sign * e)
        for sign in (1.0, -1.0)
    ]


def test_over_a_mass_range_every_mass_keeps_the_barrier_and_the_ends_are_tight():
    """Any force in the interval keeps both faces' condition for every mass of [m_lo, m_hi];
    at each end of the interval some mass of the range meets a face's with equality."""
    rng = np.random.default_rng(1)
    masses, w = (200.0, 300.0), 0.2
    grid = np.linspace(*masses, 101)
    checked = 0
    for _ in range(300):
        e_h = rng.uniform(0.5, 2.0)
        args = dict(
            e=rng.uniform(-0.4, 0.4),
            e_dot=rng.uniform(-0.02, 0.02),
            y_r_ddot=rng.uniform(-0.04, 0.04),
            e_h=e_h,
            e_h_dot=rng.uniform(-0.01, 0.0),
            e_h_ddot=rng.uniform(0.0, 1e-4),
        )
        low, high = barrier_interval(**args, rate=w, margin=0.0, masses=masses)
        if low > high:
            continue
        for f in (low, high, rng.uniform(low, high)):
            residuals = np.array([_barrier_residuals(f, m, **args, w=w) for m in grid])
            assert residuals.min() >= -1e-12
        # Tight: at the upper end some mass closes a face exactly (the upper face, by sign).
        assert min(_barrier_residuals(high, m, **args, w=w)[0] for m in masses) == pytest.approx(
            0.0, abs=1e-12
        )
        assert min(_barrier_residuals(low, m, **args, w=w)[1] for m in masses) == pytest.approx(
            0.0, abs=1e-12
        )
        checked += 1
    assert checked > 200


def test_at_the_least_rate_the_heaviest_masss_path_force_just_passes():
    """On the path at rest, corridor settled (e_h = b): every mass's holding force m y_r'' is
    inside the interval at the least rate, and the heaviest's is cut just below it."""
    masses, a, margin = (200.0, 300.0), 0.04, 1e-4
    bound = Bound(a=1.0, T=10.0, b=0.5)
    w0 = least_rate_1_s(bound, masses, margin, a)
    assert w0 * w0 * bound.b == pytest.approx(margin + 0.5 * a)
    args = dict(e=0.0, e_dot=0.0, y_r_ddot=a, e_h=bound.b, e_h_dot=0.0, e_h_ddot=0.0)
    low, high = barrier_interval(**args, rate=w0, margin=margin, masses=masses)
    assert high == pytest.approx(masses[1] * a, rel=1e-12)
    assert all(low <= m * a <= high * (1 + 1e-12) for m in np.linspace(*masses, 11))
    _, high = barrier_interval(**args, rate=0.99 * w0, margin=margin, masses=masses)
    assert high < masses[1] * a


def test_the_rate_rules():
    """Thrusters: w^2 b = half the weakest side's F / m_hi. Ideal: w^2 b = margin + 2 (r - 1)
    max|y_r''|, at least 0.1. Neither below the least rate; a configured rate as given."""
    bound, limits = Bound(a=1.0, T=300.0, b=0.1), np.array([[0.01, 0.04]])
    known = (MASS, MASS)
    assert barrier_rate_1_s(SafetyFilter(), bound, None, known, 0.0, 0.0) == 0.1
    w = barrier_rate_1_s(SafetyFilter(), bound, limits, (200.0, MASS), 0.0, 0.0)
    assert w * w * bound.b == pytest.approx(0.5 * 0.01 / MASS)
    w = barrier_rate_1_s(SafetyFilter(), bound, None, (200.0, 300.0), 1e-3, 0.04)
    assert w * w * bound.b == pytest.approx(1e-3 + 2 * 0.5 * 0.04)
    # A thrust rule slower than the least rate gives way to it.
    w = barrier_rate_1_s(SafetyFilter(), bound, limits, (100.0, 300.0), 0.0, 0.01)
    assert w == pytest.approx(least_rate_1_s(bound, (100.0, 300.0), 0.0, 0.01))
    assert w * w * bound.b > 0.5 * 0.01 / MASS
    assert barrier_rate_1_s(SafetyFilter(rate_1_s=0.3), bound, limits, known, 0.0, 0.04) == 0.3


def test_the_margin_defaults_to_the_disturbance_over_the_lightest_mass():
    barrier = CorridorBarrier(
        SafetyFilter(),
        bound=BOUND,
        masses_kg=(200.0, 300.0),
        force_limits_n=None,
        disturbance_std_n=0.1,
        path_acceleration=0.0,
    )
    assert barrier.margin_m_s2 == pytest.approx(0.1 / 200.0)
    assert barrier.account()["mass_range_kg"] == [200.0, 300.0]


@pytest.mark.parametrize(
    "preset, mass_key",
    [
        ("paper-orbit", "orbit.mass_kg"),
        ("orbit-pwm", "orbit.mass_kg"),
        ("air-bearing", "table.mass_kg"),
    ],
)
def test_each_presets_filter_holds_for_every_mass_its_campaign_draws(preset, mass_key):
    """The preset's cbf.mass_range_kg is the campaign file's mass dispersion, read from it."""
    scenario = load_scenario(preset)
    config = load_campaign_config(package_file("campaigns", f"{preset}.yaml"), scenario)
    drawn = config.dispersions[mass_key]
    assert scenario.cbf.mass_range_kg == [drawn.min, drawn.max]


def test_the_towing_filter_holds_from_the_lightest_truss_to_the_mass_bound():
    """360 kg: the tug with 0.2 of its mass in truss (truss_spread.mass_ratio); 1200 kg: the
    bound the PPC and the PID assume (1/phi_low_2, pid.nominal_mass_kg)."""
    s = load_scenario("towing")
    low, high = s.cbf.mass_range_kg
    assert low == pytest.approx(s.orbit.mass_kg * (1 + s.truss_spread.mass_ratio[0]))
    assert high == pytest.approx(1.0 / s.ppc.phi_low_2, rel=1e-3) == s.pid.nominal_mass_kg
