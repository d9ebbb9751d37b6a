"""Validation: the first field whose value cannot describe a valid run, named in a ScenarioError."""

import numpy as np
from pydrake.systems.analysis import GetIntegrationSchemes

from ppc_drake.models.actuators import side_thrust_n, thruster_axes
from ppc_drake.models.paths import peak_acceleration_m_s2
from ppc_drake.models.prescribed_performance import prescribed_bound
from ppc_drake.models.truss import MAX_MODES, MIN_DAMPING_RATIO
from ppc_drake.scenario.schema import ADAPTIVE_DRIVES, AXIS_NAMES, RBF_BOX_FIELDS, ScenarioError

MAX_DURATION_S = 1e6
MAX_SAMPLES = 2e6  # logged control samples in one run (200,000 s at 0.1 s)
MIN_MAX_STEP_S = 1e-4
MAX_RBF_NODES = 4096
MAX_HORIZON_STEPS = 1000  # the program grows with the horizon: 1000 samples is 100 s at 0.1 s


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
    _check(
        s.thrusters is None or s.servo_fans is None,
        "servo_fans",
        "give thrusters or servo_fans, not both",
    )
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
                _check(
                    np.any((axes == axis) & (signs == sign)),
                    "thrusters.thrusters",
                    f"no thruster pushes {'+-'[sign < 0]}{AXIS_NAMES[axis]}",
                )
        _check(
            np.all(axes < n_axes), "thrusters.thrusters", f"a thruster acts off the {n_axes} axes"
        )
        _nonnegative(t.min_impulse_bit_n_s, "thrusters.min_impulse_bit_n_s")
        _positive(t.specific_impulse_s, "thrusters.specific_impulse_s")
        _positive(t.pwm_period_s, "thrusters.pwm_period_s")
        _check(
            _divides(s.control_period_s, t.pwm_period_s),
            "thrusters.pwm_period_s",
            f"must be a multiple of control_period_s = {s.control_period_s:g} s",
        )
    if s.servo_fans is not None:
        _positive(s.servo_fans.thrust_limit_n, "servo_fans.thrust_limit_n")
        _positive(s.servo_fans.time_constant_s, "servo_fans.time_constant_s")
    if s.camera is not None:
        c = s.camera
        _positive(c.noise_std_m, "camera.noise_std_m")
        _positive(c.period_s, "camera.period_s")
        _check(
            _divides(s.control_period_s, c.period_s),
            "camera.period_s",
            f"must be a multiple of control_period_s = {s.control_period_s:g} s",
        )
        _nonnegative(c.latency_s, "camera.latency_s")
        _check(
            c.latency_s <= 10 * c.period_s, "camera.latency_s", "must be at most 10 camera periods"
        )
        _nonnegative(c.acceleration_std_m_s2, "camera.acceleration_std_m_s2")
        _check(0 <= c.prediction_periods <= 100, "camera.prediction_periods", "must be in 0..100")
        if c.model_mass_kg is not None:
            _positive(c.model_mass_kg, "camera.model_mass_kg")


def _validate_bias_estimate(b):
    _positive(b.acceleration_std_m_s2, "bias_estimate.acceleration_std_m_s2")
    _positive(b.walk_m_s2_per_sqrt_s, "bias_estimate.walk_m_s2_per_sqrt_s")


def _validate_path(s, n_axes):
    path = s.path
    _check(len(path.waypoints_m) >= 2, "path.waypoints_m", "needs at least 2 waypoints")
    for i, waypoint in enumerate(path.waypoints_m):
        _length(waypoint, n_axes, f"path.waypoints_m[{i}]")
    _check(
        len(path.times_s) == len(path.waypoints_m),
        "path.times_s",
        f"must have one time per waypoint ({len(path.waypoints_m)}), got {len(path.times_s)}",
    )
    _finite(path.times_s, "path.times_s")
    _check(path.times_s[0] == 0.0, "path.times_s", "must start at 0")
    _check(bool(np.all(np.diff(path.times_s) > 0)), "path.times_s", "must increase strictly")


