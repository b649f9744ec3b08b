// Run ids and settled-column ids (study/campaign/run_parameters.hpp): what they hash, and that they are stable.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <xxhash.h>

#include "study/campaign/campaign_file.hpp"

using namespace talus;

namespace {

CampaignSpec parse(const std::string& text) { return parse_campaign(text, "ids.yaml"); }

std::string only_id(const std::string& text) {
  const CampaignSpec c = parse(text);
  EXPECT_EQ(c.runs.size(), 1u);
  return c.runs.at(0).id;
}

std::string xxh(const std::string& s) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, static_cast<uint64_t>(XXH64(s.data(), s.size(), 0)));
  return buf;
}

// A valid value of p different from v (integers stay integers).
double other_value(const RunParam& p, double v) {
  for (double c : {v + 1, v - 1, v * 1.5, v * 0.5, (p.min + v) / 2, p.max, p.min})
    if (c != v && p.check(c).empty()) return c;
  ADD_FAILURE() << "no other valid value for " << p.name;
  return v;
}

}  // namespace

TEST(Canonical, EveryParameterInTableOrderAsNameEqualsValue) {
  RunSpec r;
  r.engine.particles = 2000;
  const std::string c = r.canonical();
  const std::string nc = "\n" + c;  // so that the first line also starts after a newline
  std::istringstream lines(c);
  std::size_t i = 0;
  // every parameter but the output ones at their default (off) and the engine's added since (the model
  // choices and tol_creep) at their defaults, which stay out so that old ids are kept
  std::vector<const RunParam*> listed;
  for (const RunParam& p : run_param_table())
    if (!(p.analysis && is_output_param(p.name)) && !(!p.analysis && omitted_at_default(p.name))) listed.push_back(&p);
  EXPECT_EQ(listed.size(), param_table().size() + analysis_param_table().size() - 4 - 4);
  for (std::string line; std::getline(lines, line); ++i) {
    ASSERT_LT(i, listed.size());
    EXPECT_EQ(line.substr(0, listed[i]->name.size() + 1), listed[i]->name + "=") << line;
  }
  EXPECT_EQ(i, listed.size());
  EXPECT_EQ(c.back(), '\n');
  EXPECT_NE(nc.find("\nparticles=2000\n"), std::string::npos) << c;   // integers as integers
  EXPECT_NE(nc.find("\nkn=10000000000\n"), std::string::npos) << c;   // %.17g
  EXPECT_NE(nc.find("\nrestitution=0.45000000000000001\n"), std::string::npos) << c;
  EXPECT_NE(nc.find("\nsamples_per_decade=20\n"), std::string::npos) << c;  // the analysis part follows
  EXPECT_LT(c.find("dt_factor="), c.find("displaced_ratio="));
}

TEST(Canonical, EngineSectionMatchesTheEnginesCanonicalText) {
  // engine/params.hpp's canonical_text() and study's canonical() must agree on the engine part.
  RunSpec r;
  r.engine.bo = 30;
  r.engine.a = 2.74;
  const std::string engine = canonical_text(r.engine);
  EXPECT_EQ(r.canonical().substr(0, engine.size()), engine);
}

TEST(RunId, SixteenHexDigitsOfXxh64OfCanonical) {
  RunSpec r;
  const std::string id = run_id(r);
  ASSERT_EQ(id.size(), 16u);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
  EXPECT_EQ(id, xxh(r.canonical()));
  EXPECT_EQ(xxh64_hex(r.canonical()), id);
  const CampaignSpec c = parse("name: i\nruns: [{}]\n");
  EXPECT_EQ(c.runs[0].id, run_id(c.runs[0]));
  EXPECT_EQ(c.runs[0].id, id);  // a run of all defaults is the default RunSpec
}

TEST(RunId, SameParametersSameIdWhateverTheSpelling) {
  const std::string a = only_id("name: x\ndefaults: {kn: 1e10, bo: 30, particles: 2000}\nruns: [{a: 2.74}]\n");
  EXPECT_EQ(a, only_id("name: y\nruns: [{particles: 2000, a: 2.74, bo: 30, kn: 10000000000.0}]\n"));
  EXPECT_EQ(a, only_id("name: z\ngrid: {bo: [30.0], a: [2.740]}\ndefaults: {particles: 2.0e3, kn: 1.0e+10}\n"));
  EXPECT_EQ(a, only_id("name: w\ndefaults: {a: 2.74, bo: 30}\nzip: [{particles: [2000], kn: [10000000000]}]\n"));
  // the campaign's name, store, jobs and threads are not parameters of a run
  EXPECT_EQ(a, only_id("name: other\njobs: 3\nthreads: 2\nstore: o.h5\ndefaults: {kn: 1e10, bo: 30, particles: 2000}\n"
                       "runs: [{a: 2.74}]\n"));
  EXPECT_EQ(only_id("name: m\nruns: [{bo: -0}]\n"), only_id("name: m\nruns: [{bo: 0}]\n"));
}

TEST(RunId, AnyChangeOfAnyParameterChangesTheId) {
  const RunSpec base;
  std::set<std::string> ids = {run_id(base)};
  for (const RunParam& p : run_param_table()) {
    RunSpec r = base;
    p.set(r, other_value(p, p.get(base)));
    EXPECT_TRUE(ids.insert(run_id(r)).second) << p.name << " does not change the run id";
  }
  // and the smallest possible change of a real parameter
  RunSpec r = base;
  r.engine.bo = std::nextafter(0.0, 1.0);
  EXPECT_NE(run_id(r), run_id(base));
}

