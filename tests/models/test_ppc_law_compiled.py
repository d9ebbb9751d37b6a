"""The compiled law against the numpy reference it copies (models/ppc_law.py, itself checked term
by term against hand arithmetic in test_ppc_law.py).

Two configurations: the distinct gains of test_ppc_law (no two equal, so a gain read in the
wrong slot moves the result by far more than the tolerance) and paper-orbit's resolved law
(256 nodes in six dimensions, the networks the runs fly). The two implementations perform the
same operations but sum the distance terms in another order and call another exp, so they agree
to round-off, not to the bit: the dot products (a BLAS product in numpy, a loop here) and the
sums over the nodes run in other orders. The exponent of a basis is |X^|^2 - 2 X^.v^ + |v^|^2
in units of the width; with inputs beyond their box its terms reach some hundreds, so its
round-off (a few hundred x 2.2e-16 absolute) is the relative error of exp and of the energies,
and the law's subtractions (z2 = x2 - alpha1, the feed-forward sums) can amplify it. rtol 1e-12
is a margin over the largest gap seen on this machine (1.1e-13, on a drive of 1e-126, an
exponent near 290), not a bound.
"""

import dataclasses as dc

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.ppc_law import FEEDFORWARD, PPC_FAMILY, PpcRbfnnLaw
from ppc_drake.models.ppc_law_compiled import CompiledPpcLaw
from ppc_drake.models.prescribed_performance import prescribed_bound, prescribed_bound_rate
from ppc_drake.scenario import load_scenario
from ppc_drake.systems.ppc_rbfnn_sampler import PpcRbfnnSampler
from tests.models.test_ppc_law import CONFIG

RTOL = 1e-12
CONFIGS = {
    "distinct-gains": dc.replace(CONFIG, feedforward_mass_kg=3.7),
    "paper-orbit": load_scenario("paper-orbit").resolved_ppc(),
}


def _inputs(config, n, rng, reach=0.9):
    """Random law inputs for n axes, errors within reach x e_h and network inputs in their
    boxes (some beyond, where the bases are small but not zero)."""
    e_h, e_h_dot = 0.8, -0.013
    low1, high1 = np.array(config.rbf1_low), np.array(config.rbf1_high)
    low2, high2 = np.array(config.rbf2_low), np.array(config.rbf2_high)
    y_r = rng.uniform(low1[1], high1[1], n)
    return dict(
        x1=y_r + rng.uniform(-reach, reach, n) * e_h,
        x2=rng.uniform(low2[1], high2[1], n) * 1.2,
        y_r=y_r,
        y_r_dot=rng.uniform(low1[2], high1[2], n),
        e_h=e_h,
        e_h_dot=e_h_dot,
        theta1_hat=rng.uniform(0.0, high2[5], n),
        theta2_hat=rng.uniform(0.0, 2.0, n),
        y_r_ddot=rng.normal(0.0, 0.01, n),
        bias_acceleration=rng.normal(0.0, 0.003, n),
    )


def _compiled(law, inputs):
    """(finite, force, drive) of the compiled law on the reference's keyword inputs."""
    n = inputs["x1"].size
    force, drive = np.full(n, -1.0), np.full(2 * n, -1.0)
    finite = CompiledPpcLaw(law).sample(
        np.concatenate([inputs["x1"], inputs["x2"]]),
        np.concatenate([inputs["y_r"], inputs["y_r_dot"], inputs["y_r_ddot"]]),
        np.concatenate([inputs["theta1_hat"], inputs["theta2_hat"]]),
        inputs["bias_acceleration"],
        inputs["e_h"],
        inputs["e_h_dot"],
        force,
        drive,
    )
    return finite, force, drive


@pytest.mark.parametrize("config_name", CONFIGS)
@pytest.mark.parametrize("variant", PPC_FAMILY)
@pytest.mark.parametrize("n", [1, 3, 75])
def test_the_compiled_law_is_the_numpy_law(config_name, variant, n):
    law = PpcRbfnnLaw(CONFIGS[config_name], variant)
    rng = np.random.default_rng([n, PPC_FAMILY.index(variant)])
    for _ in range(5):
        inputs = _inputs(law.config, n, rng)
        reference = law.evaluate(**inputs)
        finite, force, drive = _compiled(law, inputs)
        assert finite
        assert_allclose(force, reference.force_n, rtol=RTOL, atol=0.0)
        assert_allclose(drive[:n], reference.theta1_drive, rtol=RTOL, atol=0.0)
        assert_allclose(drive[n:], reference.theta2_drive, rtol=RTOL, atol=0.0)


