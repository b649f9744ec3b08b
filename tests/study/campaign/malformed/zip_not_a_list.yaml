# expect: 5 zip write '- ' before each group
name: zip-not-a-list
store: malformed-store/zip_not_a_list.h5
zip:
  particles: [500, 2000]
  dt_factor: [0.02, 0.01]
