# models-variants: what the two other readings of the paper change, each alone and each with the paper's
# tangential law read literally (issue 28, section 2.2; docs/physics.md, "Model choices"):
#   friction_cap: net      the Coulomb cap on the net normal force of a bonded pair (contact minus bond)
#   release: after_rest    bond, let the column come to rest inside its walls, then remove the wall
# at N = 2 000, a = 0.61, Bo 10-50 (today's edge there: Bo_c in (10, 15], docs/stop_rule.md), to show how
# far the Bo_c bracket moves and how many bonds break in the first tau_ff. The spring runs at the same
# points are those of campaigns/stop-rule.yaml. Each run is held 60 tau_ff (hold_tff: the literal law's
# columns creep, and a creeping column is not ended as standing), fidelity reference.
# Expected cost, from the measured speed of one thread (3.2-4.5e7 particle-steps/s alone,
# docs/performance.md): 60 tau_ff at H0 about 35 m is 6.9e6 steps, 1.4e10 particle-steps, about
# 7 minutes of one core a run (after_rest adds its wait in the walls, a few tau_ff); 13 runs, about
# 1.5 core-hours.
# The literal-law runs with release: after_rest may wait long in their walls: the law's contacts chatter
# (rms speed about dt a), so the bonded column meets the settling criterion slowly. In the smoke test (N = 100,
# a = 0.61, Bo = 10) it never did at dt_factor 0.05 (4.5 mm/s against 2.2 at settle_max_tff: settle_failed)
# and did, within settle_max_tff, at dt_factor 0.01, this campaign's.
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
zip:
  - tangential_law: [spring, paper, paper]
    friction_cap: [net, net, contact]
    release: [at_bonding, at_bonding, after_rest]
runs:
  # the release alone, under the spring: at Bo = 10 its bonded column rings in its walls at an rms speed of
  # 7.2 mm/s, above the settling criterion's 2.2 mm/s, for the whole settle_max_tff (settle_failed), so the
  # other Bo are not run (docs/models.md, "The friction cap and the release")
  - {bo: 10, tangential_law: spring, friction_cap: contact, release: after_rest}
