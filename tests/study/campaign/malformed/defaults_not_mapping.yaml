# expect: 4 defaults defaults is a mapping
name: defaults-not-mapping
store: malformed-store/defaults_not_mapping.h5
defaults: [particles, 2000]
grid:
  bo: [0, 10]
