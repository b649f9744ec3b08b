# expect: 5 particles 0 is outside its range
name: particles-zero
store: malformed-store/particles_zero.h5
defaults:
  particles: 0
grid:
  bo: [0, 10]
