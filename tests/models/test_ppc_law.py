"""The PPC-RBFNN law of paper 3, term by term, against arithmetic written out here from
docs/model.md §4.

Truth: `hand()` below re-derives every quantity of docs/model.md §4 in plain Python floats with
`math`; it shares no code with the package. The RBF energies S1'S1 and S2'S2 are replaced by stubs
whose values are a simple known function of the network input (`_S1`, `_S2`), so the law can be
checked exactly, and the stubs record the inputs X1, X2 the law feeds them. One test uses the real
networks with 1 and 2 nodes, whose energy is also worked out by hand.

Every gain has a distinct value (CONFIG), phi_low_1 != 1, e_h' != 0 (so Psi matters) and
theta_hat != 0, so swapping two gains, dropping Psi or a 2^(-3/4) factor, or using l1 for l2
changes the outputs far beyond the tolerances. The law is a few dozen float operations on O(1)
numbers: rtol 1e-12 is round-off only (the one inversion below is rtol 1e-9, see there).

Not observable directly: alpha1_t, alpha1 and alpha2_t are not outputs. alpha1 = x2 - z2 exactly;
|alpha1_t| and |alpha2_t| are recovered by inverting alpha1 = -z1 a^2 / (phi lam sqrt(z1^2 a^2 +
eps^2)) (and the same for u), a quadratic in a^2. Their signs never reach the outputs.
"""

import dataclasses as dc
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from ppc_drake.models.ppc_law import PpcRbfnnLaw
from ppc_drake.scenario.schema import PpcRbfnn

RTOL = 1e-12
TWO_POW_M34 = 2.0**-0.75  # 0.5946035575013605

# Distinct gains: no two are equal, none is 1 (phi_low_1 = 1 would hide a dropped phi_low_1).
CONFIG = PpcRbfnn(
    K11=1.3,
    K12=0.37,
    K21=0.71,
    K22=0.23,
    eps1=0.45,
    eps2=0.83,
    r1=0.017,
    r2=0.029,
    l1=3,
    l2=7,
    phi_low_1=1.7,
    phi_low_2=0.41,
    rbf1_low=[-13.5, -10.0, -0.7],
    rbf1_high=[13.5, 10.0, 0.7],
    rbf2_low=[-13.5, -5.5, -10.0, -0.7, 1.0, 0.0],
    rbf2_high=[13.5, 5.5, 10.0, 0.7, 1.5, 0.2],
)

# Stub energies: S(X) = c + (w . X)^2, positive and not symmetric in the inputs, so an input
# fed in the wrong slot changes the value.
_W1 = (0.11, -0.07, 0.29)
_W2 = (0.05, -0.13, 0.08, 0.21, -0.17, 0.31)


def _S1(X1):
    return 0.6 + sum(w * x for w, x in zip(_W1, X1)) ** 2


def _S2(X2):
    return 0.9 + sum(w * x for w, x in zip(_W2, X2)) ** 2


def sig(z):
    """sign(z) |z|^(1/2)."""
    return math.copysign(math.sqrt(abs(z)), z)


