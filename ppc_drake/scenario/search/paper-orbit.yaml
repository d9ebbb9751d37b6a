# The admissible set `ppc-drake falsify` searches on paper-orbit (docs/falsify.md): the
# campaign's dispersions (ppc_drake/scenario/campaigns/paper-orbit.yaml), and the initial state
# anywhere within 10 m of the planned path's start ([0, 10, 0] m; the corridor opens at 30.5 m)
# with up to 0.5 m/s per axis (the path starts at 0.63 m/s along x and z).
parameters:
  orbit.mass_kg: !Uniform {min: 200.0, max: 300.0}
  orbit.disturbance_std_n: !Uniform {min: 0.05, max: 0.2}
  orbit.initial_position_m: !UniformVector {min: [-10.0, 0.0, -10.0], max: [10.0, 20.0, 10.0]}
  orbit.initial_velocity_m_s: !UniformVector {min: [-0.5, -0.5, -0.5], max: [0.5, 0.5, 0.5]}
