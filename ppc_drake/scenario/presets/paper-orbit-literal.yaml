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
