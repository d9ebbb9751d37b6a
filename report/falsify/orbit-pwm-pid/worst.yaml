# ppc-drake falsify: the worst case found for pid (cma evaluation 0), robustness -0.9438430268320922, breached
# rerun: ppc-drake simulate orbit-pwm --controller pid --config report/falsify/orbit-pwm-pid/worst.yaml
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
  mass_kg: 242.51879254934312
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.00010123220324025077
  disturbance_period_s: 0.1
  initial_position_m: [4.6781080338191074, 0.2596237723575783, -0.4095334590496651]
  initial_velocity_m_s: [0.0009929499214263657, -0.00045672870780130324, 0.00019142564534341895]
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
camera: {noise_std_m: 0.00974709220585205, period_s: 0.1, latency_s: 0.04901729064199639, acceleration_std_m_s2: 3.0e-05,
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
  bias_n: [8.772772946702476e-05, -9.536893550140955e-05, -1.9345363872777136e-05]
  sine_amplitude_n: [7.70485717023931e-05, 6.507532549104182e-05, 7.702660508850769e-05]
  sine_frequency_hz: [0.006038511465932736, 0.009370004946820797, 0.004541315158220733]
  sine_phase_rad: [2.636537560619312, 4.141208434889208, 1.8377327745320509]
  step_n: [-2.3806265865502596e-05, -4.123224686680705e-05, -5.071472927080565e-05]
  step_time_s: 1194.4655179854485
  side_scale: [0.7241351776782523, 0.618318039360154, 0.756332224833884, 0.8374246549800901, 0.5849024064113454,
    0.921713707809906]
  misalignment_rad: [-0.004608737846071933, 0.013605505415412476, -0.013198978039981728]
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
