"""The towed truss model (models/truss.py) against beam theory and mechanics: the closed-form
clamped-free beam and the cantilever with a tip mass (Blevins, "Formulas for Natural Frequency
and Mode Shape", chapter 8), energy conservation and dissipation, Newton's law on every mass
element in the Clohessy-Wiltshire field, the a-priori deflection bound, the drawn spread."""

import dataclasses as dc
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.primitives import AffineSystem

from ppc_drake.models.truss import (
    AttachedMass,
    Truss,
    TrussSpread,
    cantilever_frequencies_rad_s,
    deflection_bound_m,
    draw_trusses,
    modal_data,
    towed_truss,
    truss_from_targets,
)
from ppc_drake.scenario.schema import OrbitPlant
from tests.cases import beam, coupled_truss, mixed_state, single_mode_tip_bound_m

# beta_n L of the clamped-free beam, roots of 1 + cos x cosh x = 0 (Blevins, chapter 8).
BETA_L = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])


# Effective modal masses L_r^2 / (rho L) of the clamped-free beam (textbook values, 4 digits).
EFFECTIVE_MASS_FRACTIONS = np.array([0.6131, 0.1883, 0.0647])


N_400_KM = OrbitPlant().mean_motion_rad_s()  # 1.13e-3 rad/s


def bisect(f, lo, hi, iterations=200):
    """A root of f in [lo, hi] (f(lo), f(hi) of opposite signs) by bisection."""
    f_lo = f(lo)
    assert f_lo * f(hi) < 0, "the bracket must hold a sign change"
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = f(mid)
        if f_lo * f_mid <= 0:
            hi = mid
        else:
            lo, f_lo = mid, f_mid
    return 0.5 * (lo + hi)


def tip_mass_beta_l(mu, lo, hi):
    """A root of the clamped-free beam with a tip mass mu (tip mass / beam mass):
    1 + cos x cosh x + mu x (cos x sinh x - sin x cosh x) = 0, divided by cosh x (same roots)."""
    return bisect(
        lambda x: (
            (
                1.0
                + math.cos(x) * math.cosh(x)
                + mu * x * (math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))
            )
            / math.cosh(x)
        ),
        lo,
        hi,
    )


def energy_scale(model, x):
    """Sum of the magnitudes of the Jacobi energy's terms (the energy itself is indefinite)."""
    size = model.mass.shape[0]
    g, v = x[:size], x[size:]
    return (
        0.5 * v @ model.mass @ v
        + 0.5 * abs(g @ model.stiffness @ g)
        + 0.5 * abs(g @ model.field_stiffness @ g)
        + abs(g @ model.field_force)
    )


def simulate_free(model, x0, times, accuracy=1e-12):
    """x' = A x + f (zero tug force) from x0 with Drake's AffineSystem and RK5; states at times."""
    A, B, f = model.state_space()
    size = A.shape[0]
    system = AffineSystem(A, B, f, np.eye(size), np.zeros((size, 3)), np.zeros(size))
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.get_input_port().FixValue(context, np.zeros(3))
    context.SetContinuousState(x0)
    integrator = ResetIntegratorFromFlags(simulator, "runge_kutta5", 0.1)
    integrator.set_target_accuracy(accuracy)
    simulator.Initialize()
    states = []
    for t in times:
        simulator.AdvanceTo(t)
        states.append(context.get_continuous_state_vector().CopyToVector())
    return np.array(states)


def test_bare_cantilever_frequencies_match_closed_form():
    """Without attached masses the basis functions are the exact modes, so the frequencies are
    w_n = (beta_n L)^2 sqrt(EI / (rho L^4)). BETA_L is given to 16 digits and the eigenproblem is
    solved on a 64-point quadrature exact to ~1e-12, so 1e-9 relative fails only a wrong root,
    stiffness or normalisation (a 1e-6 error in beta L is 2e-6 in w)."""
    truss = Truss(length_m=30.0, mass_per_length_kg_m=10.0, bending_stiffness_n_m2=2.0e5, modes=3)
    expected = BETA_L**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4))
    assert_allclose(modal_data(truss).frequencies_rad_s, expected, rtol=1e-9)
    assert_allclose(cantilever_frequencies_rad_s(truss, 3), expected, rtol=1e-9)


