"""The planned path y_r and its first two derivatives, as a Drake source system."""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, Multiplexer, Sine, TrajectorySource

from ppc_drake.site import path_polynomial


def reference_at(config, t):
    """(y_r, y_r', y_r'') at time t (s) for a SinusoidReference config: m, m/s, m/s^2."""
    amp = np.asarray(config.amplitude_m, dtype=float)
    w = 2.0 * np.pi / np.asarray(config.period_s, dtype=float)
    arg = w * t + np.deg2rad(config.phase_deg)
    return (amp * np.sin(arg) + np.asarray(config.offset_m, dtype=float),
            amp * w * np.cos(arg),
            -amp * w**2 * np.sin(arg))


def make_sinusoid_reference(config):
    """A Diagram with output `reference` = [y_r, y_r', y_r''] (3n) of a per-axis sinusoidal path.

    Built from Drake's Sine (which has the three derivatives on three ports and no offset), an
    Adder for the offset and a Multiplexer, so that the path is evaluated in C++: the corridor
    witness function reads it at every integrator step.
    """
    n = len(config.amplitude_m)
    builder = DiagramBuilder()
    sine = builder.AddNamedSystem("sine", Sine(
        np.asarray(config.amplitude_m, dtype=float),
        2.0 * np.pi / np.asarray(config.period_s, dtype=float),
        np.deg2rad(np.asarray(config.phase_deg, dtype=float))))
    offset = builder.AddNamedSystem("offset", ConstantVectorSource(np.asarray(config.offset_m, dtype=float)))
    position = builder.AddNamedSystem("position", Adder(2, n))
    stack = builder.AddNamedSystem("stack", Multiplexer([n, n, n]))
    builder.Connect(sine.get_output_port(0), position.get_input_port(0))
    builder.Connect(offset.get_output_port(), position.get_input_port(1))
    builder.Connect(position.get_output_port(), stack.get_input_port(0))
    builder.Connect(sine.get_output_port(1), stack.get_input_port(1))
    builder.Connect(sine.get_output_port(2), stack.get_input_port(2))
    builder.ExportOutput(stack.get_output_port(), "reference")
    diagram = builder.Build()
    diagram.set_name("reference")
    return diagram


def make_path_reference(path):
    """A TrajectorySource with output `reference` = [y_r, y_r', y_r''] of a TransferPath: the
    minimum-jerk segments as a PiecewisePolynomial, held at the last waypoint after its end."""
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("transfer_path", TrajectorySource(
        path_polynomial(path), output_derivative_order=2, zero_derivatives_beyond_limits=True))
    builder.ExportOutput(source.get_output_port(), "reference")  # the port name the loop uses
    diagram = builder.Build()
    diagram.set_name("reference")
    return diagram
