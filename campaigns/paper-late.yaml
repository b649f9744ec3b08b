# paper-late: does a column that stood at N = 10 000 fail later? The paper's squat columns at Bo > 20
# stand for a while and then fail (its Fig. 3b: up to 200x the collapse's duration). In campaigns/paper.yaml
# every squat column either collapsed at release or stood its 40 tau_ff window (docs/paper.md, "Columns that
# stand"). These runs are held (hold_tff): each runs exactly 150 tau_ff, about 15x a collapse, whatever the
# stop rule, and its time series (bonds, front, H, kinetic energy) show whether anything creeps.
# The columns are those nearest their standing edge in sigma_T/sigma_max: the first Bo that stood at
# a = 0.43 (Bo 30, 0.38) and 0.96 (Bo 50, 0.42), and a = 0.61 at Bo 40 (0.42), inside its bracket
# (30, 50]. Same settled columns as campaigns/paper.yaml (seed 1), same fidelity.
# Measured: 63 core-minutes in all, about 21 a run (docs/stop_rule.md).
# Stop it any time (Ctrl-C); the same command resumes it.
#   talus run campaigns/paper-late.yaml
#   talus summary results/paper-late.h5 --format csv > docs/paper/late-summary.csv
#   make figures STOP_RULE=results/paper-late.h5 OUT=docs/paper/late FORCE=1
name: paper-late
jobs: 2
threads: 1
checkpoint_minutes: 3
fidelity: fast
defaults:
  particles: 10000
  seed: 1
  kn: 1.0e10
  restitution: 0.45
  friction: 0.6
  hold_tff: 150
runs:
  - {a: 0.61, bo: 40}
  - {a: 0.43, bo: 30}
  - {a: 0.96, bo: 50}
