# expect: 5 a 0 is outside its range
name: aspect-zero
store: malformed-store/aspect_zero.h5
grid:
  a: [0, 1]
