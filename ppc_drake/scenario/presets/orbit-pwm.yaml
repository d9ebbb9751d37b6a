# Station keeping 5 m behind a target on the 400 km orbit with the paper's own actuators: the
# 12 cold-gas thrusters (0.01 N per direction) under PWM, the TOF camera with noise and the
# Kalman velocity estimate in the loop. Ours: the paper's reference needs 12 N and cannot be flown.
description: "Along-track station keeping with the paper's 0.01 N thrusters, PWM, TOF camera and Kalman estimate."
duration_s: 4000.0
random_seed: 0
control_period_s: 0.1
steady_fraction: 0.5  # the second half of the run
orbit:
  mass_kg: 300.0
  gravitational_parameter_m3_s2: 3.9860044e14
  orbit_radius_m: 6771393.0
  # Differential drag and solar pressure between two spacecraft at 400 km are 1e-6 to 1e-5 N;
  # 1e-4 N white at 0.1 s (ours) adds unmodelled thruster and plume effects.
  disturbance_std_n: 1.0e-4
  disturbance_period_s: 0.1
  initial_position_m: [5.3, 0.2, -0.2]
  initial_velocity_m_s: [0.0, 0.0, 0.0]
thrusters: {}  # the paper's 12 x 5 mN n-butane thrusters, PWM at 0.1 s (ppc_drake/models/actuators.py)
camera:
  noise_std_m: 0.01  # a time-of-flight camera at 5-10 m: 1 cm (1 sigma) per axis
  period_s: 0.1
  latency_s: 0.0
  acceleration_std_m_s2: 3.0e-5  # the thrusters' 3.3e-5 m/s^2 authority
  prediction_periods: 1
reference:  # 5 m behind along X, sweeping +-0.3 m every 3000 s; Y, Z held at 0
  amplitude_m: [0.3, 0.0, 0.0]
  period_s: [3000.0, 3000.0, 3000.0]
  phase_deg: [0.0, 0.0, 0.0]
  offset_m: [5.0, 0.0, 0.0]
bound:  # e_h = 1.0 exp(-t/300) + 0.1 m
  a: 1.0
  T: 300.0
  b: 0.1
ppc:
  K11: 0.015
  K12: 1.0e-4
  K21: 1.0e-3
  K22: 1.0e-3
  eps1: 1.0e-6
  eps2: 1.0e-8
# The MPC's effort weight, from the thrusters and the camera: 10 mN on 300 kg is 3.3e-5 m/s^2,
# and R = 1e5 s^4/m^2 gives K = [3.1e-3 1/s^2, 0.079 1/s], whose position term asks for all of
# it at a 1 cm error (the camera's noise). The default R = 10 (K = [0.30, 0.78]) would ask for
# 90x the thrusters' authority at that error, i.e. saturate on the noise at every sample.
mpc:
  effort_weight: 1.0e5
# RK3: the run stays away from the corridor (steady |e|/e_h about 0.36); it matches radau3 to
# 1e-6 m in the steady error and 0.002 N s in the delivered impulse, 1.4x faster.
simulator_config:
  integration_scheme: runge_kutta3
  max_step_size: 0.1
  accuracy: 1.0e-4
  use_error_control: true
# ppc-ff-bias's bias state in the camera's filter (docs/ppc-ff.md). White: the filter's own 3e-5.
# Walk: the biases here are the CW pull the law does not know (3 n^2 x = 8e-7 m/s^2 at 0.2 m
# radial) and the path's 1.3e-6 m/s^2 through the mass, both turning with the 3000 s sweep
# (w = 2.1e-3 rad/s): rate below 5e-9 m/s^3, spread over 1/w = 480 s: 1e-7.
bias_estimate:
  acceleration_std_m_s2: 3.0e-5
  walk_m_s2_per_sqrt_s: 1.0e-7
# The barrier filter holds for every mass the campaign draws (campaigns/orbit-pwm.yaml).
cbf:
  mass_range_kg: [200.0, 300.0]