def test_bare_cantilever_effective_masses_and_tip_values():
    """Mass-normalised clamped-free modes (int rho psi^2 dx = 1): the effective masses L_r^2 are
    0.6131, 0.1883, 0.0647 of rho L (tabulated to 4 digits, rounding 5e-5; 1e-3 absolute
    still fails a 1 % error of the shapes, which is 2 % = 1.2e-2 of the first); the tip value is
    psi(L) = +-2 / sqrt(rho L) (phi(L) = 2 for the unit-mean-square shape, exactly), and the
    root is clamped (psi(0) = 0)."""
    truss = Truss(length_m=30.0, mass_per_length_kg_m=10.0, bending_stiffness_n_m2=2.0e5, modes=3)
    modal = modal_data(truss)
    beam_mass = truss.mass_per_length_kg_m * truss.length_m
    assert_allclose(modal.participation_kg**2 / beam_mass, EFFECTIVE_MASS_FRACTIONS, atol=1e-3)
    assert np.all(modal.participation_kg > 0)  # the documented sign convention
    tip = modal.shapes([truss.length_m])[0] * math.sqrt(beam_mass)
    assert_allclose(np.abs(tip), 2.0, rtol=1e-9)  # round-off of the exponentials only
    assert_allclose(modal.shapes([0.0])[0], 0.0, atol=1e-12)
    # Mass-normalised: int rho psi_i psi_j dx = delta_ij, by an independent 200-point quadrature.
    nodes, weights = np.polynomial.legendre.leggauss(200)
    x = 0.5 * truss.length_m * (nodes + 1.0)
    psi = modal.shapes(x)
    gram = psi.T @ ((0.5 * beam_mass * weights)[:, None] * psi)
    assert_allclose(gram, np.eye(3), atol=1e-10)


def tip_mass_truss(mu):
    """The 30 m, 300 kg bare beam of these tests with a tip mass of mu times its mass."""
    return Truss(
        length_m=30.0,
        mass_per_length_kg_m=10.0,
        bending_stiffness_n_m2=2.0e5,
        modes=3,
        attached=[AttachedMass(at_fraction=1.0, mass_kg=mu * 300.0)],
    )


def test_tip_mass_first_frequency_matches_frequency_equation():
    """A tip mass of half the beam's: the first root of the closed-form tip-mass frequency equation
    (beta L = 1.41996, as tabulated by Blevins) by bisection. The assumed modes (12 basis functions
    by default) converge from above like N^-3 from ~3e-4 at 3 functions, so 1e-4 relative is met by
    the default basis and fails for a wrong mass coupling of the tip (a 1 % change of the tip mass
    moves w_1 by ~3e-3)."""
    mu = 0.5
    truss = tip_mass_truss(mu)
    x1 = tip_mass_beta_l(mu, 1.0, 1.8)
    assert abs(x1 - 1.41996) < 1e-5  # the oracle against the table (5 digits)
    w1 = x1**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4))
    assert_allclose(modal_data(truss).frequencies_rad_s[0], w1, rtol=1e-4)


def test_tip_mass_frequencies_converge_from_above():
    """Rayleigh-Ritz on nested bases: every frequency is above the exact one and decreases as
    the basis grows. The exact ones are the first three roots of the tip-mass equation. The
    1e-12 relative slack is round-off of the eigensolver (the steps are >= 2e-7 relative)."""
    mu = 0.5
    truss = tip_mass_truss(mu)
    roots = np.array(
        [
            tip_mass_beta_l(mu, 1.0, 1.8),
            tip_mass_beta_l(mu, 3.5, 4.6),
            tip_mass_beta_l(mu, 6.5, 7.8),
        ]
    )
    exact = roots**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4))
    series = np.array([modal_data(truss, basis=b).frequencies_rad_s for b in range(3, 21)])
    assert np.all(series >= exact * (1.0 - 1e-12))
    assert np.all(np.diff(series, axis=0) < 0)
    # ...and the bare beam again has its closed-form frequencies whatever the basis (the
    # basis functions are orthogonal modes: extra ones do not couple).
    bare = dc.replace(truss, attached=[])
    assert_allclose(
        modal_data(bare, basis=12).frequencies_rad_s,
        BETA_L**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4)),
        rtol=1e-9,
    )


