// Free cores (docs/campaigns.md, "The queue's order and its cores"): a campaign of two runs on jobs 2 x
// threads 1, one short and one held for ever (for this test). Once the short one has finished and no run
// is left to start, the long one takes the free core, and the log says so: the test waits for that line
// (the event, not a time: on a loaded machine it comes later, never too late), then stops the command
// (SIGINT: the run checkpoints). The checkpoint's state is the same bits as the same run's on one thread
// from start to that step (stopped there in this process): the particles, the pair list, the stop rule
// and the recorder, byte for byte. (On cores loaded by other work the run may go back to one thread,
// ThreadTrial, which changes no bit either.)
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "study/campaign/campaign_file.hpp"
#include "study/run/run_job.hpp"
#include "study/store/state_file.hpp"
#include "study/store/store.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using namespace talus;

namespace {

const talus_test::Scratch scratch("free_cores");

// Two runs of one settled column (hold_tff acts after settling; the long one holds far longer than the
// test lets it run): 600 grains, the fewest that take a second thread (CoreShare::kGrainsPerThread), with
// the fast time step.
const char* kCampaign =
    "name: free-cores\n"
    "defaults:\n"
    "  particles: 600\n"
    "  dt_factor: 0.05\n"
    "  settle_rest_velocity: 0.01\n"
    "runs:\n"
    "  - {hold_tff: 0.2}\n"
    "  - {hold_tff: 10000, bo: 5}\n";

// Waits until `file` holds `text`, or the child `pid` has exited (false), or a deadline far past any
// machine's time has passed (false: the test fails, it does not pass).
bool wait_for_line(const fs::path& file, const std::string& text, pid_t pid) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (std::chrono::steady_clock::now() < give_up) {
    if (talus_test::slurp(file.string()).find(text) != std::string::npos) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return talus_test::slurp(file.string()).find(text) != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace

TEST(FreeCores, ALongRunTakesTheFinishedRunsCoreAndKeepsItsBits) {
  const fs::path both = scratch.fresh_dir("both"), alone = scratch.fresh_dir("alone");
  std::ofstream(both / "c.yaml") << kCampaign;
  const pid_t pid = talus_test::spawn_talus({"run", "c.yaml", "--store", "s.h5", "--jobs", "2", "--threads", "1"},
                                            both.string(), (both / "out.txt").string(), (both / "err.txt").string());
  const bool took = wait_for_line(both / "s.log", "now on 2 thread(s)", pid);
  ::kill(pid, SIGINT);
  const talus_test::Exec e = talus_test::wait_talus(pid, (both / "out.txt").string(), (both / "err.txt").string());
  ASSERT_TRUE(took) << "the long run never took the free core: " << talus_test::slurp((both / "s.log").string())
                    << e.out << e.err;
  ASSERT_EQ(e.rc, 130) << e.out << e.err;

  const CampaignSpec c = parse_campaign(kCampaign, "c.yaml");
  const RunSpec& spec = c.runs[1];
  ASSERT_GT(spec.engine.hold_tff, 1);
  const StorePaths shared = StorePaths::of((both / "s.h5").string());
  std::string why;
  const auto say = [&why](const std::string& m) { why = m; };
  const auto taken = read_state_file(shared.checkpoint(spec.id), "checkpoint", spec.id, say);
  ASSERT_TRUE(taken) << why;
  const Simulation at_stop = simulation_from_bytes(taken->simulation, 1);
  ASSERT_EQ(at_stop.phase(), Phase::Collapsing);
  const uint64_t step = at_stop.steps();

  // The same run on one thread throughout, from the same settled column (copied: a cached column and one
  // settled by the run step through the same bits), stopped at the same tick.
  const StorePaths one = StorePaths::of((alone / "s.h5").string());
  fs::create_directories(one.settled);
  fs::create_directories(one.checkpoints);
  for (const auto& f : fs::directory_iterator(shared.settled)) fs::copy_file(f.path(), fs::path(one.settled) / f.path().filename());
  std::atomic<bool> stop{false};
  SettleLocks locks;
  JobContext ctx = campaign_context(one, 1000, 1, &stop, locks);
  uint64_t last_tick = 0;
  ctx.on_progress = [&](const JobProgress& p) {
    if (p.phase != "collapse") return;
    last_tick = p.steps;
    if (p.steps >= step) stop = true;
  };
  ASSERT_EQ(run_job(spec, ctx).end, JobEnd::Interrupted);
  ASSERT_EQ(last_tick, step) << "the two runs tick at the same steps";
  const auto alone_state = read_state_file(one.checkpoint(spec.id), "checkpoint", spec.id, say);
  ASSERT_TRUE(alone_state) << why;
  EXPECT_TRUE(alone_state->simulation == taken->simulation) << "the state differs at step " << step;
  EXPECT_TRUE(alone_state->recorder == taken->recorder) << "the recorder differs at step " << step;
}
