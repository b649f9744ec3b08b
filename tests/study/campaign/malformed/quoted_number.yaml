# expect: 5 kn remove the quotes
name: quoted-number
store: malformed-store/quoted_number.h5
defaults:
  kn: "1e10"
grid:
  bo: [0, 10]