def test_coupled_matrices_have_the_structure_of_a_mechanical_system():
    """M symmetric positive definite with the total mass on its rigid block and the identity on
    its modal block (mass-normalised over beam and subsystems); M_p,q = e_d L_r; K = w^2 and
    C = 2 zeta w on the modes only; G (Coriolis) antisymmetric; K - N symmetric; the
    bending directions orthonormal and normal to the axis.
    Tolerances 1e-12 of the largest entry: the sums are exact up to round-off."""
    truss = coupled_truss()
    model = towed_truss(truss, 300.0, 0.05)
    M, r = model.mass, truss.modes
    scale = np.abs(M).max()
    assert_allclose(M, M.T, rtol=0, atol=1e-12 * scale)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    total = 300.0 + 30.0 * 10.0 + 40.0
    assert_allclose(model.mass[0, 0], total, rtol=1e-12)
    assert_allclose(M[:3, :3], total * np.eye(3), rtol=0, atol=1e-12 * scale)
    assert_allclose(M[3:, 3:], np.eye(2 * r), rtol=0, atol=1e-10)
    for d, e in enumerate(model.directions):
        assert_allclose(
            M[:3, 3 + d * r : 3 + (d + 1) * r],
            np.outer(e, model.modal.participation_kg),
            rtol=0,
            atol=1e-12 * scale,
        )
    G = model.gyroscopic
    assert np.abs(G).max() > 0  # the Coriolis terms are there at n = 0.05
    assert_allclose(G, -G.T, rtol=0, atol=1e-12 * np.abs(G).max())
    # Modal stiffness w_r^2 and damping 2 zeta w_r, the same in both bending directions.
    w = model.modal.frequencies_rad_s
    assert_allclose(model.stiffness[3:, 3:], np.diag(np.tile(w**2, 2)), rtol=1e-15, atol=0)
    assert_allclose(
        model.damping[3:, 3:],
        np.diag(np.tile(2.0 * truss.damping_ratio * w, 2)),
        rtol=1e-15,
        atol=0,
    )
    assert_allclose(np.r_[model.stiffness[:3], model.damping[:3]], 0.0, atol=0)
    KN = model.stiffness - model.field_stiffness
    assert_allclose(KN, KN.T, rtol=0, atol=1e-12 * np.abs(KN).max())
    E = np.vstack([model.directions, model.axis])
    assert_allclose(E @ E.T, np.eye(3), rtol=0, atol=1e-15)


@pytest.mark.parametrize("n", [N_400_KM, 0.05])
def test_undamped_energy_is_conserved(n):
    """With the damping zeroed, the Jacobi energy (kinetic + elastic + CW field potential) is
    constant: dE/dt = v^T G v = 0. 300 s of Drake's RK5 at accuracy 1e-12 from a state with tug
    position and velocity and modal motion. The integration error is ~1e-10 of the energy's
    scale (RK5 is slightly dissipative at the 22 rad/s third mode); a missing field term is
    ~ n^2 m |g|^2, 5 % of the scale at 400 km and O(1) at n = 0.05, so 1e-8 relative is
    failed by any modelling error and passed by the integrator."""
    model = towed_truss(coupled_truss(), 300.0, n)
    model.damping[:] = 0.0
    x0 = mixed_state(model.mass.shape[0])
    times = np.linspace(5.0, 300.0, 60)
    energies = np.array([model.energy(x) for x in simulate_free(model, x0, times)])
    scale = energy_scale(model, x0)
    assert_allclose(energies, model.energy(x0), rtol=0, atol=1e-8 * scale)


