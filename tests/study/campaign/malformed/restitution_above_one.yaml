# expect: 5 restitution 1.5 is outside its range
name: restitution-above-one
store: malformed-store/restitution_above_one.h5
defaults:
  restitution: 1.5
grid:
  bo: [0, 10]
