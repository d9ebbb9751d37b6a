"""The air-bearing table's planar translation: slope and air-film drag (docs/model.md §2.2)."""

import numpy as np

from ppc_drake.models.constants import STANDARD_GRAVITY_M_S2


def table_matrices(config):
    """A, B, f0 of [p; v]' = A [p; v] + B f + f0 per axis: drag -c/m on v, slope -g sin(slope)."""
    n = len(config.initial_position_m)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, n:] = -config.drag_n_s_m / config.mass_kg * np.eye(n)
    B = np.vstack([np.zeros((n, n)), np.eye(n) / config.mass_kg])
    f0 = np.concatenate([np.zeros(n), -STANDARD_GRAVITY_M_S2 * np.sin(config.slope_rad)])
    return A, B, f0