def hand(c, x1, x2, y_r, y_r_dot, e_h, e_h_dot, th1, th2, S1=_S1, S2=_S2, variant="ppc"):
    """docs/model.md §4 for one axis, in floats. S1, S2: functions of the network inputs X1, X2.

    variant: the paper's ablations (docs/model.md §4.4) as the README defines them: "ppc-only" takes
    theta_hat = 0 and adapts nothing; "rbfnn-only" drops the transformation (z1 = e, lam = 1,
    Psi = 0)."""
    e = x1 - y_r
    D = e_h**2 - e**2
    z1 = e_h**2 * e / D
    lam = e_h**2 * (e_h**2 + e**2) / D**2
    psi = -2.0 * e_h * e**3 * e_h_dot / D**2
    if variant == "rbfnn-only":
        z1, lam, psi = e, 1.0, 0.0
    if variant == "ppc-only":
        th1 = th2 = 0.0
    s1 = S1([x1, y_r, y_r_dot])
    a1t_terms = (
        c.K11 * TWO_POW_M34 * sig(z1),
        (c.K12 / 4.0) * z1**3,
        z1 * lam**2 * th1 * s1 / (2.0 * c.l1),
        psi,
    )
    a1t = sum(a1t_terms)
    alpha1 = -z1 * a1t**2 / (c.phi_low_1 * lam * math.sqrt(z1**2 * a1t**2 + c.eps1**2))
    z2 = x2 - alpha1
    s2 = S2([x1, x2, y_r, y_r_dot, lam, th1])
    a2t_terms = (c.K21 * TWO_POW_M34 * sig(z2), (c.K22 / 4.0) * z2**3, z2 * th2 * s2 / (2.0 * c.l2))
    a2t = sum(a2t_terms)
    u = -z2 * a2t**2 / (c.phi_low_2 * math.sqrt(z2**2 * a2t**2 + c.eps2**2))
    adapt = 0.0 if variant == "ppc-only" else 1.0
    return dict(
        e=e,
        z1=z1,
        lam=lam,
        psi=psi,
        s1=s1,
        a1t=a1t,
        a1t_terms=a1t_terms,
        alpha1=alpha1,
        z2=z2,
        s2=s2,
        a2t=a2t,
        a2t_terms=a2t_terms,
        u=u,
        drive1=adapt * c.r1 / (2.0 * c.l1) * (z1 * lam) ** 2 * s1,
        drive2=adapt * c.r2 / (2.0 * c.l2) * z2**2 * s2,
    )


class _Stub:
    """Stands in for GaussianRbf.energy: rows of X -> energy(row); records every X it is given."""

    def __init__(self, fn):
        self.fn, self.calls = fn, []

    def __call__(self, X):
        X = np.asarray(X, dtype=float)
        self.calls.append(X.copy())
        return np.array([self.fn(list(row)) for row in X])


def stubbed_law(config=CONFIG, variant="ppc"):
    law = PpcRbfnnLaw(config, variant)
    law.net1.energy = _Stub(_S1)
    law.net2.energy = _Stub(_S2)
    return law


# Each case: 3 axes of (x1, x2, y_r, y_r_dot, theta1_hat, theta2_hat), one (e_h, e_h_dot).
# The errors e = x1 - y_r are of both signs and up to 0.85 e_h (where Psi is large); x2 is
# chosen so that z2 = x2 - alpha1 takes both signs for both signs of e (checked below).
CASES = {
    "shrinking": dict(
        x1=[1.1, -3.0, 4.2],
        x2=[0.9, -0.2, 0.3],
        y_r=[0.3, -2.1, 2.9],
        y_r_dot=[0.12, -0.31, 0.05],
        e_h=2.0,
        e_h_dot=-0.6,
        th1=[0.2, 0.35, 0.07],
        th2=[0.1, 0.45, 0.6],
    ),
    "near_bound": dict(
        x1=[-0.55, 7.2, -1.0],
        x2=[-1.2, 4.0, 0.15],
        y_r=[0.6, 6.0, -1.4],
        y_r_dot=[-0.4, 0.25, 0.6],
        e_h=1.35,
        e_h_dot=-0.9,
        th1=[0.15, 0.05, 0.3],
        th2=[0.25, 0.8, 0.12],
    ),
    "widening": dict(
        x1=[-2.2, 0.4, 10.1],
        x2=[0.5, -0.05, -3.0],
        y_r=[-1.5, 1.1, 8.6],
        y_r_dot=[0.7, -0.15, 0.33],
        e_h=3.1,
        e_h_dot=0.45,
        th1=[0.4, 0.11, 0.22],
        th2=[0.05, 0.3, 0.9],
    ),
}


def _axes(case):
    n = len(case["x1"])
    return [
        dict(
            x1=case["x1"][i],
            x2=case["x2"][i],
            y_r=case["y_r"][i],
            y_r_dot=case["y_r_dot"][i],
            e_h=case["e_h"],
            e_h_dot=case["e_h_dot"],
            th1=case["th1"][i],
            th2=case["th2"][i],
        )
        for i in range(n)
    ]


def _evaluate(law, case):
    a = {k: np.asarray(v, dtype=float) if isinstance(v, list) else v for k, v in case.items()}
    return law.evaluate(
        x1=a["x1"],
        x2=a["x2"],
        y_r=a["y_r"],
        y_r_dot=a["y_r_dot"],
        e_h=a["e_h"],
        e_h_dot=a["e_h_dot"],
        theta1_hat=a["th1"],
        theta2_hat=a["th2"],
    )


