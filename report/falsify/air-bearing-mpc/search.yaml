# Everything this folder's rows depend on: reusing it with any of it different
# is refused (the budget may grow; evaluations already done are kept).
preset: air-bearing
controller: mpc
search: {seed: 0, population: 8, initial_step: 0.3, cma: 4.6.0}
parameters:
  camera.latency_s: [0.0, 0.05]
  camera.noise_std_m: [0.0005, 0.002]
  perturbation.bias_n[0]: [-0.002, 0.002]
  perturbation.bias_n[1]: [-0.002, 0.002]
  perturbation.misalignment_rad[0]: [-0.02, 0.02]
  perturbation.side_scale[0]: [0.5, 1.0]
  perturbation.side_scale[1]: [0.5, 1.0]
  perturbation.side_scale[2]: [0.5, 1.0]
  perturbation.side_scale[3]: [0.5, 1.0]
  perturbation.sine_amplitude_n[0]: [0.0, 0.002]
  perturbation.sine_amplitude_n[1]: [0.0, 0.002]
  perturbation.sine_frequency_hz[0]: [0.0005, 0.05]
  perturbation.sine_frequency_hz[1]: [0.0005, 0.05]
  perturbation.sine_phase_rad[0]: [0.0, 6.283]
  perturbation.sine_phase_rad[1]: [0.0, 6.283]
  perturbation.step_n[0]: [-0.002, 0.002]
  perturbation.step_n[1]: [-0.002, 0.002]
  perturbation.step_time_s: [0.0, 2000.0]
  table.disturbance_std_n: [0.001, 0.004]
  table.drag_n_s_m: [0.1, 0.4]
  table.initial_position_m[0]: [-0.2, 0.2]
  table.initial_position_m[1]: [-0.2, 0.2]
  table.initial_velocity_m_s[0]: [-0.005, 0.005]
  table.initial_velocity_m_s[1]: [-0.005, 0.005]
  table.mass_kg: [250.0, 300.0]
  table.slope_rad[0]: [-2e-05, 2e-05]
  table.slope_rad[1]: [-2e-05, 2e-05]
code: {ppc_drake: 0.1.0, source: 54c127897017877e, drake: 1.51.1, numpy: 2.4.6, numba: 0.68.1, python: 3.11.7}
scenario:
  description: 'Paper section 6 air-bearing experiment: PPC-RBFNN vs PID on the 3 m table, camera and fans
    in the loop.'
  name: air-bearing
  duration_s: 2000.0
  random_seed: 0
  control_period_s: 0.1
  steady_from_s: null
  steady_fraction: 0.5
  max_steps_per_period: 5000
  orbit: null
  table:
    mass_kg: 300.0
    slope_rad: [1.0e-05, -1.0e-05]
    drag_n_s_m: 0.2
    disturbance_std_n: 0.002
    disturbance_period_s: 0.1
    initial_position_m: [0.0, 0.0]
    initial_velocity_m_s: [0.0, 0.0]
  thrusters: null
  servo_fans: {thrust_limit_n: 0.5, time_constant_s: 0.2}
  camera: {noise_std_m: 0.001, period_s: 0.1, latency_s: 0.0, acceleration_std_m_s2: 0.0001, prediction_periods: 1,
    model_mass_kg: 300.0}
  reference:
    amplitude_m: [1.0, 1.0]
    period_s: [570.0, 570.0]
    phase_deg: [0.0, 90.0]
    offset_m: [0.0, -1.0]
  path: null
  truss: null
  truss_spread: null
  site: null
  bound: {a: 0.5, T: 300.0, b: 0.05}
  perturbation:
    bias_n: [0.0, 0.0]
    sine_amplitude_n: [0.0, 0.0]
    sine_frequency_hz: [0.01, 0.01]
    sine_phase_rad: [0.0, 0.0]
    step_n: [0.0, 0.0]
    step_time_s: 0.0
    side_scale: [1.0, 1.0, 1.0, 1.0]
    misalignment_rad: [0.0]
  bias_estimate: {acceleration_std_m_s2: 0.0001, walk_m_s2_per_sqrt_s: 3.0e-06}
  ppc:
    K11: 0.5
    K12: 0.0001
    K21: 0.02
    K22: 0.001
    eps1: 1.0e-05
    eps2: 1.0e-06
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
    mass_range_kg: [250.0, 300.0]
  controller_gains: {}
  simulator_config: {integration_scheme: runge_kutta3, max_step_size: 0.1, accuracy: 0.0001, use_error_control: true,
    start_time: 0.0, target_realtime_rate: 0.0, publish_every_time_step: false}
