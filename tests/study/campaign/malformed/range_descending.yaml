# expect: 5 bo write it ascending
name: range-descending
store: malformed-store/range_descending.h5
grid:
  bo: {from: 100, to: 0, num: 5}
