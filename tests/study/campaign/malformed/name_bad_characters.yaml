# expect: 2 name may hold only letters, digits
name: my study!
store: malformed-store/name_bad_characters.h5
grid:
  bo: [0, 10]
