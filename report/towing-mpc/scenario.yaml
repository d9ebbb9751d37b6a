description: A tug tows a flexible truss into a slot between two assembled trusses (docs/model.md sections
  8-9).
name: towing
duration_s: 1200.0
random_seed: 0
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.75
max_steps_per_period: 5000
orbit:
  mass_kg: 300.0
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.01
  disturbance_period_s: 0.1
  initial_position_m: [-12.0, -45.0, 4.0]
  initial_velocity_m_s: [0.0, 0.0, 0.0]
table: null
thrusters:
  thrusters:
  - direction: [1.0, 0.0, 0.0]
    thrust_n: 1.0
  - direction: [1.0, 0.0, 0.0]
    thrust_n: 1.0
  - direction: [-1.0, 0.0, 0.0]
    thrust_n: 1.0
  - direction: [-1.0, 0.0, 0.0]
    thrust_n: 1.0
  - direction: [0.0, 1.0, 0.0]
    thrust_n: 1.0
  - direction: [0.0, 1.0, 0.0]
    thrust_n: 1.0
  - direction: [0.0, -1.0, 0.0]
    thrust_n: 1.0
  - direction: [0.0, -1.0, 0.0]
    thrust_n: 1.0
  - direction: [0.0, 0.0, 1.0]
    thrust_n: 1.0
  - direction: [0.0, 0.0, 1.0]
    thrust_n: 1.0
  - direction: [0.0, 0.0, -1.0]
    thrust_n: 1.0
  - direction: [0.0, 0.0, -1.0]
    thrust_n: 1.0
  min_impulse_bit_n_s: 0.02
  specific_impulse_s: 220.0
  pwm_period_s: 0.1
servo_fans: null
camera: {noise_std_m: 0.01, period_s: 0.1, latency_s: 0.0, acceleration_std_m_s2: 0.001, prediction_periods: 1,
  model_mass_kg: null}
reference:
  amplitude_m: [10.0, 10.0, 10.0]
  period_s: [100.0, 100.0, 100.0]
  phase_deg: [0.0, 90.0, 0.0]
  offset_m: [0.0, 0.0, 0.0]
path:
  waypoints_m:
  - [-12.0, -45.0, 4.0]
  - [0.0, -36.0, 0.0]
  - [0.0, 0.0, 0.0]
  times_s: [0.0, 300.0, 900.0]
truss:
  length_m: 30.0
  mass_per_length_kg_m: 10.0
  bending_stiffness_n_m2: 1034700.0
  damping_ratio: 0.01
  modes: 3
  axis: [0.0, 1.0, 0.0]
  radius_m: 0.5
  attached: []
truss_spread:
  count: 8
  mass_ratio: [0.2, 3.0]
  first_mode_hz: [0.05, 0.5]
  damping_ratio: [0.005, 0.02]
site:
  boxes:
  - name: truss A
    center_m: [-4.0, 15.0, 0.0]
    size_m: [1.0, 30.0, 1.0]
  - name: truss B
    center_m: [4.0, 15.0, 0.0]
    size_m: [1.0, 30.0, 1.0]
  - name: node
    center_m: [0.0, 32.5, 0.0]
    size_m: [10.0, 1.0, 1.0]
  truss_points: 31
bound: {a: 0.5, T: 300.0, b: 0.3}
perturbation: null
bias_estimate: {acceleration_std_m_s2: 0.001, walk_m_s2_per_sqrt_s: 3.3e-05}
ppc:
  K11: 0.2
  K12: 0.0001
  K21: 0.003
  K22: 0.001
  eps1: 0.0001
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
  phi_low_2: 0.0008333
  theta_hat0: [0.2, 0.1]
  rbf1_low: null
  rbf1_high: null
  rbf2_low: null
  rbf2_high: null
  rbf_box_reach: 0.95
  rbf_width: 0.5
  adaptive_drive: held
  feedforward_mass_kg: 657.0
pid: {kp: 0.3399, ki: 0.01098, kd: 2.533, nominal_mass_kg: 1200.0}
mpc: {horizon_steps: 30, position_weight: 1.0, velocity_weight: 0.0, effort_weight: 10.0, fuel_weight: 0.0,
  slack_weight: 1000000.0, mass_kg: null, margin_sigmas: 3.0}
cbf:
  rate_1_s: null
  margin_m_s2: null
  mass_range_kg: [360.0, 1200.0]
controller_gains: {}
simulator_config: {integration_scheme: runge_kutta3, max_step_size: 0.1, accuracy: 0.0001, use_error_control: true,
  start_time: 0.0, target_realtime_rate: 0.0, publish_every_time_step: false}
