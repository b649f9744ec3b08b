# demo: a real, small brittle-column study that shows every stage of Talus end to end
# (settle, bond, release, collapse, analysis, store, summary) in a few minutes.
#   make demo          (or: talus run campaigns/demo.yaml && talus summary results/demo.h5)
# 4 runs = 2 aspect ratios x 2 Bond numbers, N = 500. Two settled columns (one per a) are
# reused across Bo. Target: under 3 minutes on 2 cores; measured: 2 min 25 s on the 2-vCPU VM (2026-12-13, 851e9f5).
name: demo
jobs: 2                 # two runs at once ...
threads: 1              # ... one thread each
defaults:
  particles: 500        # N, mobile particles (the paper uses 10 000)
  seed: 1
grid:
  a: [1, 4]             # target aspect ratio H0/L0: a squat and a tall column
  bo: [0, 30]           # granular (Bo = 0) and brittle (Bo = 30)