def _hands(case, config=CONFIG, **kw):
    return [hand(config, **ax, **kw) for ax in _axes(case)]


def _implied_abs_gain(out, z, phi_scale, eps):
    """|a| from out = -z a^2 / (phi_scale sqrt(z^2 a^2 + eps^2)).

    With q = -out phi_scale / z = A / sqrt(z^2 A + eps^2), A = a^2 solves A^2 - q^2 z^2 A -
    q^2 eps^2 = 0. The square roots lose at most a few ulps times the condition number of the
    root (~ 1 here): rtol 1e-9 on the result is generous.
    """
    q = -out * phi_scale / z
    A = 0.5 * (q**2 * z**2 + math.sqrt(q**4 * z**4 + 4.0 * q**2 * eps**2))
    return math.sqrt(A)


CASE_IDS = sorted(CASES)


def test_cases_cover_both_signs_of_e_and_z2_and_psi_matters():
    """Precondition of the tests below, from the hand values alone: all four sign combinations
    of (e, z2) occur, Psi is a sizeable share of alpha1_t, and the theta terms are not tiny."""
    signs = set()
    for name in CASE_IDS:
        for h in _hands(CASES[name]):
            signs.add((h["e"] > 0, h["z2"] > 0))
            assert abs(h["psi"]) > 0.01 * sum(abs(t) for t in h["a1t_terms"])
            assert abs(h["a1t_terms"][2]) > 1e-3 * sum(abs(t) for t in h["a1t_terms"])
            assert abs(h["a2t_terms"][2]) > 1e-3 * sum(abs(t) for t in h["a2t_terms"])
    assert signs == {(True, True), (True, False), (False, True), (False, False)}


@pytest.mark.parametrize("name", CASE_IDS)
def test_z1(name):
    """z1 = e_h^2 e / (e_h^2 - e^2)."""
    out = _evaluate(stubbed_law(), CASES[name])
    assert_allclose(out.z1, [h["z1"] for h in _hands(CASES[name])], rtol=RTOL)


@pytest.mark.parametrize("name", CASE_IDS)
def test_alpha1_t(name):
    """|alpha1_t| = |K11 2^-3/4 sig(z1) + K12/4 z1^3 + z1 lam^2 theta1_hat S1'S1/(2 l1) + Psi|,
    recovered from alpha1 = x2 - z2 (see the module docstring)."""
    case = CASES[name]
    out = _evaluate(stubbed_law(), case)
    for i, h in enumerate(_hands(case)):
        alpha1 = case["x2"][i] - float(out.z2[i])
        implied = _implied_abs_gain(alpha1, h["z1"], CONFIG.phi_low_1 * h["lam"], CONFIG.eps1)
        assert implied == pytest.approx(abs(h["a1t"]), rel=1e-9), f"axis {i}"


@pytest.mark.parametrize("name", CASE_IDS)
def test_alpha1_and_z2(name):
    """alpha1 = -z1 a1t^2 / (phi_low_1 lam sqrt(z1^2 a1t^2 + eps1^2)) and z2 = x2 - alpha1."""
    case = CASES[name]
    out = _evaluate(stubbed_law(), case)
    hands = _hands(case)
    assert_allclose(out.z2, [h["z2"] for h in hands], rtol=RTOL)
    assert_allclose(np.asarray(case["x2"]) - out.z2, [h["alpha1"] for h in hands], rtol=1e-11)


@pytest.mark.parametrize("name", CASE_IDS)
def test_alpha2_t(name):
    """|alpha2_t| = |K21 2^-3/4 sig(z2) + K22/4 z2^3 + z2 theta2_hat S2'S2/(2 l2)|, recovered
    from u."""
    case = CASES[name]
    out = _evaluate(stubbed_law(), case)
    for i, h in enumerate(_hands(case)):
        implied = _implied_abs_gain(float(out.force_n[i]), h["z2"], CONFIG.phi_low_2, CONFIG.eps2)
        assert implied == pytest.approx(abs(h["a2t"]), rel=1e-9), f"axis {i}"


