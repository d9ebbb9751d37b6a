"""The towing mission (SPEC 7): the truss's modes against beam theory, the coupled tug-truss
model's energy and momentum, the site geometry and the clearance map, validation, the truss
spread and the `simulate towing` command line.

The truths here are written independently of ppc_drake.truss and ppc_drake.site: the closed-form
clamped-free beam and the cantilever with a tip mass (Blevins, "Formulas for Natural Frequency
and Mode Shape", chapter 8), Newton's law on every mass element of the truss in
the Clohessy-Wiltshire field, the Jacobi integral, and distances to boxes worked by hand.
"""

import csv
import dataclasses as dc
import json
import math
import types

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.primitives import AffineSystem

from ppc_drake.cli import main
from ppc_drake.scenario import ScenarioError, load_scenario
from ppc_drake.scenario.schema import OrbitPlant
from ppc_drake.simulation.simulator import simulate
from ppc_drake.models.clearance import Site, SiteBox, clearance_lower_bound, signed_distance, truss_clearance
from ppc_drake.models.paths import TransferPath, path_at, peak_acceleration_m_s2
from ppc_drake.systems.transfer_path_reference import path_polynomial
from ppc_drake.systems.transfer_path_reference import TransferPathSource
from ppc_drake.systems.truss_plant import TowedTrussPlant
from ppc_drake.studies.towing import clearance_series, deflection_bound
from ppc_drake.models.truss import AttachedMass, Truss, TrussSpread, cantilever_frequencies_rad_s, deflection_bound_m, draw_trusses, modal_data, towed_truss, truss_from_targets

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
    return bisect(lambda x: (1.0 + math.cos(x) * math.cosh(x) + mu * x * (
        math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))) / math.cosh(x), lo, hi)


def beam(**kwargs):
    """A 30 m, 300 kg truss of first mode 0.2 Hz (the towing preset's), with overrides."""
    values = dict(length_m=30.0, mass_per_length_kg_m=10.0, bending_stiffness_n_m2=1.0347e6,
                  damping_ratio=0.01, modes=3)
    values.update(kwargs)
    return Truss(**values)


def coupled_truss():
    """A truss that couples everything: tilted axis (the CW field acts on both bending
    directions and on the rigid motion) and a subsystem at 60 % of the length."""
    return beam(axis=[0.6, 0.0, 0.8], attached=[AttachedMass(at_fraction=0.6, mass_kg=40.0)])


def mixed_state(size):
    """[g, g'] with tug position and velocity, modal displacements and a modal rate."""
    x = np.zeros(2 * size)
    x[:3] = [5.0, -3.0, 2.0]           # tug position, m
    x[3], x[7] = 0.3, -0.1              # first mode of direction 1, second of direction 2
    x[size:size + 3] = [0.01, 0.02, -0.015]  # tug velocity, m/s
    x[size + 4] = 0.05                  # second mode rate of direction 1
    return x


def energy_scale(model, x):
    """Sum of the magnitudes of the Jacobi energy's terms (the energy itself is indefinite)."""
    size = model.mass.shape[0]
    g, v = x[:size], x[size:]
    return (0.5 * v @ model.mass @ v + 0.5 * abs(g @ model.stiffness @ g)
            + 0.5 * abs(g @ model.field_stiffness @ g) + abs(g @ model.field_force))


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


# ---------------------------------------------------------------------------------------------
# 1. Modal data against beam theory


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


def test_tip_mass_first_frequency_matches_frequency_equation():
    """A tip mass of half the beam's: the first root of the closed-form tip-mass frequency
    equation (beta L = 1.41996, as tabulated by Blevins) by bisection. The assumed modes (12 basis functions by
    default) converge from above like N^-3 from ~3e-4 at 3 functions, so 1e-4 relative is
    met by the default basis and fails for a wrong mass coupling of the tip (a 1 % change of
    the tip mass moves w_1 by ~3e-3)."""
    mu = 0.5
    truss = Truss(length_m=30.0, mass_per_length_kg_m=10.0, bending_stiffness_n_m2=2.0e5, modes=3,
                  attached=[AttachedMass(at_fraction=1.0, mass_kg=mu * 300.0)])
    x1 = tip_mass_beta_l(mu, 1.0, 1.8)
    assert abs(x1 - 1.41996) < 1e-5  # the oracle against the table (5 digits)
    w1 = x1**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4))
    assert_allclose(modal_data(truss).frequencies_rad_s[0], w1, rtol=1e-4)


