# expect: 5 particles the zip group repeats the same values at positions 1 and 3
name: zip-repeated-tuple
store: malformed-store/zip_repeated_tuple.h5
zip:
  - {particles: [500, 2000, 500], dt_factor: [0.02, 0.01, 0.02]}