@pytest.mark.parametrize("name", CASE_IDS)
def test_force(name):
    """u = -z2 a2t^2 / (phi_low_2 sqrt(z2^2 a2t^2 + eps2^2)), and its sign is -sign(z2)."""
    out = _evaluate(stubbed_law(), CASES[name])
    hands = _hands(CASES[name])
    assert_allclose(out.force_n, [h["u"] for h in hands], rtol=RTOL)
    assert_array_equal(np.sign(out.force_n), [-math.copysign(1.0, h["z2"]) for h in hands])


@pytest.mark.parametrize("name", CASE_IDS)
def test_theta_drives(name):
    """theta1_drive = r1/(2 l1) (z1 lam)^2 S1'S1, theta2_drive = r2/(2 l2) z2^2 S2'S2."""
    out = _evaluate(stubbed_law(), CASES[name])
    hands = _hands(CASES[name])
    assert_allclose(out.theta1_drive, [h["drive1"] for h in hands], rtol=RTOL)
    assert_allclose(out.theta2_drive, [h["drive2"] for h in hands], rtol=RTOL)


@pytest.mark.parametrize("name", CASE_IDS)
def test_network_inputs(name):
    """X1 = [x1, y_r, y_r'] and X2 = [x1, x2, y_r, y_r', lam, theta1_hat], one row per axis."""
    case = CASES[name]
    law = stubbed_law()
    _evaluate(law, case)
    (X1,), (X2,) = law.net1.energy.calls, law.net2.energy.calls
    hands = _hands(case)
    assert_allclose(X1, np.array([case["x1"], case["y_r"], case["y_r_dot"]]).T, rtol=0)
    assert_allclose(
        X2,
        np.array(
            [
                case["x1"],
                case["x2"],
                case["y_r"],
                case["y_r_dot"],
                [h["lam"] for h in hands],
                case["th1"],
            ]
        ).T,
        rtol=RTOL,
    )


# --- Each term of alpha1_t and alpha2_t alone: all other gains / estimates / e_h' zero. ---
# A term's coefficient is then checked on its own, so a wrong factor cannot be compensated by
# another term. The point: the "shrinking" case.
_ZERO_A1 = dict(K11=0.0, K12=0.0)
_ZERO_A2 = dict(K21=0.0, K22=0.0)
A1_TERMS = {  # term index in hand()["a1t_terms"] -> (config changes, input changes)
    0: (dict(K12=0.0), dict(th1=[0.0] * 3, e_h_dot=0.0)),
    1: (dict(K11=0.0), dict(th1=[0.0] * 3, e_h_dot=0.0)),
    2: (_ZERO_A1, dict(e_h_dot=0.0)),
    3: (_ZERO_A1, dict(th1=[0.0] * 3)),
}
A2_TERMS = {
    0: (dict(K22=0.0), dict(th2=[0.0] * 3)),
    1: (dict(K21=0.0), dict(th2=[0.0] * 3)),
    2: (_ZERO_A2, {}),
}


@pytest.mark.parametrize("term", sorted(A1_TERMS))
def test_each_alpha1_t_term_alone(term):
    cfg_changes, input_changes = A1_TERMS[term]
    config = dc.replace(CONFIG, **cfg_changes)
    case = {**CASES["shrinking"], **input_changes}
    out = _evaluate(stubbed_law(config), case)
    for i, h in enumerate(_hands(case, config)):
        others = [t for k, t in enumerate(h["a1t_terms"]) if k != term]
        assert others == [0.0] * 3 and h["a1t_terms"][term] != 0.0
        alpha1 = case["x2"][i] - float(out.z2[i])
        implied = _implied_abs_gain(alpha1, h["z1"], config.phi_low_1 * h["lam"], config.eps1)
        assert implied == pytest.approx(abs(h["a1t_terms"][term]), rel=1e-9), f"axis {i}"
        assert float(out.z2[i]) == pytest.approx(h["z2"], rel=RTOL)


@pytest.mark.parametrize("term", sorted(A2_TERMS))
def test_each_alpha2_t_term_alone(term):
    cfg_changes, input_changes = A2_TERMS[term]
    config = dc.replace(CONFIG, **cfg_changes)
    case = {**CASES["near_bound"], **input_changes}
    out = _evaluate(stubbed_law(config), case)
    for i, h in enumerate(_hands(case, config)):
        others = [t for k, t in enumerate(h["a2t_terms"]) if k != term]
        assert others == [0.0] * 2 and h["a2t_terms"][term] != 0.0
        implied = _implied_abs_gain(float(out.force_n[i]), h["z2"], config.phi_low_2, config.eps2)
        assert implied == pytest.approx(abs(h["a2t_terms"][term]), rel=1e-9), f"axis {i}"
        assert float(out.force_n[i]) == pytest.approx(h["u"], rel=RTOL)


