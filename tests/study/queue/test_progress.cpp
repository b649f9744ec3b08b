// How far a run is (study/queue/progress.hpp, run_share) when its end moves: the estimate of each phase
// is a guess (settling ends when the column is at rest, the collapse when the stop rule sees it end),
// and a run that runs past it once showed 108 % then 117 % while its ETA grew. Now no share passes its
// end, none goes back, and a phase past its estimate says its end is not known yet.
#include <string>

#include <gtest/gtest.h>

#include "study/campaign/cost_model.hpp"
#include "study/queue/progress.hpp"

using namespace talus;

namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// 100 grains, settling expected to take 10 steps, the collapse 40.
PlannedRun planned(double hold_tff = 0) {
  PlannedRun r{"run-a", 100, {1000.0, 4000.0}, 1000.0};
  r.hold_tff = hold_tff;
  return r;
}

JobProgress at(const std::string& phase, uint64_t steps, double time = 0, double tau_ff = 0) {
  JobProgress p;
  p.run_id = "run-a";
  p.phase = phase;
  p.steps = steps;
  p.particles = 100;
  p.time = time;
  p.tau_ff = tau_ff;
  return p;
}

}  // namespace

TEST(Progress, ARunPastItsEstimatesNeverPassesItsEndAndNeverGoesBack) {
  const PlannedRun r = planned();
  double last = 0;
  bool saw_settling_past = false, saw_collapse_past = false;
  // settling to 3x its estimate, then the collapse to 5x its own
  for (const auto& [phase, steps] : {std::pair{"settling", 30}, std::pair{"collapse", 200}})
    for (uint64_t k = 0; k <= uint64_t(steps); ++k) {
      const RunShare s = run_share(r, at(phase, k));
      const double expected = s.settling ? 10 : 40;
      EXPECT_LE(s.phase, 0.99) << phase << " " << k;
      EXPECT_LE(s.whole, 0.99) << phase << " " << k;
      EXPECT_GE(s.whole, last) << "the whole run's share went back at " << phase << " step " << k;
      EXPECT_EQ(s.end_known, double(k) < expected) << phase << " " << k;
      last = s.whole;
      (s.settling ? saw_settling_past : saw_collapse_past) |= !s.end_known;
    }
  EXPECT_TRUE(saw_settling_past && saw_collapse_past);
  EXPECT_DOUBLE_EQ(run_share(r, at("settling", 5)).whole, 0.5 * 1000 / 5000);
  EXPECT_DOUBLE_EQ(run_share(r, at("collapse", 0)).whole, 1000.0 / 5000) << "a settling that ends early skips ahead";
}

TEST(Progress, AHeldCollapseIsMeasuredInItsKnownLength) {
  const PlannedRun r = planned(10);
  const RunShare s = run_share(r, at("collapse", 400, 2.5, 0.5));  // 5 of 10 tau_ff, 10x the steps estimated
  EXPECT_TRUE(s.held && s.end_known);
  EXPECT_DOUBLE_EQ(s.phase, 0.5);
  EXPECT_LE(run_share(r, at("collapse", 900, 5.0, 0.5)).phase, 0.99) << "the hold's last tick is not its end";
  Progress progress(1, 0, 1, nullptr, nullptr, 3600.0);
  progress.plan({r});
  progress.update(0, at("collapse", 400, 2.5, 0.5));
  EXPECT_TRUE(has(progress.status_text(), "collapse 5.00 of 10 tau_ff (50%)")) << progress.status_text();
}

// The status line of a one-run command (talus simulate): a bar, a share of the estimate while the run is
// within it; past it, the bar stops where it got to, the words say what goes on, and the ETA is "?".
TEST(Progress, PastItsEstimateTheStatusSaysTheEndIsNotKnownYet) {
  Progress progress(1, 0, 1, nullptr, nullptr, 3600.0);
  progress.plan({planned()});
  progress.show_bar(true);
  progress.update(0, at("collapse", 20));  // half the collapse
  std::string line = progress.status_text();
  EXPECT_TRUE(has(line, "[############........] 60%")) << line;
  EXPECT_TRUE(has(line, "collapse 0 s (50%)")) << line;
  progress.update(0, at("collapse", 47));  // 117 % of its estimate
  line = progress.status_text();
  EXPECT_TRUE(has(line, "[###################.] holding")) << line;
  EXPECT_TRUE(has(line, "(past its estimate: until the stop rule ends it)")) << line;
  EXPECT_TRUE(has(line, "ETA ?")) << line;
  EXPECT_FALSE(has(line, "117")) << line;
  progress.update(0, at("settling", 15));  // (a fresh progress would start here: the words of settling)
  EXPECT_TRUE(has(progress.status_text(), "(past its estimate: settling until the column is at rest)"));
}
