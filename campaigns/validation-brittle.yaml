# validation-brittle: the science check of the analysis issue (docs/validation.md, second part) and the
# deposit pictures of the engine issue. a ~ 2.74, N = 2000, Bo in {0, 10, 30, 50, 80}: the paper's
# Figs. 6-8 say eta and Phi must fall as Bo rises. One settled column, reused by the five Bond numbers.
#   talus run campaigns/validation-brittle.yaml
#   make figures STORE=results/validation-brittle.h5
name: validation-brittle
jobs: 2
threads: 1
defaults:
  particles: 2000
  a: 2.74
  seed: 1
grid:
  bo: [0, 10, 30, 50, 80]
