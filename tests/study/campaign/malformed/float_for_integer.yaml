# expect: 5 particles 2000.5 is not a whole number
name: float-for-integer
store: malformed-store/float_for_integer.h5
defaults:
  particles: 2000.5
grid:
  bo: [0, 10]
