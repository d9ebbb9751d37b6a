"""The towed truss (docs/model.md §8): a uniform Euler-Bernoulli beam clamped to the tug, in numpy.

Boundary condition: clamped at the root (the adhesion mechanism holds it rigidly and the tug's
attitude is held), free at the tip. The truss bends in the two directions normal to its axis and
is rigid along it (its axial modes are sqrt(E A / (rho L^2)) ~ tens of Hz, far above the control).

Modal data come from the assumed-modes (Rayleigh-Ritz) method on the closed-form cantilever
eigenfunctions: with no attached masses the basis functions are the exact modes, so the
frequencies are the closed-form ones; attached masses (subsystems on the truss, as points) couple
them, and the method gives their modes from above, converging with the basis size.

Coupled model: generalized coordinates g = [p (3, the root = tug position), q_1 (r modes in the
first bending direction), q_2 (r, the second)]. Every mass element at distance x from the root
sits at P = p + x a + sum_d e_d psi(x)^T q_d = J(x) g + x a, so with the mass points (the tug at
x = 0, quadrature points of the beam, the attached masses) the mass matrix is sum m J^T J, and the
Clohessy-Wiltshire field acting on every element gives the generalized forces below.

What the model leaves out, and what that costs:
- The tug's attitude is held exactly. To hold it the tug must react the root moment, at least
  (sum m x) a from the truss's inertia: 900 kg x 15 m x 7.7e-4 m/s^2 = 10 N m for the heaviest
  truss on the towing path, beyond small reaction wheels. An attitude error d_theta would move
  the tip by L d_theta (3 cm per mrad at 30 m), which the clearance map does not include.
- Linear bending: no foreshortening and no axial geometric stiffness, fair for deflections of a
  few per cent of L (the towing study's largest, under PID, is 7 %).
- r modes per direction: with 3, 13 % of the beam's mass (1 - sum L_r^2 / m_beam) rides rigidly
  with the root instead of in higher modes.
- A truss axis off the coordinate axes puts part of the constant CW field force on the bending
  coordinates: a static sag (below a millimetre for the towing preset's trusses) that the a-priori
  deflection bound does not include.
"""

import dataclasses as dc
import math

import numpy as np

# beta_n L of a clamped-free beam: roots of 1 + cos(x) cosh(x) = 0.
_CANTILEVER_ROOT_GUESSES = (1.8751, 4.6941, 7.8548, 10.9955)
QUADRATURE_POINTS = 64
MIN_DAMPING_RATIO = 1e-3  # below any built truss; the deflection bound's cost grows as 1 / zeta
MAX_MODES = 8  # per direction; the 64-point quadrature integrates their products to 1e-12


@dc.dataclass
class AttachedMass:
    """A subsystem fixed on the truss, as a point mass."""

    at_fraction: float = 1.0  # distance from the root / length: 1 is the tip
    mass_kg: float = 50.0


@dc.dataclass
class Truss:
    """A long flexible truss held at its root by the tug (docs/model.md §8).

    Known to the plant only.
    """

    length_m: float = 30.0
    mass_per_length_kg_m: float = 10.0  # rho A
    bending_stiffness_n_m2: float = 2.0e5  # E I, the same in both bending directions
    damping_ratio: float = 0.01  # of every mode (structural damping of a bolted truss: 0.5-2 %)
    modes: int = 3  # bending modes kept per direction
    # Root-to-tip direction in the orbit frame (normalised when used).
    axis: list[float] = dc.field(default_factory=lambda: [0.0, 1.0, 0.0])
    radius_m: float = 0.5  # half-width of the truss's cross-section, taken off the clearance
    attached: list[AttachedMass] = dc.field(default_factory=list)

    def mass_kg(self):
        """Beam plus attached masses, in kg."""
        return self.length_m * self.mass_per_length_kg_m + sum(m.mass_kg for m in self.attached)


@dc.dataclass
class TrussSpread:
    """Trusses drawn for one study (docs/model.md §8): each is the scenario's truss with its mass,
    first bending mode and damping drawn here; none of it is known to the controllers."""

    count: int = 8
    mass_ratio: list[float] = dc.field(
        default_factory=lambda: [0.2, 3.0]
    )  # beam mass / tug mass, uniform
    first_mode_hz: list[float] = dc.field(
        default_factory=lambda: [0.05, 0.5]
    )  # bare cantilever, log-uniform
    damping_ratio: list[float] = dc.field(default_factory=lambda: [0.005, 0.02])  # uniform


