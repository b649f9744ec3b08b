# bench-campaign: the fixed small campaign that `make bench-campaign` (bench/campaign_bench.py) times end to
# end, to show how well a campaign keeps the cores busy (docs/performance.md, "Whole campaigns"):
# seven runs of N = 400-2000 with mixed a and Bo, four settled columns, listed small first (as a user might
# list them), so that the queue's longest-expected-first order has something to do. The fast fidelity keeps
# it to a few minutes on two free cores. Its results are not science: the N are too small for the paper.
name: bench-campaign
jobs: 2
threads: 1
fidelity: fast
runs:
  - {particles: 400, a: 0.5, bo: 0}
  - {particles: 400, a: 0.5, bo: 30}
  - {particles: 600, a: 4, bo: 0}
  - {particles: 600, a: 4, bo: 10}
  - {particles: 1000, a: 1, bo: 0}
  - {particles: 1000, a: 1, bo: 20}
  - {particles: 2000, a: 2, bo: 0}
