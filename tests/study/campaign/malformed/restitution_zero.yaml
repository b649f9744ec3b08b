# expect: 7 restitution 0 is outside its range
name: restitution-zero
store: malformed-store/restitution_zero.h5
grid:
  bo: [0, 10]
runs:
  - {bo: 5, restitution: 0}
