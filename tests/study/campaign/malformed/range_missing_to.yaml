# expect: 5 a a range needs 'to'
name: range-missing-to
store: malformed-store/range_missing_to.h5
grid:
  a: {from: 1, num: 4}
