description: Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass.
name: paper-orbit
duration_s: 1000.0
random_seed: 358
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.5
max_steps_per_period: 5000
orbit:
  mass_kg: 234.1085625623703
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.08112923480967105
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
perturbation: null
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
