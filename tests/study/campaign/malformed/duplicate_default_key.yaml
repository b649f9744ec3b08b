# expect: 7 seed appears twice
name: duplicate-default-key
store: malformed-store/duplicate_default_key.h5
defaults:
  seed: 1
  particles: 500
  seed: 2
grid:
  bo: [0, 10]
