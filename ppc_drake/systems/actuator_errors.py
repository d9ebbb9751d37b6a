"""The actuators' errors the controllers do not know of (models/perturbation.py)."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, Saturation

from ppc_drake.models.perturbation import misalignment_matrix


class ActuatorErrors(Diagram):
    """The force the plant receives from the one delivered: R (S+ max(f, 0) + S- min(f, 0)).

    Ports:
        in  `force` (n, N), the delivered force
        out `received_force` (n, N)
    Assumptions and limitations: the errors are constant over the run; no state.

    Drake primitives (C++ on the integrator's inner loop) computing what
    models/perturbation.received_force does in numpy: two Saturations split f into its signs,
    and one MatrixGain [R S+, R S-] scales and turns them.
    """

    def __init__(self, perturbation, n_axes):
        super().__init__()
        scale = np.ones((n_axes, 2))
        if perturbation.side_scale is not None:
            scale = np.asarray(perturbation.side_scale, dtype=float).reshape(n_axes, 2)
        rotation = np.eye(n_axes)
        if perturbation.misalignment_rad is not None:
            rotation = misalignment_matrix(perturbation.misalignment_rad, n_axes)
        zero, inf = np.zeros(n_axes), np.full(n_axes, np.inf)
        builder = DiagramBuilder()
        positive = builder.AddNamedSystem("positive_part", Saturation(zero, inf))
        negative = builder.AddNamedSystem("negative_part", Saturation(-inf, zero))
        parts = builder.AddNamedSystem("parts", Multiplexer([n_axes, n_axes]))
        gain = builder.AddNamedSystem(
            "scale_and_turn",
            MatrixGain(
                np.hstack([rotation @ np.diag(scale[:, 1]), rotation @ np.diag(scale[:, 0])])
            ),
        )
        builder.Connect(positive.get_output_port(), parts.get_input_port(0))
        builder.Connect(negative.get_output_port(), parts.get_input_port(1))
        builder.Connect(parts.get_output_port(), gain.get_input_port())
        builder.ExportInput(positive.get_input_port(), "force")
        builder.ConnectInput("force", negative.get_input_port())
        builder.ExportOutput(gain.get_output_port(), "received_force")
        builder.BuildInto(self)
        self.set_name("actuator_errors")
