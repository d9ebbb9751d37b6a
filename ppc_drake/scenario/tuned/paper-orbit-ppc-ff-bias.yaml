# `ppc-drake tune paper-orbit --controller ppc-ff-bias --budget 20` (search seed 0, seeds 0-2): candidate 1,
# worst steady max|e| over the seeds 0.000666 m (the preset's gains: 0.00136 m).
ppc:
  K11: 4.334726365239159
  K21: 0.6927928919783604
  eps1: 0.0012076665792328147
  eps2: 0.0010790840445381387
