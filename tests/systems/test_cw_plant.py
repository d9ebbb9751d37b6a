"""The Clohessy-Wiltshire plant against the textbook closed-form solution (docs/model.md §2.1).

The truth here is written independently of ppc_drake.systems.cw_plant: the closed-form CW state
transition matrix in the usual radial / along-track / cross-track frame (Curtis, "Orbital
Mechanics for Engineering Students", eqs. 7.53; Vallado, "Fundamentals of Astrodynamics", 6.8),

    x_R'' = 3 n^2 x_R + 2 n y_A',   y_A'' = -2 n x_R',   z_C'' = -n^2 z_C,

mapped into the paper's frame X = along-track, Y = -cross-track, Z = -radial (toward Earth).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator

from ppc_drake.models.clohessy_wiltshire import clohessy_wiltshire_matrices
from ppc_drake.scenario.schema import OrbitPlant
from ppc_drake.systems.cw_plant import ClohessyWiltshirePlant

# Integrator settings for every simulation below: RK5 with error control at 1e-10, so the
# integration error (~1e-9 relative over one orbit) is far below the 1e-6 test tolerance.
ACCURACY = 1e-10
MAX_STEP_S = 10.0

# p_paper = M p_std with p_std = [x_R, y_A, z_C]:  X = y_A,  Y = -z_C,  Z = -x_R.
M = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


def cw_stm_standard(n, t):
    """Closed-form CW state transition matrix, standard frame [x_R, y_A, z_C, vx_R, vy_A, vz_C]."""
    s, c, nt = math.sin(n * t), math.cos(n * t), n * t
    phi_rr = np.array([[4.0 - 3.0 * c, 0.0, 0.0], [6.0 * (s - nt), 1.0, 0.0], [0.0, 0.0, c]])
    phi_rv = np.array(
        [
            [s / n, 2.0 * (1.0 - c) / n, 0.0],
            [2.0 * (c - 1.0) / n, (4.0 * s - 3.0 * nt) / n, 0.0],
            [0.0, 0.0, s / n],
        ]
    )
    phi_vr = np.array(
        [[3.0 * n * s, 0.0, 0.0], [6.0 * n * (c - 1.0), 0.0, 0.0], [0.0, 0.0, -n * s]]
    )
    phi_vv = np.array([[c, 2.0 * s, 0.0], [-2.0 * s, 4.0 * c - 3.0, 0.0], [0.0, 0.0, c]])
    return np.block([[phi_rr, phi_rv], [phi_vr, phi_vv]])


def cw_stm_paper(n, t):
    """The same transition matrix expressed in the paper's frame [X, Y, Z, X', Y', Z']."""
    T6 = np.kron(np.eye(2), M)
    return T6 @ cw_stm_standard(n, t) @ T6.T


def forced_response_paper(n, t, accel, nodes=64):
    """State at t from rest under a constant acceleration (paper frame), by Gauss-Legendre
    quadrature of the closed-form STM: x(t) = int_0^t Phi(t - tau) [0; a] dtau."""
    g, w = np.polynomial.legendre.leggauss(nodes)
    tau = 0.5 * t * (g + 1.0)
    forcing = np.concatenate([np.zeros(3), accel])
    return 0.5 * t * sum(wi * cw_stm_paper(n, t - ti) @ forcing for ti, wi in zip(tau, w))


def simulate_plant(
    config, t_final, thrust=(0.0, 0.0, 0.0), disturbance=(0.0, 0.0, 0.0), sample_times=None
):
    """Run the plant Diagram alone with fixed inputs; return the states at sample_times."""
    plant = ClohessyWiltshirePlant(config)
    simulator = Simulator(plant)
    context = simulator.get_mutable_context()
    plant.GetInputPort("thrust_force").FixValue(context, np.asarray(thrust, dtype=float))
    plant.GetInputPort("disturbance_force").FixValue(context, np.asarray(disturbance, dtype=float))
    plant.set_initial_state(context, config.initial_position_m, config.initial_velocity_m_s)
    integrator = ResetIntegratorFromFlags(simulator, "runge_kutta5", MAX_STEP_S)
    integrator.set_target_accuracy(ACCURACY)
    simulator.Initialize()
    times = [t_final] if sample_times is None else list(sample_times)
    states = []
    for t in times:
        simulator.AdvanceTo(t)
        states.append(plant.GetOutputPort("state").Eval(context).copy())
    return np.array(states)


def cw_generator_standard(n):
    """The standard CW equations (radial, along, cross) as a 6x6 generator, from the textbook."""
    A_std = np.zeros((6, 6))
    A_std[0:3, 3:6] = np.eye(3)
    A_std[3, 0] = 3.0 * n**2
    A_std[3, 4] = 2.0 * n
    A_std[4, 3] = -2.0 * n
    A_std[5, 2] = -(n**2)
    return A_std


def test_closed_form_oracle_satisfies_standard_cw_ode():
    """Guard the oracle itself: d/dt Phi(t) = A_std Phi(t), Phi(0) = I, with A_std written from
    the standard equations above (not from the package). Central differences, h = 1 s, n ~ 1e-3:
    the truncation error is ~ (n h)^2 / 6 ~ 2e-7 relative, so 1e-6 is a safe tolerance."""
    n = 1.13e-3
    A_std = cw_generator_standard(n)
    assert_allclose(cw_stm_standard(n, 0.0), np.eye(6), atol=1e-15)  # exact at t = 0
    h = 1.0
    for t in (100.0, 1234.5, 4000.0):
        dphi = (cw_stm_standard(n, t + h) - cw_stm_standard(n, t - h)) / (2.0 * h)
        expected = A_std @ cw_stm_standard(n, t)
        assert_allclose(dphi, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


def test_matrices_match_textbook_equations_in_paper_frame():
    """A, B against the standard CW generator mapped into the paper's frame. Pure algebra on a
    few entries of size n^2 ~ 1e-6: tolerance 1e-15 absolute is round-off only."""
    n, m = 1.13e-3, 300.0
    A_std = cw_generator_standard(n)
    T6 = np.kron(np.eye(2), M)
    A, B = clohessy_wiltshire_matrices(n, m)
    assert_allclose(A, T6 @ A_std @ T6.T, rtol=0, atol=1e-15)
    # Forces are given in the paper frame and enter as accelerations f / m.
    assert_allclose(B, np.vstack([np.zeros((3, 3)), np.eye(3) / m]), rtol=0, atol=1e-15)


INITIAL_STATES = [
    # (position m, velocity m/s), paper frame [X along, Y -cross, Z to Earth]
    ([0.0, 0.0, 10.0], [0.0, 0.0, 0.0]),  # radial offset: along-track drift
    ([5.0, 0.0, 0.0], [0.0, 0.0, 0.0]),  # along-track offset: stays put
    ([0.0, 3.0, 0.0], [0.0, 0.01, 0.0]),  # cross-track oscillator
    ([1.0, -2.0, 3.0], [0.01, -0.02, 0.005]),  # everything coupled
    ([0.0, 0.0, 0.0], [0.02, 0.0, -0.01]),  # velocity only
]


@pytest.mark.parametrize("position, velocity", INITIAL_STATES)
def test_free_motion_matches_closed_form_over_one_orbit(position, velocity):
    """Free motion (zero inputs) from several initial states, sampled through one full orbit
    2 pi / n, against the closed-form CW solution. Tolerance 1e-6 of the state's scale: the
    RK5 at accuracy 1e-10 is ~1e-9 accurate, so only a wrong sign or coefficient can fail it."""
    config = OrbitPlant(initial_position_m=list(position), initial_velocity_m_s=list(velocity))
    n = config.mean_motion_rad_s()
    period = 2.0 * math.pi / n
    times = [period / 4.0, period / 2.0, 0.8 * period, period]
    states = simulate_plant(config, period, sample_times=times)
    x0 = np.concatenate([position, velocity])
    for t, x in zip(times, states):
        expected = cw_stm_paper(n, t) @ x0
        # Scales: the largest position, and the velocity it implies at orbit rate (the
        # velocity itself can return to exactly 0 after one orbit).
        pos_scale = np.abs(expected[:3]).max()
        vel_scale = np.abs(expected[3:]).max() + n * pos_scale
        assert_allclose(
            x[:3],
            expected[:3],
            rtol=1e-6,
            atol=1e-6 * pos_scale,
            err_msg=f"position at t = {t:.1f} s",
        )
        assert_allclose(
            x[3:],
            expected[3:],
            rtol=1e-6,
            atol=1e-6 * vel_scale,
            err_msg=f"velocity at t = {t:.1f} s",
        )


def test_radial_offset_drifts_minus_12_pi_along_track_per_orbit():
    """A well-known textbook number, independent of any matrix: starting at rest with radial
    offset x_R0 (here Z0 = -x_R0), after one orbit y_A = 6 (sin 2pi - 2pi) x_R0 = -12 pi x_R0,
    and x_R returns to x_R0. Z0 = 10 m (below, toward Earth) means x_R0 = -10 m, so
    X(T) = +120 pi m. Tolerance 1e-6 relative as above."""
    config = OrbitPlant(initial_position_m=[0.0, 0.0, 10.0])
    period = 2.0 * math.pi / config.mean_motion_rad_s()
    x = simulate_plant(config, period)[0]
    assert_allclose(x[0], 120.0 * math.pi, rtol=1e-6)
    assert_allclose(x[2], 10.0, rtol=1e-6)
    assert_allclose(x[1], 0.0, atol=1e-9)  # Y never excited: exact decoupling


def test_cross_track_constant_thrust_is_shifted_harmonic_oscillator():
    """Constant force f along Y from rest: Y'' = -n^2 Y + f/m gives the exact
    Y(t) = f / (m n^2) (1 - cos n t), Y'(t) = f / (m n) sin n t, and no in-plane motion.
    Sampled over one orbit. Tolerance 1e-6 relative of the peak 2 f / (m n^2)."""
    config = OrbitPlant()
    n, m, f = config.mean_motion_rad_s(), config.mass_kg, 0.01
    period = 2.0 * math.pi / n
    times = [100.0, period / 3.0, period / 2.0, period]
    states = simulate_plant(config, period, thrust=(0.0, f, 0.0), sample_times=times)
    peak = 2.0 * f / (m * n**2)
    for t, x in zip(times, states):
        assert_allclose(x[1], f / (m * n**2) * (1.0 - math.cos(n * t)), rtol=1e-6, atol=1e-6 * peak)
        assert_allclose(x[4], f / (m * n) * math.sin(n * t), rtol=1e-6, atol=1e-6 * f / (m * n))
        assert_allclose(x[[0, 2, 3, 5]], 0.0, atol=1e-12)


def test_constant_thrust_short_time_first_order():
    """Constant force from rest over t = 10 s (n t ~ 0.011). Expanding the textbook equations
    (mapped: X'' = 2 n Z' + ax, Y'' = -n^2 Y + ay, Z'' = -2 n X' + 3 n^2 Z + az) to first order
    in n by hand:
        X = ax t^2/2 + n az t^3/3,   X' = ax t + n az t^2,
        Y = ay t^2/2,                Y' = ay t,
        Z = az t^2/2 - n ax t^3/3,   Z' = az t - n ax t^2.
    Without the n terms this is y = f t^2 / (2 m). The neglected terms are O((n t)^2) ~ 1.3e-4
    relative, so rtol 1e-3; the first-order Coriolis terms are ~3 % of X and Z here, so a wrong
    Coriolis sign fails the test by 30x the tolerance."""
    config = OrbitPlant()
    m, n, t = config.mass_kg, config.mean_motion_rad_s(), 10.0
    force = np.array([0.01, -0.02, 0.03])
    ax, ay, az = force / m
    x = simulate_plant(config, t, thrust=force)[0]
    expected = np.array(
        [
            ax * t**2 / 2 + n * az * t**3 / 3,
            ay * t**2 / 2,
            az * t**2 / 2 - n * ax * t**3 / 3,
            ax * t + n * az * t**2,
            ay * t,
            az * t - n * ax * t**2,
        ]
    )
    assert_allclose(x, expected, rtol=1e-3)
    # The zeroth-order free-particle law alone: y = f t^2 / (2 m) on the decoupled Y axis.
    assert_allclose(x[1], force[1] * t**2 / (2.0 * m), rtol=1e-3)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_constant_thrust_each_axis_matches_convolution_of_closed_form(axis):
    """Constant force on one axis from rest for 3000 s (about half an orbit), against the
    Duhamel integral of the closed-form STM (64-point Gauss-Legendre, exact to ~1e-14 for this
    smooth integrand). Tolerance 1e-6 of the state's scale, as for the free motion."""
    config = OrbitPlant()
    n, m, t = config.mean_motion_rad_s(), config.mass_kg, 3000.0
    force = np.zeros(3)
    force[axis] = 0.05
    x = simulate_plant(config, t, thrust=force)[0]
    expected = forced_response_paper(n, t, force / m)
    assert_allclose(x[:3], expected[:3], rtol=1e-6, atol=1e-6 * np.abs(expected[:3]).max())
    assert_allclose(x[3:], expected[3:], rtol=1e-6, atol=1e-6 * np.abs(expected[3:]).max())


