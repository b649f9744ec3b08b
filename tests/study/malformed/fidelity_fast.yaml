# expect: 4 fidelity not calibrated yet
name: fidelity-fast
store: malformed-store/fidelity_fast.h5
fidelity: fast
grid:
  bo: [0, 10]
