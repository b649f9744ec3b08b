# expect: 6 - is indented with a tab
name: syntax-tab-indent
store: malformed-store/syntax_tab_indent.h5
grid:
  bo: [0, 10]
	a: [1, 4]