def test_tip_mass_frequencies_converge_from_above():
    """Rayleigh-Ritz on nested bases: every frequency is above the exact one and decreases as
    the basis grows. The exact ones are the first three roots of the tip-mass equation. The
    1e-12 relative slack is round-off of the eigensolver (the steps are >= 2e-7 relative)."""
    mu = 0.5
    truss = Truss(length_m=30.0, mass_per_length_kg_m=10.0, bending_stiffness_n_m2=2.0e5, modes=3,
                  attached=[AttachedMass(at_fraction=1.0, mass_kg=mu * 300.0)])
    roots = np.array([tip_mass_beta_l(mu, 1.0, 1.8), tip_mass_beta_l(mu, 3.5, 4.6),
                      tip_mass_beta_l(mu, 6.5, 7.8)])
    exact = roots**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4))
    series = np.array([modal_data(truss, basis=b).frequencies_rad_s for b in range(3, 21)])
    assert np.all(series >= exact * (1.0 - 1e-12))
    assert np.all(np.diff(series, axis=0) < 0)
    # ...and the bare beam again has its closed-form frequencies whatever the basis (the
    # basis functions are orthogonal modes: extra ones do not couple).
    bare = dc.replace(truss, attached=[])
    assert_allclose(modal_data(bare, basis=12).frequencies_rad_s,
                    BETA_L**2 * math.sqrt(2.0e5 / (10.0 * 30.0**4)), rtol=1e-9)


# ---------------------------------------------------------------------------------------------
# 2. The coupled model: structure and energy


