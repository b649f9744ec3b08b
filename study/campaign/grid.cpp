#include "study/campaign/grid.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace talus {

double round_significant(double v, int digits) {
  if (v == 0 || !std::isfinite(v)) return v;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);  // correctly rounded decimal text
  return std::strtod(buf, nullptr);
}

std::vector<double> linear_range(double from, double to, std::int64_t num) {
  std::vector<double> v;
  if (num < 2) return v;
  v.reserve(static_cast<std::size_t>(num));
  const double span = to - from;
  for (std::int64_t i = 0; i < num; ++i)
    v.push_back(round_significant(from + span * static_cast<double>(i) / static_cast<double>(num - 1)));
  v.front() = from;  // the ends are exactly as written
  v.back() = to;
  return v;
}

std::vector<double> log_range(double from, double to, std::int64_t num) {
  std::vector<double> v;
  if (num < 2 || !(from > 0) || !(to > 0)) return v;
  v.reserve(static_cast<std::size_t>(num));
  const double l0 = std::log10(from), l1 = std::log10(to);
  for (std::int64_t i = 0; i < num; ++i)
    v.push_back(round_significant(
        std::pow(10.0, l0 + (l1 - l0) * static_cast<double>(i) / static_cast<double>(num - 1))));
  v.front() = from;
  v.back() = to;
  return v;
}

std::int64_t step_count(double from, double to, double step) {
  if (!(step > 0) || from > to) return 0;
  const double n = std::floor((to - from) / step + 1e-9) + 1;
  return n > 9e15 ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(n);
}

std::vector<double> step_range(double from, double to, double step) {
  std::vector<double> v;
  const std::int64_t n = step_count(from, to, step);
  v.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) v.push_back(round_significant(from + step * static_cast<double>(i)));
  if (!v.empty()) v.front() = from;
  return v;
}

std::size_t grid_size(const std::vector<GridAxis>& axes) {
  std::size_t n = 1;
  for (const auto& a : axes) {
    const std::size_t s = a.size();
    if (s == 0) return 0;
    if (n > std::numeric_limits<std::size_t>::max() / s) return std::numeric_limits<std::size_t>::max();
    n *= s;
  }
  return n;
}

std::vector<GridPoint> expand_grid(const std::vector<GridAxis>& axes) {
  const std::size_t total = grid_size(axes);
  std::vector<GridPoint> points;
  if (total == 0) return points;
  points.reserve(total);
  std::vector<std::size_t> index(axes.size(), 0);  // an odometer: the last axis turns fastest
  for (std::size_t p = 0; p < total; ++p) {
    GridPoint point;
    for (std::size_t a = 0; a < axes.size(); ++a)
      for (std::size_t k = 0; k < axes[a].keys.size(); ++k)
        point.push_back({axes[a].keys[k], axes[a].values[k][index[a]]});
    points.push_back(std::move(point));
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++index[a] < axes[a].size()) break;
      index[a] = 0;
    }
  }
  return points;
}

}  // namespace talus
