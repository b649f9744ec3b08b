# expect: 8 bo -3 is outside its range
name: negative-bo
store: malformed-store/negative_bo.h5
grid:
  a: [1, 4]
  bo:
    - 10
    - -3
