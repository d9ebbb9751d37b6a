"""The PPC-RBFNN controller (SPEC 3): a sampled control law and continuous adaptive laws."""

import numpy as np
from pydrake.symbolic import MakeVectorVariable
from pydrake.systems.framework import DiagramBuilder, EventStatus, LeafSystem
from pydrake.systems.primitives import SymbolicVectorSystem

from ppc_drake.ppc_law import PpcRbfnnLaw
from ppc_drake.prescribed_performance import prescribed_bound, prescribed_bound_rate


class PpcRbfnnSampler(LeafSystem):
    """Samples the measurement every period and holds the force u and the adaptive-law drives.

    Inputs `state` [x1, x2] (2n), `reference` [y_r, y_r', y_r''] (3n), `theta_hat`
    [theta1_hat, theta2_hat] (2n). Outputs `force` (n, N) and `theta_drive` (2n), both discrete
    states, so the force is a zero-order hold and no output feeds through to an input.
    The drives r1/(2 l1)(z1 lam)^2 S1'S1 and r2/(2 l2) z2^2 S2'S2 depend only on the sample, as in
    a digital controller; the adaptive laws then integrate them in continuous time.
    """

    def __init__(self, ppc_config, bound_config, n_axes, period_s, variant="ppc"):
        super().__init__()
        self._law = PpcRbfnnLaw(ppc_config, variant)
        self._bound = bound_config
        self._n = n_axes
        self._state_port = self.DeclareVectorInputPort("state", 2 * n_axes)
        self._reference_port = self.DeclareVectorInputPort("reference", 3 * n_axes)
        self._theta_port = self.DeclareVectorInputPort("theta_hat", 2 * n_axes)
        self._force_index = self.DeclareDiscreteState(n_axes)
        self._drive_index = self.DeclareDiscreteState(2 * n_axes)
        # The periodic grid starts at 0, like the loggers', so that both fire at bit-identical
        # times; the initialization event makes the force right at t = 0 (loggers publish before
        # the t = 0 periodic update), which then repeats the same sample.
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._sample)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample)
        self.DeclareStateOutputPort("force", self._force_index)
        self.DeclareStateOutputPort("theta_drive", self._drive_index)

    def _sample(self, context, discrete_state):
        n, t, bound = self._n, context.get_time(), self._bound
        x = self._state_port.Eval(context)
        ref = self._reference_port.Eval(context)
        theta = self._theta_port.Eval(context)
        sample = self._law.evaluate(
            x[:n], x[n:], ref[:n], ref[n:2 * n],
            prescribed_bound(t, bound.a, bound.T, bound.b),
            prescribed_bound_rate(t, bound.a, bound.T, bound.b),
            theta[:n], theta[n:], ref[2 * n:])
        drive = np.concatenate([sample.theta1_drive, sample.theta2_drive])
        if not np.isfinite(sample.force_n.sum() + drive.sum()):
            # Outside the corridor the law is undefined; the corridor monitor normally stops the
            # run first, at the crossing itself.
            return EventStatus.ReachedTermination(
                self, f"PPC law undefined at t={t:.6g} s: sampled error outside the corridor")
        discrete_state.set_value(self._force_index, sample.force_n)
        discrete_state.set_value(self._drive_index, drive)
        return EventStatus.Succeeded()


def make_adaptive_law(ppc_config, n_axes):
    """theta_i_hat' = drive_i - sigma_i theta_i_hat - (b_i/r_i) theta_i_hat^3, as a C++ system.

    Symbolic, so Drake evaluates these stiff derivatives (b1/r1 = 100) without Python calls on
    the integrator's inner loop. Input `theta_drive` (2n), state and output `theta_hat` (2n).
    """
    theta = MakeVectorVariable(2 * n_axes, "theta_hat")
    drive = MakeVectorVariable(2 * n_axes, "drive")
    c = ppc_config
    sigma = np.repeat([c.sigma1, c.sigma2], n_axes)
    cubic = np.repeat([c.b1 / c.r1, c.b2 / c.r2], n_axes)
    dynamics = [drive[i] - sigma[i] * theta[i] - cubic[i] * theta[i] ** 3 for i in range(2 * n_axes)]
    return SymbolicVectorSystem(state=theta, input=drive, dynamics=dynamics, output=theta)


