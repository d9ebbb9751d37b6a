"""Trusses and paths shared by the tests of several layers (model, Drake system, study)."""

import math

import numpy as np

from ppc_drake.models.paths import TransferPath
from ppc_drake.models.truss import AttachedMass, Truss


def beam(**kwargs):
    """A 30 m, 300 kg truss of first mode 0.2 Hz (the towing preset's), with overrides."""
    values = dict(
        length_m=30.0,
        mass_per_length_kg_m=10.0,
        bending_stiffness_n_m2=1.0347e6,
        damping_ratio=0.01,
        modes=3,
    )
    values.update(kwargs)
    return Truss(**values)


def coupled_truss():
    """A truss that couples everything: tilted axis (the CW field acts on both bending
    directions and on the rigid motion) and a subsystem at 60 % of the length."""
    return beam(axis=[0.6, 0.0, 0.8], attached=[AttachedMass(at_fraction=0.6, mass_kg=40.0)])


def mixed_state(size):
    """[g, g'] with tug position and velocity, modal displacements and a modal rate."""
    x = np.zeros(2 * size)
    x[:3] = [5.0, -3.0, 2.0]  # tug position, m
    x[3], x[7] = 0.3, -0.1  # first mode of direction 1, second of direction 2
    x[size : size + 3] = [0.01, 0.02, -0.015]  # tug velocity, m/s
    x[size + 4] = 0.05  # second mode rate of direction 1
    return x


MIXED_PATH = TransferPath(
    waypoints_m=[[0.0, 0.0, 0.0], [4.0, -2.0, 1.0], [4.0, 6.0, -3.0], [-1.0, 6.0, 0.0]],
    times_s=[0.0, 40.0, 150.0, 190.0],
)


TOWING_PATH = TransferPath(
    waypoints_m=[[-12.0, -45.0, 4.0], [0.0, -36.0, 0.0], [0.0, 0.0, 0.0]],
    times_s=[0.0, 300.0, 900.0],
)

# A batched run against its single run (simulation/batch.py): the paper-orbit preset's integrator
# (RK3, accuracy 1e-4) matches a 1e-10 reference to 6e-6 m (its comment), and two solutions at
# that accuracy agree to twice it.
STATE_TOL_M = 1.2e-5


def single_mode_tip_bound_m(*, tug_kg, rho, length, ei, zeta, force_n):
    """The exact worst tip deflection of a one-mode bare cantilever on a free tug, from beam
    theory alone: psi(L) = 2 / sqrt(rho L) and L_1 = sqrt(rho L) 2 sigma / beta (int phi dxi =
    2 sigma / beta for the unit-mean-square shape), w = beta^2 sqrt(EI / (rho L^4)); with
    mu = 1 - L_1^2 / M, the bound |psi(L)| L_1 / (M mu) F coth(pi s / (2 w_d)) / w_n^2 of
    test_deflection_bound_is_the_l1_norm_of_the_single_mode_impulse_response."""
    beta = 1.875104068711961  # the first root of cos(b) cosh(b) = -1 (test_truss.BETA_L)
    sigma = (math.cosh(beta) + math.cos(beta)) / (math.sinh(beta) + math.sin(beta))
    beam_kg = rho * length
    participation = math.sqrt(beam_kg) * 2.0 * sigma / beta
    total = tug_kg + beam_kg
    mu = 1.0 - participation**2 / total
    w = beta**2 * math.sqrt(ei / (rho * length**4))
    s, wn2 = zeta * w / mu, w**2 / mu
    wd = math.sqrt(wn2 - s**2)
    l1 = 1.0 / math.tanh(math.pi * s / (2.0 * wd)) / wn2
    return 2.0 / math.sqrt(beam_kg) * participation / (total * mu) * l1 * force_n


def one_newton_thrusters(sides):
    """thrusters.thrusters=... of 1 N thrusters, sides[axis] = (count toward -axis, count +)."""
    items = []
    for axis, counts in enumerate(sides):
        for sign, count in zip((-1.0, 1.0), counts):
            direction = [0.0, 0.0, 0.0]
            direction[axis] = sign
            items += [f"{{direction: {direction}, thrust_n: 1.0}}"] * count
    return f"thrusters.thrusters=[{', '.join(items)}]"
