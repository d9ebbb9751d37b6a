# The admissible set `ppc-drake falsify` searches on air-bearing (docs/falsify.md):
# - the campaign's dispersions (ppc_drake/scenario/campaigns/air-bearing.yaml), and the
#   unmodelled force from half to twice the preset's 2 mN;
# - the camera's noise from half to twice its 1 mm, and a latency of up to half a period that
#   the estimator does not know of;
# - the initial state within 0.2 m per axis of the path's start (the corridor opens at
#   0.55 m), with up to 5 mm/s per axis;
# - forces beside the random one, each up to its preset level (2 mN) per axis: a bias, a
#   sinusoid of free frequency (0.0005-0.05 Hz) and phase, a step at a free time;
# - the fans: each side of each axis delivering from half to all of the force asked, and the
#   force turned by up to 0.02 rad about the vertical.
scenario:
  perturbation:
    bias_n: [0.0, 0.0]
    sine_amplitude_n: [0.0, 0.0]
    sine_frequency_hz: [0.01, 0.01]
    sine_phase_rad: [0.0, 0.0]
    step_n: [0.0, 0.0]
    side_scale: [1.0, 1.0, 1.0, 1.0]
    misalignment_rad: [0.0]
parameters:
  table.mass_kg: !Uniform {min: 250.0, max: 300.0}
  table.slope_rad: !UniformVector {min: [-2.0e-5, -2.0e-5], max: [2.0e-5, 2.0e-5]}
  table.drag_n_s_m: !Uniform {min: 0.1, max: 0.4}
  table.disturbance_std_n: !Uniform {min: 0.001, max: 0.004}
  camera.noise_std_m: !Uniform {min: 0.0005, max: 0.002}
  camera.latency_s: !Uniform {min: 0.0, max: 0.05}
  table.initial_position_m: !UniformVector {min: [-0.2, -0.2], max: [0.2, 0.2]}
  table.initial_velocity_m_s: !UniformVector {min: [-0.005, -0.005], max: [0.005, 0.005]}
  perturbation.bias_n: !UniformVector {min: [-0.002, -0.002], max: [0.002, 0.002]}
  perturbation.sine_amplitude_n: !UniformVector {min: [0.0, 0.0], max: [0.002, 0.002]}
  perturbation.sine_frequency_hz: !UniformVector {min: [0.0005, 0.0005], max: [0.05, 0.05]}
  perturbation.sine_phase_rad: !UniformVector {min: [0.0, 0.0], max: [6.283, 6.283]}
  perturbation.step_n: !UniformVector {min: [-0.002, -0.002], max: [0.002, 0.002]}
  perturbation.step_time_s: !Uniform {min: 0.0, max: 2000.0}
  perturbation.side_scale: !UniformVector {min: [0.5, 0.5, 0.5, 0.5], max: [1.0, 1.0, 1.0, 1.0]}
  perturbation.misalignment_rad: !UniformVector {min: [-0.02], max: [0.02]}
