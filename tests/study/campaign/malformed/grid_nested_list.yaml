# expect: 5 bo must be one number, got a list
name: grid-nested-list
store: malformed-store/grid_nested_list.h5
grid:
  bo: [[0, 10]]
