# The admissible set `ppc-drake falsify` searches on paper-orbit (docs/falsify.md):
# - the campaign's dispersions (ppc_drake/scenario/campaigns/paper-orbit.yaml);
# - the initial state within 10 m per axis of the planned path's start ([0, 10, 0] m; the
#   corridor opens at 30.5 m), with up to 0.5 m/s per axis (the path starts at 0.63 m/s along x
#   and z);
# - forces beside the random one, each up to its preset level (0.1 N) per axis: a bias, a
#   sinusoid of free frequency (0.001-0.1 Hz, up to the loop's bandwidth) and phase, a step at a
#   free time;
# - the actuators: each side of each axis delivering from half (one of the paper's two
#   thrusters per direction failed) to all of the force asked, and the force turned by up to
#   0.02 rad about each axis (the rotation vector's norm up to 0.035 rad, 2 degrees).
scenario:
  perturbation:
    bias_n: [0.0, 0.0, 0.0]
    sine_amplitude_n: [0.0, 0.0, 0.0]
    sine_frequency_hz: [0.01, 0.01, 0.01]
    sine_phase_rad: [0.0, 0.0, 0.0]
    step_n: [0.0, 0.0, 0.0]
    side_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    misalignment_rad: [0.0, 0.0, 0.0]
parameters:
  orbit.mass_kg: !Uniform {min: 200.0, max: 300.0}
  orbit.disturbance_std_n: !Uniform {min: 0.05, max: 0.2}
  orbit.initial_position_m: !UniformVector {min: [-10.0, 0.0, -10.0], max: [10.0, 20.0, 10.0]}
  orbit.initial_velocity_m_s: !UniformVector {min: [-0.5, -0.5, -0.5], max: [0.5, 0.5, 0.5]}
  perturbation.bias_n: !UniformVector {min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1]}
  perturbation.sine_amplitude_n: !UniformVector {min: [0.0, 0.0, 0.0], max: [0.1, 0.1, 0.1]}
  perturbation.sine_frequency_hz: !UniformVector {min: [0.001, 0.001, 0.001], max: [0.1, 0.1, 0.1]}
  perturbation.sine_phase_rad: !UniformVector {min: [0.0, 0.0, 0.0], max: [6.283, 6.283, 6.283]}
  perturbation.step_n: !UniformVector {min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1]}
  perturbation.step_time_s: !Uniform {min: 0.0, max: 1000.0}
  perturbation.side_scale: !UniformVector
    min: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    max: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  perturbation.misalignment_rad: !UniformVector {min: [-0.02, -0.02, -0.02], max: [0.02, 0.02, 0.02]}
