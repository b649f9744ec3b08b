// Bitwise equality of results (determinism and resume tests): NaN equals NaN, 0.0 differs from -0.0.
#pragma once
#include <cstring>
#include <vector>

namespace talus_test {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace talus_test
