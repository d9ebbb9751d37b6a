"""Halton centres and the Gaussian RBF basis energy S'S (paper 3, docs/model.md §4.3)."""

from fractions import Fraction

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.rbf import GaussianRbf, halton_centres

# The radical-inverse (van der Corput) sequences, index 1, 2, 3, ... written out by hand.
KNOWN_HALTON = {
    0: [
        Fraction(1, 2),
        Fraction(1, 4),
        Fraction(3, 4),
        Fraction(1, 8),
        Fraction(5, 8),
        Fraction(3, 8),
        Fraction(7, 8),
        Fraction(1, 16),
        Fraction(9, 16),
    ],
    1: [
        Fraction(1, 3),
        Fraction(2, 3),
        Fraction(1, 9),
        Fraction(4, 9),
        Fraction(7, 9),
        Fraction(2, 9),
        Fraction(5, 9),
        Fraction(8, 9),
        Fraction(1, 27),
    ],
    2: [
        Fraction(1, 5),
        Fraction(2, 5),
        Fraction(3, 5),
        Fraction(4, 5),
        Fraction(1, 25),
        Fraction(6, 25),
        Fraction(11, 25),
        Fraction(16, 25),
        Fraction(21, 25),
    ],
}


@pytest.mark.parametrize("column", [0, 1, 2])
def test_halton_first_values_are_the_known_sequence(column):
    """Bases 2, 3, 5 for the first three dimensions. The values are dyadic / triadic fractions
    built by a few float divisions and additions: rtol 1e-14 is round-off only."""
    centres = halton_centres(9, 3)
    expected = [float(f) for f in KNOWN_HALTON[column]]
    assert_allclose(centres[:, column], expected, rtol=1e-14)


def test_halton_prefix_property_and_shape():
    """More nodes extend the sequence, they do not change it (exact: same arithmetic)."""
    short, long = halton_centres(8, 6), halton_centres(256, 6)
    assert long.shape == (256, 6)
    assert_allclose(long[:8], short, rtol=0, atol=0)


@pytest.mark.parametrize("num, dim", [(8, 3), (256, 6), (1000, 12)])
def test_halton_in_unit_cube_and_distinct(num, dim):
    """All centres in [0, 1) (in fact (0, 1): index 0 is skipped) and all rows distinct."""
    c = halton_centres(num, dim)
    assert c.shape == (num, dim)
    assert np.all(c > 0.0) and np.all(c < 1.0)
    assert len(np.unique(c, axis=0)) == num
    # Low discrepancy along each axis: the mean of the first `num` points is 1/2 within
    # O(log(num) / num) (here bounded loosely by 2 / sqrt(num), much wider than Halton needs).
    assert_allclose(c.mean(axis=0), 0.5, atol=2.0 / np.sqrt(num))


@pytest.mark.parametrize("dim", [0, -1, 13])
def test_halton_rejects_bad_dimension(dim):
    with pytest.raises(ValueError):
        halton_centres(4, dim)


def direct_energy(X, centres, low, high, eta):
    """sum_i s_i(x)^2 with s_i = exp(-|x~ - v_i|^2 / (2 eta^2)), x~ = (x - low) / (high - low),
    by plain loops (independent of the package's broadcasting and of its folded exponent)."""
    out = []
    for x in np.atleast_2d(X):
        xn = [(x[j] - low[j]) / (high[j] - low[j]) for j in range(len(x))]
        total = 0.0
        for v in centres:
            d2 = sum((xn[j] - v[j]) ** 2 for j in range(len(x)))
            s = np.exp(-d2 / (2.0 * eta**2))
            total += s * s
        out.append(total)
    return np.array(out)


NETS = [
    # (num_nodes, low, high, width): the two nets of the default scenario, and a 2-D one.
    (8, [-12.0, -10.0, -0.7], [12.0, 10.0, 0.7], 0.5),
    (256, [-12.0, -1.0, -10.0, -0.7, 1.0, 0.0], [12.0, 1.0, 10.0, 0.7, 3.0, 0.3], 0.5),
    (16, [0.0, -1.0], [2.0, 1.0], 0.2),
]


@pytest.mark.parametrize("num_nodes, low, high, width", NETS)
def test_energy_matches_direct_loop_sum(num_nodes, low, high, width):
    """energy(X) against the loop sum, for 3 rows (axes) of random inputs inside and somewhat
    outside the box. Same maths, different summation order: rtol 1e-12."""
    rng = np.random.default_rng(1)
    low_a, high_a = np.array(low), np.array(high)
    X = low_a + (high_a - low_a) * rng.uniform(-0.2, 1.2, size=(3, len(low)))
    net = GaussianRbf(num_nodes, low, high, width=width)
    E = net.energy(X)
    assert E.shape == (3,)
    assert_allclose(
        E, direct_energy(X, halton_centres(num_nodes, len(low)), low, high, width), rtol=1e-12
    )


def test_energy_hand_value_single_node():
    """One node in 1-D: the centre is the Halton value 1/2. low = 0, high = 2, eta = 0.5,
    x = 1.5: x~ = 0.75, d2 = 0.0625, s = exp(-0.0625 / 0.5) = exp(-0.125), s^2 = exp(-0.25).
    Round-off only: rtol 1e-14."""
    net = GaussianRbf(1, [0.0], [2.0], width=0.5)
    assert_allclose(net.energy(np.array([[1.5]])), [np.exp(-0.25)], rtol=1e-14)
    # At the centre itself (x = 1): s = 1 exactly.
    assert_allclose(net.energy(np.array([[1.0]])), [1.0], rtol=1e-15)


@pytest.mark.parametrize("num_nodes, low, high, width", NETS)
def test_energy_in_zero_num_nodes(num_nodes, low, high, width):
    """0 < S'S <= l for inputs in the box (each s_i in (0, 1]); a very wide basis gives every
    s_i -> 1, so S'S -> l (eta = 1e4 in unit-box units: 1 - s_i^2 <= dim / eta^2 ~ 1e-7, so
    rtol 1e-6)."""
    rng = np.random.default_rng(2)
    low_a, high_a = np.array(low), np.array(high)
    X = low_a + (high_a - low_a) * rng.uniform(0.0, 1.0, size=(50, len(low)))
    E = GaussianRbf(num_nodes, low, high, width=width).energy(X)
    assert np.all(E > 0.0) and np.all(E <= num_nodes)
    wide = GaussianRbf(num_nodes, low, high, width=1e4).energy(X)
    assert_allclose(wide, num_nodes, rtol=1e-6)


def test_energy_vectorised_over_rows():
    """Each row's energy is that row's energy computed alone. The matrix product may sum in
    another order for 4 rows than for 1 (BLAS kernels), so round-off only: rtol 1e-12."""
    num_nodes, low, high, width = NETS[1]
    net = GaussianRbf(num_nodes, low, high, width=width)
    rng = np.random.default_rng(3)
    X = rng.uniform(-5.0, 5.0, size=(4, 6))
    E = net.energy(X)
    assert E.shape == (4,)
    for k in range(4):
        assert_allclose(E[k], net.energy(X[k : k + 1])[0], rtol=1e-12)
