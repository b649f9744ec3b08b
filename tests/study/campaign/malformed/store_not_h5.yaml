# expect: 3 store does not end in .h5
name: store-not-h5
store: malformed-store/store_not_h5.txt
grid:
  bo: [0, 10]
