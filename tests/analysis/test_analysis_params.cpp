// The parameter table of AnalysisParams: names, defaults through get, set, and range checks.
#include <gtest/gtest.h>

#include "analysis/analysis_params.hpp"

namespace talus {
namespace {

TEST(AnalysisParams, TableNamesEveryFieldAndReadsTheDefaults) {
  const auto& t = analysis_param_table();
  ASSERT_EQ(t.size(), 9u);
  const AnalysisParams d;
  EXPECT_EQ(find_analysis_param("displaced_ratio")->get(d), 10.0);
  EXPECT_EQ(find_analysis_param("sample_dt_tff")->get(d), 0.05);
  EXPECT_EQ(find_analysis_param("log_start_tff")->get(d), 0.01);
  EXPECT_EQ(find_analysis_param("samples_per_decade")->get(d), 20.0);
  EXPECT_EQ(find_analysis_param("contact_gap_ratio")->get(d), 0.0);  // the strict contact by default
  EXPECT_TRUE(find_analysis_param("samples_per_decade")->integer);
  // the output parameters (analysis/capture.hpp): off by default, and only they are output parameters
  EXPECT_EQ(find_analysis_param("snapshot_every_tff")->get(d), 0.0);
  EXPECT_EQ(find_analysis_param("snapshots")->get(d), 0.0);
  EXPECT_TRUE(find_analysis_param("snapshots")->integer);
  EXPECT_EQ(find_analysis_param("crack_dt_tff")->get(d), 0.0);
  EXPECT_EQ(find_analysis_param("snapshot_fields")->get(d), double(kSnapshotState));
  EXPECT_EQ((*analysis_param_choices("snapshot_fields"))[kSnapshotAll], "all");
  EXPECT_EQ(analysis_param_choices("snapshots"), nullptr);
  EXPECT_FALSE(d.captures());
  EXPECT_FALSE(d.snapshot_contacts() || d.snapshot_stress());
  int outputs = 0;
  for (const auto& f : t) outputs += is_output_param(f.name);
  EXPECT_EQ(outputs, 4);
  EXPECT_TRUE(is_output_param("snapshots") && is_output_param("snapshot_every_tff") && is_output_param("crack_dt_tff") &&
              is_output_param("snapshot_fields"));
  EXPECT_EQ(find_analysis_param("nonsense"), nullptr);
  EXPECT_EQ(d.check(), "");
}

TEST(AnalysisParams, SetAndCheck) {
  AnalysisParams p;
  find_analysis_param("displaced_ratio")->set(p, 4.5);
  find_analysis_param("samples_per_decade")->set(p, 7);
  EXPECT_EQ(p.displaced_ratio, 4.5);
  EXPECT_EQ(p.samples_per_decade, 7);
  const auto* spd = find_analysis_param("samples_per_decade");
  EXPECT_NE(spd->check(2.5), "");          // not an integer
  EXPECT_EQ(spd->check(0), "");            // 0 switches the log samples off
  const auto* dt = find_analysis_param("sample_dt_tff");
  EXPECT_NE(dt->check(0.0), "");           // must be > 0
  EXPECT_NE(dt->check(-1.0), "");
  p.sample_dt_tff = 0;
  EXPECT_NE(p.check().find("sample_dt_tff"), std::string::npos);
}

}  // namespace
}  // namespace talus