def test_coupled_matrices_have_the_structure_of_a_mechanical_system():
    """M symmetric positive definite with the total mass on its rigid block and the identity on
    its modal block (mass-normalised over beam and subsystems); M_p,q = e_d L_r; K = w^2 and
    C = 2 zeta w on the modes only; G (Coriolis) antisymmetric; K - N symmetric; the bending directions orthonormal and normal to the axis.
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
        assert_allclose(M[:3, 3 + d * r:3 + (d + 1) * r], np.outer(e, model.modal.participation_kg),
                        rtol=0, atol=1e-12 * scale)
    G = model.gyroscopic
    assert np.abs(G).max() > 0  # the Coriolis terms are there at n = 0.05
    assert_allclose(G, -G.T, rtol=0, atol=1e-12 * np.abs(G).max())
    # Modal stiffness w_r^2 and damping 2 zeta w_r, the same in both bending directions.
    w = model.modal.frequencies_rad_s
    assert_allclose(model.stiffness[3:, 3:], np.diag(np.tile(w**2, 2)), rtol=1e-15, atol=0)
    assert_allclose(model.damping[3:, 3:], np.diag(np.tile(2.0 * truss.damping_ratio * w, 2)),
                    rtol=1e-15, atol=0)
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
    step = F[size + 1:, size + 1:]  # e^{At h}
    gramian = step.T @ F[:size + 1, size + 1:]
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
    g0 = x0[:model.mass.shape[0]]
    assert work > 0.5 * (0.5 * g0 @ model.stiffness @ g0)
    assert_allclose(states[-1], x_end, rtol=0, atol=1e-8 * np.abs(x0).max())  # Drake vs expm
    assert_allclose(energies[0] - energies[-1], work, rtol=0, atol=1e-8 * scale)


def test_towed_truss_plant_is_the_model_with_summed_forces():
    """The plant Diagram: d/dt [g, g'] = A x + B (thrust + disturbance) + f of the model, the
    `state` output is the tug's [p, p'] and `truss_state` all of [g, g']. Same matrices through
    Drake's AffineSystem and an Adder: round-off only, 1e-12 of the largest derivative."""
    orbit = OrbitPlant(mass_kg=300.0)
    truss = coupled_truss()
    model = towed_truss(truss, orbit.mass_kg, orbit.mean_motion_rad_s())
    A, B, f = model.state_space()
    size = model.mass.shape[0]
    plant = TowedTrussPlant(orbit, truss)
    context = plant.CreateDefaultContext()
    thrust, disturbance = np.array([0.3, -0.2, 0.5]), np.array([0.01, 0.02, -0.03])
    plant.GetInputPort("thrust_force").FixValue(context, thrust)
    plant.GetInputPort("disturbance_force").FixValue(context, disturbance)
    x = mixed_state(size)
    context.SetContinuousState(x)
    expected = A @ x + B @ (thrust + disturbance) + f
    derivatives = plant.EvalTimeDerivatives(context).CopyToVector()
    assert_allclose(derivatives, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    assert_allclose(plant.GetOutputPort("state").Eval(context), np.r_[x[:3], x[size:size + 3]],
                    rtol=0, atol=0)
    assert_allclose(plant.GetOutputPort("truss_state").Eval(context), x, rtol=0, atol=0)


# ---------------------------------------------------------------------------------------------
# 3. Momentum and Newton's law on every mass element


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
        x = rng.normal(size=2 * size) * np.r_[np.full(3, 5.0), np.full(size - 3, 0.3),
                                              np.full(3, 0.02), np.full(size - 3, 0.1)]
        F = rng.normal(size=3)
        accel = (A @ x + B @ F + f)[size:]
        forces = np.abs(F).sum() + np.abs(model.stiffness @ x[:size]).sum() + \
            np.abs(model.damping @ x[size:]).sum()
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
    m = np.concatenate([[300.0], 0.5 * truss.length_m * truss.mass_per_length_kg_m * weights, [40.0]])
    psi = model.modal.shapes(x)
    J = np.zeros((len(x), 3, size))
    J[:, :, :3] = np.eye(3)
    for d, e in enumerate(model.directions):
        J[:, :, 3 + d * r:3 + (d + 1) * r] = e[None, :, None] * psi[:, None, :]
    # The CW field in the paper's frame, from the equations (see test_cw_plant.py):
    # X'' = 2 n Z', Y'' = -n^2 Y, Z'' = -2 n X' + 3 n^2 Z.
    A_p = np.diag([0.0, -n**2, 3.0 * n**2])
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


# ---------------------------------------------------------------------------------------------
# 4. Site geometry and the planned path


def test_signed_distance_hand_values():
    """Box centred at (1, 2, 3) of half-sizes (1, 2, 3): a point 0.5 m off a face, (0.3, 0.4) off
    an edge (0.5 m), (1, 2, 2) off a corner (3 m), the centre (-1: the nearest face is 1 m
    away) and 0.5 m inside the +z face. Exact arithmetic on small numbers: 1e-15."""
    box = SiteBox(name="b", center_m=[1.0, 2.0, 3.0], size_m=[2.0, 4.0, 6.0])
    far = SiteBox(name="far", center_m=[100.0, 0.0, 0.0], size_m=[1.0, 1.0, 1.0])
    points = np.array([[1.0, 2.0, 6.5],      # face
                       [2.3, 4.4, 3.0],      # edge
                       [3.0, 6.0, 8.0],      # corner
                       [1.0, 2.0, 3.0],      # centre
                       [1.0, 2.0, 5.5]])     # inside, near the +z face
    expected = np.array([0.5, 0.5, 3.0, -1.0, -0.5])
    d = signed_distance(points, [box, far])
    assert d.shape == (5, 2)
    assert_allclose(d[:, 0], expected, rtol=0, atol=1e-15)
    assert_allclose(d[0, 1], np.linalg.norm([99.5 - 1.0, 1.5, 6.0]), rtol=1e-15)
    # Leading dimensions pass through (times x points x boxes).
    assert signed_distance(points.reshape(1, 5, 3), [box, far]).shape == (1, 5, 2)


def test_truss_clearance_takes_the_radius_off_and_names_the_nearest_box():
    """Per instant: the smallest distance over points and boxes, minus the radius, and the box
    it belongs to. Boxes occupy z in [9, 11] and [-6, -4]; distances worked by hand; 1e-15."""
    boxes = [SiteBox(name="up", center_m=[0.0, 0.0, 10.0], size_m=[2.0, 2.0, 2.0]),
             SiteBox(name="down", center_m=[0.0, 0.0, -5.0], size_m=[2.0, 2.0, 2.0])]
    points = np.array([[[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]],     # up: 9, 7; down: 4, 6
                       [[0.0, 0.0, -2.5], [0.0, 0.0, 6.0]],    # up: 12.5, 3; down: 1.5, 10
                       [[0.0, 0.0, -2.5], [0.0, 0.0, 8.5]]])   # up: 12.5, 0.5; down: 1.5, 14.5
    clearance, nearest = truss_clearance(points, boxes, 0.5)
    assert_allclose(clearance, [4.0 - 0.5, 1.5 - 0.5, 0.5 - 0.5], rtol=0, atol=1e-15)
    assert nearest.tolist() == [1, 1, 0]


def test_box_corridor_map_is_exact_in_the_corridor_term():
    """Against a box face, the worst corridor offset moves the truss e_h toward it (not
    sqrt(3) e_h); at a box corner the worst offset is the cube's diagonal, sqrt(3) e_h. Hand
    values; the grown-box distance is exact arithmetic here (1e-12)."""
    from ppc_drake.models.clearance import box_corridor_clearance_bound

    truss = np.array([[[0.0, 0.0, 0.0], [0.0, 10.0, 0.0]]])
    face = SiteBox(center_m=[3.0, 5.0, 0.0], size_m=[2.0, 20.0, 20.0])  # face at x = 2
    assert_allclose(box_corridor_clearance_bound(truss, [face], 0.0, [0.3], 0.1), [2.0 - 0.3 - 0.1], atol=1e-12)
    point = np.array([[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]])
    corner = SiteBox(center_m=[2.0, 2.0, 2.0], size_m=[2.0, 2.0, 2.0])  # nearest corner (1, 1, 1)
    assert_allclose(box_corridor_clearance_bound(point, [corner], 0.0, [0.3], 0.0),
                    [np.sqrt(3.0) * (1.0 - 0.3)], atol=1e-12)


def test_truss_clearance_is_that_of_the_polyline_between_the_points():
    """A thin box edge 0.5 m beside the truss, midway between two points 1 m apart: points alone
    would say sqrt(0.5^2 + 0.5^2) = 0.707 m; the segment between them passes at 0.5 m. And a
    skew segment against a box corner: the least distance, by hand, is at its middle."""
    y = np.linspace(0.0, 30.0, 31)
    truss = np.stack([np.zeros(31), y, np.zeros(31)], axis=1)[None]
    edge = SiteBox(center_m=[1.0, 10.5, 0.0], size_m=[1.0, 1e-9, 4.0])
    clearance, _ = truss_clearance(truss, [edge], 0.0)
    assert_allclose(clearance, [0.5], atol=1e-6)  # the search resolves 2e-7 of the 1 m segment
    # Segment from (-1, 2, 0) to (1, 2, 0) against the unit cube at the origin (corner region
    # above its top face y = 0.5): the nearest point is (0, 2, 0), at 1.5 m from the face.
    segment = np.array([[[-1.0, 2.0, 0.0], [1.0, 2.0, 0.0]]])
    cube = SiteBox(center_m=[0.0, 0.0, 0.0], size_m=[1.0, 1.0, 1.0])
    assert_allclose(truss_clearance(segment, [cube], 0.0)[0], [1.5], atol=1e-12)
    # And a segment that crosses the cube diagonally from corner region to corner region.
    skew = np.array([[[-2.0, 1.0, 0.0], [1.0, -2.0, 0.0]]])  # passes (-0.5, -0.5, 0): a cube edge
    assert_allclose(truss_clearance(skew, [cube], 0.0)[0], [0.0], atol=1e-6)


MIXED_PATH = TransferPath(waypoints_m=[[0.0, 0.0, 0.0], [4.0, -2.0, 1.0], [4.0, 6.0, -3.0], [-1.0, 6.0, 0.0]],
                          times_s=[0.0, 40.0, 150.0, 190.0])
TOWING_PATH = TransferPath(waypoints_m=[[-12.0, -45.0, 4.0], [0.0, -36.0, 0.0], [0.0, 0.0, 0.0]],
                           times_s=[0.0, 300.0, 900.0])


@pytest.mark.parametrize("path", [TOWING_PATH, MIXED_PATH], ids=["towing", "mixed"])
def test_path_at_matches_drake_polynomial(path):
    """y_r, y_r', y_r'' of path_at against the PiecewisePolynomial and its derivatives, at
    2001 times over [0, T_end] (knots included, where both give the waypoint at rest). Values
    up to 45 m and quintics in the segment's own time: round-off ~1e-13, so 1e-9 absolute."""
    poly = path_polynomial(path)
    d1, d2 = poly.derivative(1), poly.derivative(2)
    times = np.unique(np.concatenate([np.linspace(0.0, path.times_s[-1], 2001), path.times_s]))
    for t in times:
        y, yd, ydd = path_at(path, t)
        assert_allclose(y, poly.value(t).ravel(), rtol=0, atol=1e-9)
        assert_allclose(yd, d1.value(t).ravel(), rtol=0, atol=1e-9)
        assert_allclose(ydd, d2.value(t).ravel(), rtol=0, atol=1e-9)
    for t, waypoint in zip(path.times_s, path.waypoints_m):  # rest-to-rest through each
        y, yd, ydd = path_at(path, t)
        assert_allclose(y, waypoint, rtol=0, atol=1e-12)
        assert_allclose(np.r_[yd, ydd], 0.0, atol=0)


@pytest.mark.parametrize("path", [TOWING_PATH, MIXED_PATH], ids=["towing", "mixed"])
def test_path_reference_system_holds_last_waypoint_beyond_end(path):
    """The simulated reference (TrajectorySource, zero derivatives beyond its limits): inside the
    path it equals path_at (1e-9 as above); after the end it stays at the last waypoint with
    zero velocity and acceleration, as path_at does."""
    reference = TransferPathSource(path)
    context = reference.CreateDefaultContext()
    port = reference.GetOutputPort("reference")
    end = path.times_s[-1]
    for t in np.linspace(0.0, end, 97):
        context.SetTime(t)
        assert_allclose(port.Eval(context), np.concatenate(path_at(path, t)), rtol=0, atol=1e-9)
    last = np.concatenate([path.waypoints_m[-1], np.zeros(6)])
    for t in (end + 1e-6, end + 1.0, 2.0 * end, 1e6):
        context.SetTime(t)
        assert_allclose(port.Eval(context), last, rtol=0, atol=1e-12)
        assert_allclose(np.concatenate(path_at(path, t)), last, rtol=0, atol=1e-12)


@pytest.mark.parametrize("path", [TOWING_PATH, MIXED_PATH], ids=["towing", "mixed"])
def test_peak_acceleration_is_the_sampled_maximum(path):
    """max |y_r''| per axis sampled at 400001 instants (y_r'' of the polynomial, which equals
    path_at's above). Near the peak |s''| falls off as 1/2 |s''''| du^2 with
    |s''''| / s'' = 36 at u* = (3 - sqrt 3) / 6; a sample step is at most du = 1.2e-5 of a
    segment (190 s / 4e5 on a 40 s one), so a sample lies within 6e-6 of u*: the sampled
    maximum is within 7e-10 relative (1e-8 asserted) and never above the peak (1e-12 of
    round-off)."""
    times = np.linspace(0.0, path.times_s[-1], 400001)
    sampled = np.abs(path_polynomial(path).derivative(2).vector_values(times)).max(axis=1)
    peak = peak_acceleration_m_s2(path)
    assert np.all(sampled <= peak * (1.0 + 1e-12))
    assert_allclose(sampled, peak, rtol=1e-8)


# ---------------------------------------------------------------------------------------------
# 5. The clearance map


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
    assert_allclose(s["truss_state"][:, size:size + 3], s["state"][:, 3:], rtol=0, atol=1e-15)
    assert c["deflection_m"].max() > 0  # the truss does bend under the thrust
    slack = np.linalg.norm(error, axis=1) + c["deflection_m"]
    assert np.all(np.abs(c["clearance_m"] - c["nominal_clearance_m"]) <= slack + 1e-12)  # (b)
    lower = clearance_lower_bound(c["nominal_clearance_m"], e_h, 3, c["deflection_m"].max())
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
    return types.SimpleNamespace(series={"t": t, "reference": reference, "truss_state": truss_state,
                                         "bound": np.full((len(t), 1), 0.3)})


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

    corner = dc.replace(base, truss=truss, site=Site(boxes=[SiteBox(
        name="cube", center_m=[1.5, 1.5, 1.5], size_m=[1.0, 1.0, 1.0])], truss_points=31))
    e_h = 0.1
    states = np.zeros((2, 2 * size))
    states[0, :3] = root
    states[1, :3] = root + e_h
    c = clearance_series(corner, fake_result(corner, np.array([root, root]), states))
    assert_allclose(c["nominal_clearance_m"], math.sqrt(3.0) - 0.5, rtol=0, atol=1e-12)
    assert c["clearance_m"][0] == c["nominal_clearance_m"][0]
    assert_allclose(c["deflection_m"], 0.0, atol=1e-15)
    assert_allclose(c["clearance_m"][1], clearance_lower_bound(
        c["nominal_clearance_m"][1], e_h, 3, 0.0), rtol=0, atol=1e-12)

    slab = dc.replace(corner, site=Site(boxes=[SiteBox(
        name="slab", center_m=[1.5, -15.0, 0.0], size_m=[1.0, 40.0, 2.0])], truss_points=31))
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


def test_deflection_bound_is_the_l1_norm_of_the_single_mode_impulse_response():
    """One mode: eliminating the tug, mu q'' + 2 zeta w q' + w^2 q = -L F / M with
    mu = 1 - L^2 / M; the worst deflection under |F| <= F_max is |psi(x)| L / (M mu) F_max times
    the L1 norm of e^{-s t} sin(w_d t) / w_d, which is coth(pi s / (2 w_d)) / w_n^2 exactly
    (s = zeta w / mu, w_n^2 = w^2 / mu). Sampled at 400 points per period (the rectangle rule
    on |sin| humps is low by (pi / 400)^2 / 3 = 2e-5) and truncated at 1e-7: 1e-4 relative."""
    for zeta in (0.005, 0.02):
        truss = truss_from_targets(30.0, 300.0, 0.2, zeta, modes=1)
        model = towed_truss(truss, 300.0, 0.0)
        x = np.array([10.0, 20.0, 30.0])
        bound = deflection_bound_m(model, [0.6, 0.8], x, samples_per_period=400)
        total, L, w = model.mass[0, 0], model.modal.participation_kg[0], model.modal.frequencies_rad_s[0]
        mu = 1.0 - L**2 / total
        s, wn2 = zeta * w / mu, w**2 / mu
        wd = math.sqrt(wn2 - s**2)
        l1 = 1.0 / math.tanh(math.pi * s / (2.0 * wd)) / wn2
        expected = np.abs(model.modal.shapes(x)[:, 0]) * L / (total * mu) * l1 * 1.0  # hypot(0.6, 0.8)
        assert_allclose(bound, expected, rtol=1e-4)


# ---------------------------------------------------------------------------------------------
# 6. Validation


VALIDATION = [
    ("towing", ["truss.modes=0"], "truss.modes"),
    ("towing", ["truss.damping_ratio=0"], "truss.damping_ratio"),
    ("towing", ["truss.axis=[0, 0, 0]"], "truss.axis"),
    ("towing", ["truss=null", "truss_spread=null"], "site"),
    ("paper-orbit", ["site={boxes: []}"], "site"),
    ("air-bearing", ["truss={}"], "truss"),
    ("towing", ["path.times_s=[0, 300, 200]"], "path.times_s"),
    ("towing", ["path.times_s=[0, 30, 90]"], "path"),  # 92 N needed, 2 N per side
    ("towing", ["truss_spread.mass_ratio=[3, 1]"], "truss_spread.mass_ratio"),
    ("towing", ["site=null"], "truss_spread"),  # the study needs the site
    ("towing", ["site.boxes=[]"], "site.boxes"),
    ("towing", ["path=null", "reference.offset_m=[-12, -45, 4]", "reference.amplitude_m=[0, 0, 0]"], "site"),
    # (A mass above 1/phi_low_2 is not refused: it breaks the guarantee's premise, which the
    # run's assumptions report; tests/test_assumptions.py.)
]


@pytest.mark.parametrize("name, assignments, field", VALIDATION,
                         ids=[f"{n}:{','.join(a)}" for n, a, _ in VALIDATION])
def test_validation_names_the_field_in_one_line(name, assignments, field):
    """A bad towing field gives one ScenarioError line starting with the field's name."""
    with pytest.raises(ScenarioError) as err:
        load_scenario(name, assignments=assignments)
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(f"{field}: "), message


def test_path_just_within_the_thrust_is_accepted():
    """The feasibility check's edge: the towing path's x peak is 7.7e-4 m/s^2 for the heaviest
    (300 kg tug + 3 x 300 kg truss) = 0.92 N of 2 N; halving the first segment's duration
    quadruples it to 3.7 N (refused), while 1.3x faster (1.56 N) is still accepted."""
    load_scenario("towing", assignments=["path.times_s=[0, 230, 900]"])
    with pytest.raises(ScenarioError, match="^path: "):
        load_scenario("towing", assignments=["path.times_s=[0, 150, 900]"])


# ---------------------------------------------------------------------------------------------
# 7. The truss spread


def test_draw_trusses_reproducible_and_within_ranges():
    """Same seed, same trusses; another seed, others. Each draw: beam mass / tug mass, the bare
    first mode (closed form) and the damping inside their ranges (1e-12 relative for the
    round trip of E I through the frequency), other fields kept. With 2000 draws each range is
    covered (a draw misses the top or bottom 10 % with probability 0.9^2000), and the first
    mode is log-uniform: the fraction below the geometric mean is 1/2 +- 0.011 (1 sigma), so
    0.05 is 4.5 sigma while a uniform draw would give 0.24."""
    base = beam(attached=[AttachedMass(at_fraction=0.5, mass_kg=20.0)], axis=[1.0, 0.0, 0.0])
    spread = TrussSpread(count=2000)
    first = draw_trusses(spread, base, 300.0, seed=4)
    assert first == draw_trusses(spread, base, 300.0, seed=4)
    other = draw_trusses(spread, base, 300.0, seed=5)
    assert all(a != b for a, b in zip(first, other))
    assert len(first) == 2000
    ratio = np.array([t.length_m * t.mass_per_length_kg_m for t in first]) / 300.0
    f1 = np.array([cantilever_frequencies_rad_s(t, 1)[0] for t in first]) / (2.0 * math.pi)
    zeta = np.array([t.damping_ratio for t in first])
    for values, (lo, hi) in ((ratio, spread.mass_ratio), (f1, spread.first_mode_hz),
                             (zeta, spread.damping_ratio)):
        assert np.all(values >= lo * (1 - 1e-12)) and np.all(values <= hi * (1 + 1e-12))
        assert values.min() < lo + 0.1 * (hi - lo) and values.max() > hi - 0.1 * (hi - lo)
    below = np.mean(f1 < math.sqrt(spread.first_mode_hz[0] * spread.first_mode_hz[1]))
    assert abs(below - 0.5) < 0.05
    for t in first:
        assert (t.length_m, t.modes, t.axis, t.radius_m, t.attached) == \
            (base.length_m, base.modes, base.axis, base.radius_m, base.attached)


# ---------------------------------------------------------------------------------------------
# 8. The command line


def test_cli_simulate_towing_writes_the_study(tmp_path):
    """One drawn truss, ppc-ff, 60 s: exit 0, the table, summary and figure, one row."""
    out = tmp_path / "towing"
    code = main(["simulate", "towing", "--set", "truss_spread.count=1",
                 "--duration", "60", "--controller", "ppc-ff", "--out", str(out)])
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


def test_study_summary_has_no_verdicts_without_a_finished_run():
    """A controller none of whose runs flew the whole path has no worst clearance and no map
    verdict (an empty all() would say the map held)."""
    from ppc_drake.studies.towing import summarize_study

    stalled = {"controller": "ppc", "status": "stalled", "min_clearance_m": 9.3, "completed_s": 400.0,
               "duration_s": 1200.0, "steady_max_abs_error_m": None, "map_holds": True}
    summary = summarize_study([stalled])["ppc"]
    assert summary["stalled"] == 1 and summary["ok"] == 0 and summary["flew_whole_transfer"] == 0
    assert summary["min_clearance_m"] is None and summary["map_holds"] is None


def test_a_ppc_run_stopped_at_its_breach_did_not_fly_the_whole_transfer():
    """A PPC run ends at its breach: its clearance minimum is of part of the path, so the worst
    clearance is over the runs that flew to the end (a PID run that breached and went on)."""
    from ppc_drake.studies.towing import summarize_study

    rows = [{"controller": "ppc", "status": "breached", "min_clearance_m": 0.1, "completed_s": 300.0,
             "duration_s": 1200.0, "steady_max_abs_error_m": None, "map_holds": True},
            {"controller": "ppc", "status": "breached", "min_clearance_m": 0.7, "completed_s": 1200.0,
             "duration_s": 1200.0, "steady_max_abs_error_m": 0.02, "map_holds": True}]
    summary = summarize_study(rows)["ppc"]
    assert summary["breached"] == 2 and summary["flew_whole_transfer"] == 1
    assert summary["min_clearance_m"] == 0.7


def test_cli_bad_truss_value_exits_2_and_writes_nothing(tmp_path, capsys):
    """A truss without modes is refused before any work: exit 2, no output folder, the field."""
    out = tmp_path / "towing"
    code = main(["simulate", "towing", "--set", "truss.modes=0",
                 "--duration", "60", "--controller", "ppc-ff", "--out", str(out)])
    assert code == 2
    assert not out.exists()
    assert "truss.modes" in capsys.readouterr().err
