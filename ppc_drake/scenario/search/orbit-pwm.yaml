# The admissible set `ppc-drake falsify` searches on orbit-pwm (docs/falsify.md): the
# campaign's dispersions (ppc_drake/scenario/campaigns/orbit-pwm.yaml), the camera's noise from
# half to twice its 1 cm and a latency of up to half a period that the estimator does not know
# of, and the initial state within 0.5 m of the path's start ([5, 0, 0] m; the corridor opens at
# 1.1 m) with up to 1 mm/s per axis (10 mN on 300 kg stops 1 mm/s in 30 s).
parameters:
  orbit.mass_kg: !Uniform {min: 200.0, max: 300.0}
  orbit.disturbance_std_n: !Uniform {min: 5.0e-5, max: 2.0e-4}
  camera.noise_std_m: !Uniform {min: 0.005, max: 0.02}
  camera.latency_s: !Uniform {min: 0.0, max: 0.05}
  orbit.initial_position_m: !UniformVector {min: [4.5, -0.5, -0.5], max: [5.5, 0.5, 0.5]}
  orbit.initial_velocity_m_s: !UniformVector {min: [-0.001, -0.001, -0.001], max: [0.001, 0.001, 0.001]}
