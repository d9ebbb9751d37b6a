# Everything this folder's rows depend on: reusing it with any of it different
# is refused (the budget may grow; evaluations already done are kept).
preset: paper-orbit
controller: ppc-ff-cbf
search: {seed: 0, population: 8, initial_step: 0.3, cma: 4.6.0}
parameters:
  orbit.disturbance_std_n: [0.05, 0.2]
  orbit.initial_position_m[0]: [-10.0, 10.0]
  orbit.initial_position_m[1]: [0.0, 20.0]
  orbit.initial_position_m[2]: [-10.0, 10.0]
  orbit.initial_velocity_m_s[0]: [-0.5, 0.5]
  orbit.initial_velocity_m_s[1]: [-0.5, 0.5]
  orbit.initial_velocity_m_s[2]: [-0.5, 0.5]
  orbit.mass_kg: [200.0, 300.0]
  perturbation.bias_n[0]: [-0.1, 0.1]
  perturbation.bias_n[1]: [-0.1, 0.1]
  perturbation.bias_n[2]: [-0.1, 0.1]
  perturbation.misalignment_rad[0]: [-0.02, 0.02]
  perturbation.misalignment_rad[1]: [-0.02, 0.02]
  perturbation.misalignment_rad[2]: [-0.02, 0.02]
  perturbation.side_scale[0]: [0.5, 1.0]
  perturbation.side_scale[1]: [0.5, 1.0]
  perturbation.side_scale[2]: [0.5, 1.0]
  perturbation.side_scale[3]: [0.5, 1.0]
  perturbation.side_scale[4]: [0.5, 1.0]
  perturbation.side_scale[5]: [0.5, 1.0]
  perturbation.sine_amplitude_n[0]: [0.0, 0.1]
  perturbation.sine_amplitude_n[1]: [0.0, 0.1]
  perturbation.sine_amplitude_n[2]: [0.0, 0.1]
  perturbation.sine_frequency_hz[0]: [0.001, 0.1]
  perturbation.sine_frequency_hz[1]: [0.001, 0.1]
  perturbation.sine_frequency_hz[2]: [0.001, 0.1]
  perturbation.sine_phase_rad[0]: [0.0, 6.283]
  perturbation.sine_phase_rad[1]: [0.0, 6.283]
  perturbation.sine_phase_rad[2]: [0.0, 6.283]
  perturbation.step_n[0]: [-0.1, 0.1]
  perturbation.step_n[1]: [-0.1, 0.1]
  perturbation.step_n[2]: [-0.1, 0.1]
  perturbation.step_time_s: [0.0, 1000.0]
code: {ppc_drake: 0.1.0, source: 54c127897017877e, drake: 1.51.1, numpy: 2.4.6, numba: 0.68.1, python: 3.11.7}
scenario:
  description: Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass.
  name: paper-orbit
  duration_s: 1000.0
  random_seed: 0
  control_period_s: 0.1
  steady_from_s: null
  steady_fraction: 0.5
  max_steps_per_period: 5000
  orbit:
    mass_kg: 300.0
    gravitational_parameter_m3_s2: 398600440000000.0
    orbit_radius_m: 6771393.0
    disturbance_std_n: 0.1
    disturbance_period_s: 0.1
    initial_position_m: [0.0, 0.0, 0.0]
    initial_velocity_m_s: [0.0, 0.0, 0.0]
  table: null
  thrusters: null
  servo_fans: null
  camera: null
  reference:
    amplitude_m: [10.0, 10.0, 10.0]
    period_s: [100.0, 100.0, 100.0]
    phase_deg: [0.0, 90.0, 0.0]
    offset_m: [0.0, 0.0, 0.0]
  path: null
  truss: null
  truss_spread: null
  site: null
  bound: {a: 30.0, T: 100.0, b: 0.5}
  perturbation:
    bias_n: [0.0, 0.0, 0.0]
    sine_amplitude_n: [0.0, 0.0, 0.0]
    sine_frequency_hz: [0.01, 0.01, 0.01]
    sine_phase_rad: [0.0, 0.0, 0.0]
    step_n: [0.0, 0.0, 0.0]
    step_time_s: 0.0
    side_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    misalignment_rad: [0.0, 0.0, 0.0]
  bias_estimate: {acceleration_std_m_s2: 0.00033, walk_m_s2_per_sqrt_s: 0.005}
  ppc:
    K11: 5.0
    K12: 0.0001
    K21: 2.0
    K22: 0.001
    eps1: 0.01
    eps2: 0.01
    r1: 0.01
    r2: 0.01
    sigma1: 0.01
    sigma2: 0.01
    b1: 1.0
    b2: 0.01
    l1: 8
    l2: 256
    phi_low_1: 1.0
    phi_low_2: 0.0033333333333333335
    theta_hat0: [0.2, 0.1]
    rbf1_low: null
    rbf1_high: null
    rbf2_low: null
    rbf2_high: null
    rbf_box_reach: 0.95
    rbf_width: 0.5
    adaptive_drive: held
    feedforward_mass_kg: null
  pid: {kp: 0.3399, ki: 0.01098, kd: 2.533, nominal_mass_kg: 300.0}
  mpc: {horizon_steps: 30, position_weight: 1.0, velocity_weight: 0.0, effort_weight: 10.0, fuel_weight: 0.0,
    slack_weight: 1000000.0, mass_kg: null, margin_sigmas: 3.0}
  cbf:
    rate_1_s: null
    margin_m_s2: null
    mass_range_kg: [200.0, 300.0]
  controller_gains: {}
  simulator_config: {integration_scheme: runge_kutta3, max_step_size: 0.1, accuracy: 0.0001, use_error_control: true,
    start_time: 0.0, target_realtime_rate: 0.0, publish_every_time_step: false}
