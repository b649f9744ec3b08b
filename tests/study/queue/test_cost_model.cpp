// The expected cost of runs (study/campaign/cost_model.hpp) and the ETA built on it (study/queue/progress.hpp): the
// prior follows the engine's geometry, finished runs of the store pull the estimate to what they cost,
// a column is settled once in a plan, a running run's remainder comes from its steps, and the whole
// command's ETA schedules what is left on the jobs as the queue does.
#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "study/run/bench_column.hpp"
#include "study/campaign/cost_model.hpp"
#include "study/queue/progress.hpp"
#include "study/campaign/run_parameters.hpp"

using namespace talus;

namespace {

Params with(int64_t n, double a, double bo) {
  Params p;
  p.particles = n, p.a = a, p.bo = bo;
  return p;
}

RunSpec run(int64_t n, double a, double bo) {
  RunSpec r;
  r.engine = with(n, a, bo);
  assign_id(r);
  return r;
}

}  // namespace

TEST(CostModel, PriorFollowsTheColumnsGeometryAndTheTimeStep) {
  const CostModel m;
  const RunCost base = m.expected(with(500, 1, 0));
  EXPECT_GT(base.settle, 0);
  EXPECT_GT(base.collapse, 0);
  // twice the grains: more than twice the work (more grains, and a taller column's longer free fall)
  EXPECT_GT(m.expected(with(1000, 1, 0)).total(), 2.0 * base.total());
  EXPECT_GT(m.expected(with(500, 6, 0)).collapse, base.collapse) << "a tall column falls longer";
  Params fine = with(500, 1, 0);
  fine.dt_factor /= 2;
  EXPECT_NEAR(m.expected(fine).total(), 2.0 * base.total(), 1e-6 * base.total()) << "half the time step";
  // the protocol's own bounds: settling at least 1 tau, the collapse at most max_tff
  Params capped = with(500, 1, 0);
  capped.max_tff = 2;
  EXPECT_NEAR(m.collapse_tau(capped), 2.0, 1e-12);
  EXPECT_GE(m.settle_tau(with(500, 1, 0)), 1.0);
}

TEST(CostModel, FinishedRunsPullTheEstimateToWhatTheyCost) {
  const Params p = with(500, 2, 30);
  const CostModel prior;
  // a finished run like p whose collapse took three times the prior's, and whose settling took half
  CostSample s{p, 0, 0};
  const double col = prior.expected(p).collapse / double(p.particles), set = prior.expected(p).settle / double(p.particles);
  const double moving = prior.collapse_tau(p) - p.quiet_tff;
  s.collapse_steps = static_cast<uint64_t>(std::llround(col * (3.0 * moving + p.quiet_tff) / (moving + p.quiet_tff)));
  s.settle_steps = static_cast<uint64_t>(std::llround(0.5 * set));
  const CostModel learnt({s});
  EXPECT_EQ(learnt.samples(), 1u);
  const double got_moving = learnt.collapse_tau(p) - p.quiet_tff;
  EXPECT_GT(got_moving, 2.0 * moving) << "one close run weighs more than the prior";
  EXPECT_LT(got_moving, 3.0 * moving);
  EXPECT_LT(learnt.settle_tau(p), 0.7 * prior.settle_tau(p));
  // a run far from it (another N, a and Bo) stays near the prior
  const Params far = with(10000, 8, 0);
  EXPECT_NEAR(learnt.collapse_tau(far) / prior.collapse_tau(far), 1.0, 0.05);
}