def _validate_truss(truss, field):
    for name in ("length_m", "mass_per_length_kg_m", "bending_stiffness_n_m2", "damping_ratio"):
        _positive(getattr(truss, name), f"{field}.{name}")
    _check(
        MIN_DAMPING_RATIO <= truss.damping_ratio < 1,
        f"{field}.damping_ratio",
        f"must be in [{MIN_DAMPING_RATIO:g}, 1) (a built truss, underdamped)",
    )
    _check(1 <= truss.modes <= MAX_MODES, f"{field}.modes", f"must be in 1..{MAX_MODES}")
    _length(truss.axis, 3, f"{field}.axis")
    _check(np.linalg.norm(truss.axis) > 0, f"{field}.axis", "must not be zero")
    _nonnegative(truss.radius_m, f"{field}.radius_m")
    for i, attached in enumerate(truss.attached):
        _positive(attached.mass_kg, f"{field}.attached[{i}].mass_kg")
        _check(
            0 < attached.at_fraction <= 1, f"{field}.attached[{i}].at_fraction", "must be in (0, 1]"
        )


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
            _check(
                values[0] <= values[1],
                f"truss_spread.{name}",
                "must be [low, high] with low <= high",
            )
        _check(
            MIN_DAMPING_RATIO <= spread.damping_ratio[0] and spread.damping_ratio[1] < 1,
            "truss_spread.damping_ratio",
            f"must lie in [{MIN_DAMPING_RATIO:g}, 1)",
        )
    _check(
        spread is None or s.site is not None,
        "truss_spread",
        "needs a site (the study is of its clearance)",
    )
    if s.site is not None:
        _check(
            s.path is not None, "site", "needs a path (its clearance is measured against the plan)"
        )
        _check(len(s.site.boxes) > 0, "site.boxes", "must not be empty")
        _check(s.site.truss_points >= 2, "site.truss_points", "must be at least 2 (root and tip)")
        for i, box in enumerate(s.site.boxes):
            _length(box.center_m, 3, f"site.boxes[{i}].center_m")
            _length(box.size_m, 3, f"site.boxes[{i}].size_m")
            _positive(box.size_m, f"site.boxes[{i}].size_m")
    heaviest = s.orbit.mass_kg + s.truss.mass_kg()
    if spread is not None:
        heaviest = max(
            heaviest,
            s.orbit.mass_kg * (1 + spread.mass_ratio[1]) + sum(a.mass_kg for a in s.truss.attached),
        )
    # A mass above 1/phi_low_2 still flies: it breaks the guarantee's premise, which the run's
    # assumptions report (assumptions.mass), not a physical impossibility to refuse.
    if s.path is not None and s.thrusters is not None:
        # The path must be flyable by the heaviest truss tried with the thrusters' side thrust.
        need = heaviest * peak_acceleration_m_s2(s.path)
        have = side_thrust_n(s.thrusters).min(axis=1)
        for axis in range(3):
            _check(
                need[axis] <= have[axis],
                "path",
                f"needs {need[axis]:.3g} N on {AXIS_NAMES[axis]} for {heaviest:g} kg; "
                f"the thrusters "
                f"give {have[axis]:.3g} N: slow the path or add thrust",
            )


def _validate_run(s):
    _positive(s.duration_s, "duration_s")
    _check(s.duration_s <= MAX_DURATION_S, "duration_s", f"must be <= {MAX_DURATION_S:g} s")
    _check(0 <= s.random_seed < 2**32, "random_seed", "must be in [0, 2^32)")
    _positive(s.control_period_s, "control_period_s")
    _check(s.control_period_s <= s.duration_s, "control_period_s", "must not exceed duration_s")
    samples = s.duration_s / s.control_period_s
    _check(
        samples <= MAX_SAMPLES,
        "control_period_s",
        f"{samples:.3g} samples of duration_s / control_period_s exceed {MAX_SAMPLES:g} "
        "(each is logged)",
    )
    if s.steady_from_s is not None:
        _nonnegative(s.steady_from_s, "steady_from_s")
        _check(
            s.steady_from_s < s.duration_s,
            "steady_from_s",
            f"must be < duration_s ({s.steady_from_s:g} >= {s.duration_s:g}); "
            "or null for the last (1 - steady_fraction) of the run",
        )
    _finite(s.steady_fraction, "steady_fraction")
    _check(
        0 <= s.steady_fraction < 1, "steady_fraction", f"must be in [0, 1), got {s.steady_fraction}"
    )
    _check(
        1 <= s.max_steps_per_period <= 10**7,
        "max_steps_per_period",
        f"must be in 1..1e7, got {s.max_steps_per_period}",
    )