def test_disturbance_port_adds_to_thrust():
    """thrust + disturbance enter as their sum: splitting one force between the two ports gives
    the closed-form response of the total. Same tolerance as above."""
    config = OrbitPlant()
    n, m, t = config.mean_motion_rad_s(), config.mass_kg, 2000.0
    thrust = np.array([0.02, 0.0, -0.01])
    disturbance = np.array([-0.05, 0.03, 0.04])
    x = simulate_plant(config, t, thrust=thrust, disturbance=disturbance)[0]
    expected = forced_response_paper(n, t, (thrust + disturbance) / m)
    assert_allclose(x, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


def test_set_initial_state_writes_position_and_velocity():
    """set_initial_state puts [position, velocity] into the plant's only state, and the `state`
    output reads it back (C = I, D = 0). Exact copy: tolerance 0."""
    config = OrbitPlant(initial_position_m=[1.5, -2.5, 3.5], initial_velocity_m_s=[0.1, -0.2, 0.3])
    plant = ClohessyWiltshirePlant(config)
    context = plant.CreateDefaultContext()
    plant.GetInputPort("thrust_force").FixValue(context, np.zeros(3))
    plant.GetInputPort("disturbance_force").FixValue(context, np.zeros(3))
    plant.set_initial_state(context, config.initial_position_m, config.initial_velocity_m_s)
    expected = np.array([1.5, -2.5, 3.5, 0.1, -0.2, 0.3])
    assert_allclose(context.get_continuous_state_vector().CopyToVector(), expected, rtol=0, atol=0)
    assert_allclose(plant.GetOutputPort("state").Eval(context), expected, rtol=0, atol=0)


def test_default_mean_motion_is_paper_value():
    """Paper 5, docs/model.md §2.1: n = sqrt(GM / r^3) = 1.13e-3 rad/s for the 400 km orbit.
    The paper rounds to three digits, hence 0.5 %. The exact value from the preset's numbers
    is checked to round-off (1e-12 relative)."""
    n = OrbitPlant().mean_motion_rad_s()
    assert_allclose(n, 1.13e-3, rtol=5e-3)
    assert_allclose(n, math.sqrt(3.9860044e14 / 6771393.0**3), rtol=1e-12)
