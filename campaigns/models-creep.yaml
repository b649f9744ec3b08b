# models-creep: does the paper's tangential law read literally (tangential_law: paper, docs/physics.md,
# "Model choices") make a column that stands under the spring creep, and then fail after a quiet period?
# (issue 28, section 2.1). a = 0.61, N = 1 000: the column settles with the spring (the same settled column
# as a spring run), then is bonded and released under the literal law. Three Bo across today's standing edge
# (N = 2 000: sigma_T/sigma_max in (0.23, 0.35], docs/paper.md), at sigma_T/sigma_max = (5/3) Bo R0 / H0
# about 0.25, 0.45 and 0.8 with H0 about 25 m (a measured about 0.62 at N = 1 000): Bo 7.5, 13.5 and 24.
# The middle Bo again at dt_factor 0.005 and 0.02: the creep runs on the time step, so its quiet period t_s
# should scale as 1/dt if the paper's delay is this creep. Every run is held 300 tau_ff (hold_tff; raise
# it, with max_tff, for a run that has neither failed nor stopped creeping) and records the front, the
# displaced volume and the broken bonds every 0.05 tau_ff; the stop rule's ends are logged (rule_log).
# Fidelity reference (dt_factor 0.01 and kn 1e10): `fast` is not valid for this law until checked at it.
# Expected cost, from the measured speed of one thread (3.2-4.5e7 particle-steps/s alone,
# docs/performance.md; the literal law ran at the spring's speed within 5 % on the shared machine,
# docs/notes/2026-12-25-literal-law.md): 300 tau_ff = 2.9e7 steps at dt_factor 0.01, 2.9e10
# particle-steps, about 15 minutes of one core; 30 at dt_factor 0.005, 8 at 0.02: about 1.4 core-hours in
# all, 45 minutes of wall time on two free cores.
#   talus run campaigns/models-creep.yaml
#   talus summary results/models-creep.h5 --format csv > docs/models/creep-summary.csv
name: models-creep
jobs: 2
threads: 1
checkpoint_minutes: 3
fidelity: reference
defaults:
  particles: 1000
  a: 0.61
  seed: 1
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
  tangential_law: paper
  hold_tff: 300
  max_tff: 400
runs:
  - {bo: 7.5}
  - {bo: 13.5}
  - {bo: 24}
  - {bo: 13.5, dt_factor: 0.005}
  - {bo: 13.5, dt_factor: 0.02}
