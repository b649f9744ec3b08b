# expect: 4 bo put it under defaults
name: top-level-parameter
store: malformed-store/top_level_parameter.h5
bo: 10
grid:
  a: [1, 4]
