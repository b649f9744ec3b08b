# expect: 5 particles is not a whole number
name: range-integer-fraction
store: malformed-store/range_integer_fraction.h5
grid:
  particles: {from: 500, to: 1000, num: 4}
