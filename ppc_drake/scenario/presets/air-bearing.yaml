# Paper section 6: the ground simulator on its 3 m x 3 m granite table. Two axes (X, Y), the
# rotation held; servo fans; a monocular camera with noise and a Kalman velocity estimate.
description: "Paper section 6 air-bearing experiment: PPC-RBFNN vs PID on the 3 m table, camera and fans in the loop."
duration_s: 2000.0  # 3.5 loops of the 570 s circle
random_seed: 0
control_period_s: 0.1
steady_fraction: 0.5  # t >= 1000 s of 2000: the paper's claim is about 5 mm after 1000 s
orbit: null
table:
  mass_kg: 300.0
  slope_rad: [1.0e-5, -1.0e-5]  # ours: a table levelled to 10 urad
  drag_n_s_m: 0.2  # ours: viscous shear of the air film
  disturbance_std_n: 0.002  # ours: air currents, fan wash, hose drag
  disturbance_period_s: 0.1
  initial_position_m: [0.0, 0.0]
  initial_velocity_m_s: [0.0, 0.0]
servo_fans:
  thrust_limit_n: 0.5
  time_constant_s: 0.2
camera:
  noise_std_m: 0.001  # a monocular camera at 2-3 m: 1 mm (1 sigma) per axis
  period_s: 0.1
  latency_s: 0.0
  acceleration_std_m_s2: 1.0e-4
  prediction_periods: 1
  # The commanded force enters the filter as a known acceleration over the nominal 300 kg: without
  # it the filter lags the fans' accelerations and the best PPC tuning held 13 mm, not 4 mm.
  model_mass_kg: 300.0
reference:  # y_r = [sin(pi t/285), cos(pi t/285) - 1] m: a 1 m circle every 570 s
  amplitude_m: [1.0, 1.0]
  period_s: [570.0, 570.0]
  phase_deg: [0.0, 90.0]
  offset_m: [0.0, -1.0]
bound:  # e_h = 0.5 exp(-t/300) + 0.05 m
  a: 0.5
  T: 300.0
  b: 0.05
ppc:
  # The paper says "consistent with the simulation settings", but its gains breach (see
  # paper-orbit-literal) and the orbit tuning drives 0.01 m errors with metres-per-second
  # demands. Scaled to the table: K11 sets the steady error (y_r' / (2^-0.75 K11))^2 = 1.4 mm;
  # K21 keeps the force command near the fans' 0.5 N; eps far below z a~ at millimetres.
  K11: 0.5
  K12: 1.0e-4
  K21: 0.02
  K22: 1.0e-3
  eps1: 1.0e-5
  eps2: 1.0e-6
# ppc-ff-bias's bias state in the camera's filter (docs/ppc-ff.md). White: the filter's own
# 1e-4 (camera above; 6.7e-6, the disturbance alone, lets the velocity estimate lag into a limit
# cycle). Walk: what turns with the 570 s circle (w = 0.011 rad/s): the drag on its 0.011 m/s,
# rate 0.2 x 0.011 x w / 300 = 8e-8 m/s^3, and the feed-forward's mass error over 250-300 kg on
# its 1.2e-4 m/s^2, 2.6e-7 m/s^3; a walk whose spread over 1/w = 91 s matches their sum is
# 3.4e-7 sqrt(91) = 3e-6. The slope's constant force needs no walk at all.
bias_estimate:
  acceleration_std_m_s2: 1.0e-4
  walk_m_s2_per_sqrt_s: 3.0e-6
# The barrier filter holds for every mass the campaign draws (campaigns/air-bearing.yaml).
cbf:
  mass_range_kg: [250.0, 300.0]
