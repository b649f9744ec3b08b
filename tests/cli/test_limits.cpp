// Bounds kept before a run starts and resources while it runs (docs/campaigns.md, "Limits"): files read
// whole, the physical ranges and the cost of a run, its memory, its threads; a run that runs out of
// memory; SIGHUP and a closed stdout; what the command line says of typos. Each case runs the real
// `talus` (or parses a campaign as it does); signals come from the TALUS_TEST_KILL hook, at a fixed
// tick, so that nothing here waits or times.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/queue/progress.hpp"
#include "study/run/run_job.hpp"
#include "study/campaign/run_limits.hpp"
#include "study/store/store.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using talus_test::run_talus;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::current_path() / ("limits_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The message of the InputError that parsing `text` throws ("" if it parses).
std::string parse_error(const std::string& text) {
  try {
    talus::parse_campaign(text, "c.yaml");
  } catch (const talus::InputError& e) {
    return e.what();
  }
  return "";
}

std::string one_default(const std::string& kv) { return "name: x\ndefaults:\n  " + kv + "\nruns: [{}]\n"; }

// One run of 60 grains, a second or so.
const std::string kOneRun = talus_test::tiny_campaign_head("one-run", 60) + "runs: [{}]\n";

}  // namespace

// talus run /dev/zero used to read for ever (4 GB in 15 s): a device, a FIFO and a file past the limit are
// refused before they are read, with exit 2.
TEST(Limits, FilesReadWholeAreRegularAndBounded) {
  const fs::path d = fresh_dir("files");
  auto r = run_talus({"run", "/dev/zero"}, d.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(has(r.err, "/dev/zero: the campaign file is a device")) << r.err;
  ASSERT_EQ(::mkfifo((d / "fifo.yaml").c_str(), 0644), 0);
  r = run_talus({"run", "fifo.yaml"}, d.string());  // (would block in open() if it were opened)
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(has(r.err, "is a FIFO")) << r.err;
  {
    std::ofstream big(d / "big.yaml");
    big << "name: big\nruns: [{}]\n";
  }
  fs::resize_file(d / "big.yaml", talus::kMaxInputBytes + 1);  // sparse: costs no disk
  r = run_talus({"run", "big.yaml"}, d.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(has(r.err, "larger than the limit of 67.1 MB")) << r.err;
  // the run list of an array task (--task-runs)
  std::ofstream(d / "c.yaml") << talus_test::kTinyCampaign;
  r = run_talus({"run", "c.yaml", "--store", "s.h5", "--task", "0", "--tasks", "1", "--task-runs", "/dev/zero"},
                d.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(has(r.err, "/dev/zero (--task-runs) is a device")) << r.err;
}

// Values inside the engine's ranges that made a run endless: refused at their line, with the range.
TEST(Limits, PhysicalRangesAreRefusedWithTheirRange) {
  const std::pair<std::string, std::string> cases[] = {
      {"gravity: 0", "key 'gravity': 0 is outside its range [0.01, 1000]"},
      {"radius: 1e-300", "key 'radius': 1e-300 is outside its range [1e-6, 1000]"},
      {"density: 1e-300", "key 'density': 1e-300 is outside its range [1, 1e5]"},
      {"dt_factor: 4.9e-324", "key 'dt_factor': 4.9e-324 is outside its range [1e-4, 1]"},
      {"kn: 1e-300", "key 'kn': 1e-300 is outside its range [1, 1e15]"},
  };
  for (const auto& [kv, message] : cases) {
    const std::string why = parse_error(one_default(kv));
    EXPECT_TRUE(has(why, "c.yaml:3: " + message)) << kv << ": " << why;
  }
  const fs::path d = fresh_dir("ranges");  // the same through talus: exit 2, nothing written
  std::ofstream(d / "c.yaml") << one_default("gravity: 0");
  auto r = run_talus({"run", "c.yaml", "--store", "s.h5"}, d.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.h5"));
  r = run_talus({"simulate", "--set", "gravity=0", "--out", "g.h5"}, d.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(has(r.err, "valid values of gravity: [0.01, 1000]")) << r.err;
}

// A run whose expected cost is past the bound, or whose time step is too long for its column to fall.
TEST(Limits, EndlessOrTooCostlyRunsAreRefusedWithTheirCost) {
  std::string why = parse_error(one_default("particles: 1e7"));
  EXPECT_TRUE(has(why, "is expected to cost 1.75e+14 particle-steps")) << why;
  EXPECT_TRUE(has(why, "past the limit of 1e+14")) << why;
  why = parse_error(one_default("kn: 1"));
  EXPECT_TRUE(has(why, "of the column's free-fall time")) << why;
  EXPECT_TRUE(has(why, "raise kn or lower dt_factor")) << why;
  EXPECT_EQ(parse_error(one_default("particles: 10000")), "") << "the paper's runs are well inside";
  EXPECT_NE(talus::cost_problem(talus::Params{}), "x");
  EXPECT_EQ(talus::cost_problem(talus::Params{}), "");
}

// Snapshots at every step used to fill the machine's memory: refused before anything runs, with the
// figure and the parameter to change.
TEST(Limits, RunsThatCannotFitInMemoryAreRefused) {
  talus::RunSpec r;
  r.engine.particles = 200;
  r.analysis.snapshot_every_tff = 1e-9;
  const talus::MemoryEstimate m = talus::estimate_memory(r);
  EXPECT_GT(m.snapshots, 1e10) << "one snapshot a step";
  const std::string why = talus::memory_problem({r}, 1, 24e9);
  EXPECT_TRUE(has(why, "needs about")) << why;
  EXPECT_TRUE(has(why, "raise snapshot_every_tff")) << why;
  talus::RunSpec plain;
  EXPECT_EQ(talus::memory_problem({plain}, 1, 24e9), "");
  EXPECT_TRUE(has(talus::memory_problem({plain, plain}, 2, 1.2 * talus::estimate_memory(plain).total()), "--jobs 1"));
  const fs::path d = fresh_dir("memory");
  auto x = run_talus({"simulate", "--set", "particles=200", "--set", "snapshot_every_tff=1e-9", "--out", "m.h5"},
                     d.string());
  EXPECT_EQ(x.rc, 2) << x.err;
  EXPECT_TRUE(has(x.err, "of memory")) << x.err;
  EXPECT_FALSE(has(x.err, "run  needs")) << "the run is named: " << x.err;
  EXPECT_FALSE(fs::exists(d / "m.h5.ckpt"));
}

// A run that runs out of memory is not a result: exit 71, not recorded as failed, its checkpoint kept; the
// same command then finishes it. (The hook throws std::bad_alloc where an allocation would.)
TEST(Limits, OutOfMemoryLeavesTheRunPendingAndResumes) {
  const fs::path d = fresh_dir("nomem");
  std::ofstream(d / "c.yaml") << kOneRun;
  auto r = run_talus(talus_test::tiny_run_args(), d.string(), {"TALUS_TEST_KILL=collapse_tick:2:NOMEM"});
  EXPECT_EQ(r.rc, 71) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "ran out of memory. It is not recorded as failed")) << r.err;
  const talus::StorePaths paths = talus::StorePaths::of((d / "s.h5").string());
  EXPECT_TRUE(talus::list_files(paths.runs, ".h5").empty()) << "no run recorded (as failed or otherwise)";
  EXPECT_EQ(talus::list_files(paths.checkpoints, ".ckpt").size(), 1u);
  r = run_talus(talus_test::tiny_run_args(), d.string());
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "resumed from its checkpoint")) << r.out;
  // talus simulate: the same exit code, its checkpoint kept
  auto s = run_talus({"simulate", "--set", "particles=60", "--set", "dt_factor=0.03", "--set",
                      "settle_rest_velocity=0.01", "--threads", "1", "--out", "one.h5"},
                     d.string(), {"TALUS_TEST_KILL=collapse_tick:2:NOMEM"});
  EXPECT_EQ(s.rc, 71) << s.out << s.err;
  EXPECT_FALSE(fs::exists(d / "one.h5"));
  EXPECT_TRUE(fs::exists(d / "one.h5.ckpt"));
}

// SIGHUP (a closed terminal) is a stop request like SIGTERM: checkpoint, exit 130, and talus status says
// the campaign is not finished (exit 1), until the same command finishes it (exit 0).
TEST(Limits, SighupCheckpointsAndStatusSaysNotFinished) {
  const fs::path d = fresh_dir("sighup");
  std::ofstream(d / "c.yaml") << talus_test::kTinyCampaign;
  auto r = run_talus(talus_test::tiny_run_args(), d.string(), {"TALUS_TEST_KILL=collapse_tick:2:HUP"});
  EXPECT_FALSE(r.signalled) << "killed by SIGHUP";
  EXPECT_EQ(r.rc, 130) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "[stopped by SIGHUP]")) << r.out;
  EXPECT_EQ(talus::list_files(talus::StorePaths::of((d / "s.h5").string()).checkpoints, ".ckpt").size(), 1u);
  auto st = run_talus({"status", "s.h5"}, d.string());
  EXPECT_EQ(st.rc, 1) << st.out;
  EXPECT_TRUE(has(st.out, "2 pending")) << st.out;
  r = run_talus(talus_test::tiny_run_args(), d.string());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "(bo=5) stable")) << "a run's line names what it varies: " << r.out;
  st = run_talus({"status", "s.h5"}, d.string());
  EXPECT_EQ(st.rc, 0) << st.out;
}

