# `ppc-drake tune orbit-pwm --controller pid --budget 20` (search seed 0, seeds 0-2): candidate 20, the
# only feasible one of 21, worst steady max|e| over the seeds 0.0282 m (the paper's gains breach on
# every seed: they saturate the 0.01 N thrusters).
pid:
  kd: 4.895832605035483
  ki: 0.0006338272796876655
  kp: 0.0635349374161357
