# ppc-drake falsify: the worst case found for ppc-ff-cbf (cma evaluation 30), robustness 0.14419071867992672, ok
# rerun: ppc-drake simulate paper-orbit --controller ppc-ff-cbf --config report/falsify/paper-orbit-ppc-ff-cbf/worst.yaml
description: Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass.
name: paper-orbit
duration_s: 1000.0
random_seed: 0
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.5
max_steps_per_period: 5000
orbit:
  mass_kg: 290.8172734068595
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.19588375587384882
  disturbance_period_s: 0.1
  initial_position_m: [0.9688088036329461, 19.6199934888503, 6.701244412661072]
  initial_velocity_m_s: [-0.16950338698523904, -0.49828830240905614, 0.16910082401658044]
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
  bias_n: [-0.05805614854416106, 0.011638593162970584, 0.05832309728437168]
  sine_amplitude_n: [0.057192761966650164, 0.06717879941617654, 0.011506366929885437]
  sine_frequency_hz: [0.08416284638995224, 0.0661206544047704, 0.03545293458595691]
  sine_phase_rad: [5.147996305750259, 3.904163289676433, 6.084813038252885]
  step_n: [0.0001910288224871992, -0.06951039238587281, -0.013530135128104304]
  step_time_s: 298.6304632276735
  side_scale: [0.8963376171396524, 0.5294414007859529, 0.5000526092858274, 0.800875606899959, 0.9144462929143538,
    0.87792748312768]
  misalignment_rad: [-0.012636461511050748, 0.013142807700906405, -0.00508895326211046]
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
