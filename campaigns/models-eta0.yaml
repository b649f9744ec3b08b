# models-eta0: does the paper's tangential law, read literally, raise the runout of a cohesionless column?
# Talus's eta0 prefactor on the squat branch is 8 % below eq. 8's 2.5 (docs/paper.md, Fig. 4), and the
# literal law has no static friction (docs/physics.md, "Model choices"), so its deposits may spread further.
# Bo = 0 (no bonds), a = 0.61 and 2.74, N = 2 000, both laws, the paper's time step (fidelity reference).
# Under the literal law a deposit never comes to rest (docs/models.md), so every run is held to 40 tau_ff
# and ended there; the time series gives the front at any earlier time, to set both laws side by side.
# Expected cost: about 5-10 minutes of one core a run, 4 runs.
#   talus run campaigns/models-eta0.yaml
#   talus summary results/models-eta0.h5 --format csv > docs/models/eta0-summary.csv
name: models-eta0
jobs: 1
threads: 1
checkpoint_minutes: 3
fidelity: reference
defaults:
  particles: 2000
  seed: 1
  bo: 0
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
  hold_tff: 40
  max_tff: 40
grid:
  a: [0.61, 2.74]
  tangential_law: [spring, paper]
