# paper: the full study of Langlois et al. (2015) at the paper's size, N = 10 000:
# 7 aspect ratios x 7 Bond numbers = 49 runs (Figs. 3-9, Tables 2-4).
# Seven settled columns (one per a) are reused across the seven Bo values.
# Long: several hours at least; time: to be measured (2 cores, jobs 2 x threads 1).
# Stop it any time (Ctrl-C); the same command resumes it.
name: paper
jobs: 2
threads: 1
checkpoint_minutes: 3
defaults:               # the paper's Table 3
  particles: 10000
  seed: 1
  dt_factor: 0.01       # dt = 0.01 tau_c
  kn: 1.0e10            # N/m
  restitution: 0.45
  friction: 0.6
grid:
  a: [0.43, 0.61, 0.96, 2.74, 3.18, 8, 16.1]
  bo: [0, 10, 20, 30, 50, 80, 100]
