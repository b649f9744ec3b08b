// Damaged files (docs/store.md "Checksums"): a tiny real campaign (N = 100, two runs, tiny_campaign.hpp); then
// bytes of its store and of a run file are flipped at many offsets (every metadata-ish early offset in
// steps, and random ones from a fixed seed) and `talus status`, `summary`, `collate` and `run` are run
// on each. Each must give the right answer or say that the file is damaged (exit code != 0 and a
// message): never a crash (a signal), never a wrong number, and a damaged run file is rerun.
#include <fcntl.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "study/store/seal.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::Exec;
using talus_test::run_talus;
using talus_test::physics_csv;
using talus_test::slurp;
using talus_test::write_bytes;

namespace {

const talus_test::Scratch scratch("damage");

const std::vector<std::string> kRun = talus_test::tiny_run_args();

// The campaign, run once for the whole file, and what the commands say of it.
struct Reference {
  fs::path dir;
  std::string store_bytes, summary_csv, status_out;
  std::string run_id;      // the run whose file the tests damage
  std::string run_bytes;   // its run file
  StoreSummary summary;
};

const Reference& ref() {
  static const Reference r = [] {
    Reference x;
    x.dir = talus_test::tiny_campaign_done();
    x.store_bytes = slurp((x.dir / "s.h5").string());
    x.summary_csv = run_talus({"summary", "s.h5", "--format", "csv"}, x.dir.string()).out;
    x.status_out = run_talus({"status", "s.h5"}, x.dir.string()).out;
    x.summary = read_store_summary((x.dir / "s.h5").string());
    EXPECT_EQ(x.summary.rows.size(), 2u);
    if (!x.summary.rows.empty()) {
      x.run_id = x.summary.rows[0].run_id;
      x.run_bytes = slurp((x.dir / "s.d" / "runs" / (x.run_id + ".h5")).string());
    }
    return x;
  }();
  return r;
}

// A copy of the reference campaign's folder (campaign, store, run files, settled column).
fs::path copy_of_ref(const std::string& name) {
  const fs::path d = scratch.fresh_dir(name);
  for (const auto& e : fs::directory_iterator(ref().dir))
    if (e.path().filename() != "done") fs::copy(e.path(), d / e.path().filename(), fs::copy_options::recursive);
  return d;
}

std::string flipped(std::string bytes, std::size_t offset, std::size_t n = 16) {
  for (std::size_t i = offset; i < offset + n && i < bytes.size(); ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0xff);
  return bytes;
}

// Offsets to damage in a file of `size` bytes: the seal, then every `step` bytes through the first
// 4 KB after it (superblock, root group, object headers: the metadata HDF5 parses first), then
// `random` more anywhere, from a fixed seed.
std::vector<std::size_t> offsets(std::size_t size, std::size_t step, int random) {
  std::vector<std::size_t> o = {0, 8};
  for (std::size_t k = kSealUserBlock; k < std::min(size, kSealUserBlock + 4096); k += step) o.push_back(k);
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<std::size_t> u(0, size - 1);
  for (int i = 0; i < random; ++i) o.push_back(u(rng));
  o.push_back(size - 100);  // near the end (the last datasets)
  return o;
}

std::string ref_physics_csv() {
  auto rows = ref().summary.rows;
  for (auto& r : rows) r.wall_s = 0;
  return format_rows(rows, TableFormat::Csv);
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST(Damage, EveryFlipOfTheStoreOrARunFileIsCaughtByItsSeal) {
  // In process, at many offsets: the readers refuse the file (DamagedFile), before HDF5 reads it.
  const fs::path d = scratch.fresh_dir("inproc");
  const fs::path store = d / "s.h5", run = d / "r.h5";
  for (std::size_t off : offsets(ref().store_bytes.size(), 16, 300)) {
    write_bytes(store, flipped(ref().store_bytes, off, 1));
    EXPECT_THROW(read_store_summary(store.string()), DamagedFile) << "store offset " << off;
    EXPECT_THROW(read_store_identity(store.string()), DamagedFile) << "store offset " << off;
  }
  for (std::size_t off : offsets(ref().run_bytes.size(), 16, 300)) {
    write_bytes(run, flipped(ref().run_bytes, off, 1));
    std::string why;
    EXPECT_FALSE(try_read_run_file(run.string(), false, &why)) << "run file offset " << off;
    EXPECT_TRUE(has(why, "damaged run file")) << why;
  }
  write_bytes(run, ref().run_bytes);  // and the intact file reads
  EXPECT_EQ(read_run_file(run.string()).result.eta, ref().summary.rows[0].eta);
}

TEST(Damage, FuzzedStoreIsRefusedByReadersAndRebuiltByCollateAndRun) {
  const fs::path d = copy_of_ref("fuzz_store");
  const fs::path store = d / "s.h5";
  const auto where = offsets(ref().store_bytes.size(), 512, 6);
  for (std::size_t i = 0; i < where.size(); ++i) {
    const std::size_t off = where[i];
    SCOPED_TRACE("16 bytes flipped at offset " + std::to_string(off) + " of the store");
    write_bytes(store, flipped(ref().store_bytes, off));
    Exec sum = run_talus({"summary", "s.h5", "--format", "csv"}, d.string());
    EXPECT_FALSE(sum.signalled);
    EXPECT_EQ(sum.rc, 2) << sum.out;
    EXPECT_TRUE(has(sum.err, "s.h5 is damaged") && has(sum.err, "talus collate s.h5")) << sum.err;
    EXPECT_FALSE(has(sum.out, ref().run_id)) << "a damaged store printed rows:\n" << sum.out;

    Exec st = run_talus({"status", "s.h5"}, d.string());
    EXPECT_FALSE(st.signalled);
    EXPECT_EQ(st.rc, 1);
    EXPECT_EQ(st.out, ref().status_out);  // the run files are the truth, and they are intact
    EXPECT_TRUE(has(st.err, "is damaged")) << st.err;

    // every third offset `talus run` meets the damaged store, the others `talus collate`
    Exec fix = i % 3 == 0 ? run_talus(kRun, d.string()) : run_talus({"collate", "s.h5"}, d.string());
    EXPECT_FALSE(fix.signalled);
    EXPECT_EQ(fix.rc, 0) << fix.out << fix.err;
    EXPECT_EQ(format_rows(read_store_summary(store.string()).rows, TableFormat::Csv), ref().summary_csv);
  }
}

TEST(Damage, FuzzedRunFileIsNeverDoneAndIsRunAgain) {
  const fs::path d = copy_of_ref("fuzz_run");
  const fs::path runs = d / "s.d" / "runs", file = runs / (ref().run_id + ".h5");
  const auto where = offsets(ref().run_bytes.size(), 512, 6);
  for (std::size_t off : where) {
    SCOPED_TRACE("16 bytes flipped at offset " + std::to_string(off) + " of run file " + file.string());
    for (const auto& e : fs::directory_iterator(runs))
      if (e.path().extension() != ".h5") fs::remove(e.path());  // the .corrupt of the last round
    write_bytes(d / "s.h5", ref().store_bytes);
    write_bytes(file, flipped(ref().run_bytes, off));

    Exec st = run_talus({"status", "s.h5"}, d.string());
    EXPECT_FALSE(st.signalled);
    EXPECT_EQ(st.rc, 1);
    // (the tiny campaign's Bo = 5 column stands: `stable` under engine revision 5's stop rule)
    EXPECT_TRUE(has(st.out, "2 runs: 0 done, 1 stable, 0 failed, 0 running, 1 pending")) << st.out;
    EXPECT_TRUE(has(st.err, "damaged run file")) << st.err;

    if (off == where.front()) {  // (summary reads only the store, a good copy: once is enough)
      Exec sum = run_talus({"summary", "s.h5", "--format", "csv"}, d.string());
      EXPECT_EQ(sum.rc, 0);
      EXPECT_EQ(sum.out, ref().summary_csv);
    }

    Exec col = run_talus({"collate", "s.h5"}, d.string());
    EXPECT_FALSE(col.signalled);
    EXPECT_EQ(col.rc, 1) << col.out;
    EXPECT_TRUE(has(col.err, "damaged run file") && has(col.err, ".corrupt")) << col.err;
    EXPECT_FALSE(fs::exists(file));
    StoreSummary s = read_store_summary((d / "s.h5").string());
    ASSERT_EQ(s.rows.size(), 2u);
    EXPECT_EQ(s.rows[0].status, RunStatus::pending);  // no number of the damaged file entered the store
    EXPECT_TRUE(std::isnan(s.rows[0].eta));
    EXPECT_EQ(format_rows({s.rows[1]}, TableFormat::Csv), format_rows({ref().summary.rows[1]}, TableFormat::Csv));
  }
  // and `talus run` runs the lost run again: the same bits as the first time
  Exec run = run_talus(kRun, d.string());
  EXPECT_EQ(run.rc, 0) << run.out << run.err;
  EXPECT_EQ(physics_csv(d / "s.h5"), ref_physics_csv());
}

TEST(Damage, RunReplacesADamagedRunFileInsteadOfStopping) {
  // Flipped bytes in the middle (the deposit's data) and near the end (the grain-size curve): `talus run`
  // moves the file aside, runs its run again and ends with exit 0 and the right numbers.
  for (std::size_t off : {ref().run_bytes.size() / 2, ref().run_bytes.size() - 64}) {
    SCOPED_TRACE("offset " + std::to_string(off));
    const fs::path d = copy_of_ref("rerun");
    const fs::path file = d / "s.d" / "runs" / (ref().run_id + ".h5");
    write_bytes(file, flipped(ref().run_bytes, off));
    Exec run = run_talus(kRun, d.string());
    EXPECT_FALSE(run.signalled);
    EXPECT_EQ(run.rc, 0) << run.out << run.err;
    EXPECT_TRUE(has(run.err, "damaged run file") && has(run.err, "the run will run again")) << run.err;
    EXPECT_TRUE(has(run.out, "1 finished before, 1 to run")) << run.out;
    EXPECT_TRUE(fs::exists(file.string() + ".corrupt"));
    EXPECT_EQ(physics_csv(d / "s.h5"), ref_physics_csv());
  }
}

TEST(Damage, OneFlippedBitOfSummaryEtaIsNeverPrinted) {
  // The 8 bytes of the first run's eta, wherever they are in the store (/summary/eta, its run's scalars):
  // one bit flipped in any of them, and `talus summary` refuses the store instead of printing eta.
  const double eta = ref().summary.rows[0].eta;
  char pattern[8];
  std::memcpy(pattern, &eta, 8);
  const std::string& all = ref().store_bytes;
  std::vector<std::size_t> at;
  for (std::size_t p = all.find(std::string(pattern, 8)); p != std::string::npos; p = all.find(std::string(pattern, 8), p + 1))
    at.push_back(p);
  ASSERT_GE(at.size(), 2u) << "eta is in /summary/eta and in the run's scalars";
  const fs::path d = copy_of_ref("eta_bit");
  char wrong[32];
  for (std::size_t p : at) {
    std::string b = all;
    b[p] = static_cast<char>(b[p] ^ 1);  // the lowest bit of the mantissa: eta off by one ulp
    double off_eta;
    std::memcpy(&off_eta, b.data() + p, 8);
    std::snprintf(wrong, sizeof wrong, "%.17g", off_eta);
    write_bytes(d / "s.h5", b);
    Exec sum = run_talus({"summary", "s.h5", "--format", "csv"}, d.string());
    EXPECT_EQ(sum.rc, 2) << "offset " << p;
    EXPECT_FALSE(has(sum.out, wrong)) << sum.out;
    EXPECT_TRUE(has(sum.err, "checksum mismatch")) << sum.err;
  }
  EXPECT_EQ(run_talus({"collate", "s.h5"}, d.string()).rc, 0);
  EXPECT_EQ(run_talus({"summary", "s.h5", "--format", "csv"}, d.string()).out, ref().summary_csv);
}

TEST(Damage, FletcherGuardsTheDatasetsForReadersWithoutTalus) {
  // h5py and the like do not check the seal; every dataset also carries HDF5's Fletcher32, so a flipped
  // bit of /summary/eta is an HDF5 read error there too, never a wrong number.
  const double eta = ref().summary.rows[0].eta;
  const std::string pattern(reinterpret_cast<const char*>(&eta), 8);
  const std::string plain = ref().store_bytes.substr(kSealUserBlock);  // HDF5 without the seal's block
  const fs::path f = scratch.fresh_dir("fletcher") / "plain.h5";
  int refused = 0;
  for (std::size_t p = plain.find(pattern); p != std::string::npos; p = plain.find(pattern, p + 1)) {
    std::string b = plain;
    b[p] = static_cast<char>(b[p] ^ 1);
    write_bytes(f, b);
    H5::Exception::dontPrint();
    try {
      H5::H5File h(f.string(), H5F_ACC_RDONLY);
      H5::DataSet e = h.openDataSet("/summary/eta");
      std::vector<double> v(2);
      e.read(v.data(), H5::PredType::NATIVE_DOUBLE);
      EXPECT_EQ(std::memcmp(&v[0], &eta, 8), 0) << "a wrong eta read without an error";  // (the bit was elsewhere)
    } catch (const H5::Exception&) {
      ++refused;
    }
  }
  EXPECT_GE(refused, 1);
}

TEST(Damage, SubmitTakesADamagedStoreOfItsCampaignForItsCollateToRebuild) {
  const fs::path d = copy_of_ref("submit");
  write_bytes(d / "s.h5", flipped(ref().store_bytes, 600));
  Exec dry = run_talus({"submit", "c.yaml", "--store", "s.h5", "--dry-run"}, d.string(), {"PATH=/nonexistent-talus-test"});
  EXPECT_FALSE(dry.signalled);
  EXPECT_EQ(dry.rc, 0) << dry.out << dry.err;
  // another campaign's text copied into its folder does not make it another's: its run files are c's
  std::ofstream(d / "s.d" / "campaign.yaml") << "name: another\nruns: [{}]\n";
  Exec copied = run_talus({"submit", "c.yaml", "--store", "s.h5", "--dry-run"}, d.string(),
                          {"PATH=/nonexistent-talus-test"});
  EXPECT_EQ(copied.rc, 0) << copied.out << copied.err;
  // a damaged store whose folder holds run files of another campaign only is refused
  std::ofstream(d / "other.yaml") << "name: another\nruns: [{}]\n";
  Exec other = run_talus({"submit", "other.yaml", "--store", "s.h5", "--dry-run"}, d.string(),
                         {"PATH=/nonexistent-talus-test"});
  EXPECT_EQ(other.rc, 2) << other.out << other.err;
  EXPECT_TRUE(has(other.err, "is damaged")) << other.err;
  EXPECT_TRUE(has(other.err, "holds run files, none of them of campaign 'another'")) << other.err;
}

// Without its campaign.yaml, a damaged store is this campaign's when its folder holds this campaign's
// run files: `talus submit` judges it as `talus run` does (study/store/store_owner.cpp), and refuses it only
// when nothing tells whose it is.
TEST(Damage, SubmitJudgesADamagedStoreWithoutItsCampaignTextByItsRunFiles) {
  const fs::path d = copy_of_ref("submit-no-text");
  write_bytes(d / "s.h5", flipped(ref().store_bytes, 600));
  fs::remove(d / "s.d" / "campaign.yaml");
  Exec kept = run_talus({"submit", "c.yaml", "--store", "s.h5", "--dry-run"}, d.string(), {"PATH=/nonexistent-talus-test"});
  EXPECT_EQ(kept.rc, 0) << kept.out << kept.err;
  // (the dry run wrote the campaign text and the job scripts: take them away again)
  for (const char* leftover : {"campaign.yaml", "slurm", "runs"}) fs::remove_all(d / "s.d" / leftover);
  Exec orphan = run_talus({"submit", "c.yaml", "--store", "s.h5", "--dry-run"}, d.string(),
                          {"PATH=/nonexistent-talus-test"});
  EXPECT_EQ(orphan.rc, 2) << orphan.out << orphan.err;
  EXPECT_TRUE(has(orphan.err, "nor run files")) << orphan.err;
  EXPECT_FALSE(fs::exists(d / "s.d" / "slurm")) << "a refused submission wrote its scripts";
}
