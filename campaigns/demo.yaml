# demo: a real, small brittle-column study that shows every stage of Talus end to end
# (settle, bond, release, collapse, analysis, store, summary with its fits) in a few minutes.
#   make demo          (or: talus run campaigns/demo.yaml && talus summary results/demo.h5)
# 8 runs = 4 aspect ratios x 2 Bond numbers, N = 500: the smallest grid whose summary computes all
# three fits (eta0(a) needs two Bo = 0 runs on each side of a = 3, a factor 1.5 apart; eta(Phi) needs
# three distinct Phi). Four settled columns (one per a) are reused across Bo. Measured (2026-12-18, the
# 2-vCPU VM shared with other work at load 18): 225 s of CPU time for the 8 runs, so about 2 minutes on two
# free cores; the brittle a = 2 and a = 4 columns stand and ring until the standing rule ends them.
name: demo
jobs: 2                 # two runs at once ...
threads: 1              # ... one thread each
defaults:
  particles: 500        # N, mobile particles (the paper uses 10 000)
  seed: 1
grid:
  a: [1, 2, 4, 6]       # target aspect ratio H0/L0: two squat columns (a <= 3) and two tall ones (a >= 3)
  bo: [0, 30]           # granular (Bo = 0) and brittle (Bo = 30)
