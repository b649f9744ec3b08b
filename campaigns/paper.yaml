# paper: the full study of Langlois et al. (2015) at the paper's size, N = 10 000 (docs/paper.md):
# 7 aspect ratios x 7 Bond numbers = 49 runs (Figs. 3-9, Tables 2-4), and seeds 2 and 3 at a = 2.74 and
# 0.61 across Bo (28 runs) for the seed scatter: 77 runs on 11 settled columns (one per a and seed, reused
# across Bo).
# Time step: fidelity fast (dt_factor 0.05). campaigns/paper-fidelity.yaml showed it inside the reference's
# seed scatter in eta and Phi at this N, a = 2.74, Bo 0 and 30, seeds 1-3 (docs/paper.md, section 1).
# Measured on 2 cores: 2 hours, 4.0 core-hours (about 10 hours at the reference; docs/paper.md).
# Stop it any time (Ctrl-C); the same command resumes it.
#   make paper STORE=results/paper.h5 OUT=docs/paper FORCE=1
#   talus summary results/paper.h5 --format csv > docs/paper/summary.csv
name: paper
jobs: 2
threads: 1
checkpoint_minutes: 3
fidelity: fast          # dt_factor 0.05; the paper's 0.01 is fidelity: reference
defaults:               # the paper's Table 3
  particles: 10000
  seed: 1
  kn: 1.0e10            # N/m
  restitution: 0.45
  friction: 0.6
grid:
  a: [0.43, 0.61, 0.96, 2.74, 3.18, 8, 16.1]
  bo: [0, 10, 20, 30, 50, 80, 100]
runs:                   # seeds 2 and 3 where the paper's figures look closest: a = 2.74 (Figs. 6-8) and 0.61 (Fig. 3)
  - {a: 2.74, bo: 0, seed: 2}
  - {a: 2.74, bo: 10, seed: 2}
  - {a: 2.74, bo: 20, seed: 2}
  - {a: 2.74, bo: 30, seed: 2}
  - {a: 2.74, bo: 50, seed: 2}
  - {a: 2.74, bo: 80, seed: 2}
  - {a: 2.74, bo: 100, seed: 2}
  - {a: 0.61, bo: 0, seed: 2}
  - {a: 0.61, bo: 10, seed: 2}
  - {a: 0.61, bo: 20, seed: 2}
  - {a: 0.61, bo: 30, seed: 2}
  - {a: 0.61, bo: 50, seed: 2}
  - {a: 0.61, bo: 80, seed: 2}
  - {a: 0.61, bo: 100, seed: 2}
  - {a: 2.74, bo: 0, seed: 3}
  - {a: 2.74, bo: 10, seed: 3}
  - {a: 2.74, bo: 20, seed: 3}
  - {a: 2.74, bo: 30, seed: 3}
  - {a: 2.74, bo: 50, seed: 3}
  - {a: 2.74, bo: 80, seed: 3}
  - {a: 2.74, bo: 100, seed: 3}
  - {a: 0.61, bo: 0, seed: 3}
  - {a: 0.61, bo: 10, seed: 3}
  - {a: 0.61, bo: 20, seed: 3}
  - {a: 0.61, bo: 30, seed: 3}
  - {a: 0.61, bo: 50, seed: 3}
  - {a: 0.61, bo: 80, seed: 3}
  - {a: 0.61, bo: 100, seed: 3}
