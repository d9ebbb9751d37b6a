"""A user's controller (docs/plugins.md) held by a zero-order hold, behind the ports every
closed loop wires."""

from pydrake.systems.framework import Diagram, DiagramBuilder, PortDataType
from pydrake.systems.primitives import ZeroOrderHold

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


class PluginController(Diagram):
    """A user's controller with its force sampled and held for each control period.

    Ports:
        in  whichever of `state` [x1 (n, m), x2 (n, m/s)], `reference` [y_r (n, m),
            y_r' (n, m/s), y_r'' (n, m/s^2)] and `corridor` [e_h (m), e_h' (m/s)] the plug-in
            declares; time is the context's.
        out `force` (n, N), held over each control period
    State: the held force (discrete), and the plug-in's own.
    Assumptions and limitations: the plug-in's output is sampled at t = k T (Drake's
        ZeroOrderHold), so any law, continuous or discrete, acts like the built-in controllers;
        a plug-in with its own hold is sampled at the same instants and is unchanged by it.
    """

    def __init__(self, system, *, n_axes, period_s, who):
        super().__init__()
        check_plugin_ports(system, n_axes, who)
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("plugin_law", system)
        hold = builder.AddNamedSystem("force_hold", ZeroOrderHold(period_s, n_axes))
        for i in range(law.num_input_ports()):
            port = law.get_input_port(i)
            builder.ExportInput(port, port.get_name())
        builder.Connect(law.GetOutputPort("force"), hold.get_input_port())
        builder.ExportOutput(hold.get_output_port(), "force")
        builder.BuildInto(self)
        self.set_name("plugin_controller")

    def latch_initial_force(self, root_context):
        """Hold the plug-in's force at t = 0 from the start (Drake's hold starts at 0 N and takes
        its first sample only in the first step, after the loggers' t = 0 sample)."""
        law, hold = self.GetSubsystemByName("plugin_law"), self.GetSubsystemByName("force_hold")
        force = law.GetOutputPort("force").Eval(law.GetMyContextFromRoot(root_context))
        hold.GetMyMutableContextFromRoot(root_context).SetDiscreteState(force)
