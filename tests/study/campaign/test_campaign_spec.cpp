// Parsing and expanding good campaigns (study/campaign/campaign_file.hpp): counts, order, ranges, zips, explicit runs,
// defaults, top-level keys, and the campaigns shipped in campaigns/.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/campaign/fidelity.hpp"
#include "study/campaign/strict_yaml.hpp"

using namespace talus;
namespace fs = std::filesystem;

namespace {

CampaignSpec parse(const std::string& text) { return parse_campaign(text, "test.yaml"); }

double param(const RunSpec& r, const std::string& name) {
  const RunParam* p = find_run_param(name);
  EXPECT_NE(p, nullptr) << name;
  return p ? p->get(r) : NAN;
}

std::vector<double> values_of(const CampaignSpec& c, const std::string& name) {
  std::vector<double> v;
  for (const auto& r : c.runs) v.push_back(param(r, name));
  return v;
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Campaign, EveryKeyParsesAndTheGridExpandsBoOutermostZipInnermost) {
  const CampaignSpec c = parse(R"(name: paper-small
store: paper-small.h5
jobs: 2
threads: 1
checkpoint_minutes: 3
defaults: { particles: 2000, seed: 1, dt_factor: 0.01, kn: 1.0e10, restitution: 0.45, friction: 0.6 }
grid:
  bo: [0, 10, 20, 30, 50, 80, 100]
  a: [0.43, 0.61, 0.96, 2.74, 3.18, 8, 16.1]
  seed: {from: 1, to: 3}
zip:
  - {particles: [500, 2000], dt_factor: [0.02, 0.01]}
runs:
  - {bo: 40, a: 2.74}
fidelity: reference
)");
  EXPECT_EQ(c.name, "paper-small");
  EXPECT_EQ(c.store, "paper-small.h5");
  EXPECT_TRUE(c.store_given);
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.checkpoint_minutes, 3.0);
  EXPECT_EQ(c.fidelity, "reference");
  ASSERT_EQ(c.runs.size(), 7u * 7u * 3u * 2u + 1u);
  // bo outermost, then a, then seed, then the zip group innermost
  const RunSpec& r0 = c.runs[0];
  EXPECT_EQ(r0.engine.bo, 0);
  EXPECT_EQ(r0.engine.a, 0.43);
  EXPECT_EQ(r0.engine.seed, 1);
  EXPECT_EQ(r0.engine.particles, 500);
  EXPECT_EQ(r0.engine.dt_factor, 0.02);
  EXPECT_EQ(c.runs[1].engine.particles, 2000);
  EXPECT_EQ(c.runs[1].engine.dt_factor, 0.01);
  EXPECT_EQ(c.runs[1].engine.seed, 1);
  EXPECT_EQ(c.runs[2].engine.seed, 2);
  EXPECT_EQ(c.runs[6].engine.a, 0.61);
  EXPECT_EQ(c.runs[42].engine.bo, 10);
  EXPECT_EQ(c.runs[42].engine.a, 0.43);
  EXPECT_EQ(c.runs[0].label, "bo=0 a=0.43 seed=1 particles=500 dt_factor=0.02");
  EXPECT_EQ(c.runs[0].line, 7);
  // the explicit run comes last, on the defaults (particles 2000, seed 1), not on the grid
  const RunSpec& last = c.runs.back();
  EXPECT_EQ(last.engine.bo, 40);
  EXPECT_EQ(last.engine.a, 2.74);
  EXPECT_EQ(last.engine.particles, 2000);
  EXPECT_EQ(last.engine.seed, 1);
  EXPECT_EQ(last.engine.dt_factor, 0.01);
  EXPECT_EQ(last.label, "bo=40 a=2.74 seed=1 particles=2000 dt_factor=0.01") << "every parameter the campaign varies";
  EXPECT_EQ(last.line, 14);
  EXPECT_EQ(c.varied, (std::vector<std::string>{"bo", "a", "seed", "particles", "dt_factor"}));
  // every run has its own id
  std::set<std::string> ids;
  for (const auto& r : c.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), c.runs.size());
}

