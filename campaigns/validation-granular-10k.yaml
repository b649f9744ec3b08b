# validation-granular-10k: eta0(a) at the paper's size, N = 10 000, Bo = 0, with fidelity: fast
# (dt_factor 0.05: 5x fewer steps, inside the seed scatter of the reference at N = 2000, docs/performance.md).
# a = 1 is also a reference run in campaigns/validation-granular.yaml (eta = 2.443): the pair checks fast
# at N = 10 000. floor_margin 3: at this N the runout reaches the paper's eta0, and the default floor
# (1.5 eta0 past the column) is too short for the grains thrown ahead.
#   talus run campaigns/validation-granular-10k.yaml
#   /usr/bin/python3 analysis/plots/validation_table.py results/validation-granular-10k.h5
name: validation-granular-10k
fidelity: fast
jobs: 2
threads: 1
defaults:
  particles: 10000
  bo: 0
  seed: 1
  floor_margin: 3
grid:
  a: [1, 0.5, 2, 4]
