# expect: 4 order did you mean 'longest'?
name: order-unknown
store: malformed-store/order_unknown.h5
order: longes
grid:
  bo: [0, 10]