TEST(Campaign, DefaultsOverrideThePaperValuesAndTheRestKeepThem) {
  const CampaignSpec c = parse("name: d\ndefaults: {particles: 700, friction: 0.3, samples_per_decade: 7}\n"
                               "grid: {bo: [5]}\n");
  ASSERT_EQ(c.runs.size(), 1u);
  const RunSpec& r = c.runs[0];
  EXPECT_EQ(r.engine.particles, 700);
  EXPECT_EQ(r.engine.friction, 0.3);
  EXPECT_EQ(r.engine.bo, 5);
  EXPECT_EQ(r.analysis.samples_per_decade, 7);  // analysis parameters share the namespace
  const Params paper;
  EXPECT_EQ(r.engine.kn, paper.kn);
  EXPECT_EQ(r.engine.restitution, paper.restitution);
  EXPECT_EQ(r.engine.polydispersity, paper.polydispersity);
  EXPECT_EQ(r.analysis.displaced_ratio, AnalysisParams{}.displaced_ratio);
}

TEST(Campaign, TopLevelDefaults) {
  const CampaignSpec c = parse("name: my_study-2\ngrid: {bo: [0]}\n");
  EXPECT_EQ(c.store, "results/my_study-2.h5");
  EXPECT_FALSE(c.store_given);
  EXPECT_EQ(c.jobs, 0);
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.checkpoint_minutes, 3.0);
  EXPECT_EQ(c.fidelity, "reference");
  EXPECT_EQ(c.file, "test.yaml");
  EXPECT_EQ(c.hash, xxh64_hex(c.text));
  EXPECT_EQ(c.hash.size(), 16u);
}