def expm(M):
    """e^M by scaling and squaring a Taylor series: scipy would be a dependency for this alone.
    With |M / 2^s| <= 0.5 the 20-term series' remainder is below 0.5^21 / 21! ~ 1e-25."""
    s = max(0, int(np.ceil(np.log2(max(np.abs(M).sum(axis=1).max(), 1e-300) / 0.5))))
    X = M / 2.0**s
    term = result = np.eye(M.shape[0])
    for k in range(1, 21):
        term = term @ X / k
        result = result + term
    for _ in range(s):
        result = result @ result
    return result


def dissipated_work(model, x0, duration_s, step_s=0.5):
    """int_0^T v^T C v dt along x' = A x + f from x0, exactly: on each step the state is
    e^{At s} z_k (z = [x, 1]) and the step's integral z_k^T W z_k is Van Loan's Gramian."""
    A, _, f = model.state_space()
    size = A.shape[0]
    half = size // 2
    At = np.zeros((size + 1, size + 1))
    At[:size, :size], At[:size, size] = A, f
    Q = np.zeros_like(At)
    Q[half:size, half:size] = model.damping
    F = expm(np.block([[-At.T, Q], [np.zeros_like(At), At]]) * step_s)
    step = F[size + 1 :, size + 1 :]  # e^{At h}
    gramian = step.T @ F[: size + 1, size + 1 :]
    z, work = np.append(x0, 1.0), 0.0
    for _ in range(int(round(duration_s / step_s))):
        work += z @ gramian @ z
        z = step @ z
    return work, z[:size]


@pytest.mark.parametrize("n", [N_400_KM, 0.05])
def test_damped_energy_decreases_by_the_dissipated_work(n):
    """With 1 % modal damping dE/dt = -v^T C v <= 0: the energy sampled every 0.5 s never rises
    (beyond 1e-9 of the scale, 10x the integrator's error above), and over 100 s it falls by
    exactly int v^T C v dt, computed independently of Drake by matrix exponentials (exact up to
    round-off ~1e-12), to 1e-8 of the scale as above. Over 100 s the slowest mode keeps
    e^{-2 zeta w_1 T} = e^{-2.5} = 8 % of its energy, so the work exceeds half the initial elastic
    energy: a wrong sign or factor of C cannot pass."""
    model = towed_truss(coupled_truss(), 300.0, n)
    x0 = mixed_state(model.mass.shape[0])
    times = np.arange(0.5, 100.0 + 1e-9, 0.5)
    states = simulate_free(model, x0, times)
    energies = np.array([model.energy(x0)] + [model.energy(x) for x in states])
    scale = energy_scale(model, x0)
    assert np.all(np.diff(energies) <= 1e-9 * scale)
    work, x_end = dissipated_work(model, x0, 100.0)
    g0 = x0[: model.mass.shape[0]]
    assert work > 0.5 * (0.5 * g0 @ model.stiffness @ g0)
    assert_allclose(states[-1], x_end, rtol=0, atol=1e-8 * np.abs(x0).max())  # Drake vs expm
    assert_allclose(energies[0] - energies[-1], work, rtol=0, atol=1e-8 * scale)


def test_total_momentum_rate_equals_tug_force_without_field():
    """n = 0: the elastic and damping forces are internal, so the rate of the total momentum
    sum m P'' = M[:3, :] g'' is the force on the tug, whatever the state. g'' from state_space,
    for random states and forces. Round-off of inv(M) times forces of ~K g ~ 1e2 N: 1e-9 of
    the forces' scale."""
    model = towed_truss(coupled_truss(), 300.0, 0.0)
    A, B, f = model.state_space()
    size = model.mass.shape[0]
    assert_allclose(f, 0.0, atol=0)  # no field, no constant force
    rng = np.random.default_rng(1)
    for _ in range(5):
        x = (
            rng.normal(size=2 * size)
            * np.r_[
                np.full(3, 5.0), np.full(size - 3, 0.3), np.full(3, 0.02), np.full(size - 3, 0.1)
            ]
        )
        F = rng.normal(size=3)
        accel = (A @ x + B @ F + f)[size:]
        forces = (
            np.abs(F).sum()
            + np.abs(model.stiffness @ x[:size]).sum()
            + np.abs(model.damping @ x[size:]).sum()
        )
        assert_allclose(model.mass[:3] @ accel, F, rtol=0, atol=1e-9 * forces)


