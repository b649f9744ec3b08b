# expect: 8 seed 2.5 is not a whole number
name: seed-float-in-grid
store: malformed-store/seed_float_in_grid.h5
grid:
  bo: [0, 10]
  seed:
    - 1
    - 2.5
