# The admissible set `ppc-drake falsify` searches on air-bearing (docs/falsify.md): the
# campaign's dispersions (ppc_drake/scenario/campaigns/air-bearing.yaml), the unmodelled force
# from half to twice the preset's, the camera's noise from half to twice its 1 mm and a latency
# of up to half a period that the estimator does not know of, and the initial state within
# 0.2 m of the path's start (the corridor opens at 0.55 m) with up to 5 mm/s per axis.
parameters:
  table.mass_kg: !Uniform {min: 250.0, max: 300.0}
  table.slope_rad: !UniformVector {min: [-2.0e-5, -2.0e-5], max: [2.0e-5, 2.0e-5]}
  table.drag_n_s_m: !Uniform {min: 0.1, max: 0.4}
  table.disturbance_std_n: !Uniform {min: 0.001, max: 0.004}
  camera.noise_std_m: !Uniform {min: 0.0005, max: 0.002}
  camera.latency_s: !Uniform {min: 0.0, max: 0.05}
  table.initial_position_m: !UniformVector {min: [-0.2, -0.2], max: [0.2, 0.2]}
  table.initial_velocity_m_s: !UniformVector {min: [-0.005, -0.005], max: [0.005, 0.005]}
