# paper-seeds: seeds 2 and 3 where the a-dependence of eq. 10 rests on one seed (docs/paper.md): a = 8 and
# 16.1 over the whole Bo grid, then a = 0.96, at N = 10 000 and fidelity fast, exactly as campaigns/paper.yaml
# runs seed 1. 42 runs on 6 new settled columns. Its summary sits beside the study's in docs/paper/.
# Stop it any time (Ctrl-C); the same command resumes it.
#   talus run campaigns/paper-seeds.yaml
#   talus summary results/paper-seeds.h5 --format csv > docs/paper/seeds-summary.csv
name: paper-seeds
jobs: 1
threads: 1
checkpoint_minutes: 3
fidelity: fast          # dt_factor 0.05, as campaigns/paper.yaml
order: listed           # the tall columns first: the a-dependence rests on them
defaults:               # the paper's Table 3
  particles: 10000
  kn: 1.0e10            # N/m
  restitution: 0.45
  friction: 0.6
grid:
  a: [8, 16.1, 0.96]
  seed: [2, 3]
  bo: [0, 10, 20, 30, 50, 80, 100]
