"""The spacecraft's relative translational motion: Clohessy-Wiltshire equations (SPEC 2)."""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, LinearSystem, MatrixGain


def clohessy_wiltshire_matrices(n, mass_kg):
    """A (6x6), B (6x3) of [r; v]' = A [r; v] + B f in the paper's frame (X along, Z to Earth).

    xddot = 2 n zdot + fx/m,  yddot = -n^2 y + fy/m,  zddot = -2 n xdot + 3 n^2 z + fz/m.
    """
    A = np.zeros((6, 6))
    A[0:3, 3:6] = np.eye(3)
    A[3, 5] = 2.0 * n
    A[4, 1] = -n**2
    A[5, 3] = -2.0 * n
    A[5, 2] = 3.0 * n**2
    B = np.vstack([np.zeros((3, 3)), np.eye(3) / mass_kg])
    return A, B


def forced_plant_diagram(name, motion_name, motion, n_axes, selections=None):
    """A plant Diagram: inputs `thrust_force`, `disturbance_force` (N) summed by an Adder into the
    `motion` system (a C++ LinearSystem or AffineSystem); output `state` [position, velocity].

    selections, if given, maps output names to matrices applied (by MatrixGains) to the motion
    system's output; else that output is exported as `state`.
    """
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
    diagram = builder.Build()
    diagram.set_name(name)
    return diagram


def make_cw_plant(config):
    """The orbit plant: inputs `thrust_force`, `disturbance_force` (N); output `state` [r, v].

    The dynamics are linear, so they are Drake's LinearSystem (C++ derivatives on the
    integrator's inner loop).
    """
    A, B = clohessy_wiltshire_matrices(config.mean_motion_rad_s(), config.mass_kg)
    return forced_plant_diagram("cw_plant", "clohessy_wiltshire",
                                LinearSystem(A, B, np.eye(6), np.zeros((6, 3))), 3)


def set_initial_state(plant, plant_context, config):
    """Write the scenario's initial position and velocity into the plant's context."""
    # The plant Diagram's only continuous state is its motion system's: [position, velocity]
    # first (the towed truss's modal coordinates and rates, if any, start at rest).
    x = np.zeros(plant_context.num_continuous_states())
    n = len(config.initial_position_m)
    size = x.size // 2
    x[:n], x[size:size + n] = config.initial_position_m, config.initial_velocity_m_s
    plant_context.SetContinuousState(x)
