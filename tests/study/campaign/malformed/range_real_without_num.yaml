# expect: 5 bo needs num, the number of values
name: range-real-without-num
store: malformed-store/range_real_without_num.h5
grid:
  bo: {from: 0, to: 100}
