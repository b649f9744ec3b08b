# expect: 7 bo a log range needs from > 0
name: log-range-from-zero
store: malformed-store/log_range_from_zero.h5
grid:
  bo:
    log: true
    from: 0
    to: 100
    num: 5