def draw_trusses(spread, truss, *, tug_mass_kg, seed):
    """`spread.count` copies of `truss` with drawn mass, first mode and damping.

    Reproducible by seed.
    """
    rng = np.random.default_rng([seed, 7])  # its own stream: the disturbance uses `seed` alone
    trusses = []
    for _ in range(spread.count):
        ratio = rng.uniform(*spread.mass_ratio)
        f1 = math.exp(rng.uniform(*np.log(spread.first_mode_hz)))
        zeta = rng.uniform(*spread.damping_ratio)
        drawn = truss_from_targets(
            length_m=truss.length_m,
            mass_kg=ratio * tug_mass_kg,
            first_mode_hz=f1,
            damping_ratio=zeta,
        )
        trusses.append(
            dc.replace(
                truss,
                mass_per_length_kg_m=drawn.mass_per_length_kg_m,
                bending_stiffness_n_m2=drawn.bending_stiffness_n_m2,
                damping_ratio=zeta,
            )
        )
    return trusses


def cantilever_beta_l(count):
    """The first `count` roots beta_n L of 1 + cos cosh = 0 (clamped-free beam), dimensionless."""
    roots = []
    for n in range(count):
        x = (
            _CANTILEVER_ROOT_GUESSES[n]
            if n < len(_CANTILEVER_ROOT_GUESSES)
            else (n + 0.5) * math.pi
        )
        for _ in range(50):  # Newton on f = cos x + 1 / cosh x, which has the same roots
            f = math.cos(x) + 1.0 / math.cosh(x)
            df = -math.sin(x) - math.tanh(x) / math.cosh(x)
            x -= f / df
        roots.append(x)
    return np.array(roots)


def cantilever_frequencies_rad_s(truss, count):
    """Closed-form bending frequencies of the bare uniform cantilever, in rad/s."""
    beta_l = cantilever_beta_l(count)
    return beta_l**2 * math.sqrt(
        truss.bending_stiffness_n_m2 / (truss.mass_per_length_kg_m * truss.length_m**4)
    )


def cantilever_mode_shapes(xi, beta_l):
    """Clamped-free eigenfunctions at xi = x / L (len(xi) x len(beta_l)), normalised so that
    the mean of phi^2 over the length is 1 (phi(tip) = +-2)."""
    xi = np.asarray(xi, dtype=float)[:, None]
    b = np.asarray(beta_l, dtype=float)[None, :]
    # phi = cosh - cos - sigma (sinh - sin) = (1 - sigma) e^{b xi} / 2 + (1 + sigma) e^{-b xi} / 2
    # - cos + sigma sin, with 1 - sigma in closed form: cosh and sinh, each ~e^{b xi}, would
    # cancel to nothing for high modes (sigma -> 1).
    sigma = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
    one_minus_sigma = (np.sin(b) - np.cos(b) - np.exp(-b)) / (np.sinh(b) + np.sin(b))
    grow = 0.5 * one_minus_sigma * np.exp(b * xi)
    decay = 0.5 * (1.0 + sigma) * np.exp(-b * xi)
    return grow + decay - np.cos(b * xi) + sigma * np.sin(b * xi)


@dc.dataclass
class ModalData:
    """Bending modes of the truss clamped at the root, mass-normalised (int dm psi^2 = 1)."""

    frequencies_rad_s: np.ndarray  # (r,)
    participation_kg: np.ndarray  # (r,) L_r = int dm psi_r: how base translation drives mode r
    coefficients: np.ndarray  # (basis, r): psi_r = sum_i coefficients[i, r] phi_i
    beta_l: np.ndarray  # (basis,)
    length_m: float

    def shapes(self, x_m):
        """Mode shapes psi_r(x) (len(x) x r) at distances x from the root, in 1/sqrt(kg)."""
        xi = np.asarray(x_m, dtype=float) / self.length_m
        return cantilever_mode_shapes(xi, self.beta_l) @ self.coefficients


def _beam_mass_points(truss):
    """Distances (m) and masses (kg) of points that integrate the truss exactly enough: Gauss-
    Legendre nodes of the beam plus the attached masses."""
    nodes, weights = np.polynomial.legendre.leggauss(QUADRATURE_POINTS)
    x = 0.5 * truss.length_m * (nodes + 1.0)
    m = 0.5 * truss.length_m * truss.mass_per_length_kg_m * weights
    extra_x = [a.at_fraction * truss.length_m for a in truss.attached]
    extra_m = [a.mass_kg for a in truss.attached]
    return np.concatenate([x, extra_x]), np.concatenate([m, extra_m])


