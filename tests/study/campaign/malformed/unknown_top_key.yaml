# expect: 4 gird did you mean 'grid'?
name: unknown-top-key
store: malformed-store/unknown_top_key.h5
gird:
  bo: [0, 10]
