// The HDF5 store: a run file reads back equal to what was written (bitwise, every field), a
// half-written or foreign run file is never taken for a finished run, left-over temporaries are
// ignored, the regenerated store lists every run of the campaign in order, and /summary reads fast.
#include <fcntl.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/store/seal.hpp"
#include "study/store/state_file.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "run_records.hpp"
#include "same_bits.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::same_bits;
using talus_test::slurp;

namespace {

const talus_test::Scratch scratch("store");

template <class T>
std::vector<T> ramp(std::size_t n, double scale, std::mt19937_64& rng) {
  std::vector<T> v(n);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& x : v) x = static_cast<T>(scale * u(rng));
  return v;
}

RunRecord sample_record(uint64_t seed, std::size_t samples = 37, std::size_t particles = 101) {
  std::mt19937_64 rng(seed);
  RunRecord r;
  r.engine.particles = static_cast<int64_t>(particles);
  r.engine.bo = 12.5 + double(seed);
  r.engine.a = 2.74;
  r.engine.seed = static_cast<int64_t>(seed);
  r.engine.dt_factor = 0.0123456789012345;
  r.analysis.displaced_ratio = 7.25;
  r.analysis.samples_per_decade = 13;
  talus_test::name_as_done(r);
  r.wall_s = 12.345;
  r.threads = 2;
  RunResult& x = r.result;
  x.outcome = "at_rest";
  x.failure = "";
  x.ended_by = "standing";
  x.L0 = 1.0 / 3.0, x.H0 = 2.0 / 7.0, x.a = 0.1 + 1e-17, x.tau_ff = std::sqrt(2.0);
  x.L_inf = 3.3, x.H_inf = 0.5, x.eta = 1.2345678901234567, x.phi = 0.25, x.eps_inf = 1e-300;
  x.fragments = 17, x.largest_fragment = 54, x.bonds_made = 321, x.bonds_broken = 123, x.lost = 0;
  x.t_end = 9.75, x.steps = 1234567890123ull, x.settle_steps = 42, x.energy_initial = -5.5e7, x.energy_closure = 3e-4;
  auto& s = x.series;
  s.t = ramp<double>(samples, 10, rng);
  s.front = ramp<double>(samples, 20, rng);
  s.eps = ramp<double>(samples, 1, rng);
  s.kinetic = ramp<double>(samples, 1e6, rng);
  s.potential = ramp<double>(samples, 1e7, rng);
  s.elastic = ramp<double>(samples, 1e3, rng);
  s.bond = ramp<double>(samples, 1e4, rng);
  s.dissipated = ramp<double>(samples, 1e5, rng);
  s.broken = ramp<double>(samples, 1e2, rng);
  s.bonds_intact = ramp<int64_t>(samples, 1e6, rng);
  s.fragments = ramp<int64_t>(samples, 1e3, rng);
  s.largest_fragment = ramp<int64_t>(samples, 1e3, rng);
  auto& d = x.deposit;
  d.id = ramp<int32_t>(particles, 1e6, rng);
  d.x = ramp<double>(particles, 30, rng);
  d.z = ramp<double>(particles, 10, rng);
  d.radius = ramp<double>(particles, 0.5, rng);
  d.z0 = ramp<double>(particles, 10, rng);
  d.fragment = ramp<int32_t>(particles, 100, rng);
  d.fragment_size = ramp<int32_t>(particles, 100, rng);
  d.displaced = std::vector<uint8_t>(particles, 1);
  d.main_mass = std::vector<uint8_t>(particles, 0);
  if (particles > 5) d.main_mass[3] = 1;
  x.grain.s = {1, 2, 5, 40};
  x.grain.F = {0.1, 0.2, 0.5, 1.0};
  if (particles > 5) x.deposit.x[5] = std::numeric_limits<double>::quiet_NaN();  // NaN survives the round trip too
  return r;
}

