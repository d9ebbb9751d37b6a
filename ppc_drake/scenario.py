"""Scenarios: a tree of dataclasses loaded with Drake's yaml_load_typed, plus their validation."""

import dataclasses as dc
import difflib
import math
import re
import typing
from importlib import resources
from pathlib import Path
from typing import Optional

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
from pydrake.systems.analysis import GetIntegrationSchemes, SimulatorConfig

from ppc_drake.prescribed_performance import prescribed_bound
from ppc_drake.site import Site, TransferPath, path_at, peak_acceleration_m_s2
from ppc_drake.thrusters import ServoFans, ThrusterSet, side_thrust_n, thruster_axes
from ppc_drake.truss import MAX_MODES, MIN_DAMPING_RATIO, Truss, TrussSpread

AXIS_NAMES = ("x", "y", "z")


class ScenarioError(ValueError):
    """A scenario field has a bad value; the message names the field."""


@dc.dataclass
class OrbitPlant:
    """Clohessy-Wiltshire relative motion in the paper's orbit frame (SPEC 2); known to the plant only."""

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
    model_mass_kg: Optional[float] = None


@dc.dataclass
class SinusoidReference:
    """Planned path y_r = amplitude sin(2 pi t / period + phase) + offset, per axis."""

    amplitude_m: list[float] = dc.field(default_factory=lambda: [10.0, 10.0, 10.0])
    period_s: list[float] = dc.field(default_factory=lambda: [100.0, 100.0, 100.0])
    phase_deg: list[float] = dc.field(default_factory=lambda: [0.0, 90.0, 0.0])
    offset_m: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])


@dc.dataclass
class Bound:
    """The corridor e_h(t) = a exp(-t/T) + b (m), the same on every axis."""

    a: float = 30.0
    T: float = 100.0
    b: float = 0.5


@dc.dataclass
class PpcRbfnn:
    """Gains of the PPC-RBFNN law (SPEC 3). Defaults: the paper-orbit preset (the tuning of SPEC 5)."""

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
    rbf1_low: Optional[list[float]] = None
    rbf1_high: Optional[list[float]] = None
    rbf2_low: Optional[list[float]] = None
    rbf2_high: Optional[list[float]] = None
    rbf_box_reach: float = 0.95
    rbf_width: float = 0.5  # eta, in the normalised units
    # How the adaptive laws are driven between samples: "held", the drives computed at each
    # sample and held (a digital controller), or "continuous", from the live state inside the
    # derivative (the paper's continuous-time laws). The force is a zero-order hold in both.
    adaptive_drive: str = "held"
    # ppc-ff's acceleration feed-forward is y_r'' times this mass (kg); None: 1 / phi_low_2, the
    # upper bound, which over-pushes a light system by the ratio of the bound to its mass.
    feedforward_mass_kg: Optional[float] = None


@dc.dataclass
class Pid:
    """The paper's PID gains, read per unit mass: force = nominal_mass_kg x PID output (SPEC 5)."""

    kp: float = 0.3399  # 1/s^2
    ki: float = 0.01098  # 1/s^3
    kd: float = 2.533  # 1/s
    nominal_mass_kg: float = 300.0


