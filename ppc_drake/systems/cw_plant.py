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

    masses_kg, if given, makes K spacecraft of those masses side by side in the same orbit
    (simulation/batch.py): every port then holds the 3 axes of each run, run after run, and the
    state is [r of every run (3K), v of every run (3K)].
    """

    def __init__(self, orbit_config, masses_kg=None):
        masses = [orbit_config.mass_kg] if masses_kg is None else list(masses_kg)
        A, B = _stacked(orbit_config.mean_motion_rad_s(), masses)
        super().__init__(
            name="cw_plant",
            motion_name="clohessy_wiltshire",
            motion=LinearSystem(A, B, np.eye(A.shape[0]), np.zeros(B.shape)),
            n_axes=B.shape[1],
        )


def _stacked(n, masses):
    """A, B of K independent CW spacecraft in the layout [r (3K), v (3K)]; force (3K)."""
    K = len(masses)
    A, B = np.zeros((6 * K, 6 * K)), np.zeros((6 * K, 3 * K))
    for k, mass in enumerate(masses):
        a, b = clohessy_wiltshire_matrices(n, mass)
        rows = np.r_[3 * k : 3 * k + 3, 3 * K + 3 * k : 3 * K + 3 * k + 3]
        A[np.ix_(rows, rows)], B[np.ix_(rows, np.arange(3 * k, 3 * k + 3))] = a, b
    return A, B
