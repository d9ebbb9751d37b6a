"""The PPC-RBFNN law of models/ppc_law.py compiled with numba, for the controller's sample.

models/ppc_law.py is the law as the paper writes it, vectorised in numpy, and stays the
reference: tests/models/test_ppc_law_compiled.py holds this version to it for every variant.
This one exists for speed alone (README, "Speed and memory"): on 3 axes the numpy law is some
60 array calls of about a microsecond each, most of a paper-orbit run's wall time, where the same
arithmetic as one compiled loop over the axes costs about a tenth; for a batch's hundreds of
axes it is still faster than numpy's vectorised calls. Compiled as models/compiled.py says (no
fastmath); the machine code is cached beside the module (or in the user's cache, or
NUMBA_CACHE_DIR, where that is read-only), so a new process loads it instead of compiling it.
"""

import math

import numpy as np

from ppc_drake.models.compiled import compiled
from ppc_drake.models.ppc_law import FEEDFORWARD, feedforward_mass_kg

_TWO_POW_M34 = 2.0**-0.75


@compiled
def _energy(inputs, low, inv_scale, centres_t, centre_norms):
    """S'S of one input vector: GaussianRbf.energy's expansion of the distances, term by term."""
    dim, nodes = centres_t.shape
    xs = np.empty(dim)
    norm = 0.0
    for k in range(dim):
        xs[k] = (inputs[k] - low[k]) * inv_scale[k]
        norm += xs[k] * xs[k]
    total = 0.0
    for i in range(nodes):
        dot = 0.0
        for k in range(dim):
            dot += xs[k] * centres_t[k, i]
        total += math.exp(-(norm - dot + centre_norms[i]))
    return total


@compiled
def _sig_half(z):
    return math.copysign(math.sqrt(abs(z)), z)


@compiled
def _law(
    gains,
    flags,
    net1,
    net2,
    x,
    ref,
    theta,
    bias,
    e_h,
    e_h_dot,
    force,
    drive,
):
    """One sample for n axes: writes force (n) and drive [theta1 drives, theta2 drives] (2n);
    returns whether all are finite. See CompiledPpcLaw.sample for the arguments."""
    k11, k12, k21, k22, phi1, phi2, eps1, eps2, l1, l2, r1, r2, m_ff = gains
    transform, adapt, feedforward, cancel_bias = flags
    n = force.size
    in1, in2 = np.empty(3), np.empty(6)
    finite = True
    for j in range(n):
        x1, x2, y_r, y_r_dot, y_r_ddot = x[j], x[n + j], ref[j], ref[n + j], ref[2 * n + j]
        th1, th2 = (theta[j], theta[n + j]) if adapt else (0.0, 0.0)
        e = x1 - y_r
        if transform:
            e_h2, e2 = e_h * e_h, e * e
            d = e_h2 - e2
            if d <= 0.0:
                d = math.nan
            inv_d2 = 1.0 / (d * d)
            z1 = e_h2 * e / d
            lam = e_h2 * (e_h2 + e2) * inv_d2
            psi = -2.0 * e_h * e2 * e * e_h_dot * inv_d2
        else:
            z1, lam, psi = e, 1.0, 0.0
        in1[0], in1[1], in1[2] = x1, y_r, y_r_dot
        s1 = _energy(in1, net1[0], net1[1], net1[2], net1[3])
        a1t = (
            k11 * _TWO_POW_M34 * _sig_half(z1)
            + (k12 / 4.0) * z1**3
            + z1 * lam**2 * th1 * s1 / (2.0 * l1)
            + psi
        )
        alpha1 = -z1 * a1t**2 / (phi1 * lam * math.sqrt(z1**2 * a1t**2 + eps1**2))
        if feedforward:
            alpha1 = alpha1 + y_r_dot
        z2 = x2 - alpha1
        in2[0], in2[1], in2[2], in2[3], in2[4], in2[5] = x1, x2, y_r, y_r_dot, lam, th1
        s2 = _energy(in2, net2[0], net2[1], net2[2], net2[3])
        a2t = k21 * _TWO_POW_M34 * _sig_half(z2) + (k22 / 4.0) * z2**3 + z2 * th2 * s2 / (2.0 * l2)
        u = -z2 * a2t**2 / (phi2 * math.sqrt(z2**2 * a2t**2 + eps2**2))
        if feedforward:
            u = u + y_r_ddot * m_ff
        if cancel_bias and bias.size > 0:
            u = u - bias[j] * m_ff
        force[j] = u
        if adapt:
            drive[j] = r1 / (2.0 * l1) * (z1 * lam) ** 2 * s1
            drive[n + j] = r2 / (2.0 * l2) * z2**2 * s2
        else:
            drive[j], drive[n + j] = 0.0, 0.0
        finite = finite and math.isfinite(u) and math.isfinite(drive[j] + drive[n + j])
    return finite


def _network(net):
    """A GaussianRbf's precomputed terms, as _energy reads them (one float array per term)."""
    low, inv_scale, centres_t, centre_norms = net.expansion_terms()
    return (low, inv_scale, np.ascontiguousarray(centres_t), centre_norms)


class CompiledPpcLaw:
    """PpcRbfnnLaw(config, variant).evaluate's force and drives, compiled; for the sampler."""

    def __init__(self, law):
        c = law.config
        self._gains = np.array(
            [c.K11, c.K12, c.K21, c.K22, c.phi_low_1, c.phi_low_2, c.eps1, c.eps2, c.l1, c.l2]
            + [c.r1, c.r2, feedforward_mass_kg(c)],
            dtype=float,
        )
        self._flags = np.array(
            [
                law.variant != "rbfnn-only",
                law.variant != "ppc-only",
                law.variant in FEEDFORWARD,
                law.variant == "ppc-ff-bias",
            ],
            dtype=np.bool_,
        )
        self._net1, self._net2 = _network(law.net1), _network(law.net2)
        self._no_bias = np.zeros(0)

    def sample(self, x, ref, theta, bias, e_h, e_h_dot, force, drive):
        """Writes the force (n, N) and the drives (2n, 1/s) of state x [x1 (m), x2 (m/s)],
        reference [y_r, y_r', y_r''] (m, m/s, m/s^2), estimates [theta1_hat (n), theta2_hat
        (n)] (their unit follows from the gains'), the bias estimate (n, m/s^2; None: none
        cancelled) and the corridor e_h (m), e_h' (m/s); returns whether every entry written is
        finite (False: some axis outside the corridor, or a non-finite input)."""
        return _law(
            self._gains,
            self._flags,
            self._net1,
            self._net2,
            x,
            ref,
            theta,
            self._no_bias if bias is None else bias,
            e_h,
            e_h_dot,
            force,
            drive,
        )
