# expect: 5 nmu did you mean 'num'?
name: range-unknown-key
store: malformed-store/range_unknown_key.h5
grid:
  bo: {from: 0, to: 100, nmu: 5}
