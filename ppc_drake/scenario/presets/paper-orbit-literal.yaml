# paper-orbit with the paper's own PPC gains (section 5). They breach the corridor (when and on
# which axis: the report, report/README.md): the run must stop there and report it.
description: "Paper section 5 orbit scenario with the paper's exact PPC parameters."
ppc:
  K11: 1.0
  K12: 0.001
  K21: 0.01
  K22: 0.1
  eps1: 1.0
  eps2: 1.0
  r1: 0.01
  r2: 0.01
  sigma1: 0.01
  sigma2: 0.01
  b1: 1.0
  b2: 0.01
  l1: 8
  l2: 256
  theta_hat0: [0.2, 0.1]
# The run approaches the bound, where the adaptive laws turn stiff: radau3 (L-stable) places the
# breach 0.06 s from a runge_kutta5 accuracy-1e-10 reference run, runge_kutta3 0.83 s.
simulator_config:
  integration_scheme: radau3
  max_step_size: 0.1
  accuracy: 1.0e-4
  use_error_control: true
# ppc-ff-bias's bias filter on the true state (docs/ppc-ff.md). White: the disturbance, 0.1 N over
# 300 kg. Walk: the feed-forward's mass error, the one slowly varying bias here: over the campaign's
# 200-300 kg against its 300 kg it leaves up to 0.5 |y_r''| = 0.020 m/s^2, turning at w = pi/50:
# rate 1.2e-3 m/s^3; a walk whose spread over 1/w = 16 s matches it is 1.2e-3 sqrt(16) = 5e-3.
bias_estimate:
  acceleration_std_m_s2: 3.3e-4
  walk_m_s2_per_sqrt_s: 5.0e-3
