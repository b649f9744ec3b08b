// Hostile or odd campaign files, run through the real `talus run` as an attacker would: each must end in
// exit code 2 with a message naming the file and the line, quickly, writing nothing. Also the weak
// messages of the command line (--jobs 0, --set N=200) and numbers past 2^53 given with --set.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using talus_test::run_talus;
using talus_test::tree;
using talus_test::write_bytes;

namespace {

const talus_test::Scratch scratch("hostile_yaml");

// talus with a deadline: killed (and reported as rc -1) when it has not ended after `seconds`.
talus_test::Exec run_talus_within(const std::vector<std::string>& args, const fs::path& cwd, double seconds,
                                  double* took) {
  const std::string out = (cwd / ".out").string(), err = (cwd / ".err").string();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = talus_test::spawn_talus(args, cwd.string(), out, err);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      talus_test::Exec r;
      r.rc = -1;
      r.err = "still running after " + std::to_string(seconds) + " s: killed";
      fs::remove(out), fs::remove(err);
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  *took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  talus_test::Exec r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.signalled = WIFSIGNALED(status);
  r.out = talus_test::slurp(out);
  r.err = talus_test::slurp(err);
  fs::remove(out), fs::remove(err);
  return r;
}

struct Attack {
  std::string name, text;
  int line;              // the line the message must name
  std::string must_say;  // a part of the message
};

// Runs `talus run` on the attack's text: exit 2 within a few seconds, the file and line named, nothing
// written in the folder.
void expect_refused(const Attack& a) {
  SCOPED_TRACE(a.name);
  const fs::path d = scratch.fresh_dir(a.name);
  // A store in a folder that does not exist, refused last (docs/campaigns.md, "Errors"): a talus that let
  // the attack through stops there, at once, instead of running the campaign.
  write_bytes(d / "c.yaml", a.text + (a.text.find("store:") == std::string::npos ? "\nstore: nope/x.h5\n" : ""));
  const auto before = tree(d);
  double took = 0;
  const auto r = run_talus_within({"run", "c.yaml"}, d, 10.0, &took);
  EXPECT_FALSE(r.signalled) << "talus crashed: " << r.rc << "\n" << r.err;
  EXPECT_EQ(r.rc, 2) << r.err << r.out;
  EXPECT_NE(r.err.find("c.yaml:" + std::to_string(a.line) + ":"), std::string::npos)
      << "the message does not name line " << a.line << ": " << r.err;
  EXPECT_NE(r.err.find(a.must_say), std::string::npos) << r.err;
  EXPECT_LT(took, 5.0) << "refused, but only after " << took << " s";
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(tree(d), before) << "files were written";
}

}  // namespace

// yaml-cpp 0.7 builds a self-alias as a cyclic node graph; walking it recursed without end (exit 139).
TEST(HostileYaml, SelfReferencingAliasesAreRefusedNotACrash) {
  expect_refused({"self_defaults", "name: x\ndefaults: &d {x: *d}\nruns: [{}]\n", 2,
                  "the alias *d is inside the node it names (&d, line 2)"});
  expect_refused({"self_grid", "name: x\ngrid: &g {bo: [0, *g]}\n", 2, "the alias *g is inside the node it names"});
  expect_refused({"self_list", "name: x\nruns:\n  - &r [1, [2, *r]]\n", 3, "inside the node it names"});
}

// Nine levels of ten aliases in 500 bytes stand for 10^9 nodes: the walk took 34 s before the error, x10
// for each level more. Now refused on the parse events, before any walk of the tree.
TEST(HostileYaml, AnAliasBombIsRefusedAtOnce) {
  std::string text = "name: bomb\nx0: &a0 [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string level = std::to_string(i), below = std::to_string(i - 1);
    text.append("x").append(level).append(": &a").append(level).append(" [");
    for (int k = 0; k < 10; ++k) text.append(k ? ", *a" : "*a").append(below);
    text.append("]\n");
  }
  text += "runs: [{}]\n";
  ASSERT_LT(text.size(), 600u);
  expect_refused({"bomb", text, 6, "aliases expand this file by more than 100000 YAML nodes"});
  // Aliases as people use them still work: a list of values shared by two campaigns' keys.
  const fs::path d = scratch.fresh_dir("alias_ok");
  write_bytes(d / "c.yaml",
        "name: x\nstore: nope/x.h5\ndefaults: &d {particles: 50}\ngrid: {bo: &b [0, 1]}\nzip: [{seed: *b}]\n");
  const auto r = run_talus({"run", "c.yaml"}, d.string());
  EXPECT_EQ(r.rc, 2) << r.err;  // refused for the missing folder alone, i.e. after the whole campaign passed
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(HostileYaml, DeepNestingIsRefused) {
  expect_refused({"deep", "name: x\nruns: [{}]\ndescription: " + std::string(100, '[') + std::string(100, ']') + "\n",
                  3, "nested more than 64 levels deep"});
  expect_refused({"deeper", "name: x\nruns: [{}]\ndescription: " + std::string(3000, '[') + std::string(3000, ']') +
                                "\n",
                  3, "nested too deep"});
}