@dc.dataclass
class Scenario:
    """One simulated experiment: plant, planned path, corridor, both controllers, integrator."""

    description: str = "Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass."
    # The preset it was made from (load_scenario sets it); scenario.yaml keeps it, so a rerun of
    # that file names its results after the same preset whatever preset it is laid over.
    name: str = ""
    duration_s: float = 1000.0
    # Seeds the disturbance: the same seed gives the same run, always.
    random_seed: int = 0
    control_period_s: float = 0.1  # zero-order hold of both controllers
    # Steady-state metrics use t >= steady_from_s if it is given; else t >= steady_fraction x
    # duration_s, so that a shortened run (--duration) keeps the same share of it steady.
    steady_from_s: Optional[float] = None
    steady_fraction: float = 0.5
    # RunGuard ends a run whose integrator takes more steps than this within one control period
    # (normal runs take one to four; thousands mean the step size collapsed, SPEC 5): a stall.
    max_steps_per_period: int = 5000
    # Exactly one plant: the orbit (paper 5, three axes) or the air-bearing table (paper 6, two).
    orbit: Optional[OrbitPlant] = dc.field(default_factory=OrbitPlant)
    table: Optional[TablePlant] = None
    # Actuators between the held force command and the plant; neither: the ideal force of paper 5.
    thrusters: Optional[ThrusterSet] = None
    servo_fans: Optional[ServoFans] = None
    # None: the controllers read the true state; else the camera and Kalman estimate.
    camera: Optional[Camera] = None
    reference: SinusoidReference = dc.field(default_factory=SinusoidReference)
    # If given, the planned path instead of `reference` (the towing mission's transfer), and
    # `reference` is ignored.
    path: Optional[TransferPath] = None
    # The towed truss (SPEC 7) held by the orbit plant's tug; None: the tug alone.
    truss: Optional[Truss] = None
    # The trusses `ppc-drake simulate` flies (in parallel), instead of `truss` alone; needs a site.
    truss_spread: Optional[TrussSpread] = None
    # The structures the truss must clear; needs a truss.
    site: Optional[Site] = None
    bound: Bound = dc.field(default_factory=Bound)
    ppc: PpcRbfnn = dc.field(default_factory=PpcRbfnn)
    pid: Pid = dc.field(default_factory=Pid)
    # Error-controlled RK3: far from the corridor it matches a runge_kutta5 1e-10 reference to
    # 6e-6 m and is 1.45x faster than radau3. Runs that approach the bound (the adaptive laws turn
    # stiff: b1/r1 = 100 and a cubic decay) are better resolved by radau3: see the literal preset.
    simulator_config: SimulatorConfig = dc.field(
        default_factory=lambda: SimulatorConfig(
            integration_scheme="runge_kutta3", max_step_size=0.1, accuracy=1e-4,
            use_error_control=True))

    def plant(self):
        """The plant's configuration, OrbitPlant or TablePlant."""
        return self.orbit if self.orbit is not None else self.table

    def plant_field(self):
        """The scenario key of the plant, "orbit" or "table" (for messages)."""
        return "orbit" if self.orbit is not None else "table"

    def axis_names(self):
        """The controlled axes: x, y, z in orbit; x, y on the table."""
        return AXIS_NAMES[:len(self.plant().initial_position_m)]

    def planned_path_at(self, t):
        """(y_r, y_r', y_r'') at t (s) of the path or the sinusoid reference: m, m/s, m/s^2."""
        if self.path is not None:
            return path_at(self.path, t)
        from ppc_drake.systems.reference import reference_at  # here to keep scenario import light

        return reference_at(self.reference, t)

    def resolved_ppc(self):
        """The PPC gains with the RBF input boxes filled in: as given, or placed by the rule
        (rbf.plan_boxes) from the planned path and corridor on the control grid."""
        if self.ppc.rbf1_low is not None:
            return self.ppc
        from ppc_drake.rbf import plan_boxes

        t = np.arange(0.0, self.duration_s + 0.5 * self.control_period_s, self.control_period_s)
        if self.path is None:  # the sinusoid takes the whole grid at once
            y_r, y_r_dot, _ = self.planned_path_at(t[:, None])
        else:
            plan = [self.planned_path_at(tk) for tk in t]
            y_r, y_r_dot = np.array([p[0] for p in plan]), np.array([p[1] for p in plan])
        e_h = prescribed_bound(t, self.bound.a, self.bound.T, self.bound.b)
        return dc.replace(self.ppc, **plan_boxes(y_r, y_r_dot, e_h, self.bound.T, self.ppc,
                                                 self.ppc.rbf_box_reach))

    def steady_from(self):
        """Start of the steady-state window, in s."""
        if self.steady_from_s is not None:
            return self.steady_from_s
        return self.steady_fraction * self.duration_s


