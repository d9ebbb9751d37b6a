"""The air-bearing table's planar translation (paper 2.3, 6; docs/model.md §2.2)."""

import numpy as np
from pydrake.systems.primitives import AffineSystem

from ppc_drake.models.air_bearing_table import table_matrices
from ppc_drake.systems.forced_plant import ForcedPlant


class AirBearingTablePlant(ForcedPlant):
    """The air-bearing table: planar X, Y with a constant slope force and air-film drag.

    Ports:
        in  `thrust_force` (2, N), `disturbance_force` (2, N)
        out `state` [p (2, m), v (2, m/s)]
    State: [p, v] (continuous), in a C++ AffineSystem.
    Assumptions and limitations: rotation held; slope and viscous drag constant over the table.
    """

    def __init__(self, table_config):
        A, B, f0 = table_matrices(table_config)
        n = B.shape[1]
        motion = AffineSystem(A, B, f0, np.eye(2 * n), np.zeros((2 * n, n)), np.zeros(2 * n))
        super().__init__(name="table_plant", motion_name="table_motion", motion=motion, n_axes=n)
