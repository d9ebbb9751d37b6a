# ppc-drake falsify: the worst case found for ppc (cma evaluation 13), robustness 0.291991018831264, ok
# rerun: ppc-drake simulate air-bearing --controller ppc --config report/falsify/air-bearing-ppc/worst.yaml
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
  mass_kg: 264.7892193612311
  slope_rad: [1.0193440562143474e-05, 7.85472782756269e-06]
  drag_n_s_m: 0.2674333942916265
  disturbance_std_n: 0.0016903108157451494
  disturbance_period_s: 0.1
  initial_position_m: [0.19101807894546213, -0.199999992312588]
  initial_velocity_m_s: [-0.0007543298635510854, -0.0005954673609922436]
thrusters: null
servo_fans: {thrust_limit_n: 0.5, time_constant_s: 0.2}
camera: {noise_std_m: 0.0019151023015812733, period_s: 0.1, latency_s: 0.03155097769445641, acceleration_std_m_s2: 0.0001,
  prediction_periods: 1, model_mass_kg: 300.0}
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
  bias_n: [0.0007817446294298273, 0.0019490909543516738]
  sine_amplitude_n: [0.0006623123918092082, 0.0018144623052002062]
  sine_frequency_hz: [0.005468745328149813, 0.023392169767624812]
  sine_phase_rad: [1.8905648829966233, 5.07256307744488]
  step_n: [-0.0019739928218798024, -0.0019973169392702044]
  step_time_s: 1318.258021363991
  side_scale: [0.8852691933087743, 0.5463433036288186, 0.9924508952822497, 0.8490277157245916]
  misalignment_rad: [0.015923854886988605]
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
