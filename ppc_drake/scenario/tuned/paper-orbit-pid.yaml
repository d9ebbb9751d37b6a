# `ppc-drake tune paper-orbit --controller pid --budget 30` (search seed 0, seeds 0-2): candidate 13,
# worst steady max|e| over the seeds 0.00963 m (the paper's gains: 0.118 m).
pid:
  kd: 1.6481229099440449
  ki: 0.12383889113118066
  kp: 3.6902605988126993
