# expect: 3 store mkdir -p no-such-dir-talus/sub
name: store-directory-missing
store: no-such-dir-talus/sub/store.h5
grid:
  bo: [0, 10]
