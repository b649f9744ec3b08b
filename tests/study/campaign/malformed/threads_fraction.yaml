# expect: 4 threads 1.5 is not a whole number
name: threads-fraction
store: malformed-store/threads_fraction.h5
threads: 1.5
grid:
  bo: [0, 10]
