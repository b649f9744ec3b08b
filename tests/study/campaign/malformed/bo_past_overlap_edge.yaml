# expect: 7 bo pulls bonded grains
name: bo-past-overlap-edge
store: malformed-store/bo_past_overlap_edge.h5
defaults:
  kn: 1.0e8
grid:
  bo: [10, 1000]
