# The orbit-pwm campaign of the report: the mass within [200, 300] kg (phi_low_2 = 1/300 remains a
# lower bound of 1/m) and the unmodelled force from half to twice the preset's 1e-4 N.
dispersions:
  orbit.mass_kg: !Uniform {min: 200.0, max: 300.0}
  orbit.disturbance_std_n: !Uniform {min: 5.0e-5, max: 2.0e-4}
