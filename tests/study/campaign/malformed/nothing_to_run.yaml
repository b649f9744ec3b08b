# expect: 6 grid nothing to run
name: nothing-to-run
store: malformed-store/nothing_to_run.h5
defaults:
  particles: 500
grid: {}
