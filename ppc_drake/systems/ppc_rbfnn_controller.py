"""The PPC-RBFNN controller (paper 3, docs/model.md §4): the sampled law and the adaptive laws."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder

from ppc_drake.systems.adaptive_law import held_adaptive_law
from ppc_drake.systems.continuous_adaptive_law import ContinuousAdaptiveLaw
from ppc_drake.systems.ppc_rbfnn_sampler import PpcRbfnnSampler


class PpcRbfnnController(Diagram):
    """The sampled law (PpcRbfnnSampler) closed with its adaptive laws.

    Ports:
        in  `state` [x1 (n, m), x2 (n, m/s)],
            `reference` [y_r (n, m), y_r' (n, m/s), y_r'' (n, m/s^2)];
            ppc-ff-bias also `bias_acceleration` (n, m/s^2)
        out `force` (n, N), held over each control period; `theta_hat` (2n)
    State: the sampler's held force and drives (discrete); theta_hat (continuous).
    Assumptions and limitations: those of the guarantee (docs/model.md §11); checked per run
        by simulation/assumptions.py.

    variant: "ppc" (the paper's law), "ppc-only" or "rbfnn-only" (its ablations), "ppc-ff"
    (with feed-forward) or "ppc-ff-bias" (and a bias cancelled); see models/ppc_law.PpcRbfnnLaw.
    With `runs` runs side by side (simulation/batch.py), n counts the axes of all of them.
    ppc_config.adaptive_drive chooses how the adaptive laws are driven: "held" (the drives of
    each sample) or "continuous" (from the live state, ContinuousAdaptiveLaw).
    """

    def __init__(
        self,
        *,
        ppc_config,
        bound_config,
        n_axes,
        period_s,
        variant="ppc",
        runs=1,
        safety_filter=None,
    ):
        super().__init__()
        builder = DiagramBuilder()
        sampler = builder.AddNamedSystem(
            "ppc_rbfnn_law",
            PpcRbfnnSampler(
                ppc_config=ppc_config,
                bound_config=bound_config,
                n_axes=n_axes,
                period_s=period_s,
                variant=variant,
                runs=runs,
                safety_filter=safety_filter,
            ),
        )
        builder.ExportInput(sampler.GetInputPort("state"), "state")
        builder.ExportInput(sampler.GetInputPort("reference"), "reference")
        if sampler.HasInputPort("bias_acceleration"):
            builder.ExportInput(sampler.GetInputPort("bias_acceleration"), "bias_acceleration")
        if ppc_config.adaptive_drive == "continuous":
            adaptive = builder.AddNamedSystem(
                "adaptive_law",
                ContinuousAdaptiveLaw(ppc_config, bound_config, n_axes, variant=variant),
            )
            builder.ConnectInput("state", adaptive.GetInputPort("state"))
            builder.ConnectInput("reference", adaptive.GetInputPort("reference"))
        else:
            adaptive = builder.AddNamedSystem(
                "adaptive_law", held_adaptive_law(ppc_config, n_axes, runs)
            )
            builder.Connect(sampler.GetOutputPort("theta_drive"), adaptive.get_input_port())
        builder.Connect(adaptive.get_output_port(), sampler.GetInputPort("theta_hat"))
        builder.ExportOutput(sampler.GetOutputPort("force"), "force")
        builder.ExportOutput(adaptive.get_output_port(), "theta_hat")
        if sampler.HasOutputPort("safety_filter"):
            builder.ExportOutput(sampler.GetOutputPort("safety_filter"), "safety_filter")
        builder.BuildInto(self)
        self.set_name("ppc_rbfnn_controller")

    def set_initial_estimates(self, controller_context, theta_hat0, n_axes):
        """Write theta_hat(0) = [theta1_hat0, theta2_hat0] (2 values) on every axis."""
        adaptive = self.GetSubsystemByName("adaptive_law")
        context = self.GetMutableSubsystemContext(adaptive, controller_context)
        context.SetContinuousState(np.repeat(theta_hat0, n_axes))
