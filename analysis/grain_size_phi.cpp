#include "analysis/grain_size_phi.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "analysis/fragments.hpp"

namespace talus {

double size_axis(double s) { return std::log(s); }

GrainSize grain_size_curve(std::span<const double> radius, std::span<const int32_t> fragment_size,
                           std::span<const uint8_t> counted) {
  if (radius.size() != counted.size() || fragment_size.size() != counted.size())
    throw std::invalid_argument("grain_size_curve: radius, fragment_size and counted differ in length");
  std::map<int32_t, double> volume_by_size;  // ordered: the curve comes out ascending in s
  for (std::size_t i = 0; i < counted.size(); ++i) {
    if (!counted[i]) continue;
    if (fragment_size[i] < 1)
      throw std::invalid_argument("grain_size_curve: particle " + std::to_string(i) + " has fragment size " +
                                  std::to_string(fragment_size[i]) + " (must be >= 1)");
    volume_by_size[fragment_size[i]] += sphere_volume(radius[i]);
  }
  GrainSize g;
  double cumulative = 0;
  for (const auto& [s, v] : volume_by_size) {
    cumulative += v;
    g.s.push_back(static_cast<double>(s));
    g.F.push_back(cumulative);
  }
  // Dividing by the final partial sum (not a separately summed total) makes the last F exactly 1.
  for (double& f : g.F) f /= cumulative;
  return g;
}

double grain_size_area(const GrainSize& curve, int64_t N) {
  if (N < 1) throw std::invalid_argument("grain_size_area: N must be >= 1");
  if (curve.s.size() != curve.F.size()) throw std::invalid_argument("grain_size_area: s and F differ in length");
  const double upper = size_axis(static_cast<double>(N));
  double area = 0;
  for (std::size_t k = 0; k < curve.s.size(); ++k) {
    if (curve.s[k] < 1 || curve.s[k] > static_cast<double>(N))
      throw std::invalid_argument("grain_size_area: size " + std::to_string(curve.s[k]) + " outside [1, N=" +
                                  std::to_string(N) + "]");
    if (k > 0 && !(curve.s[k] > curve.s[k - 1]))
      throw std::invalid_argument("grain_size_area: sizes must be strictly ascending");
    // F is constant, = F[k], from s[k] up to the next size present (or up to N after the last).
    const double next = k + 1 < curve.s.size() ? size_axis(curve.s[k + 1]) : upper;
    area += curve.F[k] * (next - size_axis(curve.s[k]));
  }
  return area;
}

double fragmentation_degree(const GrainSize& curve, int64_t N) {
  if (curve.s.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double area = grain_size_area(curve, N);  // validates N and the sizes
  if (N == 1) return 1.0;
  return area / size_axis(static_cast<double>(N));
}

}  // namespace talus
