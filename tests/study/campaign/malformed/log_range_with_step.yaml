# expect: 5 a a log range takes num
name: log-range-with-step
store: malformed-store/log_range_with_step.h5
grid:
  a: {from: 0.5, to: 16, step: 2, log: true}
