# expect: 6 runs each run is a mapping
name: runs-not-mapping
store: malformed-store/runs_not_mapping.h5
runs:
  - {bo: 40, a: 2.74}
  - 50