MAX_DURATION_S = 1e6
MAX_SAMPLES = 2e6  # logged control samples in one run (200,000 s at 0.1 s)
MIN_MAX_STEP_S = 1e-4
MAX_RBF_NODES = 4096
RBF_BOX_FIELDS = ("rbf1_low", "rbf1_high", "rbf2_low", "rbf2_high")
ADAPTIVE_DRIVES = ("held", "continuous")


def preset_names():
    """The names of the scenarios shipped with the package."""
    folder = resources.files("ppc_drake") / "scenarios"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def _field_names(schema, seen=None):
    """Every field name in the schema tree of `schema` (dataclasses and pydrake's __fields__)."""
    seen = set() if seen is None else seen
    if schema in seen:
        return set()
    seen.add(schema)
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        names = set(hints)
        kinds = list(hints.values())
    elif hasattr(schema, "__fields__"):
        names = {f.name for f in schema.__fields__}
        kinds = [f.type for f in schema.__fields__]
    else:
        return set()
    while kinds:
        kind = kinds.pop()
        kinds += list(typing.get_args(kind))  # Optional[X], list[X]
        names |= _field_names(kind, seen)
    return names


def unknown_field_hint(message, schema):
    """" (did you mean 'K11'?)" for the first unknown field named in a yaml_load_typed message."""
    found = re.search(r"fields \['([^']+)'", message)
    if not found:
        return ""
    names = sorted(_field_names(schema))
    wrong = found.group(1)
    same_case = [n for n in names if n.lower() == wrong.lower()]
    close = same_case or difflib.get_close_matches(wrong, names, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _overlay(scenario, text, where):
    try:
        return yaml_load_typed(schema=Scenario, data=text, defaults=scenario)
    except AssertionError:  # what yaml_load_typed raises for a scalar where a mapping belongs
        raise ScenarioError(f"{where}: a value is given where a group of fields belongs") from None
    except Exception as err:  # yaml_load_typed raises RuntimeError/ValueError/yaml errors
        msg = " ".join(str(err).split())
        raise ScenarioError(f"{where}: {msg}{unknown_field_hint(msg, Scenario)}") from None


def _set_to_yaml(assignment):
    """Turn 'ppc.K11=5' into the YAML text 'ppc: {K11: 5}'."""
    key, sep, value = assignment.partition("=")
    if not sep or not key.strip():
        raise ScenarioError(f"--set {assignment!r}: expected KEY=VALUE")
    text = value.strip() or "''"
    for part in reversed(key.strip().split(".")):
        text = f"{{{part}: {text}}}"
    return text[1:-1]


def apply_assignments(scenario, assignments):
    """The scenario with KEY=VALUE overrides applied, validated."""
    for assignment in assignments:
        scenario = _overlay(scenario, _set_to_yaml(assignment), f"--set {assignment}")
    validate(scenario)
    return scenario


def load_scenario(name="paper-orbit", config_files=(), assignments=(), overlay_text=None):
    """Build a scenario from a preset name, YAML overlays (files, then overlay_text) and KEY=VALUE
    overrides, then validate it."""
    if name not in preset_names():
        raise ScenarioError(f"scenario: unknown {name!r}; known: {', '.join(preset_names())}")
    preset = resources.files("ppc_drake") / "scenarios" / f"{name}.yaml"
    scenario = _overlay(Scenario(), preset.read_text(), f"preset {name}")
    scenario.name = name
    for path in config_files:
        try:
            text = Path(path).read_text()
        except OSError as err:
            raise ScenarioError(f"--config {path}: cannot read ({err.strerror})") from None
        scenario = _overlay(scenario, text, f"--config {path}")
    if overlay_text is not None:
        scenario = _overlay(scenario, overlay_text, "scenario overlay")
    return apply_assignments(scenario, assignments)


def load_yaml_file(schema, path, defaults):
    """A YAML file of `schema` laid over `defaults`; ScenarioError names the file and the fault."""
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise ScenarioError(f"--config {path}: cannot read ({err.strerror})") from None
    try:
        return yaml_load_typed(schema=schema, data=text, defaults=defaults)
    except Exception as err:  # yaml_load_typed raises RuntimeError/ValueError/yaml errors
        msg = " ".join(str(err).split())
        raise ScenarioError(f"--config {path}: {msg}{unknown_field_hint(msg, schema)}") from None


def _with_nulls(value, data):
    """`data` (the plain YAML tree of dataclass `value`) with every None field written as null.

    yaml_dump_typed leaves out fields that are None; loaded over a preset, such a file would
    keep the preset's value (its plant, its steady_from_s) instead of None.
    """
    out = {}
    for field in dc.fields(value):
        item = getattr(value, field.name)
        if item is None:
            out[field.name] = None
        elif field.name not in data:
            continue
        elif dc.is_dataclass(item):
            out[field.name] = _with_nulls(item, data[field.name])
        elif isinstance(item, list) and item and dc.is_dataclass(item[0]):
            out[field.name] = [_with_nulls(x, d) for x, d in zip(item, data[field.name])]
        else:
            out[field.name] = data[field.name]
    return out


def dump_scenario(scenario):
    """The fully resolved scenario as YAML text: laid over any preset with --config, it gives
    this scenario exactly (every field written, None as null, floats to the last bit)."""
    import yaml  # PyYAML, which pydrake's own YAML support requires

    data = yaml.safe_load(yaml_dump_typed(scenario))
    return yaml.safe_dump(_with_nulls(scenario, data), sort_keys=False, default_flow_style=None,
                          width=100)


def _check(ok, field, message):
    if not ok:
        raise ScenarioError(f"{field}: {message}")


def _finite(value, field):
    values = np.atleast_1d(np.asarray(value, dtype=float))
    _check(np.all(np.isfinite(values)), field, f"must be finite, got {value}")


def _positive(value, field):
    _finite(value, field)
    _check(np.all(np.asarray(value) > 0), field, f"must be > 0, got {value}")


def _nonnegative(value, field):
    _finite(value, field)
    _check(np.all(np.asarray(value) >= 0), field, f"must be >= 0, got {value}")


def _length(value, n, field):
    _check(len(value) == n, field, f"must have {n} entries, got {len(value)}")
    _finite(value, field)


def _divides(period, other):
    """Whether `other` is a whole multiple of `period` (to 1e-9 relative)."""
    ratio = other / period
    return abs(ratio - round(ratio)) <= 1e-9 * max(1.0, ratio)


def _validate_actuators_and_camera(s, n_axes):
    _check(s.thrusters is None or s.servo_fans is None, "servo_fans",
           "give thrusters or servo_fans, not both")
    if s.thrusters is not None:
        t = s.thrusters
        _check(len(t.thrusters) > 0, "thrusters.thrusters", "must not be empty")
        for i, thruster in enumerate(t.thrusters):
            _length(thruster.direction, 3, f"thrusters.thrusters[{i}].direction")
            _positive(thruster.thrust_n, f"thrusters.thrusters[{i}].thrust_n")
        try:
            axes, signs = thruster_axes(t)
        except ValueError as err:
            raise ScenarioError(f"thrusters.thrusters: {err}") from None
        for axis in range(n_axes):
            for sign in (1, -1):
                _check(np.any((axes == axis) & (signs == sign)), "thrusters.thrusters",
                       f"no thruster pushes {'+-'[sign < 0]}{AXIS_NAMES[axis]}")
        _check(np.all(axes < n_axes), "thrusters.thrusters", f"a thruster acts off the {n_axes} axes")
        _nonnegative(t.min_impulse_bit_n_s, "thrusters.min_impulse_bit_n_s")
        _positive(t.specific_impulse_s, "thrusters.specific_impulse_s")
        _positive(t.pwm_period_s, "thrusters.pwm_period_s")
        _check(_divides(s.control_period_s, t.pwm_period_s), "thrusters.pwm_period_s",
               f"must be a multiple of control_period_s = {s.control_period_s:g} s")
    if s.servo_fans is not None:
        _positive(s.servo_fans.thrust_limit_n, "servo_fans.thrust_limit_n")
        _positive(s.servo_fans.time_constant_s, "servo_fans.time_constant_s")
    if s.camera is not None:
        c = s.camera
        _positive(c.noise_std_m, "camera.noise_std_m")
        _positive(c.period_s, "camera.period_s")
        _check(_divides(s.control_period_s, c.period_s), "camera.period_s",
               f"must be a multiple of control_period_s = {s.control_period_s:g} s")
        _nonnegative(c.latency_s, "camera.latency_s")
        _check(c.latency_s <= 10 * c.period_s, "camera.latency_s", "must be at most 10 camera periods")
        _nonnegative(c.acceleration_std_m_s2, "camera.acceleration_std_m_s2")
        _check(0 <= c.prediction_periods <= 100, "camera.prediction_periods", "must be in 0..100")
        if c.model_mass_kg is not None:
            _positive(c.model_mass_kg, "camera.model_mass_kg")


def _validate_path(s, n_axes):
    path = s.path
    _check(len(path.waypoints_m) >= 2, "path.waypoints_m", "needs at least 2 waypoints")
    for i, waypoint in enumerate(path.waypoints_m):
        _length(waypoint, n_axes, f"path.waypoints_m[{i}]")
    _check(len(path.times_s) == len(path.waypoints_m), "path.times_s",
           f"must have one time per waypoint ({len(path.waypoints_m)}), got {len(path.times_s)}")
    _finite(path.times_s, "path.times_s")
    _check(path.times_s[0] == 0.0, "path.times_s", "must start at 0")
    _check(bool(np.all(np.diff(path.times_s) > 0)), "path.times_s", "must increase strictly")


def _validate_truss(truss, field):
    for name in ("length_m", "mass_per_length_kg_m", "bending_stiffness_n_m2", "damping_ratio"):
        _positive(getattr(truss, name), f"{field}.{name}")
    _check(MIN_DAMPING_RATIO <= truss.damping_ratio < 1, f"{field}.damping_ratio",
           f"must be in [{MIN_DAMPING_RATIO:g}, 1) (a built truss, underdamped)")
    _check(1 <= truss.modes <= MAX_MODES, f"{field}.modes", f"must be in 1..{MAX_MODES}")
    _length(truss.axis, 3, f"{field}.axis")
    _check(np.linalg.norm(truss.axis) > 0, f"{field}.axis", "must not be zero")
    _nonnegative(truss.radius_m, f"{field}.radius_m")
    for i, attached in enumerate(truss.attached):
        _positive(attached.mass_kg, f"{field}.attached[{i}].mass_kg")
        _check(0 < attached.at_fraction <= 1, f"{field}.attached[{i}].at_fraction", "must be in (0, 1]")


def _validate_towing(s):
    if s.truss is None:
        _check(s.truss_spread is None, "truss_spread", "needs a truss (the spread varies it)")
        _check(s.site is None, "site", "needs a truss (its clearance is the truss's)")
        return
    _check(s.orbit is not None, "truss", "needs the orbit plant (the tug that tows it)")
    _validate_truss(s.truss, "truss")
    spread = s.truss_spread
    if spread is not None:
        _check(1 <= spread.count <= 1000, "truss_spread.count", "must be in 1..1000")
        for name in ("mass_ratio", "first_mode_hz", "damping_ratio"):
            values = getattr(spread, name)
            _length(values, 2, f"truss_spread.{name}")
            _positive(values, f"truss_spread.{name}")
            _check(values[0] <= values[1], f"truss_spread.{name}", "must be [low, high] with low <= high")
        _check(MIN_DAMPING_RATIO <= spread.damping_ratio[0] and spread.damping_ratio[1] < 1,
               "truss_spread.damping_ratio", f"must lie in [{MIN_DAMPING_RATIO:g}, 1)")
    _check(spread is None or s.site is not None, "truss_spread", "needs a site (the study is of its clearance)")
    if s.site is not None:
        _check(s.path is not None, "site", "needs a path (its clearance is measured against the plan)")
        _check(len(s.site.boxes) > 0, "site.boxes", "must not be empty")
        _check(s.site.truss_points >= 2, "site.truss_points", "must be at least 2 (root and tip)")
        for i, box in enumerate(s.site.boxes):
            _length(box.center_m, 3, f"site.boxes[{i}].center_m")
            _length(box.size_m, 3, f"site.boxes[{i}].size_m")
            _positive(box.size_m, f"site.boxes[{i}].size_m")
    heaviest = s.orbit.mass_kg + s.truss.mass_kg()
    if spread is not None:
        heaviest = max(heaviest, s.orbit.mass_kg * (1 + spread.mass_ratio[1])
                       + sum(a.mass_kg for a in s.truss.attached))
    # A mass above 1/phi_low_2 still flies: it breaks the guarantee's premise, which the run's
    # assumptions report (assumptions.mass), not a physical impossibility to refuse.
    if s.path is not None and s.thrusters is not None:
        # The path must be flyable by the heaviest truss tried with the thrusters' side thrust.
        need = heaviest * peak_acceleration_m_s2(s.path)
        have = side_thrust_n(s.thrusters).min(axis=1)
        for axis in range(3):
            _check(need[axis] <= have[axis], "path",
                   f"needs {need[axis]:.3g} N on {AXIS_NAMES[axis]} for {heaviest:g} kg; the thrusters "
                   f"give {have[axis]:.3g} N: slow the path or add thrust")


def validate(s):
    """Raise ScenarioError naming the first field whose value cannot describe a valid run."""
    _positive(s.duration_s, "duration_s")
    _check(s.duration_s <= MAX_DURATION_S, "duration_s", f"must be <= {MAX_DURATION_S:g} s")
    _check(0 <= s.random_seed < 2**32, "random_seed", "must be in [0, 2^32)")
    _positive(s.control_period_s, "control_period_s")
    _check(s.control_period_s <= s.duration_s, "control_period_s", "must not exceed duration_s")
    samples = s.duration_s / s.control_period_s
    _check(samples <= MAX_SAMPLES, "control_period_s",
           f"{samples:.3g} samples of duration_s / control_period_s exceed {MAX_SAMPLES:g} "
           "(each is logged)")
    if s.steady_from_s is not None:
        _nonnegative(s.steady_from_s, "steady_from_s")
        _check(s.steady_from_s < s.duration_s, "steady_from_s",
               f"must be < duration_s ({s.steady_from_s:g} >= {s.duration_s:g}); "
               "or null for the last (1 - steady_fraction) of the run")
    _finite(s.steady_fraction, "steady_fraction")
    _check(0 <= s.steady_fraction < 1, "steady_fraction", f"must be in [0, 1), got {s.steady_fraction}")
    _check(1 <= s.max_steps_per_period <= 10**7, "max_steps_per_period",
           f"must be in 1..1e7, got {s.max_steps_per_period}")

    _check((s.orbit is None) != (s.table is None), "orbit",
           "exactly one of orbit and table must be given (the other null)")
    p, pf = s.plant(), s.plant_field()
    n_axes = 3 if s.orbit is not None else 2
    _positive(p.mass_kg, f"{pf}.mass_kg")
    if s.orbit is not None:
        _positive(p.gravitational_parameter_m3_s2, "orbit.gravitational_parameter_m3_s2")
        _positive(p.orbit_radius_m, "orbit.orbit_radius_m")
    else:
        _length(p.slope_rad, n_axes, "table.slope_rad")
        _check(np.all(np.abs(p.slope_rad) < 0.1), "table.slope_rad", "must be below 0.1 rad")
        _nonnegative(p.drag_n_s_m, "table.drag_n_s_m")
    _nonnegative(p.disturbance_std_n, f"{pf}.disturbance_std_n")
    _positive(p.disturbance_period_s, f"{pf}.disturbance_period_s")
    _length(p.initial_position_m, n_axes, f"{pf}.initial_position_m")
    _length(p.initial_velocity_m_s, n_axes, f"{pf}.initial_velocity_m_s")
    _validate_actuators_and_camera(s, n_axes)

    r = s.reference
    if s.path is not None:
        _validate_path(s, n_axes)
    else:  # with a path the sinusoid is not used
        for field in ("amplitude_m", "period_s", "phase_deg", "offset_m"):
            _length(getattr(r, field), n_axes, f"reference.{field}")
        _positive(r.period_s, "reference.period_s")
    _validate_towing(s)

    _nonnegative(s.bound.a, "bound.a")
    _positive(s.bound.T, "bound.T")
    _positive(s.bound.b, "bound.b")

    c = s.ppc
    for field in ("K11", "K12", "K21", "K22", "eps1", "eps2", "r1", "r2", "phi_low_1",
                  "phi_low_2", "rbf_width"):
        _positive(getattr(c, field), f"ppc.{field}")
    for field in ("sigma1", "sigma2", "b1", "b2"):
        _nonnegative(getattr(c, field), f"ppc.{field}")
    if c.feedforward_mass_kg is not None:
        _positive(c.feedforward_mass_kg, "ppc.feedforward_mass_kg")
    _check(c.adaptive_drive in ADAPTIVE_DRIVES, "ppc.adaptive_drive",
           f"must be one of {', '.join(ADAPTIVE_DRIVES)}, got {c.adaptive_drive!r}")
    for field in ("l1", "l2"):
        nodes = getattr(c, field)
        _check(1 <= nodes <= MAX_RBF_NODES, f"ppc.{field}", f"must be in 1..{MAX_RBF_NODES}, got {nodes}")
    _length(c.theta_hat0, 2, "ppc.theta_hat0")
    _nonnegative(c.theta_hat0, "ppc.theta_hat0")
    boxes = [getattr(c, f) for f in RBF_BOX_FIELDS]
    _check(all(b is None for b in boxes) or all(b is not None for b in boxes), "ppc.rbf1_low",
           "give all four of rbf1_low, rbf1_high, rbf2_low, rbf2_high, or none (placed by the rule)")
    _finite(c.rbf_box_reach, "ppc.rbf_box_reach")
    _check(0 < c.rbf_box_reach < 1, "ppc.rbf_box_reach", f"must be in (0, 1), got {c.rbf_box_reach}")
    if boxes[0] is not None:
        for net, dim in (("rbf1", 3), ("rbf2", 6)):
            low, high = getattr(c, f"{net}_low"), getattr(c, f"{net}_high")
            _length(low, dim, f"ppc.{net}_low")
            _length(high, dim, f"ppc.{net}_high")
            _check(all(h > lo for lo, h in zip(low, high)), f"ppc.{net}_high", "must exceed the low entries")

    for field in ("kp", "ki", "kd"):
        _nonnegative(getattr(s.pid, field), f"pid.{field}")
    _positive(s.pid.nominal_mass_kg, "pid.nominal_mass_kg")

    sim = s.simulator_config
    schemes = GetIntegrationSchemes()
    _check(sim.integration_scheme in schemes, "simulator_config.integration_scheme",
           f"unknown {sim.integration_scheme!r}; known: {', '.join(schemes)}")
    _positive(sim.max_step_size, "simulator_config.max_step_size")
    _check(sim.max_step_size >= MIN_MAX_STEP_S, "simulator_config.max_step_size",
           f"must be at least {MIN_MAX_STEP_S:g} s (a run would take forever)")
    _positive(sim.accuracy, "simulator_config.accuracy")
    _check(sim.accuracy <= 0.1, "simulator_config.accuracy", "must be at most 0.1 (relative)")
    _check(sim.start_time == 0.0, "simulator_config.start_time", "must be 0 (the corridor starts at t = 0)")

    # The transformation is defined only strictly inside the corridor, including at t = 0.
    e0 = np.asarray(p.initial_position_m) - s.planned_path_at(0.0)[0]
    e_h0 = prescribed_bound(0.0, s.bound.a, s.bound.T, s.bound.b)
    _check(np.all(np.abs(e0) < e_h0), f"{pf}.initial_position_m",
           f"initial error {np.round(e0, 6).tolist()} m is not inside the corridor e_h(0) = {e_h0:g} m")
