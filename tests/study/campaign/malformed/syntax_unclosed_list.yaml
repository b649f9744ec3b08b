# expect: 6 - a list opened with '[' is not closed with ']'
name: syntax-unclosed-list
store: malformed-store/syntax_unclosed_list.h5
grid:
  bo: [0, 10
  a: [1, 4]
