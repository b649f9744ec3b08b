# paper-small: the grid of Langlois et al. (2015) -- 7 aspect ratios x 7 Bond numbers = 49 runs --
# at N = 2000 instead of 10 000: the paper's study at a fifth of the particles, to see the trends
# of Figs. 4, 8 and 9 (runout against a, fragmentation against Bo) on a workstation.
# Seven settled columns (one per a) are reused across the seven Bo values.
# Time: to be measured (2 cores, jobs 2 x threads 1).
name: paper-small
jobs: 2
threads: 1
checkpoint_minutes: 3
defaults:               # the paper's Table 3 (written out, so the file says what was run)
  particles: 2000
  seed: 1
  dt_factor: 0.01       # dt = 0.01 tau_c
  kn: 1.0e10            # N/m
  restitution: 0.45
  friction: 0.6
grid:                   # a varies slowest, Bo fastest: runs of one settled column come together
  a: [0.43, 0.61, 0.96, 2.74, 3.18, 8, 16.1]
  bo: [0, 10, 20, 30, 50, 80, 100]
