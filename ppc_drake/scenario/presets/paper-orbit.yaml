# Paper section 5: three-axis tracking in a 400 km circular orbit, with a PPC tuning that keeps
# every axis inside the corridor (the paper's own gains breach it: see paper-orbit-literal).
description: "Paper section 5 orbit scenario; PPC tuned, PID with the paper's gains per unit mass."
duration_s: 1000.0
random_seed: 0
control_period_s: 0.1
orbit:
  mass_kg: 300.0
  gravitational_parameter_m3_s2: 3.9860044e14
  orbit_radius_m: 6771393.0
  disturbance_std_n: 0.1
  disturbance_period_s: 0.1
  initial_position_m: [0.0, 0.0, 0.0]
  initial_velocity_m_s: [0.0, 0.0, 0.0]
reference:  # y_r = [10 sin(pi t/50), 10 cos(pi t/50), 10 sin(pi t/50)] m
  amplitude_m: [10.0, 10.0, 10.0]
  period_s: [100.0, 100.0, 100.0]
  phase_deg: [0.0, 90.0, 0.0]
  offset_m: [0.0, 0.0, 0.0]
bound:  # e_h = 30 exp(-t/100) + 0.5 m
  a: 30.0
  T: 100.0
  b: 0.5
ppc:
  K11: 5.0  # 6 gives 0.037 m but 3.2x the impulse of PID (chatter); 7 and above chatter more
  K12: 1.0e-4
  K21: 2.0
  K22: 1.0e-3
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
  phi_low_2: 0.0033333333333333335  # 1/300 kg: the bare spacecraft
  theta_hat0: [0.2, 0.1]
  rbf_width: 0.5
# Error-controlled RK3: this run stays far from the corridor (steady |e|/e_h = 0.10), where it
# matches a runge_kutta5 accuracy-1e-10 reference to 6e-6 m, 1.45x faster than radau3.
simulator_config:
  integration_scheme: runge_kutta3
  max_step_size: 0.1
  accuracy: 1.0e-4
  use_error_control: true
pid:  # Ziegler-Nichols gains of the paper, per unit mass
  kp: 0.3399
  ki: 0.01098
  kd: 2.533
  nominal_mass_kg: 300.0
# ppc-ff-bias's bias filter on the true state (docs/ppc-ff.md). White: the disturbance, 0.1 N over
# 300 kg. Walk: the feed-forward's mass error, the one slowly varying bias here: over the campaign's
# 200-300 kg against its 300 kg it leaves up to 0.5 |y_r''| = 0.020 m/s^2, turning at w = pi/50:
# rate 1.2e-3 m/s^3; a walk whose spread over 1/w = 16 s matches it is 1.2e-3 sqrt(16) = 5e-3.
bias_estimate:
  acceleration_std_m_s2: 3.3e-4
  walk_m_s2_per_sqrt_s: 5.0e-3
# The barrier filter (pid-cbf, ppc-ff-cbf; docs/mpc-cbf.md) holds for every mass the campaign
# draws (campaigns/paper-orbit.yaml): assuming the nominal 300 kg, it refused the light draws the
# force that tracks the path and fought the nominal law in most samples.
cbf:
  mass_range_kg: [200.0, 300.0]
