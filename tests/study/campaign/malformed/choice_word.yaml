# expect: 5 tangential_law is not a value of
name: choice-word
store: malformed-store/choice_word.h5
defaults:
  tangential_law: papr
runs: [{bo: 10}]
