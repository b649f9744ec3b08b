// A store belongs to one campaign text. A campaign edited between a kill and the resume (a default
// changed) reruns its runs, says what changed, keeps the earlier text, and keeps the earlier runs apart:
// their run files stay, but they are not in /summary, /runs of the store or the fits. Running the earlier
// text again brings them back without running anything. Through the real binary, with tiny runs.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/store/campaign_change.hpp"
#include "study/campaign/campaign_file.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::run_talus;

namespace {

const talus_test::Scratch scratch("campaign_change");

std::string campaign(const std::string& friction) {
  // runs that end at once (a timeout of 0.01 tau_ff counts as a finished, failed run): settling is the cost
  return "name: change\ndefaults: {particles: 30, dt_factor: 0.03, max_tff: 0.01, friction: " + friction +
         "}\ngrid: {bo: [0, 5]}\n";
}

std::set<std::string> ids_of(const CampaignSpec& c) {
  std::set<std::string> s;
  for (const auto& r : c.runs) s.insert(r.id);
  return s;
}

std::set<std::string> summary_ids(const fs::path& store) {
  std::set<std::string> s;
  for (const auto& r : read_store_summary(store.string()).rows) s.insert(r.run_id);
  return s;
}

}  // namespace

TEST(CampaignChange, AnEditedDefaultIsReportedAndItsEarlierRunsKeptApart) {
  const fs::path d = scratch.fresh_dir("edited");
  const fs::path store = d / "results" / "change.h5";
  std::ofstream(d / "c.yaml") << campaign("0.6");
  auto first = run_talus({"run", "c.yaml", "--jobs", "1"}, d.string());
  ASSERT_TRUE(first.rc == 0 || first.rc == 1) << first.err;
  const std::set<std::string> old_ids = ids_of(parse_campaign(campaign("0.6"), "t"));
  ASSERT_EQ(summary_ids(store), old_ids);

  std::ofstream(d / "c.yaml", std::ios::trunc) << campaign("0.5");
  auto second = run_talus({"run", "c.yaml", "--jobs", "1"}, d.string());
  ASSERT_TRUE(second.rc == 0 || second.rc == 1) << second.err;
  EXPECT_NE(second.out.find("the campaign text differs from the one this store was last run with"),
            std::string::npos)
      << second.out;
  EXPECT_NE(second.out.find("  defaults: friction 0.6 -> 0.5\n"), std::string::npos) << second.out;
  EXPECT_NE(second.out.find("2 run(s) of the earlier text are no longer in it: bo=0, bo=5, with the earlier defaults"),
            std::string::npos)
      << second.out;
  EXPECT_NE(second.out.find("2 finished run(s) in results/change.d/runs are not in this campaign"), std::string::npos)
      << second.out;
  EXPECT_NE(second.out.find("2 to run"), std::string::npos) << second.out;

  // the store holds the new text's runs only; the earlier ones keep their run files
  const std::set<std::string> new_ids = ids_of(parse_campaign(campaign("0.5"), "t"));
  EXPECT_EQ(summary_ids(store), new_ids);
  StorePaths paths = StorePaths::of(store.string());
  for (const auto& id : old_ids) EXPECT_TRUE(fs::exists(paths.run_file(id))) << id;
  // the earlier text is kept beside the store, and the log says what changed
  const fs::path kept = fs::path(paths.dir) / ("campaign-" + xxh64_hex(campaign("0.6")) + ".yaml");
  EXPECT_EQ(talus_test::slurp(kept.string()), campaign("0.6"));
  EXPECT_NE(talus_test::slurp(paths.log).find("defaults: friction 0.6 -> 0.5"), std::string::npos);
  auto status = run_talus({"status", store.string()}, d.string());
  EXPECT_NE(status.out.find("2 more run file(s) not in the current campaign text"), std::string::npos) << status.out;

  // back to the earlier text: its runs are back, and nothing runs again
  std::ofstream(d / "c.yaml", std::ios::trunc) << campaign("0.6");
  auto back = run_talus({"run", "c.yaml", "--jobs", "1"}, d.string());
  EXPECT_NE(back.out.find("2 finished before, 0 to run"), std::string::npos) << back.out;
  EXPECT_NE(back.out.find("  defaults: friction 0.5 -> 0.6\n"), std::string::npos) << back.out;
  EXPECT_EQ(summary_ids(store), old_ids);

  // a comment alone changes the text, not the runs
  std::ofstream(d / "c.yaml", std::ios::app) << "# a note\n";
  auto note = run_talus({"run", "c.yaml", "--jobs", "1"}, d.string());
  EXPECT_NE(note.out.find("the runs are the same"), std::string::npos) << note.out;
}

// The store's rebuild leaves the runs of another text out of /summary, /runs and the fits.
TEST(CampaignChange, RegenerateLeavesRunsOfAnotherTextOut) {
  const fs::path d = scratch.fresh_dir("regenerate");
  StorePaths paths = StorePaths::of((d / "s.h5").string());
  paths.create_dirs();
  const CampaignSpec now = parse_campaign("name: s\ndefaults: {particles: 20}\ngrid: {bo: [0]}\n", "t");
  const CampaignSpec before = parse_campaign("name: s\ndefaults: {particles: 20, friction: 0.5}\ngrid: {bo: [0]}\n", "t");
  for (const CampaignSpec* c : {&now, &before}) {
    RunRecord r;
    r.run_id = c->runs[0].id;
    r.settle_id = settle_id(c->runs[0]);
    r.engine = c->runs[0].engine;
    r.analysis = c->runs[0].analysis;
    r.status = RunStatus::done;
    r.result.outcome = "at_rest";
    r.result.a = 1;
    r.result.eta = 2;
    r.result.phi = 0.5;
    write_run_file(paths.run_file(r.run_id), r);
  }
  std::vector<std::string> fitted;
  const CollateReport rep = regenerate_store(paths, now, [&](const std::vector<SummaryRow>& rows) {
    for (const auto& r : rows) fitted.push_back(r.run_id);
    return compute_fits(rows);
  });
  EXPECT_EQ(rep.runs, 1);
  EXPECT_EQ(rep.outside, std::vector<std::string>{before.runs[0].id});
  EXPECT_EQ(fitted, std::vector<std::string>{now.runs[0].id}) << "the fits saw a run of another text";
  EXPECT_EQ(summary_ids(paths.store), std::set<std::string>{now.runs[0].id});
  EXPECT_EQ(runs_outside(paths, now), std::vector<std::string>{before.runs[0].id});
  const auto lines = describe_change(before, now);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "defaults: friction 0.5 -> 0.6");
}
