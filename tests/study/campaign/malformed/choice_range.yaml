# expect: 5 release is a choice
name: choice-range
store: malformed-store/choice_range.h5
grid:
  release: {from: 0, to: 1, num: 2}
