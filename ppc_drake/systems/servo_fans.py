"""The air-bearing table's servo fans (paper 2.3, docs/model.md §6.2)."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import FirstOrderLowPassFilter, Saturation


class ServoFanActuator(Diagram):
    """Servo fans: the command saturated at the thrust limit, then a first-order lag.

    Ports:
        in  `force_command` (n, N)
        out `force` (n, N), the thrust the fans deliver
    State: the lag's (continuous), the fans' thrust; it starts at 0 (fans at rest).
    Assumptions and limitations: the same limit and time constant on every axis and sign.

    Drake primitives (C++ on the integrator's inner loop): Saturation then
    FirstOrderLowPassFilter, in a Diagram. Saturating before the lag keeps the filter state,
    i.e. the fan thrust, within the limit, so a large command cannot wind it up beyond what a
    fan delivers.
    """

    def __init__(self, servo_fans, n_axes):
        super().__init__()
        limit = np.full(n_axes, servo_fans.thrust_limit_n)
        builder = DiagramBuilder()
        saturation = builder.AddNamedSystem("thrust_limit", Saturation(-limit, limit))
        lag = builder.AddNamedSystem(
            "fan_lag", FirstOrderLowPassFilter(servo_fans.time_constant_s, n_axes)
        )
        builder.Connect(saturation.get_output_port(), lag.get_input_port())
        builder.ExportInput(saturation.get_input_port(), "force_command")
        builder.ExportOutput(lag.get_output_port(), "force")
        builder.BuildInto(self)
        self.set_name("servo_fan_actuator")