TEST(CostModel, PriorExpectsAStrongSquatColumnToStandItsWindow) {
  const CostModel m;
  // granular: never stands; the prior's collapse, the same at any a
  EXPECT_EQ(stand_chance(with(10000, 0.43, 0)), 0.0);
  // the N = 2000 held runs (docs/stop_rule.md): a = 0.61 stood at Bo = 15, not at 10; a = 2.74 collapsed at 30
  EXPECT_GE(stand_chance(with(2000, 0.61, 15)), 0.45);
  EXPECT_LT(stand_chance(with(2000, 0.61, 10)), 0.2);
  EXPECT_LT(stand_chance(with(2000, 2.74, 30)), 0.5);
  EXPECT_GT(stand_chance(with(2000, 2.74, 50)), 0.8);
  // the bonds must hold a taller column's weight: more grains, or a taller a, stand less at one Bo
  EXPECT_LT(stand_chance(with(10000, 0.61, 30)), stand_chance(with(2000, 0.61, 30)));
  EXPECT_LT(stand_chance(with(10000, 16.1, 100)), 0.2);
  EXPECT_GT(stand_chance(with(10000, 0.43, 100)), 0.95);
  // so a column that should stand is expected to last about the stand window, one that cannot the prior
  const Params squat = with(10000, 0.43, 100);
  EXPECT_GT(m.collapse_tau(squat), 0.9 * squat.stand_window_tff);
  EXPECT_LE(m.collapse_tau(squat), squat.stand_window_tff + 1e-9);
  EXPECT_NEAR(m.collapse_tau(with(10000, 16.1, 10)), m.collapse_tau(with(10000, 16.1, 0)), 0.01);
  // and longest-first runs it before the granular run of its own column
  EXPECT_GT(m.expected(squat).collapse, 2.5 * m.expected(with(10000, 0.43, 0)).collapse);
}

// A held run (hold_tff, campaigns/stop-rule.yaml) runs exactly its hold, past max_tff too; its length
// is not the stop rule's, so it teaches the model nothing of the runs the rule ends.
TEST(CostModel, AHeldRunLastsItsHoldAndTeachesNothingOfTheRule) {
  const CostModel prior;
  Params held = with(10000, 0.61, 40);
  held.hold_tff = 150;
  EXPECT_DOUBLE_EQ(prior.collapse_tau(held), 150.0);
  held.hold_tff = 600;  // above max_tff (400): the engine holds it all the same
  EXPECT_DOUBLE_EQ(prior.collapse_tau(held), 600.0);
  // a finished held run beside an unheld one of the same column
  const Params free = with(10000, 0.61, 40);
  CostSample s{held, 0, 0};
  s.collapse_steps = static_cast<uint64_t>(std::llround(600.0 * column_tau(held) / held.dt()));
  const CostModel learnt({s});
  EXPECT_DOUBLE_EQ(learnt.collapse_tau(free), prior.collapse_tau(free));
}

TEST(CostModel, AColumnIsSettledOnceInAPlan) {
  const std::vector<RunSpec> runs = {run(500, 1, 0), run(500, 1, 30), run(500, 4, 0), run(500, 4, 30)};
  ASSERT_EQ(settle_id(runs[0]), settle_id(runs[1]));
  const CostModel m;
  auto plan = plan_runs(runs, m, nullptr);
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_GT(plan[0].cost.settle, 0);
  EXPECT_EQ(plan[1].cost.settle, 0) << "its column is settled by the first run";
  EXPECT_GT(plan[1].settle_alone, 0);
  EXPECT_GT(plan[2].cost.settle, 0);
  EXPECT_EQ(plan[3].cost.settle, 0);
  const std::string cached = settle_id(runs[2]);
  plan = plan_runs(runs, m, [&](const std::string& col) { return col == cached; });
  EXPECT_GT(plan[0].cost.settle, 0);
  EXPECT_EQ(plan[2].cost.settle, 0) << "cached already";
  EXPECT_EQ(plan[0].id, runs[0].id);
  EXPECT_EQ(plan[0].particles, 500);
}

