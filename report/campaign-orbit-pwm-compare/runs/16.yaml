description: Along-track station keeping with the paper's 0.01 N thrusters, PWM, TOF camera and Kalman
  estimate.
name: orbit-pwm
duration_s: 4000.0
random_seed: 16
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.5
max_steps_per_period: 5000
orbit:
  mass_kg: 205.5687086080006
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 9.899842378997562e-05
  disturbance_period_s: 0.1
  initial_position_m: [5.3, 0.2, -0.2]
  initial_velocity_m_s: [0.0, 0.0, 0.0]
table: null
thrusters:
  thrusters:
  - direction: [1.0, 0.0, 0.0]
    thrust_n: 0.005
  - direction: [1.0, 0.0, 0.0]
    thrust_n: 0.005
  - direction: [-1.0, 0.0, 0.0]
    thrust_n: 0.005
  - direction: [-1.0, 0.0, 0.0]
    thrust_n: 0.005
  - direction: [0.0, 1.0, 0.0]
    thrust_n: 0.005
  - direction: [0.0, 1.0, 0.0]
    thrust_n: 0.005
  - direction: [0.0, -1.0, 0.0]
    thrust_n: 0.005
  - direction: [0.0, -1.0, 0.0]
    thrust_n: 0.005
  - direction: [0.0, 0.0, 1.0]
    thrust_n: 0.005
  - direction: [0.0, 0.0, 1.0]
    thrust_n: 0.005
  - direction: [0.0, 0.0, -1.0]
    thrust_n: 0.005
  - direction: [0.0, 0.0, -1.0]
    thrust_n: 0.005
  min_impulse_bit_n_s: 5.0e-05
  specific_impulse_s: 65.0
  pwm_period_s: 0.1
servo_fans: null
camera: {noise_std_m: 0.01, period_s: 0.1, latency_s: 0.0, acceleration_std_m_s2: 3.0e-05, prediction_periods: 1,
  model_mass_kg: null}
reference:
  amplitude_m: [0.3, 0.0, 0.0]
  period_s: [3000.0, 3000.0, 3000.0]
  phase_deg: [0.0, 0.0, 0.0]
  offset_m: [5.0, 0.0, 0.0]
path: null
truss: null
truss_spread: null
site: null
bound: {a: 1.0, T: 300.0, b: 0.1}
perturbation: null
bias_estimate: {acceleration_std_m_s2: 3.0e-05, walk_m_s2_per_sqrt_s: 1.0e-07}
ppc:
  K11: 0.015
  K12: 0.0001
  K21: 0.001
  K22: 0.001
  eps1: 1.0e-06
  eps2: 1.0e-08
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
mpc: {horizon_steps: 30, position_weight: 1.0, velocity_weight: 0.0, effort_weight: 100000.0, fuel_weight: 0.0,
  slack_weight: 1000000.0, mass_kg: null, margin_sigmas: 3.0}
cbf:
  rate_1_s: null
  margin_m_s2: null
  mass_range_kg: [200.0, 300.0]
controller_gains: {}
simulator_config: {integration_scheme: runge_kutta3, max_step_size: 0.1, accuracy: 0.0001, use_error_control: true,
  start_time: 0.0, target_realtime_rate: 0.0, publish_every_time_step: false}
