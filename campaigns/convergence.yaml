# convergence: the speed-accuracy chart of issue 5. One lever at a time around the reference
# (dt_factor 0.01, kn 1e10, N = 2000, skin 0.2 R0, sample_dt_tff 0.05), at a = 2.74, Bo in {0, 30},
# seeds 1-3 (the seed scatter is the band against which each lever's error in eta and Phi is judged).
#
# The reference is N = 2000, not 10 000: on the project's 2-core machine one N = 10 000 run at a = 2.74
# costs about an hour (4.9e10 particle-steps to rest at ~1.5e7/s), so the whole file at N = 10 000 would be
# ~100 CPU-hours. N = 10 000 is still one level of the N lever (6 runs).
# Levers: dt_factor {0.005, 0.01, 0.02, 0.05, 0.08, 0.1, 0.2} (0.1 and 0.2 are past the stability edge
#   ~0.09 of docs/stability.md: they must be stopped by the guard and recorded as failed);
#   kn {1e8, 1e9, 1e10}; N {500, 1000, 2000, 5000, 10000}; skin {0.05, 0.1, 0.2, 0.4} R0 (numerics only:
#   eta and Phi must not move beyond round-off growth); sample_dt_tff {0.01, 0.05, 0.2} (the analysis interval).
# Plus the fast candidate (dt_factor 0.05 with kn 1e9 together). 19 settings x 2 Bo x 3 seeds = 114 runs.
# The grid/zip product cannot express "one lever at a time", so the runs are listed, in the order they
# are worth running: `order: listed` keeps the campaign's order in the queue (a column's Bo = 30 run two places after its
# Bo = 0 run, which settles it), so a campaign stopped part-way has the reference, the fast candidate
# (and each of its two levers alone) and the cheap levers first, and the dear ones (dt 0.005, N = 5000 and 10 000) last. Resume with the same
# command; the chart draws whatever has finished.
# Cost: roughly 20 CPU-hours, over half of it in N = 5000 and N = 10 000 (docs/performance.md has the
# measured cost of each setting).
name: convergence
jobs: 2
threads: 1
checkpoint_minutes: 3
order: listed
defaults:               # the reference
  particles: 2000
  a: 2.74
  dt_factor: 0.01
  kn: 1.0e10
  skin: 0.2
  sample_dt_tff: 0.05
  restitution: 0.45
  friction: 0.6
