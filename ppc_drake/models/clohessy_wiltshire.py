"""Clohessy-Wiltshire relative motion in the paper's orbit frame (docs/model.md §2.1)."""

import numpy as np


def clohessy_wiltshire_matrices(n, mass_kg):
    """A (6x6), B (6x3) of [r; v]' = A [r; v] + B f in the paper's frame (X along, Z to Earth).

    xddot = 2 n zdot + fx/m,  yddot = -n^2 y + fy/m,  zddot = -2 n xdot + 3 n^2 z + fz/m.
    """
    A = np.zeros((6, 6))
    A[0:3, 3:6] = np.eye(3)
    A[3, 5] = 2.0 * n
    A[4, 1] = -(n**2)
    A[5, 3] = -2.0 * n
    A[5, 2] = 3.0 * n**2
    B = np.vstack([np.zeros((3, 3)), np.eye(3) / mass_kg])
    return A, B
