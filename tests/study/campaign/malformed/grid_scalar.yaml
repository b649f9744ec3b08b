# expect: 6 bo put it in defaults
name: grid-scalar
store: malformed-store/grid_scalar.h5
grid:
  a: [1, 4]
  bo: 10
