# expect: 8 runs is the same as the run bo=10 a=1 (line 4)
name: run-equals-grid-point
store: malformed-store/run_equals_grid_point.h5
grid:
  bo: [0, 10]
  a: [1, 4]
runs:
  - {a: 1, bo: 10}