def test_generalized_equations_are_newton_on_every_mass_element():
    """n = 0.05 rad/s, tilted truss with a subsystem: every element at P = p + x a + sum e_d psi q_d
    obeys m P'' = m (A_p P + A_v P') + its share of force, so by virtual work
    M g'' = [F; 0] - K g - C g' + sum m J^T (A_p P + A_v J g'). The sum is taken here on a
    97-point Gauss rule of our own (the package uses 64 points) with J built from the mode shapes
    and directions. Both rules are exact to ~1e-12 for these shapes: 1e-9 of the forces' scale."""
    truss = coupled_truss()
    n = 0.05
    model = towed_truss(truss, 300.0, n)
    A, B, f = model.state_space()
    size, r = model.mass.shape[0], truss.modes
    nodes, weights = np.polynomial.legendre.leggauss(97)
    x = np.concatenate([[0.0], 0.5 * truss.length_m * (nodes + 1.0), [0.6 * truss.length_m]])
    m = np.concatenate(
        [[300.0], 0.5 * truss.length_m * truss.mass_per_length_kg_m * weights, [40.0]]
    )
    psi = model.modal.shapes(x)
    J = np.zeros((len(x), 3, size))
    J[:, :, :3] = np.eye(3)
    for d, e in enumerate(model.directions):
        J[:, :, 3 + d * r : 3 + (d + 1) * r] = e[None, :, None] * psi[:, None, :]
    # The CW field in the paper's frame, from the equations (see test_cw_plant.py):
    # X'' = 2 n Z', Y'' = -n^2 Y, Z'' = -2 n X' + 3 n^2 Z.
    A_p = np.diag([0.0, -(n**2), 3.0 * n**2])
    A_v = np.array([[0.0, 0.0, 2.0 * n], [0.0, 0.0, 0.0], [-2.0 * n, 0.0, 0.0]])
    my_mass = np.einsum("p,pia,pib->ab", m, J, J)
    rng = np.random.default_rng(2)
    for _ in range(5):
        state = mixed_state(size) + rng.normal(size=2 * size) * 0.1
        g, v = state[:size], state[size:]
        F = rng.normal(size=3)
        P = np.einsum("pia,a->pi", J, g) + x[:, None] * model.axis
        Pdot = np.einsum("pia,a->pi", J, v)
        field = m[:, None] * (P @ A_p.T + Pdot @ A_v.T)  # per element, N
        Q = np.einsum("pia,pi->a", J, field) - model.stiffness @ g - model.damping @ v
        Q[:3] += F
        accel = (A @ state + B @ F + f)[size:]
        scale = np.abs(F).sum() + np.abs(field).sum() + np.abs(model.stiffness @ g).sum()
        assert_allclose(my_mass @ accel, Q, rtol=0, atol=1e-9 * scale)
        # The rigid rows: total momentum rate = tug force + the field on every element.
        assert_allclose(model.mass[:3] @ accel, F + field.sum(axis=0), rtol=0, atol=1e-9 * scale)


def test_deflection_bound_is_the_l1_norm_of_the_single_mode_impulse_response():
    """One mode: eliminating the tug, mu q'' + 2 zeta w q' + w^2 q = -L F / M with
    mu = 1 - L^2 / M; the worst deflection under |F| <= F_max is |psi(x)| L / (M mu) F_max times
    the L1 norm of e^{-s t} sin(w_d t) / w_d, which is coth(pi s / (2 w_d)) / w_n^2 exactly
    (s = zeta w / mu, w_n^2 = w^2 / mu). Sampled at 400 points per period (the rectangle rule
    on |sin| humps is low by (pi / 400)^2 / 3 = 2e-5) and truncated at 1e-7: 1e-4 relative."""
    for zeta in (0.005, 0.02):
        truss = truss_from_targets(
            length_m=30.0, mass_kg=300.0, first_mode_hz=0.2, damping_ratio=zeta, modes=1
        )
        model = towed_truss(truss, 300.0, 0.0)
        x = np.array([10.0, 20.0, 30.0])
        bound = deflection_bound_m(model, [0.6, 0.8], x, samples_per_period=400)
        total, L, w = (
            model.mass[0, 0],
            model.modal.participation_kg[0],
            model.modal.frequencies_rad_s[0],
        )
        mu = 1.0 - L**2 / total
        s, wn2 = zeta * w / mu, w**2 / mu
        wd = math.sqrt(wn2 - s**2)
        l1 = 1.0 / math.tanh(math.pi * s / (2.0 * wd)) / wn2
        expected = (
            np.abs(model.modal.shapes(x)[:, 0]) * L / (total * mu) * l1 * 1.0
        )  # hypot(0.6, 0.8)
        assert_allclose(bound, expected, rtol=1e-4)


