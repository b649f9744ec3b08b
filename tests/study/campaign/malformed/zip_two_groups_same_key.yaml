# expect: 6 seed is varied twice: in a zip group (line 5)
name: zip-two-groups-same-key
store: malformed-store/zip_two_groups_same_key.h5
zip:
  - {seed: [1, 2], bo: [0, 10]}
  - {seed: [3, 4], a: [1, 4]}