void expect_equal(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.run_id, b.run_id);
  EXPECT_EQ(a.settle_id, b.settle_id);
  EXPECT_EQ(a.status, b.status);
  EXPECT_TRUE(same_bits(a.wall_s, b.wall_s));
  EXPECT_EQ(a.threads, b.threads);
  for (const auto& f : param_table()) EXPECT_TRUE(same_bits(f.get(a.engine), f.get(b.engine))) << f.name;
  for (const auto& f : analysis_param_table()) EXPECT_TRUE(same_bits(f.get(a.analysis), f.get(b.analysis))) << f.name;
  const RunResult &x = a.result, &y = b.result;
  EXPECT_EQ(x.outcome, y.outcome);
  EXPECT_EQ(x.failure, y.failure);
  EXPECT_EQ(x.ended_by, y.ended_by);
  for (auto m : {&RunResult::L0, &RunResult::H0, &RunResult::a, &RunResult::tau_ff, &RunResult::L_inf,
                 &RunResult::H_inf, &RunResult::eta, &RunResult::phi, &RunResult::eps_inf, &RunResult::t_end,
                 &RunResult::energy_initial, &RunResult::energy_closure})
    EXPECT_TRUE(same_bits(x.*m, y.*m));
  EXPECT_EQ(x.fragments, y.fragments);
  EXPECT_EQ(x.largest_fragment, y.largest_fragment);
  EXPECT_EQ(x.bonds_made, y.bonds_made);
  EXPECT_EQ(x.bonds_broken, y.bonds_broken);
  EXPECT_EQ(x.lost, y.lost);
  EXPECT_EQ(x.steps, y.steps);
  EXPECT_EQ(x.settle_steps, y.settle_steps);
  const auto &s = x.series, &t = y.series;
  EXPECT_TRUE(same_bits(s.t, t.t));
  EXPECT_TRUE(same_bits(s.front, t.front));
  EXPECT_TRUE(same_bits(s.eps, t.eps));
  EXPECT_TRUE(same_bits(s.kinetic, t.kinetic));
  EXPECT_TRUE(same_bits(s.potential, t.potential));
  EXPECT_TRUE(same_bits(s.elastic, t.elastic));
  EXPECT_TRUE(same_bits(s.bond, t.bond));
  EXPECT_TRUE(same_bits(s.dissipated, t.dissipated));
  EXPECT_TRUE(same_bits(s.broken, t.broken));
  EXPECT_TRUE(same_bits(s.bonds_intact, t.bonds_intact));
  EXPECT_TRUE(same_bits(s.fragments, t.fragments));
  EXPECT_TRUE(same_bits(s.largest_fragment, t.largest_fragment));
  const auto &d = x.deposit, &e = y.deposit;
  EXPECT_TRUE(same_bits(d.id, e.id));
  EXPECT_TRUE(same_bits(d.x, e.x));
  EXPECT_TRUE(same_bits(d.z, e.z));
  EXPECT_TRUE(same_bits(d.radius, e.radius));
  EXPECT_TRUE(same_bits(d.z0, e.z0));
  EXPECT_TRUE(same_bits(d.fragment, e.fragment));
  EXPECT_TRUE(same_bits(d.fragment_size, e.fragment_size));
  EXPECT_TRUE(same_bits(d.displaced, e.displaced));
  EXPECT_TRUE(same_bits(d.main_mass, e.main_mass));
  EXPECT_TRUE(same_bits(x.grain.s, y.grain.s));
  EXPECT_TRUE(same_bits(x.grain.F, y.grain.F));
}

CampaignSpec campaign_of(const std::vector<RunRecord>& recs, const std::vector<RunSpec>& extra = {}) {
  CampaignSpec c;
  c.name = "test-store";
  c.text = "name: test-store\n# synthetic\n";
  c.hash = xxh64_hex(c.text);
  for (const auto& r : recs) {
    RunSpec s;
    s.engine = r.engine;
    s.analysis = r.analysis;
    s.id = r.run_id;
    c.runs.push_back(s);
  }
  for (const auto& s : extra) c.runs.push_back(s);
  return c;
}

// A run file as Talus wrote it before files were sealed: the HDF5 file without the 512-byte user
// block holding the seal (HDF5 finds the superblock at 0 and reads the file as before). Tests that
// edit a file with HDF5, as an old file would be, make it one: an edited sealed file is damaged.
void strip_seal(const fs::path& p) {
  std::string all = slurp(p);
  ASSERT_EQ(all.compare(0, 8, "TALUSXH1"), 0) << p << " is not sealed";
  std::ofstream(p, std::ios::binary | std::ios::trunc) << all.substr(kSealUserBlock);
  ASSERT_EQ(check_seal(p.string()).state, SealState::Unsealed);
}

}  // namespace

