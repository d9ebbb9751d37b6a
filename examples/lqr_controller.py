"""An example plug-in controller: a discrete-time LQR on the nominal per-axis model, with the
planned path's acceleration fed forward (docs/plugins.md).

    ppc-drake simulate --controller examples/lqr_controller.py:make

Each axis is taken as a double integrator of the nominal mass m (Clohessy-Wiltshire coupling,
the table's slope and drag and the truss are unknown to it), sampled with the control period T
and a zero-order hold: e[k+1] = A e[k] + B a[k] for e = [position error, velocity error] and
a the commanded acceleration beyond the path's. Drake's DiscreteTimeLinearQuadraticRegulator
gives K for the weights below, and the law is one linear map of the inputs:

    force = m (y_r'' - K [x1 - y_r, x2 - y_r'])

It has no integral action: a constant force it does not know (the table's slope) leaves a
constant error. Its gains are scenario fields (controller_gains.<name>), so `ppc-drake tune`
can search them.
"""

import numpy as np
from pydrake.systems.controllers import DiscreteTimeLinearQuadraticRegulator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer

# Per unit mass (error in m, m/s; acceleration in m/s^2). These give about the PID's
# proportional gain (K ~ [0.3 1/s^2, 0.8 1/s] at T = 0.1 s); tune them per scenario.
DEFAULT_GAINS = {
    "position_weight": 1.0,  # 1/m^2
    "velocity_weight": 0.0,  # s^2/m^2
    "effort_weight": 10.0,  # s^4/m^2
}


def lqr_gain(period_s, *, position_weight, velocity_weight, effort_weight):
    """K (1 x 2: 1/s^2, 1/s) of the sampled double integrator with these LQR weights."""
    T = period_s
    A = np.array([[1.0, T], [0.0, 1.0]])
    B = np.array([[0.5 * T**2], [T]])
    Q = np.diag([position_weight, velocity_weight])
    R = np.array([[effort_weight]])
    K, _ = DiscreteTimeLinearQuadraticRegulator(A, B, Q, R)
    return K


class LqrController(Diagram):
    """force = m (y_r'' - K e) per axis.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
        out `force` (n, N); the closed loop holds it over each control period
    """

    def __init__(self, *, n_axes, period_s, mass_kg, gains):
        super().__init__()
        k_position, k_velocity = lqr_gain(period_s, **gains)[0]
        eye = np.eye(n_axes)
        # [x1, x2, y_r, y_r', y_r''] -> force.
        D = mass_kg * np.hstack(
            [-k_position * eye, -k_velocity * eye, k_position * eye, k_velocity * eye, eye]
        )
        builder = DiagramBuilder()
        inputs = builder.AddNamedSystem("inputs", Multiplexer([2 * n_axes, 3 * n_axes]))
        law = builder.AddNamedSystem("lqr_law", MatrixGain(D))
        builder.ExportInput(inputs.get_input_port(0), "state")
        builder.ExportInput(inputs.get_input_port(1), "reference")
        builder.Connect(inputs.get_output_port(), law.get_input_port())
        builder.ExportOutput(law.get_output_port(), "force")
        builder.BuildInto(self)
        self.set_name("lqr")


def make(scenario):
    """The LQR for `scenario`: its axes and control period, the PID's nominal mass (kg), and
    the weights of DEFAULT_GAINS overridden by scenario.controller_gains."""
    gains = {**DEFAULT_GAINS, **{k: v for k, v in scenario.controller_gains.items()}}
    unknown = sorted(set(gains) - set(DEFAULT_GAINS))
    if unknown:
        raise ValueError(f"controller_gains: unknown {unknown}; known: {sorted(DEFAULT_GAINS)}")
    return LqrController(
        n_axes=len(scenario.axis_names()),
        period_s=scenario.control_period_s,
        mass_kg=scenario.pid.nominal_mass_kg,
        gains=gains,
    )


make.name = "lqr"  # what tables, rows and files call it
