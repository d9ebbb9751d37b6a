"""Physical constants shared by the models."""

STANDARD_GRAVITY_M_S2 = 9.80665  # g0: defines Isp in seconds; the table's slope force
