# ppc-drake falsify: the worst case found for ppc-ff-cbf (cma evaluation 16), robustness -0.6854064904092826, stalled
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
  mass_kg: 298.95293466725786
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.17678103142886725
  disturbance_period_s: 0.1
  initial_position_m: [-4.896432581587744, 17.35093658643654, 9.98515406535158]
  initial_velocity_m_s: [-0.2786624140620159, 0.056406384191025394, 0.05127618771930842]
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
  bias_n: [-0.006970632988730852, -0.04313656552720635, 0.09711550283007633]
  sine_amplitude_n: [0.06196012428640103, 0.02680838482788325, 0.08733013291909549]
  sine_frequency_hz: [0.08273016664229305, 0.07821438504555733, 0.09853994375180064]
  sine_phase_rad: [5.1113247527850785, 3.5424497280611105, 4.849955978493234]
  step_n: [0.030833557312672205, -0.02360575468215345, -0.015672961104099672]
  step_time_s: 479.77090219115627
  side_scale: [0.8222058376116448, 0.7262010770312657, 0.5001233595325179, 0.5131217540457766, 0.6071172794675816,
    0.8151428652244682]
  misalignment_rad: [0.013041759940329457, -0.019937711091670064, -0.0008853334087808654]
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
cbf: {rate_1_s: null, margin_m_s2: null, mass_kg: null}
controller_gains: {}
simulator_config: {integration_scheme: runge_kutta3, max_step_size: 0.1, accuracy: 0.0001, use_error_control: true,
  start_time: 0.0, target_realtime_rate: 0.0, publish_every_time_step: false}