TEST(Store, RunFileRoundTripIsBitwise) {
  fs::path d = scratch.fresh_dir("roundtrip");
  RunRecord r = sample_record(1);
  r.result.failure = "unicode ok: τ_ff, \"quoted\", comma, newline\nend";
  std::string path = (d / "run.h5").string();
  write_run_file(path, r);
  expect_equal(r, read_run_file(path));
  // header-only read: same attributes and scalars, no data
  RunRecord h = read_run_file(path, false);
  EXPECT_EQ(h.run_id, r.run_id);
  EXPECT_EQ(h.result.steps, r.result.steps);
  EXPECT_TRUE(h.result.deposit.x.empty());
  // no temporary is left behind
  for (const auto& f : fs::directory_iterator(d)) EXPECT_EQ(f.path().filename(), "run.h5");
}

TEST(Store, ARunFileFromBeforeEndedByReadsAsUnknown) {
  // Run files written before commit 01df2fe have no 'ended_by': they stay readable, with it empty.
  fs::path d = scratch.fresh_dir("no_ended_by");
  RunRecord r = sample_record(6);
  std::string path = (d / "run.h5").string();
  write_run_file(path, r);
  {
    H5::H5File f(path, H5F_ACC_RDWR);
    H5::Group g = f.openGroup("runs").openGroup(r.run_id);
    ASSERT_TRUE(g.attrExists("ended_by"));
    g.removeAttr("ended_by");
  }
  EXPECT_THROW(read_run_file(path), DamagedFile);  // edited after it was sealed
  strip_seal(path);
  EXPECT_THROW(read_run_file(path), UnsealedFile);  // no result, unless asked (--accept-unsealed)
  accept_unsealed_run_files(true);
  RunRecord back = read_run_file(path);
  accept_unsealed_run_files(false);
  EXPECT_EQ(back.result.ended_by, "");
  EXPECT_EQ(back.result.eta, r.result.eta);
}

TEST(Store, EmptySeriesRoundTrip) {
  fs::path d = scratch.fresh_dir("empty");
  RunRecord r = sample_record(2, 0, 0);
  r.result.grain = {};
  r.status = RunStatus::failed;
  r.result.outcome = "settle_failed";
  r.result.failure = "the column did not settle";
  write_run_file((d / "run.h5").string(), r);
  expect_equal(r, read_run_file((d / "run.h5").string()));
}

TEST(Store, TruncatedOrIncompleteRunFileIsNeverDone) {
  fs::path d = scratch.fresh_dir("truncated");
  RunRecord r = sample_record(3, 400, 4000);
  std::string good = (d / "good.h5").string();
  write_run_file(good, r);
  std::string all = slurp(good);
  ASSERT_GT(all.size(), 10000u);
  // every prefix of the file, as a crash in the middle of a non-atomic copy would leave it
  for (double frac : {0.0, 0.01, 0.25, 0.5, 0.9, 0.999}) {
    std::string p = (d / "cut.h5").string();
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(all.data(), std::streamsize(all.size() * frac));
    std::string why;
    EXPECT_FALSE(try_read_run_file(p, false, &why)) << "prefix " << frac << " was read as a finished run";
    EXPECT_NE(why.find("damaged run file"), std::string::npos) << why;  // the seal tells (study/store/seal.hpp)
  }
  // the same prefixes of a file from before the seal, read as --accept-unsealed reads them: HDF5 itself
  // finds it incomplete
  accept_unsealed_run_files(true);
  const std::string legacy = all.substr(kSealUserBlock);
  for (double frac : {0.0, 0.01, 0.25, 0.5, 0.9, 0.999}) {
    std::string p = (d / "cut_legacy.h5").string();
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(legacy.data(), std::streamsize(legacy.size() * frac));
    std::string why;
    EXPECT_FALSE(try_read_run_file(p, false, &why)) << "prefix " << frac << " was read as a finished run";
    EXPECT_TRUE(why.find("not a complete Talus run file") != std::string::npos ||
                why.find("damaged run file") != std::string::npos) << why;
  }
  accept_unsealed_run_files(false);
  // a well-formed HDF5 file without the 'complete' mark (written up to just before it)
  {
    H5::H5File f((d / "nomark.h5").string(), H5F_ACC_TRUNC);
    f.createGroup("runs").createGroup(r.run_id);
  }
  EXPECT_FALSE(try_read_run_file((d / "nomark.h5").string(), false, nullptr));
  EXPECT_FALSE(try_read_run_file((d / "missing.h5").string(), false, nullptr));
}

