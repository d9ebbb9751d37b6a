"""The tracking error e = x1 - y_r of the true state: what the corridor is about."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer


class TrackingError(Diagram):
    """e = x1 - y_r per axis, from the plant's state and the planned path.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
        out `error` (n, m)
    State: none.
    Assumptions and limitations: Drake primitives (Multiplexer, MatrixGain), so that the error
        the corridor witness reads at every integrator step, and the logger, is computed in C++.
    """

    def __init__(self, n_axes):
        super().__init__()
        builder = DiagramBuilder()
        stack = builder.AddNamedSystem("stack", Multiplexer([2 * n_axes, 3 * n_axes]))
        selector = np.zeros((n_axes, 5 * n_axes))
        selector[:, :n_axes] = np.eye(n_axes)
        selector[:, 2 * n_axes : 3 * n_axes] = -np.eye(n_axes)
        difference = builder.AddNamedSystem("x1_minus_y_r", MatrixGain(selector))
        builder.Connect(stack.get_output_port(), difference.get_input_port())
        builder.ExportInput(stack.get_input_port(0), "state")
        builder.ExportInput(stack.get_input_port(1), "reference")
        builder.ExportOutput(difference.get_output_port(), "error")
        builder.BuildInto(self)
        self.set_name("tracking_error")
