# The admissible set `ppc-drake falsify` searches on orbit-pwm (docs/falsify.md):
# - the campaign's dispersions (ppc_drake/scenario/campaigns/orbit-pwm.yaml);
# - the camera's noise from half to twice its 1 cm, and a latency of up to half a period that
#   the estimator does not know of;
# - the initial state within 0.5 m per axis of the path's start ([5, 0, 0] m; the corridor
#   opens at 1.1 m), with up to 1 mm/s per axis (10 mN on 300 kg stops 1 mm/s in 30 s);
# - forces beside the random one, each up to its preset level (0.1 mN) per axis: a bias, a
#   sinusoid of free frequency (0.0002-0.02 Hz) and phase, a step at a free time;
# - the thrusters: each side of each axis delivering from half (one of its two thrusters
#   failed) to all of its pulses, and the force turned by up to 0.02 rad about each axis (the
#   rotation vector's norm up to 0.035 rad, 2 degrees).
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
  orbit.disturbance_std_n: !Uniform {min: 5.0e-5, max: 2.0e-4}
  camera.noise_std_m: !Uniform {min: 0.005, max: 0.02}
  camera.latency_s: !Uniform {min: 0.0, max: 0.05}
  orbit.initial_position_m: !UniformVector {min: [4.5, -0.5, -0.5], max: [5.5, 0.5, 0.5]}
  orbit.initial_velocity_m_s: !UniformVector
    min: [-0.001, -0.001, -0.001]
    max: [0.001, 0.001, 0.001]
  perturbation.bias_n: !UniformVector {min: [-1.0e-4, -1.0e-4, -1.0e-4], max: [1.0e-4, 1.0e-4, 1.0e-4]}
  perturbation.sine_amplitude_n: !UniformVector {min: [0.0, 0.0, 0.0], max: [1.0e-4, 1.0e-4, 1.0e-4]}
  perturbation.sine_frequency_hz: !UniformVector {min: [2.0e-4, 2.0e-4, 2.0e-4], max: [0.02, 0.02, 0.02]}
  perturbation.sine_phase_rad: !UniformVector {min: [0.0, 0.0, 0.0], max: [6.283, 6.283, 6.283]}
  perturbation.step_n: !UniformVector {min: [-1.0e-4, -1.0e-4, -1.0e-4], max: [1.0e-4, 1.0e-4, 1.0e-4]}
  perturbation.step_time_s: !Uniform {min: 0.0, max: 4000.0}
  perturbation.side_scale: !UniformVector
    min: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    max: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  perturbation.misalignment_rad: !UniformVector {min: [-0.02, -0.02, -0.02], max: [0.02, 0.02, 0.02]}
