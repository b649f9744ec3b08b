# expect: 5 a num is 1, but a range needs num >= 2
name: range-num-one
store: malformed-store/range_num_one.h5
grid:
  a: {from: 1, to: 4, num: 1}