class ContinuousAdaptiveLaw(LeafSystem):
    """The adaptive laws with their drives evaluated from the live inputs (ppc.adaptive_drive =
    continuous): theta_hat' = drive(x(t), y_r(t), e_h(t), theta_hat) - sigma theta_hat -
    (b/r) theta_hat^3, the paper's continuous-time reading; the force stays a zero-order hold.

    Inputs `state` [x1, x2] (2n) and `reference` (3n), as the sampler's; continuous state and
    output `theta_hat` (2n). Every derivative evaluation calls the numpy law in Python, so this
    reading runs a few times slower than the held one (a SymbolicVectorSystem).
    Outside the corridor the drives are undefined: trial states there are evaluated at the
    error clipped to the bound (see DoCalcTimeDerivatives).
    """

    def __init__(self, ppc_config, bound_config, n_axes, variant="ppc"):
        super().__init__()
        self._law = PpcRbfnnLaw(ppc_config, variant)
        self._bound = bound_config
        self._n = n_axes
        c = ppc_config
        self._sigma = np.repeat([c.sigma1, c.sigma2], n_axes)
        self._cubic = np.repeat([c.b1 / c.r1, c.b2 / c.r2], n_axes)
        self._state_port = self.DeclareVectorInputPort("state", 2 * n_axes)
        self._reference_port = self.DeclareVectorInputPort("reference", 3 * n_axes)
        self._theta_index = self.DeclareContinuousState(2 * n_axes)
        self.DeclareStateOutputPort("theta_hat", self._theta_index)

    def DoCalcTimeDerivatives(self, context, derivatives):
        n, t, bound = self._n, context.get_time(), self._bound
        x = self._state_port.Eval(context)
        ref = self._reference_port.Eval(context)
        theta = context.get_continuous_state_vector().CopyToVector()
        e_h = prescribed_bound(t, bound.a, bound.T, bound.b)
        # An implicit integrator's trial states (Newton iterates, Jacobian differences) can lie
        # outside the corridor, where the law is NaN; NaN trials make radau3 recurse until the
        # stack overflows (a segfault, seen on paper-orbit-literal). The drives of such trials
        # are taken at the error clipped to just inside; accepted steps never stay outside,
        # because the corridor monitor stops a PPC run at the crossing.
        x1 = ref[:n] + np.clip(x[:n] - ref[:n], -(1 - 1e-9) * e_h, (1 - 1e-9) * e_h)
        sample = self._law.evaluate(
            x1, x[n:], ref[:n], ref[n:2 * n], e_h, prescribed_bound_rate(t, bound.a, bound.T, bound.b),
            theta[:n], theta[n:], ref[2 * n:])
        drive = np.concatenate([sample.theta1_drive, sample.theta2_drive])
        derivatives.get_mutable_vector().SetFromVector(
            drive - self._sigma * theta - self._cubic * theta**3)


def make_ppc_rbfnn_controller(ppc_config, bound_config, n_axes, period_s, variant="ppc"):
    """The controller Diagram: inputs `state`, `reference`; outputs `force` (N), `theta_hat`.

    variant: "ppc" (the paper's law), "ppc-only" or "rbfnn-only" (its ablations), or "ppc-ff"
    (with feed-forward); see PpcRbfnnLaw. ppc_config.adaptive_drive chooses how the adaptive
    laws are driven: "held" (the drives of each sample, held) or "continuous" (from the live
    state, ContinuousAdaptiveLaw).
    """
    builder = DiagramBuilder()
    sampler = builder.AddNamedSystem(
        "ppc_rbfnn_law", PpcRbfnnSampler(ppc_config, bound_config, n_axes, period_s, variant))
    builder.ExportInput(sampler.GetInputPort("state"), "state")
    builder.ExportInput(sampler.GetInputPort("reference"), "reference")
    if ppc_config.adaptive_drive == "continuous":
        adaptive = builder.AddNamedSystem(
            "adaptive_law", ContinuousAdaptiveLaw(ppc_config, bound_config, n_axes, variant))
        builder.ConnectInput("state", adaptive.GetInputPort("state"))
        builder.ConnectInput("reference", adaptive.GetInputPort("reference"))
    else:
        adaptive = builder.AddNamedSystem("adaptive_law", make_adaptive_law(ppc_config, n_axes))
        builder.Connect(sampler.GetOutputPort("theta_drive"), adaptive.get_input_port())
    builder.Connect(adaptive.get_output_port(), sampler.GetInputPort("theta_hat"))
    builder.ExportOutput(sampler.GetOutputPort("force"), "force")
    builder.ExportOutput(adaptive.get_output_port(), "theta_hat")
    diagram = builder.Build()
    diagram.set_name("ppc_rbfnn_controller")
    return diagram


def set_initial_estimates(controller, controller_context, ppc_config, n_axes, held_at_zero=False):
    """Write theta_hat(0) = [theta1_hat0, theta2_hat0] on every axis (or 0) into the context."""
    adaptive = controller.GetSubsystemByName("adaptive_law")
    context = controller.GetMutableSubsystemContext(adaptive, controller_context)
    theta0 = np.zeros(2) if held_at_zero else ppc_config.theta_hat0
    context.SetContinuousState(np.repeat(theta0, n_axes))
