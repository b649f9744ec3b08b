# expect: 9 bo appears twice in the values of 'bo' (lines 6 and 9)
name: duplicate-grid-value
store: malformed-store/duplicate_grid_value.h5
grid:
  bo:
    - 0
    - 10
    - 20
    - 0
