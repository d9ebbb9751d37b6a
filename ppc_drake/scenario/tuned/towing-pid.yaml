# `ppc-drake tune towing --controller pid --budget 20` (search seed 0, seeds 0-2, the preset's truss): candidate 11,
# one of 12 feasible of 21, worst steady max|e| over the seeds 0.0693 m (the paper's gains: 0.110 m).
pid:
  kd: 3.3538385163028734
  ki: 0.002250748398164647
  kp: 0.0931457436583856
