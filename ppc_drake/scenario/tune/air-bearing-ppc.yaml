# `ppc-drake tune air-bearing --controller ppc-ff-bias --config <this>`: the PPC family's gains
# searched at the table's scale (the default ranges are the orbit's, 10-1000x too large here):
# a decade around the preset's K11 0.5, K21 0.02, eps1 1e-5, eps2 1e-6.
ranges:
  ppc.K11: {low: 0.15, high: 1.5}
  ppc.K21: {low: 0.006, high: 0.06}
  ppc.eps1: {low: 3.0e-6, high: 3.0e-5}
  ppc.eps2: {low: 3.0e-7, high: 3.0e-6}
