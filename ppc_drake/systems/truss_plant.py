"""The tug towing a flexible truss in orbit (docs/model.md §8): Clohessy-Wiltshire motion of
every mass element, and the truss's bending modes coupled to the tug's translation."""

import numpy as np
from pydrake.systems.primitives import AffineSystem

from ppc_drake.models.truss import towed_truss
from ppc_drake.systems.forced_plant import ForcedPlant


class TowedTrussPlant(ForcedPlant):
    """The tug and the truss clamped to it, in the Clohessy-Wiltshire field.

    Ports:
        in  `thrust_force` (3, N), `disturbance_force` (3, N), both on the tug
        out `state` the tug's [p (3, m), v (3, m/s)], what the sensors and the corridor see;
            `truss_state` [g, g'] with g = [p (m), q_1, q_2 (modal, m)], for the clearance and
            the animation
    State: [g, g'] (continuous), in a C++ AffineSystem (the CW field's constant force on the
        truss's extent is its affine term).
    Assumptions and limitations: linear bending of a clamped-free beam, a few modes per
        direction, the tug's attitude held exactly (models/truss.py lists what that costs).
    """

    def __init__(self, orbit_config, truss_config):
        model = towed_truss(truss_config, orbit_config.mass_kg, orbit_config.mean_motion_rad_s())
        A, B, f0 = model.state_space()
        size = A.shape[0]
        motion = AffineSystem(A, B, f0, np.eye(size), np.zeros((size, 3)), np.zeros(size))
        tug = np.zeros((6, size))  # picks p and p' out of the state [g, g'], g = [p, q_1, q_2]
        tug[:3, :3] = np.eye(3)
        tug[3:, size // 2 : size // 2 + 3] = np.eye(3)
        super().__init__(
            name="towed_truss_plant",
            motion_name="tug_and_truss",
            motion=motion,
            n_axes=3,
            selections={"state": tug, "truss_state": None},
        )
