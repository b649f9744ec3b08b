// The one place the engine meets OpenMP for loops over particles. With one thread the loop
// runs plain: a serialised OpenMP region still pays for its barrier in futex calls (measured:
// ~2 system calls per step). Both paths run the same iterations with the same arithmetic.
#pragma once
#include <algorithm>
#include <cstddef>

namespace talus {

template <class F>
void parallel_for(int threads, std::size_t n, F&& body) {
  if (threads > 1) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t k = 0; k < n; ++k) body(k);
  } else {
    for (std::size_t k = 0; k < n; ++k) body(k);
  }
}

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
