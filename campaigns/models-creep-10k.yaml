# models-creep-10k: the paper's tangential law read literally, at the paper's size (issue 28, section 2.3;
# docs/models.md). One squat column that stands under the spring: a = 0.61, N = 10 000, Bo = 40, where
# sigma_T/sigma_max = (5/3) Bo R0/H0 = 0.42 (H0 = 79.4 m), the value of the middle column of
# campaigns/models-creep.yaml (N = 1 000, Bo = 13.5: 0.43). Under the spring this column stood for the 150
# tau_ff it was held (campaigns/paper-late.yaml, at fast). Here it settles under the spring (at this file's
# time step, so its packing differs in detail from the study's column, settled at fast), is bonded and
# released under the literal law at the paper's time step (dt_factor 0.01: the literal law's creep runs on
# the time step, so fast is not used), and is held 120 tau_ff.
# Expected cost, from the measured one-thread speed at N = 10 000 (4-5e7 particle-steps/s, docs/performance.md):
# 120 tau_ff is about 2.1e7 steps, 2.1e11 particle-steps: about 75 minutes of one core, plus the settling.
#   talus run campaigns/models-creep-10k.yaml
#   talus summary results/models-creep-10k.h5 --format csv > docs/models/creep-10k-summary.csv
name: models-creep-10k
jobs: 1
threads: 1
checkpoint_minutes: 3
fidelity: reference
defaults:
  particles: 10000
  a: 0.61
  seed: 1
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
  tangential_law: paper
  hold_tff: 120
  max_tff: 400
runs:
  - {bo: 40}
