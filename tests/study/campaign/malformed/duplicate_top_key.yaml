# expect: 7 grid appears twice in the same mapping (first on line 4)
name: duplicate-top-key
store: malformed-store/duplicate_top_key.h5
grid:
  bo: [0, 10]
jobs: 1
grid:
  a: [1, 4]
