# the release spring carry-over fix (engine revision 2, 35a7504): the same runs with the binary before and after it
name: spring-carry-old
jobs: 1
threads: 1
store: results/spring-old.h5
defaults:
  particles: 500
  a: 2.74
grid:
  seed: [1, 2, 3, 4, 5, 6]
  bo: [0, 5]
