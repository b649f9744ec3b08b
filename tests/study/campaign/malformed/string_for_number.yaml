# expect: 5 restitution expected a number, got 'high'
name: string-for-number
store: malformed-store/string_for_number.h5
defaults:
  restitution: high
grid:
  bo: [0, 10]