# --- Limits ---


def test_zero_error_gives_zero_alpha1():
    """e = 0: z1 = 0, lam = 1, Psi = 0 whatever e_h', so alpha1_t = 0 and alpha1 = 0 exactly:
    z2 = x2, theta1_drive = 0, and u is the hand value with z2 = x2."""
    case = {**CASES["shrinking"], "x1": [0.3, -2.1, 2.9]}  # = y_r
    out = _evaluate(stubbed_law(), case)
    assert_array_equal(out.z1, 0.0)
    assert_array_equal(out.z2, case["x2"])
    assert_array_equal(out.theta1_drive, 0.0)
    hands = _hands(case)
    for h in hands:
        assert h["lam"] == 1.0 and h["a1t"] == 0.0 and h["alpha1"] == 0.0
    assert_allclose(out.force_n, [h["u"] for h in hands], rtol=RTOL)


@pytest.mark.parametrize("name", CASE_IDS)
def test_tiny_eps_limits(name):
    """eps -> 0: u -> -sign(z2) |alpha2_t| / phi_low_2 and alpha1 -> -sign(z1) |alpha1_t| /
    (phi_low_1 lam). With eps = 1e-9 the relative gap is eps^2 / (2 z^2 a^2) ~ 1e-18."""
    config = dc.replace(CONFIG, eps1=1e-9, eps2=1e-9)
    case = CASES[name]
    out = _evaluate(stubbed_law(config), case)
    for i, h in enumerate(_hands(case, config)):
        alpha1 = -math.copysign(1.0, h["z1"]) * abs(h["a1t"]) / (config.phi_low_1 * h["lam"])
        assert case["x2"][i] - float(out.z2[i]) == pytest.approx(alpha1, rel=1e-11), f"axis {i}"
        z2 = case["x2"][i] - alpha1
        u = -math.copysign(1.0, z2) * abs(h["a2t"]) / config.phi_low_2
        assert float(out.force_n[i]) == pytest.approx(u, rel=1e-11), f"axis {i}"


@pytest.mark.parametrize("name", CASE_IDS)
def test_three_axes_equal_three_single_axis_evaluations(name):
    """With the real networks (8 and 256 nodes): the vectorised law is the per-axis law. The
    energy is one matrix product whose summation order may differ with the row count: rtol
    1e-12."""
    law = PpcRbfnnLaw(CONFIG)
    case = CASES[name]
    out = _evaluate(law, case)
    for i, ax in enumerate(_axes(case)):
        one = {k: ([v] if k not in ("e_h", "e_h_dot") else v) for k, v in ax.items()}
        single = _evaluate(law, one)
        for field in ("force_n", "theta1_drive", "theta2_drive", "z1", "z2"):
            value = getattr(single, field)
            assert value.shape == (1,)
            assert_allclose(getattr(out, field)[i], value[0], rtol=RTOL, err_msg=field)


