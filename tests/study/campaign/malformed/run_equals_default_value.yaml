# expect: 9 runs is the same as the run seed=2 bo=0 (line 4)
name: run-equals-default-value
store: malformed-store/run_equals_default_value.h5
grid:
  seed: [1, 2]
defaults:
  seed: 2
runs:
  - {bo: 0}
  - {}