// `talus run | head`: SIGPIPE used to end it silently. A closed stdout is a stop request, said on stderr.
TEST(Limits, ClosedStdoutStopsWithAReason) {
  const fs::path d = fresh_dir("epipe");
  std::ofstream(d / "c.yaml") << kOneRun;
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  ::close(p[0]);  // the reader has gone before talus writes a line
  const std::string err = (d / "err").string();
  pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(p[1], 1);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(e, 2);
    if (::chdir(d.c_str()) != 0) ::_exit(126);
    std::vector<std::string> args = talus_test::tiny_run_args();
    std::vector<char*> argv = {const_cast<char*>(TALUS_BIN)};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(TALUS_BIN, argv.data());
    ::_exit(127);
  }
  ::close(p[1]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string e = talus_test::slurp(err);
  EXPECT_TRUE(has(e, "stdout is closed")) << e;
  EXPECT_TRUE(has(e, "[stopped: stdout was closed]")) << e;
  auto r = run_talus(talus_test::tiny_run_args(), d.string());  // then the same command finishes it
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
}

// threads: 1000 on a few cores spun for minutes: capped at the cores, with a warning.
TEST(Limits, ThreadsAreCappedAtTheCores) {
  const fs::path d = fresh_dir("threads");
  auto r = run_talus({"simulate", "--set", "particles=60", "--set", "dt_factor=0.03", "--set", "settle_rest_velocity=0.01",
                      "--set", "rest_velocity=0.05", "--set", "quiet_tff=1", "--set", "max_tff=30", "--threads", "1000",
                      "--out", "t.h5"},
                     d.string(), {"TALUS_TEST_KILL=settle_tick:1:TERM"});  // (the header says it all: stop there)
  EXPECT_EQ(r.rc, 130) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "--threads 1000 is more than the " + std::to_string(talus::machine_cores()) + " core(s)"))
      << r.err;
  EXPECT_TRUE(has(r.out, ", " + std::to_string(talus::machine_cores()) + " thread(s)")) << r.out;
}

