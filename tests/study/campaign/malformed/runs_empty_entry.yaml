# expect: 6 runs each run is a mapping of parameters
name: runs-empty-entry
store: malformed-store/runs_empty_entry.h5
runs:
  - {bo: 10}
  -
  - {bo: 20}