runs:
  # --- reference
  - {seed: 1, bo: 0}
  - {seed: 1, bo: 30}
  - {seed: 2, bo: 0}
  - {seed: 2, bo: 30}
  - {seed: 3, bo: 0}
  - {seed: 3, bo: 30}
  # --- the fast candidate: dt_factor 0.05 with kn 1.0e9 together (5 x sqrt(10) = 16x fewer steps), then each alone
  - {dt_factor: 0.05, kn: 1.0e9, seed: 1, bo: 0}
  - {dt_factor: 0.05, kn: 1.0e9, seed: 1, bo: 30}
  - {dt_factor: 0.05, kn: 1.0e9, seed: 2, bo: 0}
  - {dt_factor: 0.05, kn: 1.0e9, seed: 2, bo: 30}
  - {dt_factor: 0.05, kn: 1.0e9, seed: 3, bo: 0}
  - {dt_factor: 0.05, kn: 1.0e9, seed: 3, bo: 30}
  - {dt_factor: 0.05, seed: 1, bo: 0}
  - {dt_factor: 0.05, seed: 1, bo: 30}
  - {dt_factor: 0.05, seed: 2, bo: 0}
  - {dt_factor: 0.05, seed: 2, bo: 30}
  - {dt_factor: 0.05, seed: 3, bo: 0}
  - {dt_factor: 0.05, seed: 3, bo: 30}
  - {kn: 1.0e9, seed: 1, bo: 0}
  - {kn: 1.0e9, seed: 1, bo: 30}
  - {kn: 1.0e9, seed: 2, bo: 0}
  - {kn: 1.0e9, seed: 2, bo: 30}
  - {kn: 1.0e9, seed: 3, bo: 0}
  - {kn: 1.0e9, seed: 3, bo: 30}
  # --- dt_factor: 0.02, 0.08, 0.1, 0.2 (0.1 and 0.2 past the edge: must fail)
  - {dt_factor: 0.02, seed: 1, bo: 0}
  - {dt_factor: 0.02, seed: 1, bo: 30}
  - {dt_factor: 0.02, seed: 2, bo: 0}
  - {dt_factor: 0.02, seed: 2, bo: 30}
  - {dt_factor: 0.02, seed: 3, bo: 0}
  - {dt_factor: 0.02, seed: 3, bo: 30}
  - {dt_factor: 0.08, seed: 1, bo: 0}
  - {dt_factor: 0.08, seed: 1, bo: 30}
  - {dt_factor: 0.08, seed: 2, bo: 0}
  - {dt_factor: 0.08, seed: 2, bo: 30}
  - {dt_factor: 0.08, seed: 3, bo: 0}
  - {dt_factor: 0.08, seed: 3, bo: 30}
  - {dt_factor: 0.1, seed: 1, bo: 0}
  - {dt_factor: 0.1, seed: 1, bo: 30}
  - {dt_factor: 0.1, seed: 2, bo: 0}
  - {dt_factor: 0.1, seed: 2, bo: 30}
  - {dt_factor: 0.1, seed: 3, bo: 0}
  - {dt_factor: 0.1, seed: 3, bo: 30}
  - {dt_factor: 0.2, seed: 1, bo: 0}
  - {dt_factor: 0.2, seed: 1, bo: 30}
  - {dt_factor: 0.2, seed: 2, bo: 0}
  - {dt_factor: 0.2, seed: 2, bo: 30}
  - {dt_factor: 0.2, seed: 3, bo: 0}
  - {dt_factor: 0.2, seed: 3, bo: 30}
  # --- kn: 1.0e8
  - {kn: 1.0e8, seed: 1, bo: 0}
  - {kn: 1.0e8, seed: 1, bo: 30}
  - {kn: 1.0e8, seed: 2, bo: 0}
  - {kn: 1.0e8, seed: 2, bo: 30}
  - {kn: 1.0e8, seed: 3, bo: 0}
  - {kn: 1.0e8, seed: 3, bo: 30}
  # --- particles: 500, 1000
  - {particles: 500, seed: 1, bo: 0}
  - {particles: 500, seed: 1, bo: 30}
  - {particles: 500, seed: 2, bo: 0}
  - {particles: 500, seed: 2, bo: 30}
  - {particles: 500, seed: 3, bo: 0}
  - {particles: 500, seed: 3, bo: 30}
  - {particles: 1000, seed: 1, bo: 0}
  - {particles: 1000, seed: 1, bo: 30}
  - {particles: 1000, seed: 2, bo: 0}
  - {particles: 1000, seed: 2, bo: 30}
  - {particles: 1000, seed: 3, bo: 0}
  - {particles: 1000, seed: 3, bo: 30}
  # --- skin: 0.1, 0.4, 0.05
  - {skin: 0.1, seed: 1, bo: 0}
  - {skin: 0.1, seed: 1, bo: 30}
  - {skin: 0.1, seed: 2, bo: 0}
  - {skin: 0.1, seed: 2, bo: 30}
  - {skin: 0.1, seed: 3, bo: 0}
  - {skin: 0.1, seed: 3, bo: 30}
  - {skin: 0.4, seed: 1, bo: 0}
  - {skin: 0.4, seed: 1, bo: 30}
  - {skin: 0.4, seed: 2, bo: 0}
  - {skin: 0.4, seed: 2, bo: 30}
  - {skin: 0.4, seed: 3, bo: 0}
  - {skin: 0.4, seed: 3, bo: 30}
  - {skin: 0.05, seed: 1, bo: 0}
  - {skin: 0.05, seed: 1, bo: 30}
  - {skin: 0.05, seed: 2, bo: 0}
  - {skin: 0.05, seed: 2, bo: 30}
  - {skin: 0.05, seed: 3, bo: 0}
  - {skin: 0.05, seed: 3, bo: 30}
  # --- dt_factor: 0.005
  - {dt_factor: 0.005, seed: 1, bo: 0}
  - {dt_factor: 0.005, seed: 1, bo: 30}
  - {dt_factor: 0.005, seed: 2, bo: 0}
  - {dt_factor: 0.005, seed: 2, bo: 30}
  - {dt_factor: 0.005, seed: 3, bo: 0}
  - {dt_factor: 0.005, seed: 3, bo: 30}
  # --- sample_dt_tff: 0.2, 0.01
  - {sample_dt_tff: 0.2, seed: 1, bo: 0}
  - {sample_dt_tff: 0.2, seed: 1, bo: 30}
  - {sample_dt_tff: 0.2, seed: 2, bo: 0}
  - {sample_dt_tff: 0.2, seed: 2, bo: 30}
  - {sample_dt_tff: 0.2, seed: 3, bo: 0}
  - {sample_dt_tff: 0.2, seed: 3, bo: 30}
  - {sample_dt_tff: 0.01, seed: 1, bo: 0}
  - {sample_dt_tff: 0.01, seed: 1, bo: 30}
  - {sample_dt_tff: 0.01, seed: 2, bo: 0}
  - {sample_dt_tff: 0.01, seed: 2, bo: 30}
  - {sample_dt_tff: 0.01, seed: 3, bo: 0}
  - {sample_dt_tff: 0.01, seed: 3, bo: 30}
  # --- particles: 5000, 10000 (the dearest: last)
  - {particles: 5000, seed: 1, bo: 0}
  - {particles: 5000, seed: 1, bo: 30}
  - {particles: 5000, seed: 2, bo: 0}
  - {particles: 5000, seed: 2, bo: 30}
  - {particles: 5000, seed: 3, bo: 0}
  - {particles: 5000, seed: 3, bo: 30}
  - {particles: 10000, seed: 1, bo: 0}
  - {particles: 10000, seed: 1, bo: 30}
  - {particles: 10000, seed: 2, bo: 0}
  - {particles: 10000, seed: 2, bo: 30}
  - {particles: 10000, seed: 3, bo: 0}
  - {particles: 10000, seed: 3, bo: 30}
