"""The spacecraft's relative translational motion: Clohessy-Wiltshire (docs/model.md §2.1)."""

import numpy as np
from pydrake.systems.primitives import LinearSystem

from ppc_drake.models.clohessy_wiltshire import clohessy_wiltshire_matrices
from ppc_drake.systems.forced_plant import ForcedPlant


class ClohessyWiltshirePlant(ForcedPlant):
    """The orbit plant: a point mass in the Clohessy-Wiltshire field of a circular orbit.

    Ports:
        in  `thrust_force` (3, N), `disturbance_force` (3, N)
        out `state` [r (3, m), v (3, m/s)] in the paper's orbit frame
    State: [r, v] (continuous), in a C++ LinearSystem.
    Assumptions and limitations: linearised relative motion about a circular orbit (valid for
        separations far below the orbit radius); translation only, attitude held.
    """

    def __init__(self, orbit_config):
        A, B = clohessy_wiltshire_matrices(orbit_config.mean_motion_rad_s(), orbit_config.mass_kg)
        super().__init__(
            name="cw_plant",
            motion_name="clohessy_wiltshire",
            motion=LinearSystem(A, B, np.eye(6), np.zeros((6, 3))),
            n_axes=3,
        )
