# expect: 5 to appears twice
name: duplicate-range-key
store: malformed-store/duplicate_range_key.h5
grid:
  seed: {from: 1, to: 3, to: 4}