TEST(Store, RegenerateIgnoresTemporariesAndBrokenFiles) {
  fs::path d = scratch.fresh_dir("regen");
  StorePaths paths = StorePaths::of((d / "camp.h5").string());
  paths.create_dirs();
  RunRecord a = sample_record(10), b = sample_record(11), c = sample_record(12), e = sample_record(13);
  b.status = RunStatus::failed;
  b.result.outcome = "max_time";
  b.result.failure = "still moving at max_tff";
  write_run_file(paths.run_file(a.run_id), a);
  write_run_file(paths.run_file(b.run_id), b);
  // c: only a left-over temporary of an interrupted write (a complete file, but not in place)
  write_run_file(paths.run_file(c.run_id) + ".4242-0.tmp", c);
  // e: a truncated file at its final name (not produced by talus, but it must not count)
  write_run_file(paths.run_file(e.run_id), e);
  std::string all = slurp(paths.run_file(e.run_id));
  std::ofstream(paths.run_file(e.run_id), std::ios::binary | std::ios::trunc).write(all.data(), 1000);

  CampaignSpec camp = campaign_of({c, a, e, b});
  CollateReport rep = regenerate_store(paths, camp, compute_fits);
  EXPECT_EQ(rep.runs, 2);
  EXPECT_EQ(rep.pending, 2);
  EXPECT_EQ(rep.skipped.size(), 1u);
  EXPECT_FALSE(fs::exists(paths.store_tmp));
  EXPECT_FALSE(fs::exists(paths.run_file(e.run_id)));  // moved aside: its run runs again
  EXPECT_TRUE(fs::exists(paths.run_file(e.run_id) + ".corrupt"));

  StoreSummary s = read_store_summary(paths.store);
  EXPECT_EQ(s.name, "test-store");
  EXPECT_EQ(s.campaign_hash, camp.hash);
  EXPECT_EQ(s.campaign_text, camp.text);
  EXPECT_EQ(s.format_version, kStoreFormatVersion);
  ASSERT_EQ(s.rows.size(), 4u);  // campaign order
  EXPECT_EQ(s.rows[0].run_id, c.run_id);
  EXPECT_EQ(s.rows[0].status, RunStatus::pending);
  EXPECT_TRUE(std::isnan(s.rows[0].eta));
  EXPECT_EQ(s.rows[0].bo, c.engine.bo);
  EXPECT_EQ(s.rows[1].run_id, a.run_id);
  EXPECT_EQ(s.rows[1].status, RunStatus::done);
  EXPECT_TRUE(same_bits(s.rows[1].eta, a.result.eta));
  EXPECT_EQ(s.rows[1].steps, static_cast<int64_t>(a.result.steps));
  EXPECT_EQ(s.rows[2].status, RunStatus::pending);
  EXPECT_EQ(s.rows[3].status, RunStatus::failed);
  EXPECT_EQ(s.rows[3].failure, b.result.failure);
  ASSERT_EQ(s.fits.size(), 3u);
  for (const auto& f : s.fits) EXPECT_NE(f.status.find("not enough runs"), std::string::npos) << f.name;

  // the store's copy of a run is the run file's content
  {
    H5::H5File f(paths.store, H5F_ACC_RDONLY);
    EXPECT_EQ(f.openGroup("runs").getNumObjs(), 2u);
    H5::DataSet x = f.openDataSet("runs/" + a.run_id + "/deposit/x");
    H5::Attribute unit = x.openAttribute("unit");
    std::string u;
    unit.read(unit.getStrType(), u);
    EXPECT_EQ(u, "m");
  }
}

TEST(Store, RunsOutsideTheCampaignAreLeftOutButKept) {
  // The store belongs to one campaign text (docs/store.md, "A campaign that changed"): a run file of a
  // run the campaign does not have stays on disk, but not in /summary, /runs or the fits.
  fs::path d = scratch.fresh_dir("extra");
  StorePaths paths = StorePaths::of((d / "camp.h5").string());
  paths.create_dirs();
  RunRecord a = sample_record(20), old = sample_record(21);
  write_run_file(paths.run_file(a.run_id), a);
  write_run_file(paths.run_file(old.run_id), old);
  const CollateReport rep = regenerate_store(paths, campaign_of({a}), compute_fits);
  EXPECT_EQ(rep.outside, std::vector<std::string>{old.run_id});
  StoreSummary s = read_store_summary(paths.store);
  ASSERT_EQ(s.rows.size(), 1u);
  EXPECT_EQ(s.rows[0].run_id, a.run_id);
  EXPECT_TRUE(fs::exists(paths.run_file(old.run_id)));
  H5::H5File f(paths.store, H5F_ACC_RDONLY);
  EXPECT_EQ(f.openGroup("runs").getNumObjs(), 1u);
}

