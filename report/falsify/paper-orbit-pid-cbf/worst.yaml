# ppc-drake falsify: the worst case found for pid-cbf (cma evaluation 33), robustness 0.054249142086578606, ok
# rerun: ppc-drake simulate paper-orbit --controller pid-cbf --config report/falsify/paper-orbit-pid-cbf/worst.yaml
description: Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass.
name: paper-orbit
duration_s: 1000.0
random_seed: 0
control_period_s: 0.1
steady_from_s: null
steady_fraction: 0.5
max_steps_per_period: 5000
orbit:
  mass_kg: 299.99787729829717
  gravitational_parameter_m3_s2: 398600440000000.0
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.19759303261086286
  disturbance_period_s: 0.1
  initial_position_m: [-5.4600006093725275, 0.01034013976001881, 4.23945105455066]
  initial_velocity_m_s: [-0.21135928695505402, -0.3702210788285958, 0.4433936735770062]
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
  bias_n: [-0.09693009580549997, -0.045948861488240546, -0.04119915468374849]
  sine_amplitude_n: [0.027823219214548306, 0.010737972312338855, 0.04749720340799783]
  sine_frequency_hz: [0.07982555476549218, 0.02897010622375636, 0.02469544136672832]
  sine_phase_rad: [4.904941868699781, 5.859409939057802, 0.671528800180671]
  step_n: [-0.08748793283274009, 0.06562768845364417, -0.022520317839266918]
  step_time_s: 367.577595828001
  side_scale: [0.9355492883530264, 0.9573949308647564, 0.5005780953049963, 0.7487800776207532, 0.9516704142001826,
    0.8753853595395056]
  misalignment_rad: [0.005423879612059111, -0.014815401930248637, 0.012253826981121128]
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