TEST(CostModel, ARunningRunsRemainderComesFromItsSteps) {
  PlannedRun r{"x", 100, {1000.0, 4000.0}, 1000.0};
  EXPECT_DOUBLE_EQ(remaining_work(r, true, 0), 5000.0);
  EXPECT_DOUBLE_EQ(remaining_work(r, true, 4), 600.0 + 4000.0);   // 400 of 1000 settled
  EXPECT_DOUBLE_EQ(remaining_work(r, false, 10), 3000.0);         // 1000 of 4000 collapsed
  EXPECT_DOUBLE_EQ(remaining_work(r, false, 41), 200.0) << "just past its estimate: a twentieth of it";
  EXPECT_DOUBLE_EQ(remaining_work(r, false, 100), 6000.0) << "far past it: as long again as it overran";
  PlannedRun cached{"y", 100, {0.0, 4000.0}, 1000.0};  // planned from a cached column, yet settling
  EXPECT_DOUBLE_EQ(remaining_work(cached, true, 4), 600.0 + 4000.0);
}

TEST(CostModel, FinishTimeSchedulesWhatIsLeftOnTheJobs) {
  // two jobs at 1 particle-step/s: one busy for 10 more, three runs of 10 waiting
  EXPECT_DOUBLE_EQ(finish_seconds({10}, {10, 10, 10}, 2, 1.0), 20.0);
  EXPECT_DOUBLE_EQ(finish_seconds({10, 5}, {}, 2, 2.0), 5.0);
  EXPECT_DOUBLE_EQ(finish_seconds({}, {30}, 4, 1.0), 30.0) << "one run left: the other jobs cannot help";
  EXPECT_DOUBLE_EQ(finish_seconds({}, {}, 2, 1.0), 0.0);
  EXPECT_TRUE(std::isinf(finish_seconds({1}, {}, 1, 0.0))) << "no speed measured yet";
}

// The status line: each running run's share of its phase's expected steps, settling included, and an
// ETA only once a plan is given (not elapsed/done x remaining, blind to the running runs).
TEST(CostModel, StatusLineShowsEachPhasesShareAndWaitsForASpeed) {
  Progress progress(2, 0, 1, nullptr, nullptr, 3600.0);
  PlannedRun r{"run-a", 100, {1000.0, 4000.0}, 1000.0};
  JobProgress jp;
  jp.run_id = "run-a";
  jp.label = "a=1 bo=0";
  jp.phase = "settling";
  jp.steps = 0;
  jp.particles = 130;
  progress.update(0, jp);
  EXPECT_EQ(progress.status_text().find("ETA"), std::string::npos) << "no plan, no ETA";
  progress.plan({r, PlannedRun{"run-b", 100, {0.0, 4000.0}, 1000.0}});
  jp.steps = 5;
  progress.update(0, jp);
  const std::string line = progress.status_text();
  EXPECT_NE(line.find("a=1 bo=0: settling 0 s (50%)"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA ?"), std::string::npos) << "a speed measured over too short a time: " << line;
}

// `talus bench` settles with ticks (its status line), and hears when the column is ready, before it times
// anything (the line is gone by then); a cached column settles nothing.
TEST(CostModel, BenchSettlingTicksAndEndsBeforeTheTimedSteps) {
  Params p;
  p.particles = 60, p.dt_factor = 0.03, p.settle_rest_velocity = 0.01;
  const std::string cache = ::testing::TempDir() + "/talus_bench_settle_ticks";
  std::filesystem::remove_all(cache);
  int ticks = 0, settled = 0;
  uint64_t last = 0;
  RunControl control;
  control.tick_steps = 50;
  control.on_tick = [&](const Simulation& s) {
    EXPECT_EQ(s.phase(), Phase::Settling);
    EXPECT_GT(s.steps(), last);
    last = s.steps();
    ++ticks;
    return true;
  };
  BenchResult b = run_bench(p, 5, 1, cache, control, [&] { ++settled; });
  EXPECT_GT(ticks, 3);
  EXPECT_EQ(settled, 1);
  EXPECT_FALSE(b.settled_from_cache);
  ticks = 0;
  b = run_bench(p, 5, 1, cache, control, [&] { ++settled; });
  EXPECT_TRUE(b.settled_from_cache);
  EXPECT_EQ(ticks, 0);
  EXPECT_EQ(settled, 2);
  std::filesystem::remove_all(cache);
}
