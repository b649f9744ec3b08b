# expect: 5 friction -0.1 is outside its range
name: friction-negative
store: malformed-store/friction_negative.h5
defaults:
  friction: -0.1
grid:
  bo: [0, 10]