def test_real_networks_with_one_and_two_nodes():
    """The law with its own GaussianRbf nets of 1 and 2 nodes. Halton nodes 1 and 2 are the
    radical inverses of 1 and 2 in bases 2, 3, 5, 7, 11, 13: (1/2, 1/3, 1/5, ...) and
    (1/4, 2/3, 2/5, 2/7, 2/11, 2/13). S'S = sum_i s_i^2 = sum_i exp(-|X~ - v_i|^2 / eta^2) with
    X~ = (X - low) / (high - low)."""
    # lam reaches ~40 near the bound: its normalisation range is widened so no energy underflows.
    config = dc.replace(
        CONFIG,
        l1=1,
        l2=2,
        rbf_width=1.5,
        rbf2_low=[-12.0, -1.0, -10.0, -0.7, 1.0, 0.0],
        rbf2_high=[12.0, 1.0, 10.0, 0.7, 30.0, 0.5],
    )
    law = PpcRbfnnLaw(config)
    bases = (2, 3, 5, 7, 11, 13)
    v1 = [[1.0 / b for b in bases[:3]]]
    v2 = [[1.0 / b for b in bases], [0.25] + [2.0 / b for b in bases[1:]]]
    assert_allclose(law.net1.centres, v1, rtol=1e-15)  # precondition on the node layout
    assert_allclose(law.net2.centres, v2, rtol=1e-15)

    def energy(centres, low, high):
        def S(X):
            Xn = [(x - lo) / (hi - lo) for x, lo, hi in zip(X, low, high)]
            return sum(
                math.exp(-sum((a - b) ** 2 for a, b in zip(Xn, v)) / config.rbf_width**2)
                for v in centres
            )

        return S

    S1 = energy(v1, config.rbf1_low, config.rbf1_high)
    S2 = energy(v2, config.rbf2_low, config.rbf2_high)
    for name in CASE_IDS:
        case = CASES[name]
        out = _evaluate(law, case)
        hands = _hands(case, config, S1=S1, S2=S2)
        assert all(1e-6 < h["s1"] <= 1.0 and 1e-6 < h["s2"] <= 2.0 for h in hands)
        assert_allclose(out.force_n, [h["u"] for h in hands], rtol=1e-11)
        assert_allclose(out.theta1_drive, [h["drive1"] for h in hands], rtol=1e-11)
        assert_allclose(out.theta2_drive, [h["drive2"] for h in hands], rtol=1e-11)


@pytest.mark.parametrize("law_maker", [stubbed_law, PpcRbfnnLaw], ids=["stub_nets", "real_nets"])
def test_outside_the_corridor_is_nan(law_maker):
    """|e| >= e_h (beyond it, and exactly on it) makes every output of that axis NaN; the axes
    inside the corridor are unaffected."""
    case = {**CASES["shrinking"], "x1": [1.1, 0.3 + 2.5, -2.1 - 2.0]}  # e = 0.8, 2.5 > e_h, -e_h
    law = law_maker(CONFIG) if law_maker is PpcRbfnnLaw else law_maker()
    out = _evaluate(law, case)
    inside = hand(CONFIG, **_axes(case)[0]) if law_maker is stubbed_law else None
    for field in ("force_n", "theta1_drive", "theta2_drive", "z1", "z2"):
        value = getattr(out, field)
        assert np.isnan(value[1]) and np.isnan(value[2]), field
        assert np.isfinite(value[0]), field
    if inside is not None:
        assert float(out.force_n[0]) == pytest.approx(inside["u"], rel=RTOL)
    single = _evaluate(law, {k: (v[1:2] if isinstance(v, list) else v) for k, v in case.items()})
    assert np.isnan(single.force_n).all() and np.isnan(single.z2).all()


@pytest.mark.parametrize("variant", ["ppc-only", "rbfnn-only"])
@pytest.mark.parametrize("name", CASE_IDS)
def test_ablations_against_hand_values(name, variant):
    """The two ablations behind the report's ablation verdicts, term by term: force, z1, z2,
    drives and what the second network is fed (lam = 1 for rbfnn-only, theta1 = 0 for
    ppc-only), against the hand derivation with the ablation's substitutions."""
    law = stubbed_law(variant=variant)
    out = _evaluate(law, CASES[name])
    hands = [hand(CONFIG, **ax, variant=variant) for ax in _axes(CASES[name])]
    assert_allclose(out.force_n, [h["u"] for h in hands], rtol=RTOL)
    assert_allclose(out.z1, [h["z1"] for h in hands], rtol=RTOL)
    assert_allclose(out.z2, [h["z2"] for h in hands], rtol=RTOL)
    assert_allclose(out.theta1_drive, [h["drive1"] for h in hands], rtol=RTOL, atol=0)
    assert_allclose(out.theta2_drive, [h["drive2"] for h in hands], rtol=RTOL, atol=0)
    X2 = law.net2.energy.calls[-1]
    if variant == "rbfnn-only":
        assert_array_equal(X2[:, 4], 1.0)
    else:
        assert_array_equal(X2[:, 5], 0.0)
    # And they differ from the full law on these cases (an ablation that is the law is no test).
    full = _evaluate(stubbed_law(), CASES[name])
    assert np.all(np.abs(out.force_n - full.force_n) > 1e-6 * np.abs(full.force_n))
