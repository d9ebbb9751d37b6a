"""The towing mission's planned transfer path as a Drake source (docs/model.md §9)."""

import numpy as np
from pydrake.polynomial import Polynomial
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from ppc_drake.models.paths import minimum_jerk_segments


def path_polynomial(path):
    """The minimum-jerk path as a Drake PiecewisePolynomial, each segment in its own time."""
    starts, moves, _, durations = minimum_jerk_segments(path)
    segments = []
    for p0, d, T in zip(starts, moves, durations):
        segments.append(
            np.array(
                [
                    [Polynomial([p, 0.0, 0.0, 10 * m / T**3, -15 * m / T**4, 6 * m / T**5])]
                    for p, m in zip(p0, d)
                ],
                dtype=object,
            )
        )
    return PiecewisePolynomial(segments, list(map(float, path.times_s)))


class TransferPathSource(Diagram):
    """Rest-to-rest minimum-jerk segments through the path's waypoints, then held at the last.

    Ports:
        out `reference` [y_r (3, m), y_r' (3, m/s), y_r'' (3, m/s^2)]
    State: none.
    Assumptions and limitations: a TrajectorySource of path_polynomial, so the path is
        evaluated in C++; models/paths.path_at is the same path in numpy.
    """

    def __init__(self, path_config):
        super().__init__()
        builder = DiagramBuilder()
        source = builder.AddNamedSystem(
            "transfer_path",
            TrajectorySource(
                path_polynomial(path_config),
                output_derivative_order=2,
                zero_derivatives_beyond_limits=True,
            ),
        )
        builder.ExportOutput(source.get_output_port(), "reference")
        builder.BuildInto(self)
        self.set_name("reference")