// yaml-cpp reads every number as a double: past 2^53 it rounds, and ...993 ran as ...992 without a word.
TEST(HostileYaml, IntegersPastTwoToThe53AreRefusedAsWritten) {
  expect_refused({"seed_993", "name: x\ndefaults: {seed: 9007199254740993}\nruns: [{}]\n", 2,
                  "key 'seed': 9007199254740993 is outside its range [0, 9007199254740992]"});
  expect_refused({"seed_995", "name: x\ngrid:\n  seed: [1, 9007199254740995]\n", 3,
                  "9007199254740995 is outside its range"});  // (the message said ...996)
  expect_refused({"seed_exp", "name: x\nruns: [{seed: 9.007199254740993e15}]\n", 2,
                  "9.007199254740993e15 is outside its range"});
  expect_refused({"seed_range", "name: x\ngrid:\n  seed: {from: 9007199254740991, to: 9007199254740993}\n", 3,
                  "9007199254740993 is outside its range"});
  expect_refused({"jobs_big", "name: x\njobs: 9007199254740993\nruns: [{}]\n", 2,
                  "9007199254740993 is not allowed"});
  // 2^53 itself is exact, and allowed
  const fs::path d = scratch.fresh_dir("seed_max");
  write_bytes(d / "c.yaml", "name: x\nstore: nope/x.h5\ndefaults: {seed: 9007199254740992}\nruns: [{}]\n");
  const auto r = run_talus({"run", "c.yaml"}, d.string());
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(HostileYaml, TextThatIsNotUtf8OrHoldsControlBytesIsRefused) {
  expect_refused({"latin1", "name: x\nruns: [{}]\ndescription: caf\xe9 au lait\n", 3,
                  "not valid UTF-8: the byte 0xe9 at column 17"});
  expect_refused({"overlong", "name: x\n# \xc0\xaf\nruns: [{}]\n", 2, "not valid UTF-8"});
  expect_refused({"surrogate", "name: x\nruns: [{}]\ndescription: \xed\xa0\x80\n", 3, "not valid UTF-8"});
  expect_refused({"truncated", "name: x\nruns: [{}]\ndescription: \xe2\x82", 3, "not valid UTF-8"});
  expect_refused({"nul_raw", std::string("name: x\nruns: [{}]\ndescription: \"a") + '\0' + "b\"\n", 3,
                  "a NUL byte (0x00) at column 16"});  // (the message was "unknown escape character")
  expect_refused({"nul_plain", std::string("name: x\ndescription: a") + '\0' + "b\nruns: [{}]\n", 2, "a NUL byte"});
  expect_refused({"nul_escape", "name: x\nruns: [{}]\ndescription: \"a\\0b\"\n", 3,
                  "key 'description': the text holds a NUL byte"});
  expect_refused({"bell", "name: x\nruns: [{}]\ndescription: ding\a\n", 3, "the control character 0x07"});
  // UTF-8 proper is text, and kept
  const fs::path d = scratch.fresh_dir("utf8_ok");
  write_bytes(d / "c.yaml", "name: x\nstore: nope/x.h5\ndescription: \"τ_ff, café, 雪崩 \U0001F3D4\"\nruns: [{}]\n");
  const auto r = run_talus({"run", "c.yaml"}, d.string());
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(HostileYaml, AStoreNamedDotH5IsCalledNameless) {
  expect_refused({"dot_h5", "name: x\nstore: .h5\nruns: [{}]\n", 2, "'.h5' has no name before .h5"});
  expect_refused({"dir_dot_h5", "name: x\nstore: results/.h5\nruns: [{}]\n", 2,
                  "has no name before .h5: name the file, e.g. store: results/my-study.h5"});
}

// Weak messages of the command line.
TEST(HostileCli, CountsAreAnsweredInWords) {
  const fs::path d = scratch.fresh_dir("counts");
  write_bytes(d / "c.yaml", "name: x\nruns: [{}]\n");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", "c.yaml", "--jobs", "0"},
           {"run", "c.yaml", "--threads", "-1"},
           {"run", "c.yaml", "--jobs", "1.5"},
           {"bench", "--particles", "0"},
           {"simulate", "--threads", "0"}}) {
    std::string line;
    for (const auto& a : args) line.append(a).append(" ");
    SCOPED_TRACE(line);
    const auto r = run_talus(args, d.string());
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_NE(r.err.find("is a whole number from 1 to "), std::string::npos) << r.err;
    EXPECT_LT(r.err.size(), 200u) << "a long message (CLI11 printed DBL_MAX's 309 digits): " << r.err;
  }
  const auto m = run_talus({"run", "c.yaml", "--checkpoint-minutes", "-1"}, d.string());
  EXPECT_EQ(m.rc, 2);
  EXPECT_NE(m.err.find("'-1' is not allowed: --checkpoint-minutes is how often running jobs save a checkpoint, a number >= 0"), std::string::npos) << m.err;
  EXPECT_EQ(tree(d), std::set<std::string>{"c.yaml"});
}

TEST(HostileCli, SetSuggestsTheParameterACommonNameStandsFor) {
  const fs::path d = scratch.fresh_dir("set");
  struct Case {
    std::string set, must_say;
  };
  for (const Case& c : std::vector<Case>{
           {"N=200", "unknown parameter 'N'; did you mean 'particles'?"},  // (it suggested 'a')
           {"mu=0.5", "did you mean 'friction'?"},
           {"dt=0.01", "did you mean 'dt_factor'?"},
           {"seed=9007199254740993", "9007199254740993 is outside [0, 9007199254740992]"},
       }) {
    SCOPED_TRACE(c.set);
    // (a second, unknown key after it: a talus that let the first through stops there instead of running)
    const auto r = run_talus({"simulate", "--set", c.set, "--set", "zzz=1", "--out", (d / "r.h5").string()},
                             d.string());
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_NE(r.err.find(c.must_say), std::string::npos) << r.err;
  }
  EXPECT_TRUE(tree(d).empty());
}
