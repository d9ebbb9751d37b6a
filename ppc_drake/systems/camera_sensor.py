"""The relative-position sensor (paper 2.2-2.3, docs/model.md §7.1): a camera sampling
position with noise and latency."""

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    DiscreteTimeDelay,
    Gain,
    MatrixGain,
    RandomSource,
    ZeroOrderHold,
)

from ppc_drake.models.sensing import latency_split


class CameraSensor(Diagram):
    """measured_position = position + N(0, noise_std_m^2) per axis, one frame per period (m).

    Ports:
        in  `state` [position (n, m), velocity (n, m/s)]
        out `measured_position` (n, m)
    State: the held frames (discrete), and the noise source's (redrawn every period).
    Assumptions and limitations: white Gaussian noise per axis, no bias or outliers; the
        latency is constant.

    Frame k is taken at t = k period (from t = 0) and delivered latency_s later; the output holds
    it until the next frame is delivered. Before the first delivery it holds what
    set_frames_before_first sets (0 by default).
    Drake primitives, so the sensor adds no Python to the loop: a MatrixGain picks the position,
    a RandomSource (Gaussian, redrawn every period: each frame its own noise) scaled by a Gain is
    added, then either a ZeroOrderHold (latency < one period) or a DiscreteTimeDelay of m
    periods (which samples itself) takes the frames, and a ZeroOrderHold offset by the rest of
    the latency delivers them. The noise is seeded by the Diagram's SetRandomContext.
    """

    def __init__(self, camera_config, n_axes):
        super().__init__()
        noise_std_m, period_s = camera_config.noise_std_m, camera_config.period_s
        if noise_std_m < 0 or period_s <= 0 or camera_config.latency_s < 0:
            raise ValueError("camera: need noise_std_m >= 0, period_s > 0, latency_s >= 0")
        whole, rest = latency_split(camera_config.latency_s, period_s)
        builder = DiagramBuilder()
        position = builder.AddNamedSystem(
            "position", MatrixGain(np.hstack([np.eye(n_axes), np.zeros((n_axes, n_axes))]))
        )
        noise = builder.AddNamedSystem(
            "pixel_noise", RandomSource(RandomDistribution.kGaussian, n_axes, period_s)
        )
        noise_scale = builder.AddNamedSystem("noise_std", Gain(noise_std_m, n_axes))
        noisy = builder.AddNamedSystem("noisy_position", Adder(2, n_axes))
        builder.Connect(noise.get_output_port(), noise_scale.get_input_port())
        builder.Connect(position.get_output_port(), noisy.get_input_port(0))
        builder.Connect(noise_scale.get_output_port(), noisy.get_input_port(1))
        if whole == 0:
            frames = builder.AddNamedSystem("frames", ZeroOrderHold(period_s, n_axes))
        else:
            frames = builder.AddNamedSystem("frames", DiscreteTimeDelay(period_s, whole, n_axes))
        builder.Connect(noisy.get_output_port(), frames.get_input_port())
        delivered = frames
        if rest > 0.0:
            delivered = builder.AddNamedSystem(
                "delivery", ZeroOrderHold(period_s, n_axes, offset_sec=rest)
            )
            builder.Connect(frames.get_output_port(), delivered.get_input_port())
        builder.ExportInput(position.get_input_port(), "state")
        builder.ExportOutput(delivered.get_output_port(), "measured_position")
        builder.BuildInto(self)
        self.set_name("camera_sensor")

    def set_frames_before_first(self, root_context, position_m):
        """Make the frames held before the first delivery read position_m (m), in root_context."""
        for name in ("frames", "delivery"):
            if self.HasSubsystemNamed(name):
                system = self.GetSubsystemByName(name)
                context = system.GetMyMutableContextFromRoot(root_context)
                size = context.get_discrete_state_vector().size()
                # A DiscreteTimeDelay holds its whole buffer: every slot gets the position.
                context.SetDiscreteState(np.tile(position_m, size // len(position_m)))
