# models-variants: what the friction cap changes, alone and with the paper's tangential law read literally,
# and whether the release after rest can be run (issue 28, section 2.2; docs/physics.md, "Model choices"):
#   friction_cap: net      the Coulomb cap on the net normal force of a bonded pair (contact minus bond)
#   tangential_law: paper  the paper's eqs. 2-3 read literally
#   release: after_rest    bond, let the column come to rest inside its walls, then remove the wall
# at N = 2 000, a = 0.61, Bo 10-50 (the spring's edge there at fast: Bo_c in (10, 15], docs/stop_rule.md), to
# show how far the Bo_c bracket moves and how many bonds break in the first tau_ff. The default model runs at
# the same points, at the same fidelity, so that every variant is set against the same settled column. Each
# run is held 60 tau_ff (hold_tff: the literal law's columns creep, and a creeping column is not ended as
# standing), fidelity reference.
# Expected cost, from the measured speed of one thread (3.2-4.5e7 particle-steps/s alone,
# docs/performance.md): 60 tau_ff at H0 about 35 m is 6.9e6 steps, 1.4e10 particle-steps, about
# 6 minutes of one core a run; 18 runs, about 2 core-hours.
# The release after rest waits for the settling criterion (rms speed below settle_rest_velocity sqrt(g R0),
# 2.2 mm/s here). At Bo = 10 the bonded column rings in its walls at 7.2 mm/s (spring) and 6.1 mm/s (literal
# law) for the whole settle_max_tff (settle_failed), so it is run at that Bo only (docs/models.md).
#   talus run campaigns/models-variants.yaml
#   talus summary results/models-variants.h5 --format csv > docs/models/variants-summary.csv
name: models-variants
jobs: 2
threads: 1
checkpoint_minutes: 3
fidelity: reference
defaults:
  particles: 2000
  a: 0.61
  seed: 1
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
  hold_tff: 60
grid:
  bo: [10, 20, 30, 50]
  tangential_law: [spring, paper]
  friction_cap: [contact, net]
runs:
  - {bo: 10, tangential_law: spring, friction_cap: contact, release: after_rest}
  - {bo: 10, tangential_law: paper, friction_cap: contact, release: after_rest}
