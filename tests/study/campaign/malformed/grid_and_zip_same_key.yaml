# expect: 8 particles is varied twice: in grid (line 5) and in this zip group
name: grid-and-zip-same-key
store: malformed-store/grid_and_zip_same_key.h5
grid:
  particles: [500, 2000]
  bo: [0, 10]
zip:
  - particles: [500, 1000]
    dt_factor: [0.02, 0.01]
