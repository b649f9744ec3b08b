# expect: 4 fidelity did you mean 'reference'?
name: fidelity-unknown
store: malformed-store/fidelity_unknown.h5
fidelity: referense
grid:
  bo: [0, 10]
