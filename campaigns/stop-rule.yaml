# stop-rule: the measurements behind the stop rule (docs/stop_rule.md). Every run is held (hold_tff):
# it runs its whole time whatever the rule, records when each rule would have ended it (rule_log), and its
# time series (front, H, Phi, fragments, bonds, kinetic energy) show how long the outcome kept changing.
# Tall columns (a = 2.74) give the tail of a brittle deposit; small ones (a = 0.43-0.96) at Bo >= 20 are
# where the paper saw a static period before the failure (its Fig. 3b); at N = 2000 the columns are
# stronger for the same Bo, so the search runs from Bo = 5 up to where they stand (Bo = 20-50 stood). fast fidelity (dt_factor 0.05),
# to afford 150 tau_ff per run; the N = 10 000 run at the end checks the tail at the paper's size.
#   talus run campaigns/stop-rule.yaml
#   /usr/bin/python3 analysis/plots/stop_rule_tail.py results/stop-rule.h5 --out docs/figures
name: stop-rule
jobs: 2
threads: 1
fidelity: fast
checkpoint_minutes: 3
defaults:
  particles: 2000
  seed: 1
  hold_tff: 150
runs:
  - {a: 2.74, bo: 10}
  - {a: 0.61, bo: 10, hold_tff: 100}
  - {a: 2.74, bo: 30}
  - {a: 0.61, bo: 5}
  - {a: 0.61, bo: 15}
  - {a: 2.74, bo: 50}
  - {a: 2.74, bo: 80}
  - {a: 0.43, bo: 5, hold_tff: 100}
  - {a: 0.43, bo: 10, hold_tff: 100}
  - {a: 0.96, bo: 5, hold_tff: 100}
  - {a: 0.96, bo: 10, hold_tff: 100}
  - {a: 0.61, bo: 20}
  - {a: 0.61, bo: 30}
  - {a: 0.61, bo: 50}
  - {a: 2.74, bo: 0, hold_tff: 60}
  - {a: 0.61, bo: 20, particles: 10000, hold_tff: 100}
  - {a: 2.74, bo: 30, particles: 10000, hold_tff: 100}