// The messages the docs promise: --checkpoint-minutes takes what checkpoint_minutes: takes; a number too
// small for a double and a YAML tag are refused as such.
TEST(Limits, NumbersAreReadAlikeInYamlAndOnTheCommandLine) {
  EXPECT_EQ(parse_error("name: x\ncheckpoint_minutes: 0\nruns: [{}]\n"), "");
  EXPECT_TRUE(has(parse_error("name: x\ncheckpoint_minutes: 1e308\nruns: [{}]\n"), "at most 1e6"));
  const fs::path d = fresh_dir("numbers");
  std::ofstream(d / "c.yaml") << talus_test::kTinyCampaign;
  auto r = run_talus({"run", "c.yaml", "--store", "s.h5", "--checkpoint-minutes", "1e308"}, d.string());
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(has(r.err, "at most 1e6")) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.h5"));
  std::string why = parse_error(one_default("bo: 1e-400"));
  EXPECT_TRUE(has(why, "c.yaml:3: key 'bo': '1e-400' is too close to 0 to be a double")) << why;
  why = parse_error(one_default("bo: 1e-320"));  // (a subnormal double: fewer digits than written)
  EXPECT_TRUE(has(why, "too close to 0 to be a double")) << why;
  auto set = run_talus({"simulate", "--set", "bo=1e-320", "--out", "tiny.h5"}, d.string());
  EXPECT_EQ(set.rc, 2) << set.err;
  EXPECT_TRUE(has(set.err, "too close to 0")) << set.err;
  EXPECT_EQ(parse_error(one_default("bo: +5")), "");  // and --set reads "+5" too
  auto plus = run_talus({"simulate", "--set", "bo=+5", "--set", "bo=1e-320", "--out", "plus.h5"}, d.string());
  EXPECT_TRUE(has(plus.err, "--set bo=1e-320")) << "bo=+5 passed, the next one is refused: " << plus.err;
  why = parse_error(one_default("bo: !!float 3"));
  EXPECT_TRUE(has(why, "the YAML tag !!float")) << why;
  EXPECT_FALSE(has(why, "quotes")) << why;
  EXPECT_TRUE(has(parse_error(one_default("bo: \"3\"")), "remove the quotes"));
}

