# expect: 5 bo is not a finite number
name: inf-in-grid
store: malformed-store/inf_in_grid.h5
grid:
  bo: [0, .inf]