def test_draw_trusses_reproducible_and_within_ranges():
    """Same seed, same trusses; another seed, others. Each draw: beam mass / tug mass, the bare
    first mode (closed form) and the damping inside their ranges (1e-12 relative for the
    round trip of E I through the frequency), other fields kept. With 2000 draws each range is
    covered (a draw misses the top or bottom 10 % with probability 0.9^2000), and the first
    mode is log-uniform: the fraction below the geometric mean is 1/2 +- 0.011 (1 sigma), so
    0.05 is 4.5 sigma while a uniform draw would give 0.24."""
    base = beam(attached=[AttachedMass(at_fraction=0.5, mass_kg=20.0)], axis=[1.0, 0.0, 0.0])
    spread = TrussSpread(count=2000)
    first = draw_trusses(spread, base, tug_mass_kg=300.0, seed=4)
    assert first == draw_trusses(spread, base, tug_mass_kg=300.0, seed=4)
    other = draw_trusses(spread, base, tug_mass_kg=300.0, seed=5)
    assert all(a != b for a, b in zip(first, other))
    assert len(first) == 2000
    ratio = np.array([t.length_m * t.mass_per_length_kg_m for t in first]) / 300.0
    f1 = np.array([cantilever_frequencies_rad_s(t, 1)[0] for t in first]) / (2.0 * math.pi)
    zeta = np.array([t.damping_ratio for t in first])
    for values, (lo, hi) in (
        (ratio, spread.mass_ratio),
        (f1, spread.first_mode_hz),
        (zeta, spread.damping_ratio),
    ):
        assert np.all(values >= lo * (1 - 1e-12)) and np.all(values <= hi * (1 + 1e-12))
        assert values.min() < lo + 0.1 * (hi - lo) and values.max() > hi - 0.1 * (hi - lo)
    below = np.mean(f1 < math.sqrt(spread.first_mode_hz[0] * spread.first_mode_hz[1]))
    assert abs(below - 0.5) < 0.05
    for t in first:
        assert (t.length_m, t.modes, t.axis, t.radius_m, t.attached) == (
            base.length_m,
            base.modes,
            base.axis,
            base.radius_m,
            base.attached,
        )


def test_deflection_bound_stays_a_bound_at_its_default_sampling():
    """At the default 100 samples per period the rectangle rule on |h| is low by
    (pi / 100)^2 / 3 = 3.3e-4; the result is raised by (pi / 100)^2 = 9.9e-4 so that it stays a
    bound. Against the exact one-mode tip value (beam theory only, no model quantity): never
    below it (the truncation at 1e-7 of the decay is the only other error, 1e-7 relative), and
    above by at most the raise."""
    for zeta in (0.005, 0.02):
        truss = Truss(
            length_m=30.0,
            mass_per_length_kg_m=10.0,
            bending_stiffness_n_m2=1.0347e6,
            damping_ratio=zeta,
            modes=1,
        )
        bound = deflection_bound_m(towed_truss(truss, 300.0, 0.0), [2.2, 3.2], [30.0])[0]
        force = math.hypot(2.2, 3.2)
        exact = single_mode_tip_bound_m(
            tug_kg=300.0, rho=10.0, length=30.0, ei=1.0347e6, zeta=zeta, force_n=force
        )
        assert exact * (1.0 - 1e-7) <= bound <= exact * (1.0 + (math.pi / 100) ** 2), (
            bound / exact - 1.0
        )
