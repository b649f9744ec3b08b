# expect: 4 jobs must be at least 1
name: jobs-zero
store: malformed-store/jobs_zero.h5
jobs: 0
grid:
  bo: [0, 10]
