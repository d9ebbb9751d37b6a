# `ppc-drake tune air-bearing --controller pid --budget 20` (search seed 0, seeds 0-2): candidate 10,
# worst steady max|e| over the seeds 0.00165 m (the paper's gains: 0.00167 m).
pid:
  kd: 9.350063164416772
  ki: 0.02419427458596884
  kp: 0.9997434256347812
