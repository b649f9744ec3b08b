// A failed run has no deposit: its results (eta, Phi, L_inf, H_inf, eps_inf; and H0, a, tau_ff when the
// column never settled) are NaN in its run file and in /summary, never 0 (which reads as eta = 0), its
// row of `talus summary` shows '-', and the fits leave it out. Through the real binary, with runs that
// fail within a second: one in its settling (dt_factor 1 blows up), one in its collapse (a timeout).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::run_talus;

namespace {

const talus_test::Scratch scratch("failed_runs");

const char* kCampaign =
    "name: fails\n"
    "defaults: {particles: 30, dt_factor: 0.03}\n"
    "runs:\n"
    "  - {dt_factor: 1}     # unstable while settling\n"
    "  - {max_tff: 0.01}    # settles, then times out at once\n";

}  // namespace

TEST(FailedRuns, TheirResultsAreNaNInTheRunFileTheSummaryAndTheTable) {
  const fs::path d = scratch.fresh_dir("nan");
  std::ofstream(d / "c.yaml") << kCampaign;
  const auto r = run_talus({"run", "c.yaml", "--jobs", "1"}, d.string());
  ASSERT_EQ(r.rc, 1) << r.err << r.out;  // a run failed
  const CampaignSpec c = parse_campaign(kCampaign, "t");
  const StorePaths paths = StorePaths::of((d / "results" / "fails.h5").string());

  const RunRecord settle = read_run_file(paths.run_file(c.runs[0].id), false);
  const RunRecord collapse = read_run_file(paths.run_file(c.runs[1].id), false);
  ASSERT_EQ(settle.status, RunStatus::failed);
  ASSERT_EQ(collapse.status, RunStatus::failed);
  EXPECT_EQ(settle.result.outcome, "unstable");
  EXPECT_EQ(collapse.result.outcome, "max_time");
  for (const RunRecord* rec : {&settle, &collapse}) {
    SCOPED_TRACE(rec->result.outcome);
    const RunResult& x = rec->result;
    for (double v : {x.L_inf, x.H_inf, x.eta, x.phi, x.eps_inf}) EXPECT_TRUE(std::isnan(v)) << v;
  }
  // the column that never settled has no height or aspect ratio; the one that did keeps them
  EXPECT_TRUE(std::isnan(settle.result.a) && std::isnan(settle.result.H0) && std::isnan(settle.result.tau_ff));
  EXPECT_GT(settle.result.L0, 0);
  EXPECT_GT(collapse.result.a, 0);
  EXPECT_GT(collapse.result.H0, 0);
  EXPECT_GT(collapse.result.t_end, 0);  // what was measured up to the failure stays

  const StoreSummary s = read_store_summary(paths.store);
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_TRUE(std::isnan(s.rows[0].eta) && std::isnan(s.rows[0].a) && std::isnan(s.rows[0].phi));
  EXPECT_TRUE(std::isnan(s.rows[1].eta) && std::isnan(s.rows[1].L_inf) && std::isnan(s.rows[1].eps_inf));

  // `talus summary`: '-' in the eta column of both rows
  const auto t = run_talus({"summary", paths.store}, d.string());
  ASSERT_EQ(t.rc, 0) << t.err;
  std::istringstream lines(t.out);
  std::string line, header;
  std::map<std::string, std::string> eta_cell;
  std::size_t eta_end = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("run_id", 0) == 0) {
      header = line;
      eta_end = line.find(" eta ") + 4;  // right-aligned numbers end under the header's last letter
      continue;
    }
    for (const auto& run : c.runs)
      if (!header.empty() && line.rfind(run.id, 0) == 0) {
        std::size_t b = line.find_last_of(' ', eta_end - 1);
        eta_cell[run.id] = line.substr(b + 1, eta_end - b - 1);
      }
  }
  ASSERT_EQ(eta_cell.size(), 2u) << t.out;
  for (const auto& [id, cell] : eta_cell) EXPECT_EQ(cell, "-") << id << "\n" << t.out;
}

// A failed run file from before this rule (zeros for its results) still reads as NaN in /summary, and
// failed rows take no part in the fits.
TEST(FailedRuns, OlderFilesWithZerosReadAsNaNAndTheFitsSkipThem) {
  RunRecord r;
  r.run_id = "0000000000000001";
  r.status = RunStatus::failed;
  r.result.outcome = "settle_failed";
  r.result.L0 = 6.9;  // the rest 0, as written before
  const SummaryRow row = summary_row(r);
  EXPECT_TRUE(std::isnan(row.eta) && std::isnan(row.phi) && std::isnan(row.L_inf) && std::isnan(row.a));
  EXPECT_EQ(row.L0, 6.9);
  const std::string csv = format_rows({row}, TableFormat::Csv);
  std::istringstream in(csv);
  std::string header, values;
  std::getline(in, header);
  std::getline(in, values);
  std::map<std::string, std::string> cell;
  std::istringstream h(header), v(values);
  for (std::string name, value; std::getline(h, name, ',') && std::getline(v, value, ',');) cell[name] = value;
  for (const char* c : {"a", "H0", "L_inf", "H_inf", "eta", "phi", "eps_inf"})
    EXPECT_EQ(cell[c], "") << c << " of a failed run is not empty (NaN) in:\n" << csv;

  // the fits of done Bo = 0 runs do not move when failed rows join them
  std::vector<SummaryRow> rows;
  for (double a : {0.5, 1.0, 2.0}) {
    SummaryRow x;
    x.status = RunStatus::done;
    x.a = x.a_target = a;
    x.particles = 500;
    x.eta = 2.5 * a;
    x.phi = 0.1 * a;
    rows.push_back(x);
  }
  const auto base = compute_fits(rows);
  SummaryRow failed = row;
  failed.particles = 500;
  failed.a_target = 1.0;
  rows.push_back(failed);
  const auto with_failed = compute_fits(rows);
  ASSERT_EQ(base.size(), with_failed.size());
  for (std::size_t i = 0; i < base.size(); ++i) {
    EXPECT_EQ(base[i].runs, with_failed[i].runs) << base[i].name;
    EXPECT_EQ(base[i].status, with_failed[i].status) << base[i].name;
  }
}