def _validate_plant(s, n_axes):
    p, pf = s.plant(), s.plant_field()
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


def _validate_reference(s, n_axes):
    if s.path is not None:
        _validate_path(s, n_axes)
        return
    r = s.reference  # with a path the sinusoid is not used
    for field in ("amplitude_m", "period_s", "phase_deg", "offset_m"):
        _length(getattr(r, field), n_axes, f"reference.{field}")
    _positive(r.period_s, "reference.period_s")


PPC_POSITIVE = (
    "K11",
    "K12",
    "K21",
    "K22",
    "eps1",
    "eps2",
    "r1",
    "r2",
    "phi_low_1",
    "phi_low_2",
    "rbf_width",
)
PPC_NONNEGATIVE = ("sigma1", "sigma2", "b1", "b2")


def _validate_ppc(c):
    for field in PPC_POSITIVE:
        _positive(getattr(c, field), f"ppc.{field}")
    for field in PPC_NONNEGATIVE:
        _nonnegative(getattr(c, field), f"ppc.{field}")
    if c.feedforward_mass_kg is not None:
        _positive(c.feedforward_mass_kg, "ppc.feedforward_mass_kg")
    _check(
        c.adaptive_drive in ADAPTIVE_DRIVES,
        "ppc.adaptive_drive",
        f"must be one of {', '.join(ADAPTIVE_DRIVES)}, got {c.adaptive_drive!r}",
    )
    for field in ("l1", "l2"):
        nodes = getattr(c, field)
        _check(
            1 <= nodes <= MAX_RBF_NODES,
            f"ppc.{field}",
            f"must be in 1..{MAX_RBF_NODES}, got {nodes}",
        )
    _length(c.theta_hat0, 2, "ppc.theta_hat0")
    _nonnegative(c.theta_hat0, "ppc.theta_hat0")
    _validate_rbf_boxes(c)


def _validate_rbf_boxes(c):
    boxes = [getattr(c, f) for f in RBF_BOX_FIELDS]
    _check(
        all(b is None for b in boxes) or all(b is not None for b in boxes),
        "ppc.rbf1_low",
        "give all four of rbf1_low, rbf1_high, rbf2_low, rbf2_high, or none (placed by the rule)",
    )
    _finite(c.rbf_box_reach, "ppc.rbf_box_reach")
    _check(
        0 < c.rbf_box_reach < 1, "ppc.rbf_box_reach", f"must be in (0, 1), got {c.rbf_box_reach}"
    )
    if boxes[0] is None:
        return
    for net, dim in (("rbf1", 3), ("rbf2", 6)):
        low, high = getattr(c, f"{net}_low"), getattr(c, f"{net}_high")
        _length(low, dim, f"ppc.{net}_low")
        _length(high, dim, f"ppc.{net}_high")
        _check(
            all(h > lo for lo, h in zip(low, high)),
            f"ppc.{net}_high",
            "must exceed the low entries",
        )


def _validate_pid(pid):
    for field in ("kp", "ki", "kd"):
        _nonnegative(getattr(pid, field), f"pid.{field}")
    _positive(pid.nominal_mass_kg, "pid.nominal_mass_kg")


def _validate_mpc(mpc):
    _check(
        isinstance(mpc.horizon_steps, int) and 1 <= mpc.horizon_steps <= MAX_HORIZON_STEPS,
        "mpc.horizon_steps",
        f"must be a whole number from 1 to {MAX_HORIZON_STEPS}, got {mpc.horizon_steps}",
    )
    for field in ("position_weight", "velocity_weight", "fuel_weight", "margin_sigmas"):
        _nonnegative(getattr(mpc, field), f"mpc.{field}")
    # R > 0 keeps the program strictly convex in the moves and the Riccati equation solvable.
    _positive(mpc.effort_weight, "mpc.effort_weight")
    _positive(mpc.slack_weight, "mpc.slack_weight")
    if mpc.mass_kg is not None:
        _positive(mpc.mass_kg, "mpc.mass_kg")


