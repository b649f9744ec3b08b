# expect: 7 runs is the same as the run bo=40 a=2.74 (line 5)
name: duplicate-runs
store: malformed-store/duplicate_runs.h5
runs:
  - {bo: 40, a: 2.74}
  - {bo: 50, a: 2.74}
  - {a: 2.74, bo: 40.0}
