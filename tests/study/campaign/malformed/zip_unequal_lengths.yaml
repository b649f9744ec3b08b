# expect: 5 dt_factor has 3 values but 'particles' (line 5) has 2
name: zip-unequal-lengths
store: malformed-store/zip_unequal_lengths.h5
zip:
  - {particles: [500, 2000], dt_factor: [0.02, 0.01, 0.005]}
