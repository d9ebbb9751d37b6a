"""The scenario schema: a tree of dataclasses that Drake's yaml_load_typed reads and writes.

The model groups (actuators, truss, site, paths) are defined beside their numpy models and
gathered here; every field's meaning and unit is in its comment or its dataclass's docstring.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

from ppc_drake.models.actuators import ServoFans, ThrusterSet, force_limits_n
from ppc_drake.models.clearance import Site
from ppc_drake.models.mpc import Mpc
from ppc_drake.models.paths import SinusoidReference, TransferPath, path_at, sinusoid_at
from ppc_drake.models.perturbation import Perturbation
from ppc_drake.models.prescribed_performance import prescribed_bound
from ppc_drake.models.rbf import plan_boxes
from ppc_drake.models.safety_filter import SafetyFilter
from ppc_drake.models.truss import Truss, TrussSpread

AXIS_NAMES = ("x", "y", "z")
RBF_BOX_FIELDS = ("rbf1_low", "rbf1_high", "rbf2_low", "rbf2_high")
ADAPTIVE_DRIVES = ("held", "continuous")


class ScenarioError(ValueError):
    """A scenario field has a bad value; the message names the field."""


@dc.dataclass
class OrbitPlant:
    """Clohessy-Wiltshire relative motion in the paper's orbit frame (docs/model.md §2.1).

    Known to the plant only.
    """

    mass_kg: float = 300.0
    gravitational_parameter_m3_s2: float = 3.9860044e14
    orbit_radius_m: float = 6771393.0  # 400 km circular orbit
    # Unknown force disturbance, Gaussian per axis, resampled every disturbance_period_s.
    disturbance_std_n: float = 0.1
    disturbance_period_s: float = 0.1
    initial_position_m: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    initial_velocity_m_s: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])

    def mean_motion_rad_s(self):
        """Orbit rate n = sqrt(GM / r^3), in rad/s."""
        return math.sqrt(self.gravitational_parameter_m3_s2 / self.orbit_radius_m**3)


@dc.dataclass
class TablePlant:
    """The air-bearing table (paper 2.3, 6): planar X, Y, rotation held; known to the plant only.

    x'' = (u + d - drag x' - m g sin(slope)) / m per axis. Slope and drag are ours (the paper gives
    neither): a granite table levelled to 10 urad (0.01 mm/m) leaves 300 kg x 9.81 x 1e-5 = 0.03 N,
    as large as the 0.036 N the path needs; the air film's viscous shear is mu A / h =
    1.8e-5 Pa s x 0.1 m^2 / 10 um = 0.18 N s/m, taken as 0.2.
    """

    mass_kg: float = 300.0
    slope_rad: list[float] = dc.field(default_factory=lambda: [1e-5, -1e-5])
    drag_n_s_m: float = 0.2
    # Unmodelled forces on the table (air currents, fan wash, hose drag): ours, Gaussian per axis.
    disturbance_std_n: float = 0.002
    disturbance_period_s: float = 0.1
    initial_position_m: list[float] = dc.field(default_factory=lambda: [0.0, 0.0])
    initial_velocity_m_s: list[float] = dc.field(default_factory=lambda: [0.0, 0.0])


@dc.dataclass
class Camera:
    """A position sensor with noise and latency, and the Kalman filter that estimates velocity."""

    noise_std_m: float = 0.001  # 1 sigma per axis
    period_s: float = 0.1
    latency_s: float = 0.0  # from the frame's instant to its delivery
    # Process noise of the filter's double-integrator model: the unknown thrust and disturbance.
    acceleration_std_m_s2: float = 1e-4
    # Periods the estimate is propagated ahead (latency in whole periods + 1 puts the estimate at
    # the controller's own sample instant).
    prediction_periods: int = 1
    # If given, the filter's model takes the force command as a known acceleration command /
    # model_mass_kg (a nominal mass, e.g. 1 / phi_low_2); None: thrust is process noise.
    model_mass_kg: float | None = None


@dc.dataclass
class BiasEstimate:
    """ppc-ff-bias's estimate of the unknown slowly varying acceleration (docs/ppc-ff.md): per
    axis the filter adds a bias state b to its double integrator, x'' = u / m_ff + b + a.

    With a camera it is the camera's Kalman filter augmented by b; without one, a filter of b
    alone on the true velocity's increments. Both take the force command through ppc-ff's mass
    m_ff. The values are chosen per preset from its physics (the preset says how); the
    defaults are paper-orbit's.
    """

    # The white part a the filter assumes, N(0, std^2), constant over each sample: the unknown
    # disturbance force over the mass (m/s^2).
    acceleration_std_m_s2: float = 3.3e-4
    # b is a random walk: its std over one second (m/s^2 per sqrt(s)); it sets how fast the
    # estimate follows a changing bias, against how much white noise it lets through.
    walk_m_s2_per_sqrt_s: float = 5e-3


@dc.dataclass
class Bound:
    """The corridor e_h(t) = a exp(-t/T) + b (m), the same on every axis."""

    a: float = 30.0
    T: float = 100.0
    b: float = 0.5


@dc.dataclass
class PpcRbfnn:
    """Gains of the PPC-RBFNN law (paper 3, docs/model.md §4).

    Defaults: the paper-orbit preset's.
    """

    K11: float = 5.0
    K12: float = 1e-4
    K21: float = 2.0
    K22: float = 1e-3
    eps1: float = 0.01
    eps2: float = 0.01
    r1: float = 0.01
    r2: float = 0.01
    sigma1: float = 0.01
    sigma2: float = 0.01
    b1: float = 1.0
    b2: float = 0.01
    l1: int = 8
    l2: int = 256
    phi_low_1: float = 1.0  # x1' = x2 exactly
    phi_low_2: float = 1.0 / 300.0  # lower bound of the control gain 1/m (1/kg)
    theta_hat0: list[float] = dc.field(default_factory=lambda: [0.2, 0.1])
    # RBF inputs X1 = [x1, y_r, y_r'], X2 = [x1, x2, y_r, y_r', lam, theta1_hat]: each is
    # normalised to [0, 1] over [low, high] (its expected range), where the Halton centres lie.
    # None (all four): placed from the scenario's plan and corridor by rbf.plan_boxes, so that
    # they cover the law up to |e| = rbf_box_reach e_h (docs/rbf-design.md).
    rbf1_low: list[float] | None = None
    rbf1_high: list[float] | None = None
    rbf2_low: list[float] | None = None
    rbf2_high: list[float] | None = None
    rbf_box_reach: float = 0.95
    rbf_width: float = 0.5  # eta, in the normalised units
    # How the adaptive laws are driven between samples: "held", the drives computed at each
    # sample and held (a digital controller), or "continuous", from the live state inside the
    # derivative (the paper's continuous-time laws). The force is a zero-order hold in both.
    adaptive_drive: str = "held"
    # ppc-ff's acceleration feed-forward is y_r'' times this mass (kg); None: 1 / phi_low_2, the
    # upper bound, which over-pushes a light system by the ratio of the bound to its mass.
    feedforward_mass_kg: float | None = None


@dc.dataclass
class Pid:
    """The paper's PID gains, read per unit mass: force = nominal_mass_kg x PID output
    (docs/model.md §5)."""

    kp: float = 0.3399  # 1/s^2
    ki: float = 0.01098  # 1/s^3
    kd: float = 2.533  # 1/s
    nominal_mass_kg: float = 300.0


@dc.dataclass
class Scenario:
    """One simulated experiment: plant, planned path, corridor, both controllers, integrator."""

    description: str = (
        "Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass."
    )
    # The preset it was made from (load_scenario sets it); scenario.yaml keeps it, so a rerun of
    # that file names its results after the same preset whatever preset it is laid over.
    name: str = ""
    duration_s: float = 1000.0
    # Seeds the disturbance: the same seed gives the same run, always.
    random_seed: int = 0
    control_period_s: float = 0.1  # zero-order hold of both controllers
    # Steady-state metrics use t >= steady_from_s if it is given; else t >= steady_fraction x
    # duration_s, so that a shortened run (--duration) keeps the same share of it steady.
    steady_from_s: float | None = None
    steady_fraction: float = 0.5
    # RunGuard ends a run whose integrator takes more steps than this within one control period
    # (normal runs take one to four; thousands mean the step size collapsed, docs/model.md §10):
    # a stall.
    max_steps_per_period: int = 5000
    # Exactly one plant: the orbit (paper 5, three axes) or the air-bearing table (paper 6, two).
    orbit: OrbitPlant | None = dc.field(default_factory=OrbitPlant)
    table: TablePlant | None = None
    # Actuators between the held force command and the plant; neither: the ideal force of paper 5.
    thrusters: ThrusterSet | None = None
    servo_fans: ServoFans | None = None
    # None: the controllers read the true state; else the camera and Kalman estimate.
    camera: Camera | None = None
    reference: SinusoidReference = dc.field(default_factory=SinusoidReference)
    # If given, the planned path instead of `reference` (the towing mission's transfer), and
    # `reference` is ignored.
    path: TransferPath | None = None
    # The towed truss (docs/model.md §8) held by the orbit plant's tug; None: the tug alone.
    truss: Truss | None = None
    # The trusses `ppc-drake simulate` flies (in parallel), instead of `truss` alone; needs a site.
    truss_spread: TrussSpread | None = None
    # The structures the truss must clear; needs a truss.
    site: Site | None = None
    bound: Bound = dc.field(default_factory=Bound)
    # Forces and actuator errors no controller knows of (models/perturbation.py): what
    # `ppc-drake falsify` searches over. None: there are none.
    perturbation: Perturbation | None = None
    # ppc-ff-bias's bias filter; the other controllers ignore it.
    bias_estimate: BiasEstimate = dc.field(default_factory=BiasEstimate)
    ppc: PpcRbfnn = dc.field(default_factory=PpcRbfnn)
    pid: Pid = dc.field(default_factory=Pid)
    # The corridor MPC (`mpc`) and the barrier of the filtered controllers (`pid-cbf`,
    # `ppc-ff-cbf`): docs/mpc-cbf.md. The other controllers ignore them.
    mpc: Mpc = dc.field(default_factory=Mpc)
    cbf: SafetyFilter = dc.field(default_factory=SafetyFilter)
    # The gains of a plug-in controller (docs/plugins.md), by the names it reads; the built-in
    # controllers ignore them. Fields like the others: --set, overlays, tune and dispersions.
    controller_gains: dict[str, float] = dc.field(default_factory=dict)
    # Error-controlled RK3: far from the corridor it matches a runge_kutta5 1e-10 reference to
    # 6e-6 m and is 1.45x faster than radau3. Runs that approach the bound (the adaptive laws turn
    # stiff: b1/r1 = 100 and a cubic decay) are better resolved by radau3: see the literal preset.
    simulator_config: SimulatorConfig = dc.field(
        default_factory=lambda: SimulatorConfig(
            integration_scheme="runge_kutta3",
            max_step_size=0.1,
            accuracy=1e-4,
            use_error_control=True,
        )
    )

    def plant(self):
        """The plant's configuration, OrbitPlant or TablePlant."""
        return self.orbit if self.orbit is not None else self.table

    def plant_field(self):
        """The scenario key of the plant, "orbit" or "table" (for messages)."""
        return "orbit" if self.orbit is not None else "table"

    def axis_names(self):
        """The controlled axes: x, y, z in orbit; x, y on the table."""
        return AXIS_NAMES[: len(self.plant().initial_position_m)]

    def planned_path_at(self, t):
        """(y_r, y_r', y_r'') at t (s) of the path or the sinusoid reference: m, m/s, m/s^2."""
        if self.path is not None:
            return path_at(self.path, t)
        return sinusoid_at(self.reference, t)

    def resolved_ppc(self):
        """The PPC gains with the RBF input boxes filled in: as given, or placed by the rule
        (rbf.plan_boxes) from the planned path and corridor on the control grid."""
        if self.ppc.rbf1_low is not None:
            return self.ppc

        t = np.arange(0.0, self.duration_s + 0.5 * self.control_period_s, self.control_period_s)
        if self.path is None:  # the sinusoid takes the whole grid at once
            y_r, y_r_dot, _ = self.planned_path_at(t[:, None])
        else:
            plan = [self.planned_path_at(tk) for tk in t]
            y_r, y_r_dot = np.array([p[0] for p in plan]), np.array([p[1] for p in plan])
        e_h = prescribed_bound(t, self.bound)
        return dc.replace(
            self.ppc,
            **plan_boxes(
                y_r,
                y_r_dot,
                e_h,
                corridor_time_s=self.bound.T,
                ppc=self.ppc,
                reach=self.ppc.rbf_box_reach,
            ),
        )

    def force_limits_n(self):
        """(n_axes, 2) largest force the actuators deliver along [-axis, +axis] (N).

        None if the actuators are ideal.
        """
        return force_limits_n(self.thrusters, self.servo_fans, len(self.axis_names()))

    def steady_from(self):
        """Start of the steady-state window, in s."""
        if self.steady_from_s is not None:
            return self.steady_from_s
        return self.steady_fraction * self.duration_s
