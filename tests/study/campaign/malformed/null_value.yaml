# expect: 5 seed has no value
name: null-value
store: malformed-store/null_value.h5
defaults:
  seed:
  particles: 500
grid:
  bo: [0, 10]
