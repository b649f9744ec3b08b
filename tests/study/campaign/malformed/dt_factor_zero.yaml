# expect: 6 dt_factor 0 is outside its range
name: dt-factor-zero
store: malformed-store/dt_factor_zero.h5
defaults:
  seed: 1
  dt_factor: 0
grid:
  bo: [0, 10]
