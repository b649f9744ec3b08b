# paper-fidelity: which fidelity the paper study (campaigns/paper.yaml) may use, decided at its own size.
# fast (dt_factor 0.05) against the reference (the paper's dt_factor 0.01) at N = 10 000, a = 2.74,
# Bo 0 and 30, seeds 1-3. fast is good enough for the grid only if its mean error in eta and Phi (paired
# by seed) stays inside the reference's seed scatter at both Bo:
#   /usr/bin/python3 analysis/plots/speed_accuracy.py results/paper-fidelity.h5 --table
# The runs are listed seed by seed, fast before reference, so a campaign stopped part-way already holds
# whole pairs. Cost: about 4 CPU-hours, most of it in the six reference runs. Ctrl-C stops it; the same
# command resumes it.
name: paper-fidelity
jobs: 2
threads: 1
checkpoint_minutes: 3
defaults:               # the reference: the paper's Table 3
  particles: 10000
  a: 2.74
  dt_factor: 0.01
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
runs:
  - {dt_factor: 0.05, seed: 1, bo: 0}
  - {dt_factor: 0.05, seed: 1, bo: 30}
  - {seed: 1, bo: 0}
  - {seed: 1, bo: 30}
  - {dt_factor: 0.05, seed: 2, bo: 0}
  - {dt_factor: 0.05, seed: 2, bo: 30}
  - {seed: 2, bo: 0}
  - {seed: 2, bo: 30}
  - {dt_factor: 0.05, seed: 3, bo: 0}
  - {dt_factor: 0.05, seed: 3, bo: 30}
  - {seed: 3, bo: 0}
  - {seed: 3, bo: 30}
