// Grid expansion (docs/campaigns.md): ranges of values, and the Cartesian product of axes.
// Pure functions, no YAML: campaign_spec.cpp reads the file into axes and calls these.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace talus {

// Range values are rounded to 12 significant digits, so that {from: 0, to: 1, num: 11} gives 0.3 (not
// 0.30000000000000004) and a run id does not depend on the last bit of a platform's pow().
double round_significant(double v, int digits = 12);
// num values from `from` to `to`, both ends included, evenly spaced. num >= 2.
std::vector<double> linear_range(double from, double to, std::int64_t num);
// num values from `from` to `to` (both > 0), both ends included, evenly spaced in log10. num >= 2.
std::vector<double> log_range(double from, double to, std::int64_t num);
// from, from + step, ... up to `to` included (to within 1e-9 step). step > 0, from <= to.
std::vector<double> step_range(double from, double to, double step);
// How many values step_range would give (computed without building them, to refuse huge ranges).
std::int64_t step_count(double from, double to, double step);

struct GridValue {
  double value = 0;
  int line = 0;   // 1-based line of the campaign file where it is written
};

// One axis of the product: a grid key, or a zip group (keys that take their i-th values together).
struct GridAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<GridValue>> values;  // values[k][i]: i-th value of keys[k]; all the same length
  int line = 0;                                // where the axis is written
  std::size_t size() const { return values.empty() ? 0 : values.front().size(); }
};

struct Assignment {
  std::string key;
  GridValue value;
};
using GridPoint = std::vector<Assignment>;  // one value for every key of every axis, in axis order

// Number of points of the product: 1 for no axes, 0 if an axis is empty; SIZE_MAX on overflow.
std::size_t grid_size(const std::vector<GridAxis>& axes);
// The Cartesian product, as nested loops written in axis order: the first axis is the outermost loop
// (changes slowest), the last axis the innermost (changes fastest). No axes: one empty point.
std::vector<GridPoint> expand_grid(const std::vector<GridAxis>& axes);

}  // namespace talus
