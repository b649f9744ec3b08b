# expect: 5 bo a run takes one value per parameter
name: run-with-list
store: malformed-store/run_with_list.h5
runs:
  - {bo: [40, 50], a: 2.74}
