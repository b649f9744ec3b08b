// The one place the engine meets OpenMP for a loop over particles (the first half kick; the
// second is fused into the force gather). With one thread the loop
// runs plain: a serialised OpenMP region still pays for its barrier in futex calls (measured:
// ~2 system calls per step). Both paths run the same iterations with the same arithmetic.
#pragma once
#include <algorithm>
#include <cstddef>

namespace talus {

// max over k of body(k); max is exact and order-free, so any split gives the same bits.
template <class F>
double parallel_max(int threads, std::size_t n, F&& body) {
  double m = 0;
  if (threads > 1) {
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : m)
    for (std::size_t k = 0; k < n; ++k) m = std::max(m, body(k));
  } else {
    for (std::size_t k = 0; k < n; ++k) m = std::max(m, body(k));
  }
  return m;
}

}  // namespace talus
