// The standing rule (engine/simulation.cpp, docs/stability.md): a column that stands but rings, its
// rms speed never below rest_velocity, ends once a window of 10 quiet_tff passes with no bond broken
// and no grain moved R0/2; a collapse that is still flowing is never cut short by it; and the window
// survives a checkpoint, so that a resumed run ends where an uninterrupted one does.
#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "scene.hpp"

using namespace talus;

namespace {

// Small and coarse; rest_velocity so low that the rms rule can never end the run, as in a column
// whose undamped modes keep it ringing.
Params ringing(double bo) {
  Params p;
  p.particles = 120;
  p.a = 1.5;
  p.bo = bo;
  p.dt_factor = 0.03;
  p.quiet_tff = 0.5;  // window 5 tau_ff
  p.rest_velocity = 1e-12;
  p.max_tff = 200;
  return p;
}

double front(const Simulation& s) {
  double f = 0;
  const Particles& q = s.particles();
  for (std::size_t k = 0; k < q.size(); ++k)
    if (q.mobile(k)) f = std::max(f, q.x[k] + q.radius[k]);
  return f;
}

}  // namespace

TEST(StopRule, AStandingColumnThatRingsEndsByTheStandingRule) {
  Simulation s(ringing(80), 1);
  const Outcome o = s.run();
  ASSERT_FALSE(outcome_is_failure(o)) << s.failure();
  EXPECT_TRUE(s.ended_standing_still());
  EXPECT_STREQ(s.ended_by(), "standing");  // what the store records
  const double tau = s.column().tau_ff;
  EXPECT_GE(s.time(), 5.0 * tau);    // one whole window at least
  EXPECT_LT(s.time(), 100.0 * tau);  // long before max_tff
  EXPECT_LT(front(s), 1.5 * s.column().L0) << "the column should stand";
}

TEST(StopRule, AFlowingCollapseIsNotCutShort) {
  Params by_rms = ringing(0);
  by_rms.rest_velocity = 1e-2;  // the default: ends by the rms rule
  Simulation a(by_rms, 1), b(ringing(0), 1);
  ASSERT_FALSE(outcome_is_failure(a.run())) << a.failure();
  ASSERT_FALSE(outcome_is_failure(b.run())) << b.failure();
  EXPECT_FALSE(a.ended_standing_still());
  EXPECT_TRUE(b.ended_standing_still());
  EXPECT_STREQ(a.ended_by(), "rest");
  EXPECT_STREQ(b.ended_by(), "standing");
  EXPECT_GE(b.time(), a.time()) << "the standing rule ended a collapse before it was at rest";
  // the same deposit: nothing moved half a radius over the last window
  EXPECT_NEAR(front(b), front(a), 0.5 * by_rms.radius);
}

TEST(StopRule, TheWindowSurvivesACheckpoint) {
  Simulation whole(ringing(80), 1);
  ASSERT_FALSE(outcome_is_failure(whole.run())) << whole.failure();

  Simulation part(ringing(80), 1);
  int restores = 0;
  const Outcome q = talus::test::run_through_checkpoints(part, 20000, /*alternate_threads=*/false, restores);
  EXPECT_EQ(q, whole.outcome());
  EXPECT_GT(restores, 3);
  EXPECT_TRUE(part.ended_standing_still());
  EXPECT_EQ(part.steps(), whole.steps());
  EXPECT_EQ(part.time(), whole.time());
}