def test_the_variants_differ_where_the_reference_says_they_do():
    """The flags reach the arithmetic: each variant's force differs from the paper law's by what
    the reference says (a flag read in the wrong slot would make two variants equal)."""
    inputs = _inputs(CONFIGS["distinct-gains"], 3, np.random.default_rng(7))
    forces = {
        v: _compiled(PpcRbfnnLaw(CONFIGS["distinct-gains"], v), inputs)[1] for v in PPC_FAMILY
    }
    for v in PPC_FAMILY:
        if v != "ppc":
            assert np.all(np.abs(forces[v] - forces["ppc"]) > 1e-6), v
    # The bias enters ppc-ff-bias alone, through the feed-forward mass.
    assert_allclose(
        forces["ppc-ff"] - forces["ppc-ff-bias"],
        inputs["bias_acceleration"] * 3.7,
        rtol=1e-9,
    )
    assert set(FEEDFORWARD) <= set(forces)


def test_without_a_bias_estimate_nothing_is_cancelled():
    law = PpcRbfnnLaw(CONFIGS["distinct-gains"], "ppc-ff-bias")
    inputs = _inputs(law.config, 3, np.random.default_rng(3))
    no_bias = {**inputs, "bias_acceleration": None}
    _, force, _ = _compiled(law, no_bias)
    assert_allclose(force, law.evaluate(**no_bias).force_n, rtol=RTOL, atol=0.0)
    assert_allclose(force, _compiled(PpcRbfnnLaw(law.config, "ppc-ff"), inputs)[1], rtol=RTOL)


@pytest.mark.parametrize("variant", [v for v in PPC_FAMILY if v != "rbfnn-only"])
def test_a_sample_outside_the_corridor_is_not_finite_on_that_axis_only(variant):
    law = PpcRbfnnLaw(CONFIGS["paper-orbit"], variant)
    inputs = _inputs(law.config, 3, np.random.default_rng(11))
    inputs["x1"][1] = inputs["y_r"][1] + 1.01 * inputs["e_h"]
    finite, force, drive = _compiled(law, inputs)
    reference = law.evaluate(**inputs)
    assert not finite
    assert np.isnan(force[1]) and np.isnan(reference.force_n[1])
    keep = [0, 2]
    assert_allclose(force[keep], reference.force_n[keep], rtol=RTOL, atol=0.0)
    assert_allclose(
        drive[[0, 2, 3, 5]],
        np.concatenate([reference.theta1_drive[keep], reference.theta2_drive[keep]]),
        rtol=RTOL,
        atol=0.0,
    )


def test_rbfnn_only_knows_no_corridor_so_outside_it_stays_finite():
    law = PpcRbfnnLaw(CONFIGS["paper-orbit"], "rbfnn-only")
    inputs = _inputs(law.config, 3, np.random.default_rng(11))
    inputs["x1"][1] = inputs["y_r"][1] + 1.01 * inputs["e_h"]
    finite, force, drive = _compiled(law, inputs)
    reference = law.evaluate(**inputs)
    assert finite
    assert_allclose(force, reference.force_n, rtol=RTOL, atol=0.0)
    assert_allclose(drive[3:], reference.theta2_drive, rtol=RTOL, atol=0.0)


@pytest.mark.parametrize("variant", ["ppc", "ppc-ff-bias"])
def test_the_sampler_feeds_its_ports_to_the_law_in_their_places(variant):
    """The sampler's update against the numpy law on the same port values: a port read into
    another's place (state and theta_hat are both 2n long) moves the held force and drives."""
    scenario = load_scenario("paper-orbit")
    config, n, t = scenario.resolved_ppc(), 3, 12.5
    sampler = PpcRbfnnSampler(
        ppc_config=config,
        bound_config=scenario.bound,
        n_axes=n,
        period_s=scenario.control_period_s,
        variant=variant,
    )
    inputs = _inputs(config, n, np.random.default_rng(5))
    inputs["e_h"] = prescribed_bound(t, scenario.bound)
    inputs["e_h_dot"] = prescribed_bound_rate(t, scenario.bound)
    inputs["x1"] = inputs["y_r"] + 0.5 * inputs["e_h"] * np.array([0.9, -0.4, 0.2])
    context = sampler.CreateDefaultContext()
    context.SetTime(t)
    ports = {
        "state": np.concatenate([inputs["x1"], inputs["x2"]]),
        "reference": np.concatenate([inputs["y_r"], inputs["y_r_dot"], inputs["y_r_ddot"]]),
        "theta_hat": np.concatenate([inputs["theta1_hat"], inputs["theta2_hat"]]),
    }
    if variant == "ppc-ff-bias":
        ports["bias_acceleration"] = inputs["bias_acceleration"]
    else:
        inputs["bias_acceleration"] = None
    for name, value in ports.items():
        sampler.GetInputPort(name).FixValue(context, value)
    held = sampler.EvalUniquePeriodicDiscreteUpdate(context)
    reference = PpcRbfnnLaw(config, variant).evaluate(**inputs)
    assert_allclose(held.get_value(0), reference.force_n, rtol=RTOL, atol=0.0)
    assert_allclose(
        held.get_value(1),
        np.concatenate([reference.theta1_drive, reference.theta2_drive]),
        rtol=RTOL,
        atol=0.0,
    )
