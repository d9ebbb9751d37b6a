"""Trusses and paths shared by the tests of several layers (model, Drake system, study)."""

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