TEST(RunId, AGrownGridKeepsTheIdsOfItsOldPoints) {
  const CampaignSpec small = parse("name: g\ndefaults: {particles: 500}\ngrid: {a: [1, 4], bo: [0, 30]}\n");
  const CampaignSpec grown = parse("name: g\ndefaults: {particles: 500}\ngrid: {a: [1, 2, 4], bo: [0, 10, 30, 60]}\n"
                                   "runs: [{a: 8, bo: 0}]\n");
  std::set<std::string> big;
  for (const auto& r : grown.runs) big.insert(r.id);
  for (const auto& r : small.runs) EXPECT_TRUE(big.count(r.id)) << r.label << " lost its id";
  EXPECT_EQ(big.size(), 13u);
  // reordering the grid keys reorders the runs but keeps every id
  const CampaignSpec swapped = parse("name: g\ndefaults: {particles: 500}\ngrid: {bo: [0, 30], a: [1, 4]}\n");
  std::set<std::string> s1, s2;
  for (const auto& r : small.runs) s1.insert(r.id);
  for (const auto& r : swapped.runs) s2.insert(r.id);
  EXPECT_EQ(s1, s2);
}

TEST(RunId, AChangedDefaultChangesTheIdsOfTheRunsItReaches) {
  const std::string grid = "grid: {bo: [0, 30]}\nruns: [{bo: 5, friction: 0.4}]\n";
  const CampaignSpec before = parse("name: d\ndefaults: {friction: 0.6}\n" + grid);
  const CampaignSpec after = parse("name: d\ndefaults: {friction: 0.5}\n" + grid);
  ASSERT_EQ(before.runs.size(), 3u);
  ASSERT_EQ(after.runs.size(), 3u);
  EXPECT_NE(before.runs[0].id, after.runs[0].id);
  EXPECT_NE(before.runs[1].id, after.runs[1].id);
  EXPECT_EQ(before.runs[2].id, after.runs[2].id);  // this run sets its own friction
}

TEST(SettleId, XxhOfTheEnginesSettleSignature) {
  RunSpec r;
  EXPECT_EQ(settle_id(r), xxh(settle_signature(r.engine)));
  EXPECT_EQ(settle_id(r).size(), 16u);
}

TEST(SettleId, OneSettledColumnPerAAndSeedSharedAcrossBo) {
  const CampaignSpec c = parse("name: s\ndefaults: {particles: 500}\ngrid: {a: [1, 4], seed: [1, 2], bo: [0, 10, 30]}\n");
  ASSERT_EQ(c.runs.size(), 12u);
  std::map<std::pair<double, long long>, std::set<std::string>> by_column;  // (a, seed) -> settle ids
  std::set<std::string> all;
  for (const auto& r : c.runs) {
    by_column[{r.engine.a, static_cast<long long>(r.engine.seed)}].insert(settle_id(r));
    all.insert(settle_id(r));
  }
  for (const auto& [column, ids] : by_column) EXPECT_EQ(ids.size(), 1u) << "a=" << column.first << " seed=" << column.second;
  EXPECT_EQ(all.size(), 4u);  // a and seed make different columns
  // while the run ids all differ
  std::set<std::string> runs;
  for (const auto& r : c.runs) runs.insert(r.id);
  EXPECT_EQ(runs.size(), 12u);
  // and N makes another column too
  RunSpec r = c.runs[0], s = c.runs[0];
  s.engine.particles = 501;
  EXPECT_NE(settle_id(r), settle_id(s));
}

TEST(RunParams, OneNamespaceAndThePaperDefaultsAreValid) {
  std::set<std::string> names;
  const RunSpec paper;
  for (const RunParam& p : run_param_table()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " appears twice";
    EXPECT_EQ(p.check(p.get(paper)), "") << p.name << " = " << p.get(paper) << " (its default) fails its own check";
    EXPECT_EQ(find_run_param(p.name), &p);
    EXPECT_FALSE(p.description.empty()) << p.name << " has no description for the docs";
  }
  EXPECT_EQ(names.size(), param_table().size() + analysis_param_table().size());
  EXPECT_EQ(find_run_param("no_such_parameter"), nullptr);
  EXPECT_TRUE(paper.engine.check().empty()) << paper.engine.check();
}

TEST(RunId, AModelChoiceEntersTheIdOnlyWhenSetAwayFromItsDefault) {
  // the id of a default run is the one it had before the model choices existed (the canonical text has no
  // line for them); a chosen model has its own id, its word in the text
  const std::string plain = only_id("name: m\nruns: [{bo: 20, a: 0.65, particles: 300, dt_factor: 0.05}]\n");
  EXPECT_EQ(plain, "c316225ba5c6b9d4");  // talus simulate's id of this run at commit 27ea3b6
  EXPECT_EQ(plain, only_id("name: m\nruns: [{bo: 20, a: 0.65, particles: 300, dt_factor: 0.05, tangential_law: "
                           "spring, release: at_bonding, friction_cap: contact, tol_creep: 0.001}]\n"));
  const CampaignSpec c = parse("name: m\nruns: [{bo: 20, tangential_law: paper}]\n");
  EXPECT_NE(c.runs[0].canonical().find("\ntangential_law=paper\n"), std::string::npos);
  EXPECT_NE(c.runs[0].id, only_id("name: m\nruns: [{bo: 20}]\n"));
  EXPECT_EQ(settle_id(c.runs[0]), settle_id(parse("name: m\nruns: [{bo: 20}]\n").runs[0]));  // one settled column
}
