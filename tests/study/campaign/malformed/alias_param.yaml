# expect: 5 N did you mean 'particles'?
name: alias-param
store: malformed-store/alias_param.h5
defaults:
  N: 2000
grid:
  bo: [0, 10]
