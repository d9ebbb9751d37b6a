# The towing mission (docs/model.md sections 8-9, the paper's Fig. 1, not simulated in the paper; all values ours):
# a 300 kg tug holds the root of a 30 m truss and slides it into a slot between two assembled
# trusses, 8 m apart, until its tip is 2 m short of the node that joins them. The trusses tried
# are drawn (truss_spread) from 0.2-3 tug masses, a 0.05-0.5 Hz first mode and 0.5-2 % damping.
description: "A tug tows a flexible truss into a slot between two assembled trusses (docs/model.md sections 8-9)."
duration_s: 1200.0
random_seed: 0
control_period_s: 0.1
steady_fraction: 0.75  # t >= 900 s of 1200: the hold at the assembly point
orbit:
  mass_kg: 300.0  # the tug
  gravitational_parameter_m3_s2: 3.9860044e14
  orbit_radius_m: 6771393.0
  # Thrust noise and plume impingement on the neighbours' side: 1 % of one thruster, white at 0.1 s.
  disturbance_std_n: 0.01
  disturbance_period_s: 0.1
  initial_position_m: [-12.0, -45.0, 4.0]
  initial_velocity_m_s: [0.0, 0.0, 0.0]
truss:  # the nominal truss: 300 kg, first mode 0.2 Hz (E I from beam theory), 1 % damping
  length_m: 30.0
  mass_per_length_kg_m: 10.0
  bending_stiffness_n_m2: 1.0347e6
  damping_ratio: 0.01
  modes: 3
  axis: [0.0, 1.0, 0.0]  # root to tip along +Y
  radius_m: 0.5
truss_spread:
  count: 8
  mass_ratio: [0.2, 3.0]
  first_mode_hz: [0.05, 0.5]
  damping_ratio: [0.005, 0.02]
path:  # line up with the slot (300 s), then slide in along +Y (600 s), then hold
  waypoints_m: [[-12.0, -45.0, 4.0], [0.0, -36.0, 0.0], [0.0, 0.0, 0.0]]
  times_s: [0.0, 300.0, 900.0]
site:
  boxes:
    - {name: truss A, center_m: [-4.0, 15.0, 0.0], size_m: [1.0, 30.0, 1.0]}
    - {name: truss B, center_m: [4.0, 15.0, 0.0], size_m: [1.0, 30.0, 1.0]}
    - {name: node, center_m: [0.0, 32.5, 0.0], size_m: [10.0, 1.0, 1.0]}
  truss_points: 31
# Two 1 N hydrazine thrusters per direction (2 N per side). The path's peak acceleration is
# 7.7e-4 m/s^2 (x, lining up) and 5.8e-4 m/s^2 (y, sliding in): 0.92 N for the heaviest tug and
# truss (1200 kg), so half the thrust is left for the control. 20 ms minimum on-time (0.02 N s)
# and 220 s: a 1 N monopropellant thruster in pulse mode.
thrusters:
  thrusters:
    - {direction: [1.0, 0.0, 0.0], thrust_n: 1.0}
    - {direction: [1.0, 0.0, 0.0], thrust_n: 1.0}
    - {direction: [-1.0, 0.0, 0.0], thrust_n: 1.0}
    - {direction: [-1.0, 0.0, 0.0], thrust_n: 1.0}
    - {direction: [0.0, 1.0, 0.0], thrust_n: 1.0}
    - {direction: [0.0, 1.0, 0.0], thrust_n: 1.0}
    - {direction: [0.0, -1.0, 0.0], thrust_n: 1.0}
    - {direction: [0.0, -1.0, 0.0], thrust_n: 1.0}
    - {direction: [0.0, 0.0, 1.0], thrust_n: 1.0}
    - {direction: [0.0, 0.0, 1.0], thrust_n: 1.0}
    - {direction: [0.0, 0.0, -1.0], thrust_n: 1.0}
    - {direction: [0.0, 0.0, -1.0], thrust_n: 1.0}
  min_impulse_bit_n_s: 0.02
  specific_impulse_s: 220.0
  pwm_period_s: 0.1
camera:  # a lidar on the tug ranging the site at 10-50 m: 1 cm per axis
  noise_std_m: 0.01
  period_s: 0.1
  latency_s: 0.0
  acceleration_std_m_s2: 1.0e-3
  prediction_periods: 1
bound:  # e_h = 0.5 exp(-t/300) + 0.3 m on each axis
  a: 0.5
  T: 300.0
  b: 0.3
# Chosen by flying the 8 trusses with ppc-ff over K11 in 0.1-0.3 and K21 in 0.001-0.006: 0.2 and
# 0.003 keep all eight; lower K21 stalls near the bound, higher chatters the thrusters.
ppc:
  K11: 0.2
  K12: 1.0e-4
  K21: 0.003
  K22: 1.0e-3
  eps1: 1.0e-4
  eps2: 1.0e-6
  # An upper bound of the towed mass: the tug and the heaviest truss of the spread.
  phi_low_2: 8.333e-4  # 1 / 1200 kg
  # ppc-ff's acceleration feed-forward mass: the geometric mean of the mass range 360-1200 kg,
  # off by at most 1.83x either way. With the bound (1200 kg) the lightest trusses are pushed
  # 3.3x too hard: one of 32 rode to |e|/e_h = 0.97 and stopped (README, towing).
  feedforward_mass_kg: 657.0
pid:  # the paper's gains per unit mass, on the same mass bound as the PPC's phi_low_2
  nominal_mass_kg: 1200.0
simulator_config:
  integration_scheme: runge_kutta3
  max_step_size: 0.1
  accuracy: 1.0e-4
  use_error_control: true
# ppc-ff-bias's bias state in the camera's filter (docs/ppc-ff.md). White: the filter's own 1e-3.
# Walk: the feed-forward's mass error (657 kg against 360-1200: up to 0.83 |y_r''|, about
# 3.3e-4 m/s^2 on the slide) changing over the path's 100 s blends, 3.3e-6 m/s^3, spread over
# 100 s: 3.3e-5; the truss's CW pull (3e-5 m/s^2) changes slower. Its modes (0.05-0.5 Hz) are
# faster than this walk: the filter reads them as white.
bias_estimate:
  acceleration_std_m_s2: 1.0e-3
  walk_m_s2_per_sqrt_s: 3.3e-5
# The barrier filter holds for every towed mass of the spread: the tug with the lightest truss
# (0.2 x 300 kg) to the bound the PPC and the PID use (1200 kg, phi_low_2).
cbf:
  mass_range_kg: [360.0, 1200.0]
