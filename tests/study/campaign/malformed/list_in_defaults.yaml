# expect: 5 bo put the list under grid
name: list-in-defaults
store: malformed-store/list_in_defaults.h5
defaults:
  bo: [0, 10]
grid:
  a: [1, 4]
