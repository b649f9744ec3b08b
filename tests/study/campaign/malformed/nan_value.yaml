# expect: 5 kn is not a finite number
name: nan-value
store: malformed-store/nan_value.h5
defaults:
  kn: .nan
grid:
  bo: [0, 10]
