# The air-bearing campaign of the report: what the table's controllers do not know, dispersed.
# The mass stays within [250, 300] kg so that phi_low_2 = 1/300 remains a lower bound of 1/m (the
# feed-forward's 300 kg is then up to 20 % heavy); each axis's slope spans -2e-5..2e-5 rad (a
# table levelled to 20 urad: up to 0.06 N), and the air film's drag 0.1-0.4 N s/m.
dispersions:
  table.mass_kg: !Uniform {min: 250.0, max: 300.0}
  table.slope_rad: !UniformVector {min: [-2.0e-5, -2.0e-5], max: [2.0e-5, 2.0e-5]}
  table.drag_n_s_m: !Uniform {min: 0.1, max: 0.4}