TEST(Campaign, IntegerRangeWithAndWithoutStep) {
  EXPECT_EQ(values_of(parse("name: r\ngrid: {seed: {from: 1, to: 3}}\n"), "seed"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(values_of(parse("name: r\ngrid: {seed: {from: 10, to: 20, step: 5}}\n"), "seed"),
            (std::vector<double>{10, 15, 20}));
  EXPECT_EQ(values_of(parse("name: r\ngrid: {particles: {from: 500, to: 2000, num: 4}}\n"), "particles"),
            (std::vector<double>{500, 1000, 1500, 2000}));
  EXPECT_EQ(values_of(parse("name: r\ngrid: {particles: {from: 1000, to: 100000, num: 3, log: true}}\n"), "particles"),
            (std::vector<double>{1000, 10000, 100000}));
}

TEST(Campaign, LinearLogAndStepRangesOfReals) {
  EXPECT_EQ(values_of(parse("name: r\ngrid: {friction: {from: 0, to: 1, num: 5}}\n"), "friction"),
            (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  const auto lg = values_of(parse("name: r\ngrid: {bo: {from: 0.1, to: 10, num: 5, log: true}}\n"), "bo");
  EXPECT_EQ(lg, (std::vector<double>{0.1, 0.316227766017, 1, 3.16227766017, 10}));
  EXPECT_EQ(values_of(parse("name: r\ngrid: {dt_factor: {from: 0.005, to: 0.02, step: 0.005}}\n"), "dt_factor"),
            (std::vector<double>{0.005, 0.01, 0.015, 0.02}));
  // log: false is a linear range
  EXPECT_EQ(values_of(parse("name: r\ngrid: {bo: {from: 0, to: 100, num: 3, log: false}}\n"), "bo"),
            (std::vector<double>{0, 50, 100}));
  // a block-style range reads the same
  EXPECT_EQ(values_of(parse("name: r\ngrid:\n  bo:\n    from: 0\n    to: 100\n    num: 3\n"), "bo"),
            (std::vector<double>{0, 50, 100}));
}

TEST(Campaign, ZipGroupsVaryTogetherAndMultiplyAcrossGroups) {
  const CampaignSpec c = parse(R"(name: z
zip:
  - {particles: [500, 2000, 8000], dt_factor: [0.02, 0.01, 0.01]}
  - {a: [1, 4], seed: [7, 8]}
)");
  ASSERT_EQ(c.runs.size(), 6u);
  EXPECT_EQ(values_of(c, "particles"), (std::vector<double>{500, 500, 2000, 2000, 8000, 8000}));
  EXPECT_EQ(values_of(c, "dt_factor"), (std::vector<double>{0.02, 0.02, 0.01, 0.01, 0.01, 0.01}));
  EXPECT_EQ(values_of(c, "a"), (std::vector<double>{1, 4, 1, 4, 1, 4}));
  EXPECT_EQ(values_of(c, "seed"), (std::vector<double>{7, 8, 7, 8, 7, 8}));
  EXPECT_EQ(c.runs[0].line, 2);
}

TEST(Campaign, ZipTakesRangesToo) {
  const CampaignSpec c = parse("name: z\nzip:\n  - {bo: {from: 0, to: 20, num: 3}, seed: [1, 2, 3]}\n");
  EXPECT_EQ(values_of(c, "bo"), (std::vector<double>{0, 10, 20}));
  EXPECT_EQ(values_of(c, "seed"), (std::vector<double>{1, 2, 3}));
}

TEST(Campaign, ExplicitRunsOnlyAndTheEmptyRun) {
  const CampaignSpec c = parse("name: e\ndefaults: {bo: 20}\nruns:\n  - {}\n  - {bo: 40, a: 2}\n  - bo: 60\n    seed: 3\n");
  ASSERT_EQ(c.runs.size(), 3u);
  EXPECT_EQ(c.runs[0].engine.bo, 20);
  EXPECT_EQ(c.runs[0].label, "bo=20 a=1 seed=1") << "the defaults' values of what the other runs vary";
  EXPECT_EQ(c.runs[0].line, 4);
  EXPECT_EQ(c.runs[1].engine.bo, 40);
  EXPECT_EQ(c.runs[1].engine.a, 2);
  EXPECT_EQ(c.runs[1].line, 5);
  EXPECT_EQ(c.runs[2].engine.bo, 60);
  EXPECT_EQ(c.runs[2].engine.seed, 3);
  EXPECT_EQ(c.runs[2].line, 6);
}

TEST(Campaign, AGridKeyAlsoInDefaultsServesTheExplicitRuns) {
  const CampaignSpec c = parse("name: g\ndefaults: {bo: 25}\ngrid: {bo: [0, 10]}\nruns: [{a: 3}]\n");
  EXPECT_EQ(values_of(c, "bo"), (std::vector<double>{0, 10, 25}));
}

TEST(Campaign, WholeNumbersMayBeWrittenAsReals) {
  const CampaignSpec c = parse("name: w\ndefaults: {particles: 1e4, seed: 2.0}\ngrid: {bo: [0]}\n");
  EXPECT_EQ(c.runs[0].engine.particles, 10000);
  EXPECT_EQ(c.runs[0].engine.seed, 2);
}

TEST(Campaign, StoreInAnExistingDirectory) {
  const fs::path dir = fs::temp_directory_path() / "talus-test-campaign-store";
  fs::create_directories(dir);
  const std::string store = (dir / "s.h5").string();
  const CampaignSpec c = parse("name: s\nstore: " + store + "\ngrid: {bo: [0]}\n");
  EXPECT_EQ(c.store, store);
  EXPECT_EQ(check_store_path(store), "");
  EXPECT_EQ(check_store_path("plain.h5"), "");  // the current directory
  fs::remove_all(dir);
  EXPECT_NE(check_store_path(store).find("mkdir -p " + dir.string()), std::string::npos) << check_store_path(store);
  EXPECT_NE(check_store_path("x.hdf5").find(".h5"), std::string::npos);
  EXPECT_NE(check_store_path(fs::temp_directory_path().string() + "/").find(".h5"), std::string::npos);
}

TEST(Campaign, DescriptionIsKept) {
  EXPECT_EQ(parse("name: d\ndescription: a test\nruns: [{}]\n").description, "a test");
}

TEST(Campaign, ErrorTextNamesFileLineAndKey) {
  EXPECT_EQ(error_of("name: x\ngrid:\n  bo: [0, -3]\n").rfind("test.yaml:3: key 'bo': -3 is outside its range [0, ", 0),
            0u)
      << error_of("name: x\ngrid:\n  bo: [0, -3]\n");
  const InputError e("f.yaml", 0, "", "boom");
  EXPECT_STREQ(e.what(), "f.yaml: boom");
  const InputError k("f.yaml", 2, "grid", "boom");
  EXPECT_STREQ(k.what(), "f.yaml:2: key 'grid': boom");
  EXPECT_EQ(k.file, "f.yaml");
  EXPECT_EQ(k.line, 2);
  EXPECT_EQ(k.key, "grid");
  EXPECT_EQ(k.message, "boom");
}

TEST(YamlHelpers, EditDistanceAndSuggestions) {
  EXPECT_EQ(yaml::edit_distance("grid", "gird"), 2u);
  EXPECT_EQ(yaml::edit_distance("", "abc"), 3u);
  EXPECT_EQ(yaml::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(yaml::closest("gird", {"name", "grid", "zip"}), "grid");
  EXPECT_EQ(yaml::closest("BO", {"bo", "a"}), "bo");
  EXPECT_EQ(yaml::closest("xyzzy", {"bo", "a"}), "");
  EXPECT_EQ(yaml::did_you_mean("runz", {"runs", "zip"}), "; did you mean 'runs'?");
}

TEST(YamlHelpers, FormatNumber) {
  EXPECT_EQ(yaml::format_number(0.45), "0.45");
  EXPECT_EQ(yaml::format_number(1e10), "1e10");
  EXPECT_EQ(yaml::format_number(1e6), "1e6");
  EXPECT_EQ(yaml::format_number(2000), "2000");
  EXPECT_EQ(yaml::format_number(1e-5), "1e-5");
  EXPECT_EQ(yaml::format_number(-3), "-3");
}

// ---- the docs ------------------------------------------------------------------------------------------
TEST(Docs, ParameterReferenceInCampaignsMdIsMadeFromTheTables) {
  // docs/campaigns.md holds run_param_reference() between two markers; when a table changes, this fails and
  // writes the new block to param-reference.md in the working directory, to paste over the old one.
  std::ifstream in(fs::path(TALUS_SOURCE_DIR) / "docs" / "campaigns.md");
  ASSERT_TRUE(in) << "docs/campaigns.md is missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), {});
  const std::string begin = "<!-- parameters: begin (made by run_param_reference(); do not edit by hand) -->\n";
  const std::string end = "<!-- parameters: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "marker missing: " << begin;
  ASSERT_NE(e, std::string::npos) << "marker missing: " << end;
  const std::string have = doc.substr(b + begin.size(), e - b - begin.size());
  const std::string want = run_param_reference();
  if (have != want) {
    std::ofstream("param-reference.md") << want;
    ADD_FAILURE() << "docs/campaigns.md's parameter table is out of date: paste "
                  << (fs::current_path() / "param-reference.md").string() << " between the markers";
  }
}

// ---- the shipped campaigns -------------------------------------------------------------------------------
namespace {
const fs::path kCampaigns = fs::path(TALUS_SOURCE_DIR) / "campaigns";
const std::vector<double> kPaperA = {0.43, 0.61, 0.96, 2.74, 3.18, 8, 16.1};
const std::vector<double> kPaperBo = {0, 10, 20, 30, 50, 80, 100};
std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}
}  // namespace

TEST(ShippedCampaigns, EveryFileInCampaignsIsValid) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(kCampaigns))
    if (f.path().extension() == ".yaml") {
      EXPECT_NO_THROW(load_campaign(f.path().string())) << f.path();
      ++n;
    }
  EXPECT_GE(n, 3);
}

TEST(ShippedCampaigns, Demo) {
  const CampaignSpec c = load_campaign((kCampaigns / "demo.yaml").string());
  EXPECT_EQ(c.name, "demo");
  EXPECT_EQ(c.store, "results/demo.h5");  // what `make demo` summarises
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.threads, 1);
  ASSERT_EQ(c.runs.size(), 8u);
  for (const auto& r : c.runs) {
    EXPECT_EQ(r.engine.particles, 500);
    EXPECT_EQ(r.engine.seed, 1);
  }
  // just large enough for every fit of the summary (study/store/summary.cpp): eta0(a) wants two Bo = 0 runs on
  // each side of a = 3, a factor 1.5 apart or more; eta(Phi) three distinct Phi (Bo = 0 gives Phi = 1, the
  // tall brittle columns two more: 0.31 and 0.27 measured)
  EXPECT_EQ(distinct(values_of(c, "a")), (std::vector<double>{1, 2, 4, 6}));
  EXPECT_EQ(distinct(values_of(c, "bo")), (std::vector<double>{0, 30}));
}

TEST(ShippedCampaigns, PaperGridAtTwoSizes) {
  // paper.yaml adds seeds 2 and 3 at a = 2.74 and 0.61 across Bo (49 + 2 x 2 x 7 runs) and runs at fidelity
  // fast, which campaigns/paper-fidelity.yaml checked at N = 10 000 (docs/paper.md)
  for (const auto& [file, n, runs, dt] : {std::tuple{"paper-small.yaml", 2000, 49u, 0.01},
                                          std::tuple{"paper.yaml", 10000, 77u, 0.05}}) {
    const CampaignSpec c = load_campaign((kCampaigns / file).string());
    ASSERT_EQ(c.runs.size(), runs) << file;
    for (const auto& r : c.runs) {
      EXPECT_EQ(r.engine.particles, n) << file;
      EXPECT_EQ(r.engine.kn, 1e10);
      EXPECT_EQ(r.engine.restitution, 0.45);
      EXPECT_EQ(r.engine.friction, 0.6);
      EXPECT_EQ(r.engine.dt_factor, dt) << file;
    }
    EXPECT_EQ(distinct(values_of(c, "a")), kPaperA) << file;
    EXPECT_EQ(distinct(values_of(c, "bo")), kPaperBo) << file;
  }
}

TEST(CampaignSpec, FidelityFastSitsBeneathTheRuns) {
  const CampaignSpec ref = parse("name: f\ngrid:\n  bo: [0, 30]\n");
  const CampaignSpec fast = parse("name: f\nfidelity: fast\ngrid:\n  bo: [0, 30]\n");
  // a run, a grid or a zip may vary what the fidelity sets; a default may not (it would undo the fidelity)
  const CampaignSpec mixed = parse("name: f\nfidelity: fast\nruns:\n  - {dt_factor: 0.02}\n  - {}\n");
  ASSERT_EQ(fast.runs.size(), 2u);
  const Fidelity* f = find_fidelity("fast");
  ASSERT_NE(f, nullptr);
  ASSERT_FALSE(f->settings.empty());
  for (const auto& [name, value] : f->settings) EXPECT_EQ(find_run_param(name)->get(fast.runs[0]), value) << name;
  EXPECT_EQ(fast.fidelity, "fast");
  EXPECT_EQ(ref.runs[0].engine.dt_factor, 0.01);  // the paper's
  EXPECT_EQ(ref.runs[0].engine.kn, 1e10);
  EXPECT_NE(fast.runs[0].id, ref.runs[0].id);     // other settings, other runs
  EXPECT_EQ(fast.runs[0].engine.dt_factor, 0.05);
  EXPECT_EQ(mixed.runs[0].engine.dt_factor, 0.02);  // the run's own value wins
  EXPECT_EQ(mixed.runs[1].engine.dt_factor, 0.05);
  EXPECT_THROW(parse("name: f\nfidelity: fast\ndefaults:\n  dt_factor: 0.02\ngrid:\n  bo: [0, 30]\n"), InputError);
  EXPECT_THROW(parse("name: f\nfidelity: quick\ngrid:\n  bo: [0]\n"), InputError);
}
