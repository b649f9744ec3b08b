# expect: 6 Bo did you mean 'bo'?
name: unknown-param-grid
store: malformed-store/unknown_param_grid.h5
grid:
  a: [1, 4]
  Bo: [0, 10]