def modal_data(truss, basis=None):
    """The truss's first `truss.modes` bending modes.

    Assumed modes on `basis` cantilever functions.
    """
    # With attached masses the assumed modes converge from above: 9 extra functions put the
    # first three frequencies of a tip mass of half the beam within 3.1e-4 of the closed form.
    basis = basis or truss.modes + (9 if truss.attached else 0)
    beta_l = cantilever_beta_l(basis)
    x, m = _beam_mass_points(truss)
    phi = cantilever_mode_shapes(x / truss.length_m, beta_l)
    mass = phi.T @ (m[:, None] * phi)
    # int EI phi_i'' phi_j'' dx = EI L (beta_i / L)^4 delta_ij: the phi are orthogonal in stiffness
    # and have a mean square of 1.
    stiffness = np.diag(truss.bending_stiffness_n_m2 * beta_l**4 / truss.length_m**3)
    # Generalized symmetric eigenproblem K v = w^2 M v through the Cholesky factor of M.
    chol = np.linalg.cholesky(mass)
    inv = np.linalg.inv(chol)
    w2, u = np.linalg.eigh(inv @ stiffness @ inv.T)
    coefficients = (inv.T @ u)[:, : truss.modes]  # mass-normalised: v^T M v = 1
    shapes = phi @ coefficients
    participation = m @ shapes
    sign = np.sign(participation)  # convention: positive participation
    return ModalData(
        frequencies_rad_s=np.sqrt(w2[: truss.modes]),
        participation_kg=participation * sign,
        coefficients=coefficients * sign,
        beta_l=beta_l,
        length_m=truss.length_m,
    )


def bending_directions(axis):
    """Two unit vectors normal to the truss axis (and to each other), in the orbit frame."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    seed = np.eye(3)[int(np.argmin(np.abs(a)))]
    e1 = seed - (seed @ a) * a
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(a, e1)])


@dc.dataclass
class TowedTruss:
    """The linear model M g'' + (C - G) g' + (K - N) g = [F; 0] + f0 of tug plus truss."""

    mass: np.ndarray  # M (3 + 2r square), kg
    stiffness: np.ndarray  # K: elastic (the modes), N/m
    damping: np.ndarray  # C: modal damping
    field_stiffness: (
        np.ndarray
    )  # N = sum m J^T A_p J: the CW gravity-gradient and centrifugal terms
    gyroscopic: np.ndarray  # G = sum m J^T A_v J: Coriolis, antisymmetric
    field_force: np.ndarray  # f0 = sum m J^T A_p x a: the CW field on the truss's extent
    modal: ModalData
    axis: np.ndarray  # unit root-to-tip vector
    directions: np.ndarray  # (2, 3) bending directions e_1, e_2

    def state_space(self):
        """A, B, f of x' = A x + B F + f with x = [g, g'], F the force on the tug (N)."""
        size = self.mass.shape[0]
        inv = np.linalg.inv(self.mass)
        A = np.zeros((2 * size, 2 * size))
        A[:size, size:] = np.eye(size)
        A[size:, :size] = -inv @ (self.stiffness - self.field_stiffness)
        A[size:, size:] = -inv @ (self.damping - self.gyroscopic)
        B = np.vstack([np.zeros((size, 3)), inv[:, :3]])
        f = np.concatenate([np.zeros(size), inv @ self.field_force])
        return A, B, f

    def energy(self, x):
        """Jacobi energy (J) of state x: kinetic + elastic + CW field potential; constant when
        undamped and unforced (the Coriolis terms do no work)."""
        size = self.mass.shape[0]
        g, v = x[:size], x[size:]
        return (
            0.5 * v @ self.mass @ v
            + 0.5 * g @ (self.stiffness - self.field_stiffness) @ g
            - g @ self.field_force
        )

    def point_jacobians(self, x_m):
        """J(x) (len(x), 3, 3 + 2r): position of the truss point at x from the root = J g + x a."""
        return point_jacobians(self.modal, self.directions, x_m)

    def points(self, g, x_m):
        """Positions (len(x), 3) in m of the truss points at x from the root, for coordinates g
        (or (n, len(x), 3) for a series g of shape (n, 3 + 2r))."""
        J = self.point_jacobians(x_m)
        offsets = np.asarray(x_m, dtype=float)[:, None] * self.axis
        return np.einsum("pij,...j->...pi", J, g) + offsets


def point_jacobians(modal, directions, x_m):
    """J(x) (len(x), 3, 3 + 2r) of the points at x (m) from the root.

    For bending directions (2, 3).
    """
    psi = modal.shapes(x_m)
    r = psi.shape[1]
    J = np.zeros((len(psi), 3, 3 + 2 * r))
    J[:, :, :3] = np.eye(3)
    for d, e in enumerate(directions):
        J[:, :, 3 + d * r : 3 + (d + 1) * r] = e[None, :, None] * psi[:, None, :]
    return J


def cw_field_matrices(n_rad_s):
    """A_p, A_v of the CW acceleration A_p r + A_v v in the paper's frame (docs/model.md §2.1)."""
    A_p = np.diag([0.0, -(n_rad_s**2), 3.0 * n_rad_s**2])
    A_v = np.zeros((3, 3))
    A_v[0, 2] = 2.0 * n_rad_s
    A_v[2, 0] = -2.0 * n_rad_s
    return A_p, A_v


