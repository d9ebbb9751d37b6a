"""A plant driven by thrust and disturbance forces: the shell shared by the three plants."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain


class ForcedPlant(Diagram):
    """An Adder of thrust and disturbance forces into a motion system (a C++ LinearSystem or
    AffineSystem, so no Python runs on the integrator's inner loop).

    Ports:
        in  `thrust_force` (n, N), `disturbance_force` (n, N)
        out `state` [position (n, m), velocity (n, m/s)] of the controlled body, and any other
            output named in `selections`
    State: the motion system's continuous state; its first entries of each half are the
        controlled body's position and velocity (see set_initial_state).
    Assumptions and limitations: linear (or affine) dynamics in the forces.
    """

    def __init__(self, *, name, motion_name, motion, n_axes, selections=None):
        """selections, if given, maps output names to matrices applied (by MatrixGains) to the
        motion system's output; else that output is exported as `state`."""
        super().__init__()
        builder = DiagramBuilder()
        forces = builder.AddNamedSystem("force_sum", Adder(2, n_axes))
        motion = builder.AddNamedSystem(motion_name, motion)
        builder.Connect(forces.get_output_port(), motion.get_input_port())
        builder.ExportInput(forces.get_input_port(0), "thrust_force")
        builder.ExportInput(forces.get_input_port(1), "disturbance_force")
        for port, matrix in (selections or {"state": None}).items():
            source = motion.get_output_port()
            if matrix is not None:
                select = builder.AddNamedSystem(f"{port}_selection", MatrixGain(matrix))
                builder.Connect(source, select.get_input_port())
                source = select.get_output_port()
            builder.ExportOutput(source, port)
        builder.BuildInto(self)
        self.set_name(name)

    def set_initial_state(self, plant_context, position_m, velocity_m_s):
        """Write the controlled body's initial position (m) and velocity (m/s); the rest (a
        towed truss's modal coordinates and rates) starts at rest."""
        x = np.zeros(plant_context.num_continuous_states())
        n = len(position_m)
        size = x.size // 2
        x[:n], x[size : size + n] = position_m, velocity_m_s
        plant_context.SetContinuousState(x)
