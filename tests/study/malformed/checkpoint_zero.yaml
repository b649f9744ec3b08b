# expect: 4 checkpoint_minutes must be > 0
name: checkpoint-zero
store: malformed-store/checkpoint_zero.h5
checkpoint_minutes: 0
grid:
  bo: [0, 10]
