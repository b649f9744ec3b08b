# expect: 5 bo not both
name: range-num-and-step
store: malformed-store/range_num_and_step.h5
grid:
  bo: {from: 0, to: 100, num: 5, step: 25}
