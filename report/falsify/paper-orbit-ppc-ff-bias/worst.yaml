# ppc-drake falsify: the worst case found for ppc-ff-bias (cma evaluation 30), robustness 0.31735056646409876, ok
# rerun: ppc-drake simulate paper-orbit --controller ppc-ff-bias --config report/falsify/paper-orbit-ppc-ff-bias/worst.yaml
description: Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass.
name: paper-orbit
duration_s: 1000.0
random_seed: 0
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.5
max_steps_per_period: 5000
orbit:
  mass_kg: 296.41003455634853
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.14650715516887552
  disturbance_period_s: 0.1
  initial_position_m: [5.025295946214829, 10.31481267400327, -0.13680907530541297]
  initial_velocity_m_s: [0.04208722600519155, -0.2947768748212216, -0.2603077230073129]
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
  bias_n: [-0.095172636276185, -0.022956669168765653, -0.06373654716994084]
  sine_amplitude_n: [0.009357655478451762, 0.061994481194839884, 0.07275187361807611]
  sine_frequency_hz: [0.08952781805592641, 0.046315380483540655, 0.05015098006047149]
  sine_phase_rad: [5.538970426142108, 3.5606610835011554, 1.7078827642928127]
  step_n: [0.04494168679877142, 0.03920780653190853, -0.003395030998115625]
  step_time_s: 627.2030930858892
  side_scale: [0.5531660099910041, 0.56384401172311, 0.5512042061941158, 0.501203376794991, 0.8980945498658361,
    0.7465619812904699]
  misalignment_rad: [-0.014992278569853176, -0.016366461457182985, 0.011449367568004697]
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