def _validate_cbf(cbf):
    if cbf.rate_1_s is not None:
        _positive(cbf.rate_1_s, "cbf.rate_1_s")
    if cbf.mass_range_kg is not None:
        _length(cbf.mass_range_kg, 2, "cbf.mass_range_kg")
        _positive(cbf.mass_range_kg, "cbf.mass_range_kg")
        low, high = cbf.mass_range_kg
        _check(low <= high, "cbf.mass_range_kg", f"must be [low, high], got {cbf.mass_range_kg}")
    if cbf.margin_m_s2 is not None:
        _nonnegative(cbf.margin_m_s2, "cbf.margin_m_s2")


def _validate_simulator(sim):
    schemes = GetIntegrationSchemes()
    _check(
        sim.integration_scheme in schemes,
        "simulator_config.integration_scheme",
        f"unknown {sim.integration_scheme!r}; known: {', '.join(schemes)}",
    )
    _positive(sim.max_step_size, "simulator_config.max_step_size")
    _check(
        sim.max_step_size >= MIN_MAX_STEP_S,
        "simulator_config.max_step_size",
        f"must be at least {MIN_MAX_STEP_S:g} s (a run would take forever)",
    )
    _positive(sim.accuracy, "simulator_config.accuracy")
    _check(sim.accuracy <= 0.1, "simulator_config.accuracy", "must be at most 0.1 (relative)")
    _check(
        sim.start_time == 0.0,
        "simulator_config.start_time",
        "must be 0 (the corridor starts at t = 0)",
    )


def _validate_initial_error(s):
    # The transformation is defined only strictly inside the corridor, including at t = 0.
    e0 = np.asarray(s.plant().initial_position_m) - s.planned_path_at(0.0)[0]
    e_h0 = prescribed_bound(0.0, s.bound)
    _check(
        np.all(np.abs(e0) < e_h0),
        f"{s.plant_field()}.initial_position_m",
        f"initial error {np.round(e0, 6).tolist()} m is not inside the corridor "
        f"e_h(0) = {e_h0:g} m",
    )


def _validate_perturbation(s, n_axes):
    p = s.perturbation
    if p is None:
        return
    for field in ("bias_n", "sine_amplitude_n", "sine_frequency_hz", "sine_phase_rad", "step_n"):
        if getattr(p, field) is not None:
            _length(getattr(p, field), n_axes, f"perturbation.{field}")
    if p.sine_amplitude_n is not None:
        _check(
            p.sine_frequency_hz is not None,
            "perturbation.sine_frequency_hz",
            "is needed with sine_amplitude_n",
        )
    if p.sine_frequency_hz is not None:
        _nonnegative(p.sine_frequency_hz, "perturbation.sine_frequency_hz")
    _nonnegative(p.step_time_s, "perturbation.step_time_s")
    if p.side_scale is not None:
        _length(p.side_scale, 2 * n_axes, "perturbation.side_scale")
        _check(
            np.all((np.asarray(p.side_scale) >= 0) & (np.asarray(p.side_scale) <= 2)),
            "perturbation.side_scale",
            f"each side's share must be in [0, 2] (0: failed), got {p.side_scale}",
        )
    if p.misalignment_rad is not None:
        _length(p.misalignment_rad, 3 if n_axes == 3 else 1, "perturbation.misalignment_rad")
        _check(
            np.linalg.norm(p.misalignment_rad) <= 0.5,
            "perturbation.misalignment_rad",
            f"must turn the force by at most 0.5 rad, got {p.misalignment_rad}",
        )


def validate(s):
    """Raise ScenarioError naming the first field whose value cannot describe a valid run."""
    _validate_run(s)
    _check(
        (s.orbit is None) != (s.table is None),
        "orbit",
        "exactly one of orbit and table must be given (the other null)",
    )
    n_axes = 3 if s.orbit is not None else 2
    _validate_plant(s, n_axes)
    _validate_actuators_and_camera(s, n_axes)
    _validate_reference(s, n_axes)
    _validate_towing(s)
    _validate_perturbation(s, n_axes)
    _nonnegative(s.bound.a, "bound.a")
    _positive(s.bound.T, "bound.T")
    _positive(s.bound.b, "bound.b")
    _validate_ppc(s.ppc)
    _validate_pid(s.pid)
    _validate_mpc(s.mpc)
    _validate_cbf(s.cbf)
    _validate_bias_estimate(s.bias_estimate)
    for name, value in s.controller_gains.items():  # the plug-in itself says which it knows
        _finite(value, f"controller_gains.{name}")
    _validate_simulator(s.simulator_config)
    _validate_initial_error(s)
