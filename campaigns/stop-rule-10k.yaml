# stop-rule-10k: does the stop rule cut the slow adjustment of a strong column's deposit at the paper's size?
# (issue 28, section 3; docs/stop_rule.md.) The three strongest collapses of the study's a = 2.74 column
# (N = 10 000, seed 1, fidelity fast: the grid's own settings, so the same settled column as
# campaigns/paper.yaml), Bo = 50, 80 and 100, each held 100 tau_ff whatever the rule. The grid's runs ended
# by `settled` at 10.2-10.5 tau_ff (docs/paper/summary.csv). The held runs' rule_log says where each rule
# would have ended them, and analysis/plots/stop_rule_tail.py how far eta and Phi then were from their
# values at 100 tau_ff.
# Expected cost: 100 tau_ff at fast is about 5e6 steps, 5e10 particle-steps, about 20 minutes of one core a run.
#   talus run campaigns/stop-rule-10k.yaml
#   /usr/bin/python3 analysis/plots/stop_rule_tail.py results/stop-rule-10k.h5 --out docs/stop_rule/10k --table --force
#   talus summary results/stop-rule-10k.h5 --format csv > docs/stop_rule/10k/summary.csv
name: stop-rule-10k
jobs: 1
threads: 1
checkpoint_minutes: 3
fidelity: fast
defaults:
  particles: 10000
  seed: 1
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
  a: 2.74
  hold_tff: 100
runs:
  - {bo: 50}
  - {bo: 80}
  - {bo: 100}