// Typos in commands and options get the suggestion the campaign checker gives for keys.
TEST(Limits, TyposInCommandsAndOptionsGetDidYouMean) {
  auto r = run_talus({"simualte"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "'simualte' is not a talus command; did you mean 'simulate'?")) << r.err;
  r = run_talus({"run", "--job", "2", "c.yaml"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "'--job' is not an option of talus run; did you mean '--jobs'?")) << r.err;
  r = run_talus({"simulate", "--set", "bo=1", "--outt=x.h5"});
  EXPECT_TRUE(has(r.err, "did you mean '--out'?")) << r.err;
  EXPECT_EQ(run_talus({"status", "--help"}).rc, 0);
}

// A run's label names every parameter its campaign varies: two runs that differ only in dt_factor used
// to print alike.
TEST(Limits, LabelsNameEveryVariedParameter) {
  const talus::CampaignSpec c = talus::parse_campaign(
      "name: x\ngrid:\n  bo: [0, 10]\nruns:\n  - {dt_factor: 0.02}\n  - {dt_factor: 0.005, bo: 10}\n", "c.yaml");
  ASSERT_EQ(c.runs.size(), 4u);
  EXPECT_EQ(c.runs[0].label, "bo=0 dt_factor=0.01");
  EXPECT_EQ(c.runs[1].label, "bo=10 dt_factor=0.01");
  EXPECT_EQ(c.runs[2].label, "bo=0 dt_factor=0.02");
  EXPECT_EQ(c.runs[3].label, "bo=10 dt_factor=0.005");
}

// A duration past any sense is said in words, never negative (the shares of the progress line:
// tests/study/queue/test_progress.cpp).
TEST(Limits, DurationsNeverOverflow) {
  EXPECT_EQ(talus::format_duration(1e30), "over 100 years");
  EXPECT_EQ(talus::format_duration(9.2e18), "over 100 years") << "past LONG_MAX once printed as negative minutes";
  EXPECT_EQ(talus::format_duration(3 * 86400 + 7200), "3d02h");
  EXPECT_EQ(talus::format_duration(3700), "1h01m");
}

// A stop request is read at every tick: a tick is at most ~1e6 particle-steps whatever N (it was at least 20
// steps, 2e7 particle-steps at N = 1e6, seconds of waiting for Ctrl-C).
TEST(Limits, TicksComeWithinAMillionParticleStepsAtAnyN) {
  for (const int64_t n : {1LL, 100LL, 10000LL, 100000LL, 1000000LL}) {
    const uint64_t tick = talus::tick_steps_for(n);
    EXPECT_GE(tick, 1u);
    EXPECT_LE(double(tick) * double(n), 1.0e6) << "N = " << n;
  }
}
