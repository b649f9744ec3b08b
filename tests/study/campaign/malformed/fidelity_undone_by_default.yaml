# expect: 6 dt_factor the default would undo the fidelity
name: fidelity-undone-by-default
store: malformed-store/fidelity_undone_by_default.h5
fidelity: fast
defaults:
  dt_factor: 0.01
grid:
  bo: [0, 30]
