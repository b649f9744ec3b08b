# validation-brittle: the science check of the analysis issue (docs/validation.md, second part) and the
# deposit pictures of the engine issue. a ~ 2.74, N = 2000, Bo in {0, 10, 30, 50, 80}: the paper's
# Figs. 6-8 say eta and Phi must fall as Bo rises. Seeds 1-3 give each point its scatter; one settled
# column per seed, reused by the five Bond numbers. Bo = 80 (slow to come to rest: a few grains keep
# rattling for hundreds of tau_ff, docs/stability.md) is listed last, so that a stopped campaign has the
# others first; its runs with rest_velocity 0.02 (a rest threshold twice the default) come before the
# default ones: they end when only the rattlers move.
# Bo = 0 and 30 are the same runs (same ids) as the reference of campaigns/convergence.yaml: their run
# files can be copied between the two stores' <store>.d/runs/ instead of being run twice.
#   talus run campaigns/validation-brittle.yaml
#   make figures STORE=results/validation-brittle.h5
name: validation-brittle
jobs: 2
threads: 1
defaults:
  particles: 2000
  a: 2.74
grid:
  seed: [1, 2, 3]
  bo: [0, 10, 30, 50]
runs:
  - {seed: 1, bo: 80}
  - {seed: 1, bo: 80, rest_velocity: 0.02}
  - {seed: 2, bo: 80, rest_velocity: 0.02}
  - {seed: 3, bo: 80, rest_velocity: 0.02}
  - {seed: 2, bo: 80}
  - {seed: 3, bo: 80}
