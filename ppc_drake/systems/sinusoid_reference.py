"""The paper's planned path, a per-axis sinusoid, as a Drake source (docs/model.md §12)."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, Multiplexer, Sine


class SinusoidReferenceSource(Diagram):
    """y_r = amplitude sin(2 pi t / period + phase) + offset per axis, with y_r' and y_r''.

    Ports:
        out `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
    State: none.
    Assumptions and limitations: Drake's Sine (its three derivatives on three ports, no
        offset), an Adder for the offset and a Multiplexer, so the path is evaluated in C++:
        the corridor witness reads it at every integrator step. models/paths.sinusoid_at is
        the same path in numpy.
    """

    def __init__(self, reference_config):
        super().__init__()
        c = reference_config
        n = len(c.amplitude_m)
        builder = DiagramBuilder()
        sine = builder.AddNamedSystem(
            "sine",
            Sine(
                np.asarray(c.amplitude_m, dtype=float),
                2.0 * np.pi / np.asarray(c.period_s, dtype=float),
                np.deg2rad(np.asarray(c.phase_deg, dtype=float)),
            ),
        )
        offset = builder.AddNamedSystem(
            "offset", ConstantVectorSource(np.asarray(c.offset_m, dtype=float))
        )
        position = builder.AddNamedSystem("position", Adder(2, n))
        stack = builder.AddNamedSystem("stack", Multiplexer([n, n, n]))
        builder.Connect(sine.get_output_port(0), position.get_input_port(0))
        builder.Connect(offset.get_output_port(), position.get_input_port(1))
        builder.Connect(position.get_output_port(), stack.get_input_port(0))
        builder.Connect(sine.get_output_port(1), stack.get_input_port(1))
        builder.Connect(sine.get_output_port(2), stack.get_input_port(2))
        builder.ExportOutput(stack.get_output_port(), "reference")
        builder.BuildInto(self)
        self.set_name("reference")
