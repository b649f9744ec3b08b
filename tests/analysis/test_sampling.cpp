// The sample schedule: the union of a logarithmic and a linear family, strictly increasing.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "analysis/sampling.hpp"

namespace talus {
namespace {

// dt = 1 ms, tau_ff = 1 s: log times 0.01 s x 10^(k/20) -> steps 10, 11, 13, 14, 16, ...;
// linear times 0.05 s x j -> steps 50, 100, 150, ...
TEST(SampleSchedule, UnionOfLogAndLinearFamilies) {
  const AnalysisParams ap;  // defaults: log_start 0.01, 20 per decade, linear 0.05 tau_ff
  const SampleSchedule sch(ap, 1e-3, 1.0);
  EXPECT_EQ(sch.log_step(0), 10u);
  EXPECT_EQ(sch.log_step(1), 11u);   // 10 x 10^0.05 = 11.22
  EXPECT_EQ(sch.log_step(2), 13u);   // 12.59
  EXPECT_EQ(sch.log_step(30), 316u); // 10 x 10^1.5 = 316.2
  EXPECT_EQ(sch.log_step(40), 1000u);
  EXPECT_EQ(sch.linear_step(1), 50u);
  EXPECT_EQ(sch.linear_step(7), 350u);

  EXPECT_EQ(sch.next_after(0), 10u);
  EXPECT_EQ(sch.next_after(10), 11u);
  EXPECT_EQ(sch.next_after(315), 316u);  // log point before the next linear one (350)
  EXPECT_EQ(sch.next_after(316), 350u);  // linear point before the next log one (354)

  const uint64_t last = 20000;  // 20 tau_ff
  const std::vector<uint64_t> steps = sch.steps_until(last);
  ASSERT_FALSE(steps.empty());
  EXPECT_TRUE(std::adjacent_find(steps.begin(), steps.end(), std::greater_equal<uint64_t>()) == steps.end())
      << "not strictly increasing";
  // Exactly the union of the two families within (0, last].
  std::set<uint64_t> expected;
  for (uint64_t k = 0; sch.log_step(k) <= last; ++k) expected.insert(sch.log_step(k));
  for (uint64_t j = 1; sch.linear_step(j) <= last; ++j) expected.insert(sch.linear_step(j));
  EXPECT_EQ(std::vector<uint64_t>(expected.begin(), expected.end()), steps);
  // Both families are present: a pure log point and a pure linear point.
  EXPECT_TRUE(std::binary_search(steps.begin(), steps.end(), 316u));
  EXPECT_TRUE(std::binary_search(steps.begin(), steps.end(), 19950u));  // linear j = 399
  // 100 is both the log point k = 20 and the linear point j = 2: one sample.
  EXPECT_EQ(std::count(steps.begin(), steps.end(), 100u), 1);
}

TEST(SampleSchedule, CoarseStepMergesEarlyLogPointsAndStaysIncreasing) {
  // dt = 10 ms: the first log times (10 ms .. 20 ms) fall on steps 1 and 2 only.
  const AnalysisParams ap;
  const SampleSchedule sch(ap, 1e-2, 1.0);
  EXPECT_EQ(sch.next_after(0), 1u);
  EXPECT_EQ(sch.next_after(1), 2u);
  const std::vector<uint64_t> steps = sch.steps_until(5000);
  for (std::size_t i = 1; i < steps.size(); ++i) ASSERT_LT(steps[i - 1], steps[i]);
}

TEST(SampleSchedule, LinearOnlyWhenLogFamilyIsOff) {
  AnalysisParams ap;
  ap.samples_per_decade = 0;
  const SampleSchedule sch(ap, 1e-3, 2.0);  // linear every 0.1 s = 100 steps
  EXPECT_EQ(sch.steps_until(450), (std::vector<uint64_t>{100, 200, 300, 400}));
}

TEST(SampleSchedule, SameInputsSameSchedule) {
  const AnalysisParams ap;
  const SampleSchedule a(ap, 1.17e-5, 1.63), b(ap, 1.17e-5, 1.63);
  EXPECT_EQ(a.steps_until(2000000), b.steps_until(2000000));
}

TEST(SampleSchedule, RejectsNonPositiveTimes) {
  const AnalysisParams ap;
  EXPECT_THROW(SampleSchedule(ap, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SampleSchedule(ap, 1e-3, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace talus
