# expect: 5 a from and to are both 2
name: range-same-ends
store: malformed-store/range_same_ends.h5
grid:
  a: {from: 2, to: 2, num: 3}