TEST(Store, StoreIdentityAndForeignFiles) {
  fs::path d = scratch.fresh_dir("identity");
  EXPECT_FALSE(read_store_identity((d / "none.h5").string()));
  std::ofstream((d / "junk.h5").string()) << "not hdf5";
  EXPECT_THROW(read_store_identity((d / "junk.h5").string()), StoreError);
  EXPECT_THROW(read_store_summary((d / "junk.h5").string()), StoreError);
}

TEST(Store, CsvHeaderStartsWithTheDocumentedColumnsInOrder) {
  std::string csv = format_rows({}, TableFormat::Csv);
  const std::string documented = "run_id,status,bo,a_target,a,particles,seed,L0,H0,L_inf,H_inf,eta,phi,eps_inf,steps,wall_s";
  EXPECT_EQ(csv.substr(0, documented.size() + 1), documented + ",");
  EXPECT_EQ(csv,
            documented + ",outcome,ended_by,settle_id,tau_ff,t_end,fragments,largest_fragment,bonds_made,bonds_broken,lost,"
                     "threads,engine_revision,energy_closure,failure\n");
}

TEST(Store, CsvRoundTripsNumbersAndQuotesText) {
  RunRecord r = sample_record(5);
  r.result.failure = "a, \"b\"";
  std::string csv = format_rows({summary_row(r)}, TableFormat::Csv);
  std::string line = csv.substr(csv.find('\n') + 1);
  EXPECT_NE(line.find("1.2345678901234567"), std::string::npos) << line;  // eta at %.17g
  EXPECT_NE(line.find("\"a, \"\"b\"\"\""), std::string::npos) << line;
}

// (How long it takes: bench/summary_read.cpp, beside the same rows read from the run files.)
TEST(Store, SummaryOfManyRunsReadsFast) {
  fs::path d = scratch.fresh_dir("many");
  StorePaths paths = StorePaths::of((d / "big.h5").string());
  paths.create_dirs();
  std::vector<RunRecord> recs;
  for (int i = 0; i < 300; ++i) {
    recs.push_back(sample_record(1000 + i, 200, 2000));
    write_run_file(paths.run_file(recs.back().run_id), recs.back());
  }
  regenerate_store(paths, campaign_of(recs), compute_fits);
  StoreSummary s = read_store_summary(paths.store);
  std::string table = format_rows(s.rows, TableFormat::Table);
  EXPECT_EQ(s.rows.size(), 300u);
  EXPECT_GT(table.size(), 300u * 50);
}

TEST(StateFile, DetectsDamageAndForeignIds) {
  StateFile st;
  st.kind = "checkpoint";
  st.id = "0123456789abcdef";
  st.wall_s = 3.25;
  st.simulation = std::string("\0sim\xff bytes", 11);
  st.recorder = "rec";
  std::string b = pack_state(st);
  std::string why;
  auto back = unpack_state(b, "checkpoint", st.id, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->simulation, st.simulation);
  EXPECT_EQ(back->recorder, st.recorder);
  EXPECT_EQ(back->wall_s, 3.25);
  EXPECT_FALSE(unpack_state(b, "settled", st.id, &why));
  EXPECT_FALSE(unpack_state(b, "checkpoint", "fedcba9876543210", &why));
  for (std::size_t cut : {std::size_t(0), std::size_t(5), b.size() / 2, b.size() - 1})
    EXPECT_FALSE(unpack_state(b.substr(0, cut), "checkpoint", st.id, &why)) << cut;
  std::string flipped = b;
  flipped[20] ^= 1;
  EXPECT_FALSE(unpack_state(flipped, "checkpoint", st.id, &why));
  EXPECT_NE(why.find("checksum"), std::string::npos);
}

