# expect: 6 << merge keys (<<: *anchor) are not supported
name: merge-key
store: malformed-store/merge_key.h5
runs:
  - &base {bo: 30, a: 2}
  - {<<: *base, seed: 2}
