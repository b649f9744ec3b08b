# expect: 5 frction did you mean 'friction'?
name: unknown-param-defaults
store: malformed-store/unknown_param_defaults.h5
defaults:
  frction: 0.5
grid:
  bo: [0, 10]
