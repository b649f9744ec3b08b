// A real run's file holds its profile (run/run_profile.hpp, docs/store.md "profile/"), whose phases add up
// to its wall time and whose particle-steps are its steps, and `talus profile` prints it with each phase's
// particle-steps per second.
#include <gtest/gtest.h>

#include <filesystem>

#include "study/run/run_profile.hpp"
#include "study/store/store.hpp"
#include "profile_phase.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;

namespace {

using talus_test::phase;

}  // namespace

TEST(RunProfile, ARunFileSaysWhereItsWallTimeWent) {
  const fs::path dir = talus_test::tiny_campaign_done();
  int settled = 0;
  for (const auto& e : fs::directory_iterator(dir / "s.d" / "runs")) {
    if (e.path().extension() != ".h5") continue;
    const RunRecord r = read_run_file(e.path().string(), false);
    ASSERT_EQ(r.profile.size(), std::size_t(RunTimer::kPhases)) << e.path();
    double wall = 0;
    for (const auto& x : r.profile) {
      wall += x.wall_s;
      EXPECT_GE(x.wall_s, 0) << x.phase;
    }
    // everything but the run file's own write, which comes after its wall time is taken
    EXPECT_NEAR(wall, r.wall_s, 0.05 + 0.02 * r.wall_s);
    const double N = double(r.engine.particles);
    EXPECT_EQ(phase(r.profile, "collapse").particle_steps + phase(r.profile, "tail").particle_steps,
              double(r.result.steps) * N);
    const double settle = phase(r.profile, "settle").particle_steps;
    if (settle > 0) {
      ++settled;
      EXPECT_EQ(settle, double(r.result.settle_steps) * N) << "it settled its own column";
    }
    EXPECT_GT(phase(r.profile, "tail").particle_steps, 0) << "a run that ended by its stop rule has a tail";
  }
  EXPECT_EQ(settled, 1) << "two runs of one settled column: one settles it, the other loads it";

  const auto e = talus_test::run_talus({"profile", (dir / "s.h5").string()});
  EXPECT_EQ(e.rc, 0) << e.err;
  EXPECT_NE(e.out.find("the phases of its 2 run(s), summed"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("p-steps/s"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("settle"), std::string::npos) << e.out;
  const auto bad = talus_test::run_talus({"profile", (dir / "c.yaml").string()});
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("give a run file"), std::string::npos) << bad.err;
}
