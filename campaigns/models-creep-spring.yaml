# models-creep-spring: the columns of campaigns/models-creep.yaml under Talus's default spring, ended by the
# stop rule (docs/stop_rule.md), so that docs/models.md sets each creeping column beside what the spring does
# with the same settled column. a = 0.61, N = 1 000, Bo 7.5, 13.5 and 24, fidelity reference.
# Measured: 3 runs, a few minutes each on one core.
#   talus run campaigns/models-creep-spring.yaml
#   talus summary results/models-creep-spring.h5 --format csv > docs/models/creep-spring-summary.csv
name: models-creep-spring
jobs: 1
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
grid:
  bo: [7.5, 13.5, 24]
