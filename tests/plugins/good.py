"""Plug-in controllers that work, for the tests (docs/plugins.md): each is what a user would
write, a LeafSystem with some of the documented inputs and a `force` output."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class _Law(LeafSystem):
    """force = law(context, inputs) for the inputs named in `inputs`."""

    def __init__(self, n_axes, inputs, law):
        super().__init__()
        self._ports = {name: self.DeclareVectorInputPort(name, width) for name, width in inputs}
        self._law = law
        self.DeclareVectorOutputPort("force", BasicVector(n_axes), self._calc)

    def _calc(self, context, output):
        values = {name: port.Eval(context) for name, port in self._ports.items()}
        output.SetFromVector(self._law(context, values))


def make_pd(scenario):
    """The built-in PID's law with ki = 0, written as a continuous map: held by the plug-in's
    hold, it must fly exactly as the built-in DiscretePid with ki = 0."""
    n, pid = len(scenario.axis_names()), scenario.pid

    def law(context, v):
        e = v["state"][:n] - v["reference"][:n]
        e_dot = v["state"][n:] - v["reference"][n : 2 * n]
        return -pid.nominal_mass_kg * (pid.kp * e + pid.kd * e_dot)

    return _Law(n, [("state", 2 * n), ("reference", 3 * n)], law)


make_pd.name = "pd"


def make_clock(scenario):
    """force_j = 1 + t (N): shows when the hold samples, from t = 0 (no input at all)."""
    n = len(scenario.axis_names())
    return _Law(n, [], lambda context, v: np.full(n, 1.0 + context.get_time()))


make_clock.name = "clock"


def make_corridor_echo(scenario):
    """force = [e_h, e_h', 0...] (read as N): shows the corridor input."""
    n = len(scenario.axis_names())
    return _Law(n, [("corridor", 2)], lambda context, v: np.r_[v["corridor"], np.zeros(n - 2)])


make_corridor_echo.name = "corridor-echo"


def make_heavy_only(scenario):
    """Zero force, but refuses a tug heavier than 310 kg (a factory that fails for some draws)."""
    if scenario.orbit.mass_kg > 310.0:
        raise ValueError(f"mass {scenario.orbit.mass_kg} kg is outside this law's range")
    n = len(scenario.axis_names())
    return _Law(n, [], lambda context, v: np.zeros(n))


make_heavy_only.name = "mass-limited"
