# expect: 5 bo put the range under grid
name: range-in-defaults
store: malformed-store/range_in_defaults.h5
defaults:
  bo: {from: 0, to: 100, num: 5}
grid:
  a: [1, 4]
