# expect: 0 - is empty