TEST(Fits, ComputedFromTheRowsWhenThereAreEnough) {
  // Synthetic rows that follow the paper's laws exactly: the fits must give them back.
  std::vector<SummaryRow> rows;
  auto row = [](double bo, double a, double eta, double phi) {
    SummaryRow r;
    r.status = RunStatus::done;
    r.bo = bo;
    r.a_target = a;
    r.a = a;
    r.particles = 500;
    r.eta = eta;
    r.phi = phi;
    return r;
  };
  for (double a : {0.5, 1.0, 2.0, 2.5}) rows.push_back(row(0, a, 2.5 * a, 1.0));
  for (double a : {4.0, 8.0, 16.0}) rows.push_back(row(0, a, 3.6 * std::pow(a, 0.7), 1.0));
  const double a = 2.0, eta0 = 5.0;
  for (double phi : {0.05, 0.2, 0.4, 0.6, 0.8}) rows.push_back(row(50 * (1 - phi), a, eta0 * (0.4 + 0.6 * std::pow(phi, 3.2)), phi));
  rows.push_back(row(10, 2.0, 1.0, 0.5));
  rows.back().status = RunStatus::failed;  // failed and pending runs take no part
  rows.push_back(row(10, 2.0, 0.1, 0.01));
  rows.back().status = RunStatus::stable;  // nor does a column that stood (it never collapsed)
  auto fits = compute_fits(rows);
  ASSERT_EQ(fits.size(), 3u);
  auto value = [](const FitRecord& f, const std::string& k) {
    for (const auto& [n, v] : f.values)
      if (n == k) return v;
    return std::nan("");
  };
  EXPECT_EQ(fits[0].name, "eta0_low");
  EXPECT_EQ(fits[0].status, "ok");
  EXPECT_EQ(fits[0].runs, 4);
  EXPECT_NEAR(value(fits[0], "k"), 2.5, 1e-9);
  EXPECT_NEAR(value(fits[0], "n"), 1.0, 1e-9);
  EXPECT_EQ(fits[1].status, "ok");
  EXPECT_NEAR(value(fits[1], "k"), 3.6, 1e-9);
  EXPECT_NEAR(value(fits[1], "n"), 0.7, 1e-9);
  EXPECT_EQ(fits[2].status, "ok") << fits[2].status;
  EXPECT_EQ(fits[2].runs, 12);  // 5 brittle runs + the 7 Bo = 0 runs (Phi = 1, ratio 1); not the failed or stable one
  EXPECT_NEAR(value(fits[2], "alpha"), 0.4, 1e-6);
  EXPECT_NEAR(value(fits[2], "beta"), 0.6, 1e-6);
  EXPECT_NEAR(value(fits[2], "gamma"), 3.2, 1e-5);
  std::string text = format_fits(fits, TableFormat::Table);
  EXPECT_NE(text.find("alpha = 0.4"), std::string::npos) << text;
}

TEST(Fits, APowerLawNeedsARangeOfA) {
  // three seeds of one design point (a = 2.87 .. 2.90): an exponent from them is noise, so it is refused
  std::vector<SummaryRow> rows;
  for (double a : {2.875, 2.883, 2.896}) {
    SummaryRow r;
    r.status = RunStatus::done, r.bo = 0, r.a_target = 2.74, r.a = a, r.particles = 2000, r.eta = 5 + (a - 2.88) * 10;
    rows.push_back(r);
  }
  auto by_name = [](const std::vector<FitRecord>& fits, const std::string& n) {
    for (const auto& f : fits)
      if (f.name == n) return f;
    return FitRecord{};
  };
  const FitRecord narrow = by_name(compute_fits(rows), "eta0_low");
  EXPECT_NE(narrow.status.find("not enough spread in a"), std::string::npos) << narrow.status;
  // with a = 1 and 2 added the fit runs
  for (double a : {1.0, 2.0}) {
    SummaryRow r = rows[0];
    r.a = a, r.a_target = a, r.eta = 2.5 * a;
    rows.push_back(r);
  }
  EXPECT_EQ(by_name(compute_fits(rows), "eta0_low").status, "ok");
}

TEST(Store, ARunFileFromBeforeEngineRevisionsReadsAsRevisionOne) {
  // Run files written before commit 36daeb9 have no 'engine_revision': they were made by revision 1.
  fs::path d = scratch.fresh_dir("no_engine_revision");
  RunRecord r = sample_record(7);
  std::string path = (d / "run.h5").string();
  r.engine_revision = 1;  // not the default: the value read must be the value written
  write_run_file(path, r);
  EXPECT_EQ(read_run_file(path).engine_revision, 1);
  r.engine_revision = kEngineRevision;
  write_run_file(path, r);
  EXPECT_EQ(read_run_file(path).engine_revision, kEngineRevision);
  {
    H5::H5File f(path, H5F_ACC_RDWR);
    H5::Group g = f.openGroup("runs").openGroup(r.run_id);
    ASSERT_TRUE(g.attrExists("engine_revision"));
    g.removeAttr("engine_revision");
  }
  strip_seal(path);
  accept_unsealed_run_files(true);  // (--accept-unsealed: a file from before the seal)
  EXPECT_EQ(read_run_file(path).engine_revision, 1);
  accept_unsealed_run_files(false);
}
