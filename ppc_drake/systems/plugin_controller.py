"""A user's controller (docs/plugins.md) held by a zero-order hold, behind the ports every
closed loop wires."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem, PortDataType

# The inputs a plug-in may declare, with their widths for n axes; it needs none of them.
PLUGIN_INPUTS = {
    "state": lambda n: 2 * n,  # [x1 (n, m), x2 (n, m/s)], estimated if there is a camera
    "reference": lambda n: 3 * n,  # [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)]
    "corridor": lambda n: 2,  # [e_h (m), e_h' (m/s)]
}


class PluginError(ValueError):
    """A plug-in controller that cannot be used; the message is one line that says why."""


def check_plugin_ports(system, n_axes, who):
    """PluginError unless `system` has a vector output `force` of n_axes and only the inputs
    of PLUGIN_INPUTS, each vector-valued with its width."""

    def vector_port(port, kind, width):
        if port.get_data_type() != PortDataType.kVectorValued:
            raise PluginError(f"{who}: {kind} port {port.get_name()!r} must be vector-valued")
        if port.size() != width:
            raise PluginError(
                f"{who}: {kind} port {port.get_name()!r} has size {port.size()}, "
                f"expected {width} for {n_axes} axes"
            )

    if not system.HasOutputPort("force"):
        outputs = [system.get_output_port(i).get_name() for i in range(system.num_output_ports())]
        raise PluginError(f"{who}: no output port 'force' (it has {outputs or 'none'})")
    vector_port(system.GetOutputPort("force"), "output", n_axes)
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        if port.get_name() not in PLUGIN_INPUTS:
            raise PluginError(
                f"{who}: input port {port.get_name()!r} is not one of "
                f"{', '.join(PLUGIN_INPUTS)} (the ports a closed loop can connect)"
            )
        vector_port(port, "input", PLUGIN_INPUTS[port.get_name()](n_axes))


class NonFiniteForce(RuntimeError):
    """A controller commanded a NaN or infinite force."""


class CheckedHold(LeafSystem):
    """A zero-order hold that refuses a non-finite sample.

    Drake's ZeroOrderHold would pass a NaN on to the plant, whose error-controlled integrator
    then retries its step without end (no step is ever taken, so nothing stops it); this hold
    raises NonFiniteForce at the sample instead, which ends the run as failed with the time.

    Ports:
        in  `force_command` (n, N); out `force` (n, N), the latest sample, held
    State (discrete): the held force.
    """

    def __init__(self, period_s, n_axes, who):
        super().__init__()
        self._who = who
        self._input = self.DeclareVectorInputPort("force_command", n_axes)
        self._held = self.DeclareDiscreteState(n_axes)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._sample)
        self.DeclareStateOutputPort("force", self._held)

    def _sample(self, context, discrete_state):
        discrete_state.set_value(self._held, self.checked(context))

    def checked(self, context):
        """The input sample; NonFiniteForce if any entry is NaN or infinite."""
        force = self._input.Eval(context)
        if not np.all(np.isfinite(force)):
            raise NonFiniteForce(
                f"{self._who} commanded a non-finite force {force} at t={context.get_time():g} s"
            )
        return force


class PluginController(Diagram):
    """A user's controller with its force sampled and held for each control period.

    Ports:
        in  whichever of `state` [x1 (n, m), x2 (n, m/s)], `reference` [y_r (n, m),
            y_r' (n, m/s), y_r'' (n, m/s^2)] and `corridor` [e_h (m), e_h' (m/s)] the plug-in
            declares; time is the context's.
        out `force` (n, N), held over each control period
    State: the held force (discrete), and the plug-in's own.
    Assumptions and limitations: the plug-in's output is sampled at t = k T (CheckedHold), so
        any law, continuous or discrete, acts like the built-in controllers; a plug-in with its
        own hold is sampled at the same instants and is unchanged by it.
    """

    def __init__(self, system, *, n_axes, period_s, who):
        super().__init__()
        check_plugin_ports(system, n_axes, who)
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("plugin_law", system)
        hold = builder.AddNamedSystem("force_hold", CheckedHold(period_s, n_axes, who))
        for i in range(law.num_input_ports()):
            port = law.get_input_port(i)
            builder.ExportInput(port, port.get_name())
        builder.Connect(law.GetOutputPort("force"), hold.get_input_port())
        builder.ExportOutput(hold.get_output_port(), "force")
        builder.BuildInto(self)
        self.set_name("plugin_controller")

    def latch_initial_force(self, root_context):
        """Hold the plug-in's force at t = 0 from the start (the periodic sample at t = 0 comes
        only in the first step, after the loggers' t = 0 sample)."""
        hold = self.GetSubsystemByName("force_hold")
        force = hold.checked(hold.GetMyContextFromRoot(root_context))
        hold.GetMyMutableContextFromRoot(root_context).SetDiscreteState(force)
