# stability-bo: the Bond-number edges of docs/stability.md (issue 5). One settled column (N = 500,
# a = 2.74, seed 1; seeds 2 and 3 for Bo = 0 and 1e-4) under Bo from 1e-4 (must give the granular result of Bo = 0: eta within the seed
# scatter, Phi = 1) to 3000 (beyond the paper's 100: the column must stay whole and be recorded
# "stable", or fail in blocks, with the guard quiet). Bo past C/kn = 0.1 R0 (3.9e4 at kn = 1e10) is
# refused before running (engine/params.cpp).
#   talus run campaigns/stability-bo.yaml
#   talus summary results/stability-bo.h5
name: stability-bo
jobs: 2
threads: 1
defaults:
  particles: 500
  a: 2.74
  seed: 1
grid:
  bo: [0, 0.0001, 0.01, 100, 300, 1000, 3000]
runs:                    # the seed scatter of Bo = 0 and of Bo = 1e-4 (is the difference between them noise?)
  - {seed: 2, bo: 0}
  - {seed: 2, bo: 0.0001}
  - {seed: 3, bo: 0}
  - {seed: 3, bo: 0.0001}
