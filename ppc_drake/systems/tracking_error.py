"""The tracking error e = x1 - y_r of the true state: what the corridor is about."""

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, Demultiplexer, Gain


class TrackingError(Diagram):
    """e = x1 - y_r per axis, from the plant's state and the planned path.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
        out `error` (n, m)
    State: none.
    Assumptions and limitations: Drake primitives (Demultiplexer, Gain, Adder), so that the
        error the corridor witness reads at every integrator step, and the logger, is computed
        in C++, in O(n): a batch's thousands of axes (simulation/batch.py) stay cheap.
    """

    def __init__(self, n_axes):
        super().__init__()
        builder = DiagramBuilder()
        state = builder.AddNamedSystem("state_parts", Demultiplexer([n_axes, n_axes]))
        path = builder.AddNamedSystem("path_parts", Demultiplexer([n_axes] * 3))
        minus_y_r = builder.AddNamedSystem("minus_y_r", Gain(-1.0, n_axes))
        difference = builder.AddNamedSystem("x1_minus_y_r", Adder(2, n_axes))
        builder.Connect(path.get_output_port(0), minus_y_r.get_input_port())
        builder.Connect(state.get_output_port(0), difference.get_input_port(0))
        builder.Connect(minus_y_r.get_output_port(), difference.get_input_port(1))
        builder.ExportInput(state.get_input_port(), "state")
        builder.ExportInput(path.get_input_port(), "reference")
        builder.ExportOutput(difference.get_output_port(), "error")
        builder.BuildInto(self)
        self.set_name("tracking_error")
