# expect: 5 bo the list is empty
name: grid-empty-list
store: malformed-store/grid_empty_list.h5
grid:
  bo: []
  a: [1, 4]
