# expect: 5 friction expected a number, got 'true'
name: bool-for-number
store: malformed-store/bool_for_number.h5
defaults:
  friction: true
grid:
  bo: [0, 10]
