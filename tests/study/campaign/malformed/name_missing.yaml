# expect: 0 name the campaign has no name
store: malformed-store/name_missing.h5
grid:
  bo: [0, 10]
