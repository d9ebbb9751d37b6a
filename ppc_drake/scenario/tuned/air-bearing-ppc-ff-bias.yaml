# `ppc-drake tune air-bearing --controller ppc-ff-bias --budget 20 --config
# ppc_drake/scenario/tune/air-bearing-ppc.yaml` (search seed 0, seeds 0-2): candidate 3, worst steady
# max|e| over the seeds 0.00104 m (the preset's gains: 0.00188 m).
ppc:
  K11: 0.5244646854433045
  K21: 0.05166824070843264
  eps1: 1.9632463958447447e-05
  eps2: 3.018976656011944e-07