def towed_truss(truss, tug_mass_kg, n_rad_s):
    """The coupled tug-truss model for a tug of tug_mass_kg on an orbit of rate n_rad_s."""
    modal = modal_data(truss)
    axis = np.asarray(truss.axis, dtype=float) / np.linalg.norm(truss.axis)
    directions = bending_directions(axis)
    x, m = _beam_mass_points(truss)
    x, m = np.concatenate([[0.0], x]), np.concatenate([[tug_mass_kg], m])  # the tug at the root
    J = point_jacobians(modal, directions, x)
    A_p, A_v = cw_field_matrices(n_rad_s)
    w = modal.frequencies_rad_s
    elastic = np.zeros((3 + 2 * truss.modes,) * 2)
    damping = np.zeros_like(elastic)
    elastic[3:, 3:] = np.diag(np.tile(w**2, 2))
    damping[3:, 3:] = np.diag(np.tile(2.0 * truss.damping_ratio * w, 2))
    return TowedTruss(
        mass=np.einsum("p,pia,pib->ab", m, J, J),
        stiffness=elastic,
        damping=damping,
        field_stiffness=np.einsum("p,pia,ij,pjb->ab", m, J, A_p, J),
        gyroscopic=np.einsum("p,pia,ij,pjb->ab", m, J, A_v, J),
        field_force=np.einsum("p,pia,ij,j->a", m * x, J, A_p, axis),
        modal=modal,
        axis=axis,
        directions=directions,
    )


def truss_from_targets(*, length_m, mass_kg, first_mode_hz, damping_ratio, **kwargs):
    """A uniform Truss of the given length (m), mass (kg) and bare-cantilever first mode (Hz)."""
    rho = mass_kg / length_m
    w1 = 2.0 * math.pi * first_mode_hz
    ei = rho * length_m**4 * (w1 / cantilever_beta_l(1)[0] ** 2) ** 2
    return Truss(
        length_m=length_m,
        mass_per_length_kg_m=rho,
        bending_stiffness_n_m2=ei,
        damping_ratio=damping_ratio,
        **kwargs,
    )


def deflection_bound_m(model, force_limit_n, x_m, *, samples_per_period=100, decay=1e-7):
    """Largest bending deflection |w(x)| (m) any tug force with |F . e_d| <= force_limit_n[d]
    on each bending direction d can cause, at each distance x from the root (len(x),).

    The peak-to-peak gain of the force-to-deflection system is the L1 norm of its impulse
    response, so this bound holds for every force history, resonant ones included: for one
    lightly damped mode it is 2 sqrt(1 - L^2 / M) / (pi zeta) times the quasi-static deflection.
    The orbit rate is left out. Away from resonance its terms are n / w < 0.01 of the modal ones,
    but near resonance the Coriolis coupling between the two directions is of order
    n / (zeta w), up to 0.7 for the softest truss of the towing preset's spread: there this is an
    approximation of the bound, not a bound.
    The rectangle rule on |h| undershoots a sinusoid's L1 norm by (pi / samples)^2 / 3; the
    result is raised by 3 times that, so that it stays a bound.
    """
    r = model.modal.frequencies_rad_s.size
    total = model.mass[0, 0]
    # Eliminating the tug's acceleration: (I - L L^T / M) q'' + C q' + K q = -L F_d / M.
    coupling = model.mass[3 : 3 + r, :3] @ model.directions[0]
    reduced_mass = np.eye(r) - np.outer(coupling, coupling) / total
    inv = np.linalg.inv(reduced_mass)
    A = np.block(
        [
            [np.zeros((r, r)), np.eye(r)],
            [
                -inv @ model.stiffness[3 : 3 + r, 3 : 3 + r],
                -inv @ model.damping[3 : 3 + r, 3 : 3 + r],
            ],
        ]
    )
    b = np.concatenate([np.zeros(r), -inv @ coupling / total])
    values, vectors = np.linalg.eig(A)
    weights = np.linalg.solve(vectors, b)
    outputs = (
        np.hstack([model.modal.shapes(x_m), np.zeros((len(x_m), r))]) @ vectors
    )  # (points, 2r)
    # Sample the impulse response finely against the fastest mode until it has decayed.
    dt = 2 * np.pi / np.abs(values.imag).max() / samples_per_period
    horizon = np.log(1.0 / decay) / np.abs(values.real).min()
    norms = np.zeros(len(x_m))
    for start in np.arange(0.0, horizon, 20000 * dt):  # in chunks: memory stays small
        t = start + dt * np.arange(20000)
        h = ((outputs * weights) @ np.exp(np.outer(values, t))).real  # (points, times)
        norms += np.abs(h).sum(axis=1) * dt
    limits = np.broadcast_to(np.asarray(force_limit_n, dtype=float), (2,))
    return norms * (1.0 + (np.pi / samples_per_period) ** 2) * np.hypot(*limits)
