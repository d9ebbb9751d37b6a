# The paper-orbit campaign of the report: the spacecraft's mass and the disturbance dispersed.
# The mass stays within [200, 300] kg so that phi_low_2 = 1/300 remains a lower bound of 1/m,
# the one thing the law assumes; the disturbance spans half to twice the paper's 0.1 N.
dispersions:
  orbit.mass_kg: !Uniform {min: 200.0, max: 300.0}
  orbit.disturbance_std_n: !Uniform {min: 0.05, max: 0.2}
