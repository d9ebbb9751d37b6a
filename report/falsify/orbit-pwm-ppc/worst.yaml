# ppc-drake falsify: the worst case found for ppc (random evaluation 11), robustness -0.9208770011970266, stalled
# rerun: ppc-drake simulate orbit-pwm --controller ppc --config report/falsify/orbit-pwm-ppc/worst.yaml
description: Along-track station keeping with the paper's 0.01 N thrusters, PWM, TOF camera and Kalman
  estimate.
name: orbit-pwm
duration_s: 4000.0
random_seed: 0
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.5
max_steps_per_period: 5000
orbit:
  mass_kg: 282.28071330945886
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.00012001752797663953
  disturbance_period_s: 0.1
  initial_position_m: [5.324001807649919, 0.18068632557021247, 0.33694373642907094]
  initial_velocity_m_s: [0.0005151931716642474, 0.0003825429588812093, 0.0008259482120137563]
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
camera: {noise_std_m: 0.01086940635617162, period_s: 0.1, latency_s: 0.041106857953222005, acceleration_std_m_s2: 3.0e-05,
  prediction_periods: 1, model_mass_kg: null}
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
perturbation:
  bias_n: [-6.418746248340135e-05, 4.964485501624898e-05, -8.266373537709145e-05]
  sine_amplitude_n: [8.30694265517731e-05, 1.7311363702046545e-05, 5.863783547983778e-05]
  sine_frequency_hz: [0.01917650483655196, 0.014386962044402981, 0.01961405790853403]
  sine_phase_rad: [3.6099394262264366, 6.178291961275147, 5.259166500296784]
  step_n: [5.564964522038566e-05, 7.769797738230005e-05, 2.6298303452323326e-05]
  step_time_s: 1425.4581855062859
  side_scale: [0.9689525543179947, 0.5473883391805835, 0.5024497074942877, 0.6614604018319892, 0.995372359120611,
    0.63234756419422]
  misalignment_rad: [-0.0029657503882391384, -0.0041299245138629904, -0.011913276240980614]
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
