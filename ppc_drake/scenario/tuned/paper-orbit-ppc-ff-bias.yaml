# `ppc-drake tune paper-orbit --controller ppc-ff-bias --budget 20` (search seed 0, seeds 0-2): candidate 15,
# worst steady max|e| over the seeds 0.000113 m (the preset's gains: 0.00124 m). The same candidate
# as ppc-ff's tuning (the same seeded draws): gains that command about 330 N every other sample.
ppc:
  K11: 2.8205861344130274
  K21: 7.828499645386404
  eps1: 0.002892573598871277
  eps2: 0.0012706987483227135
