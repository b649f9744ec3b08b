# expect: 4 checkpoint_minutes must be >= 0
name: checkpoint-negative
store: malformed-store/checkpoint_negative.h5
checkpoint_minutes: -1
grid:
  bo: [0, 10]
