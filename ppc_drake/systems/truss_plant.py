"""The tug towing a flexible truss in orbit (SPEC 7): Clohessy-Wiltshire motion of every mass
element, and the truss's bending modes coupled to the tug's translation (ppc_drake/truss.py)."""

import numpy as np
from pydrake.systems.primitives import AffineSystem

from ppc_drake.systems.cw_plant import forced_plant_diagram
from ppc_drake.truss import towed_truss


def make_towed_truss_plant(orbit, truss):
    """The plant as a Diagram: inputs `thrust_force`, `disturbance_force` (N, on the tug);
    outputs `state` (the tug's [p, v], what the sensors and the corridor see) and `truss_state`
    ([g, g'] with g = [p, q_1, q_2], for the clearance and the animation).

    Linear with the CW field's constant force on the truss's extent: Drake's AffineSystem.
    """
    model = towed_truss(truss, orbit.mass_kg, orbit.mean_motion_rad_s())
    A, B, f0 = model.state_space()
    size = A.shape[0]
    motion = AffineSystem(A, B, f0, np.eye(size), np.zeros((size, 3)), np.zeros(size))
    tug = np.zeros((6, size))  # picks p and p' out of the state [g, g'], g = [p, q_1, q_2]
    tug[:3, :3] = np.eye(3)
    tug[3:, size // 2:size // 2 + 3] = np.eye(3)
    return forced_plant_diagram("towed_truss_plant", "tug_and_truss", motion, 3,
                                {"state": tug, "truss_state": None})
