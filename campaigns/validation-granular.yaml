# validation-granular: the science check of the analysis issue (docs/validation.md, first part).
# Bo = 0: eta against the paper's eta0(a) = 2.5a (a <= 3), 3.6 a^0.7 (a >= 3) at N = 2000 for
# a in {0.5, 1, 2, 4, 8}, and at a = 1 the particle number N in {500, 5000, 10000} (the paper's size).
#   talus run campaigns/validation-granular.yaml
name: validation-granular
jobs: 2
threads: 1
defaults:
  bo: 0
  seed: 1
grid:
  a: [0.5, 1, 2, 4, 8]
  particles: [2000]
runs:
  - {a: 1, particles: 500}
  - {a: 1, particles: 5000}
  - {a: 1, particles: 10000, floor_margin: 3}   # with 1.5, one grain flew past the floor's end (480 m)
