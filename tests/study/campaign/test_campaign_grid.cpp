// Ranges and the Cartesian product (study/campaign/grid.hpp), without YAML.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/campaign/grid.hpp"

using namespace talus;

TEST(Ranges, LinearIncludesBothEndsAndRoundsTo12Digits) {
  const std::vector<double> v = linear_range(0, 1, 11);
  ASSERT_EQ(v.size(), 11u);
  for (int i = 0; i <= 10; ++i) EXPECT_EQ(v[i], i / 10.0) << i;  // exactly 0.3, not 0.30000000000000004
  EXPECT_EQ(linear_range(0, 1, 5), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(linear_range(10, 100, 4), (std::vector<double>{10, 40, 70, 100}));
  EXPECT_EQ(linear_range(-1, 1, 3), (std::vector<double>{-1, 0, 1}));
  EXPECT_TRUE(linear_range(0, 1, 1).empty());
}

TEST(Ranges, LogIsEvenInLog10WithExactEnds) {
  const std::vector<double> v = log_range(0.1, 10, 5);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], 0.1);
  EXPECT_EQ(v[1], 0.316227766017);  // 10^-0.5 to 12 significant digits
  EXPECT_EQ(v[2], 1.0);
  EXPECT_EQ(v[3], 3.16227766017);
  EXPECT_EQ(v[4], 10.0);
  EXPECT_EQ(log_range(1, 1000, 4), (std::vector<double>{1, 10, 100, 1000}));
  EXPECT_EQ(log_range(1000, 100000, 3), (std::vector<double>{1000, 10000, 100000}));
  EXPECT_TRUE(log_range(0, 10, 3).empty());
}

TEST(Ranges, StepIncludesTheEndWhenItFalls) {
  EXPECT_EQ(step_range(1, 3, 1), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(step_range(0, 1, 0.1).size(), 11u);  // 1.0 is reached despite 0.1 not being exact
  EXPECT_EQ(step_range(0, 1, 0.1)[3], 0.3);
  EXPECT_EQ(step_range(0, 10, 4), (std::vector<double>{0, 4, 8}));  // 12 is past the end
  EXPECT_EQ(step_range(5, 5, 1), (std::vector<double>{5}));
  EXPECT_EQ(step_count(1, 3, 1), 3);
  EXPECT_EQ(step_count(3, 1, 1), 0);
}

TEST(Ranges, RoundSignificant) {
  EXPECT_EQ(round_significant(0.30000000000000004), 0.3);
  EXPECT_EQ(round_significant(1e10), 1e10);
  EXPECT_EQ(round_significant(2.74), 2.74);
  EXPECT_EQ(round_significant(0.0), 0.0);
  EXPECT_EQ(round_significant(-1.0000000000001), -1.0);
}

namespace {
GridAxis axis(const std::string& key, std::vector<double> values) {
  GridAxis a;
  a.keys = {key};
  a.values.emplace_back();
  for (double v : values) a.values.back().push_back({v, 1});
  return a;
}
std::string show(const GridPoint& p) {
  std::string s;
  for (const auto& a : p) {  // (+= piece by piece: GCC 12 warns falsely on a + "=" + b here, PR 105651)
    s += a.key;
    s += '=';
    s += std::to_string(static_cast<int>(a.value.value));
    s += ' ';
  }
  return s;
}
}  // namespace

TEST(Grid, CartesianProductFirstAxisSlowest) {
  const std::vector<GridAxis> axes = {axis("a", {1, 2}), axis("bo", {0, 10, 20})};
  EXPECT_EQ(grid_size(axes), 6u);
  const auto pts = expand_grid(axes);
  ASSERT_EQ(pts.size(), 6u);
  const std::vector<std::string> want = {"a=1 bo=0 ",  "a=1 bo=10 ", "a=1 bo=20 ",
                                         "a=2 bo=0 ",  "a=2 bo=10 ", "a=2 bo=20 "};
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(show(pts[i]), want[i]) << i;
}

TEST(Grid, ThreeAxesCountAndEveryCombinationOnce) {
  const std::vector<GridAxis> axes = {axis("x", {1, 2, 3}), axis("y", {1, 2}), axis("z", {1, 2, 3, 4})};
  const auto pts = expand_grid(axes);
  ASSERT_EQ(pts.size(), 24u);
  std::vector<std::string> seen;
  for (const auto& p : pts) seen.push_back(show(p));
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::unique(seen.begin(), seen.end()), seen.end());
  EXPECT_EQ(show(pts.front()), "x=1 y=1 z=1 ");
  EXPECT_EQ(show(pts[1]), "x=1 y=1 z=2 ");
  EXPECT_EQ(show(pts[4]), "x=1 y=2 z=1 ");
  EXPECT_EQ(show(pts.back()), "x=3 y=2 z=4 ");
}

TEST(Grid, ZipAxisMovesItsKeysTogether) {
  GridAxis zip;
  zip.keys = {"p", "q"};
  zip.values = {{{500, 1}, {2000, 1}}, {{2, 1}, {1, 1}}};
  const auto pts = expand_grid({axis("a", {1, 4}), zip});
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(show(pts[0]), "a=1 p=500 q=2 ");
  EXPECT_EQ(show(pts[1]), "a=1 p=2000 q=1 ");
  EXPECT_EQ(show(pts[2]), "a=4 p=500 q=2 ");
  EXPECT_EQ(show(pts[3]), "a=4 p=2000 q=1 ");
}

TEST(Grid, EmptyAxisAndNoAxes) {
  EXPECT_EQ(grid_size({axis("a", {})}), 0u);
  EXPECT_TRUE(expand_grid({axis("a", {1}), axis("b", {})}).empty());
  EXPECT_EQ(grid_size({}), 1u);
  ASSERT_EQ(expand_grid({}).size(), 1u);
  EXPECT_TRUE(expand_grid({}).front().empty());
}

TEST(Grid, SizeSaturatesInsteadOfOverflowing) {
  std::vector<GridAxis> axes;
  std::vector<double> many(1000);
  for (char k = 'a'; k < 'i'; ++k) axes.push_back(axis(std::string(1, k), many));  // 1e24 points
  EXPECT_EQ(grid_size(axes), SIZE_MAX);
}
