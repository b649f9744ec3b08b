// Snapshots and the crack record through the real `talus` (docs/store.md, "Snapshots and cracks"): a tiny
// campaign with snapshots and cracks gives the same physics bits as without them; its run file holds the
// snapshots (not copied into the store), the crack record (copied) and an XDMF beside it; a run killed
// mid-collapse and resumed keeps the same snapshots and cracks bit for bit; the contact forces and stress of
// snapshot_fields leave every bit of the state as it was (h5diff); `talus export` writes XYZ and LAMMPS
// dumps that parse back to the snapshots' numbers, and refuses bad input with exit code 2.
#include <H5Cpp.h>
#include <signal.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/store/snapshot_file.hpp"
#include "study/store/store.hpp"
#include "scratch.hpp"
#include "same_bits.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::run_args;
using talus_test::run_talus;
using talus_test::same_bits;

namespace {

const talus_test::Scratch scratch("snapshots");

const std::string kPhysics = talus_test::tiny_campaign_head("snap-test", 60);
const char* kOutput =
    "  snapshots: 6\n"
    "  crack_dt_tff: 0.05\n";
const char* kFields = "  snapshot_fields: all\n";

// The campaign's one run, with or without the output keys.
struct Store : talus_test::CampaignDir {
  std::string run_file() const {
    StorePaths p = StorePaths::of(store.string());
    auto files = list_files(p.runs, ".h5");
    return files.size() == 1 ? p.runs + "/" + files[0] : "";
  }
};

Store fresh(const std::string& name, bool output, bool fields = false) {
  const std::string text =
      std::string(kPhysics) + (output ? kOutput : "") + (fields ? kFields : "") + "grid:\n  bo: [2]\n";
  return {talus_test::campaign_dir(scratch.fresh_dir(name), text, "snap-test.h5")};
}

void expect_same_snapshot(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.id, b.id);
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.z, b.z));
  EXPECT_TRUE(same_bits(a.vx, b.vx));
  EXPECT_TRUE(same_bits(a.vz, b.vz));
  EXPECT_TRUE(same_bits(a.omega, b.omega));
  EXPECT_TRUE(same_bits(a.radius, b.radius));
  EXPECT_TRUE(same_bits(a.z0, b.z0));
  EXPECT_EQ(a.fragment, b.fragment);
  EXPECT_EQ(a.fragment_size, b.fragment_size);
  EXPECT_EQ(a.bonds, b.bonds);
  EXPECT_TRUE(same_bits(a.contact_fx, b.contact_fx));
  EXPECT_TRUE(same_bits(a.contact_fz, b.contact_fz));
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_TRUE(same_bits(a.stress_xx, b.stress_xx));
  EXPECT_TRUE(same_bits(a.stress_xz, b.stress_xz));
  EXPECT_TRUE(same_bits(a.stress_zz, b.stress_zz));
}

// h5diff's verdict on object oa of file a against ob of file b: 0 the same, 1 different, else h5diff failed.
int h5diff(const std::string& a, const std::string& b, const std::string& oa, const std::string& ob) {
  const std::string cmd = "h5diff -q '" + a + "' '" + b + "' '" + oa + "' '" + ob + "' >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class Snapshots : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    with_ = new Store(fresh("with", true));
    plain_ = new Store(fresh("plain", false));
    fields_ = new Store(fresh("fields", true, true));
    rc_with_ = run_talus(run_args(*with_), with_->dir.string()).rc;
    rc_plain_ = run_talus(run_args(*plain_), plain_->dir.string()).rc;
    rc_fields_ = run_talus(run_args(*fields_), fields_->dir.string()).rc;
  }
  static void TearDownTestSuite() { delete with_, delete plain_, delete fields_; }
  static Store *with_, *plain_, *fields_;
  static int rc_with_, rc_plain_, rc_fields_;
};
Store *Snapshots::with_ = nullptr, *Snapshots::plain_ = nullptr, *Snapshots::fields_ = nullptr;
int Snapshots::rc_with_ = -1, Snapshots::rc_plain_ = -1, Snapshots::rc_fields_ = -1;

}  // namespace

TEST(SnapshotParams, OffTheyStayOutOfTheRunIdOnTheyChangeIt) {
  RunSpec r;
  const std::string c = r.canonical();
  EXPECT_EQ(c.find("snapshot"), std::string::npos) << c;
  EXPECT_EQ(c.find("crack_dt_tff"), std::string::npos) << c;
  // the text ends as it did before the output parameters existed: every old id is kept
  const std::string tail = "contact_gap_ratio=0\n";
  ASSERT_GE(c.size(), tail.size());
  EXPECT_EQ(c.substr(c.size() - tail.size()), tail);
  const std::string plain_id = run_id(r);
  r.analysis.snapshots = 5;
  EXPECT_NE(r.canonical().find("\nsnapshots=5\n"), std::string::npos);
  EXPECT_NE(run_id(r), plain_id);
  r.analysis.snapshots = 0;
  r.analysis.crack_dt_tff = 0.05;
  EXPECT_NE(r.canonical().find("\ncrack_dt_tff=0.050000000000000003\n"), std::string::npos);
  EXPECT_NE(run_id(r), plain_id);
  r.analysis.crack_dt_tff = 0;
  r.analysis.snapshots = 5;
  const std::string snap_id = run_id(r);
  r.analysis.snapshot_fields = kSnapshotStress;
  EXPECT_NE(r.canonical().find("\nsnapshot_fields=stress\n"), std::string::npos);  // by its word
  EXPECT_NE(run_id(r), snap_id);
}

// The contact forces and stress are evaluated from the state at each snapshot and change nothing: the run
// file of a run with them and that of the same run without them hold the same bits, group by group and
// dataset by dataset (h5diff), but for the new fields.
TEST_F(Snapshots, ForcesAndStressChangeNoBitOfTheState) {
  ASSERT_EQ(rc_with_, 0);
  ASSERT_EQ(rc_fields_, 0);
  if (std::system("h5diff --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "h5diff is not installed (hdf5-tools)";
  const std::string a = with_->run_file(), b = fields_->run_file();
  const RunRecord ra = read_run_file(a), rb = read_run_file(b);
  EXPECT_NE(ra.run_id, rb.run_id);  // an output parameter set: another run id
  for (const char* g : {"series", "deposit", "grain", "scalars", "cracks"})
    EXPECT_EQ(h5diff(a, b, "/runs/" + ra.run_id + "/" + g, "/runs/" + rb.run_id + "/" + g), 0) << g;
  const SnapshotIndex ia = read_snapshot_index(a), ib = read_snapshot_index(b);
  ASSERT_EQ(ia.t.size(), ib.t.size());
  EXPECT_FALSE(ia.contacts || ia.stress);
  EXPECT_TRUE(ib.contacts && ib.stress);
  EXPECT_EQ(h5diff(a, b, "/snapshots/t", "/snapshots/t"), 0);
  EXPECT_EQ(h5diff(a, b, "/snapshots/walls", "/snapshots/walls"), 0);
  for (std::size_t k = 0; k < ia.t.size(); ++k) {
    char g[48];
    std::snprintf(g, sizeof g, "/snapshots/%06zu/", k);
    for (const char* d : {"id", "position", "velocity", "omega", "radius", "z0", "fragment", "fragment_size", "bonds",
                          "bond_rows", "crack_rows", "crack_t"})
      EXPECT_EQ(h5diff(a, b, g + std::string(d), g + std::string(d)), 0) << g << d;
    const Snapshot s = read_snapshot(b, k);
    ASSERT_EQ(s.contacts.size(), s.id.size());
    ASSERT_EQ(s.stress_zz.size(), s.id.size());
    // a column under its own weight: the grains push on each other, most are in compression
    int64_t contacts = 0, compressed = 0;
    for (std::size_t i = 0; i < s.id.size(); ++i)
      contacts += s.contacts[i], compressed += s.stress_xx[i] + s.stress_zz[i] > 0;
    EXPECT_GT(contacts, int64_t(s.id.size())) << "snapshot " << k;
    EXPECT_GT(compressed, int64_t(s.id.size() / 2)) << "snapshot " << k;
  }
}

TEST_F(Snapshots, ChangeNoPhysicsBit) {
  ASSERT_EQ(rc_with_, 0);
  ASSERT_EQ(rc_plain_, 0);
  const RunRecord a = read_run_file(with_->run_file()), b = read_run_file(plain_->run_file());
  EXPECT_NE(a.run_id, b.run_id);  // output parameters set: another run id
  EXPECT_EQ(a.result.steps, b.result.steps);
  EXPECT_EQ(a.result.eta, b.result.eta);
  EXPECT_EQ(std::memcmp(&a.result.phi, &b.result.phi, sizeof(double)), 0);
  EXPECT_TRUE(same_bits(a.result.series.t, b.result.series.t));
  EXPECT_TRUE(same_bits(a.result.series.front, b.result.series.front));
  EXPECT_TRUE(same_bits(a.result.series.kinetic, b.result.series.kinetic));
  EXPECT_TRUE(same_bits(a.result.series.bonds_intact, b.result.series.bonds_intact));
  EXPECT_TRUE(same_bits(a.result.deposit.x, b.result.deposit.x));
  EXPECT_TRUE(same_bits(a.result.deposit.z, b.result.deposit.z));
  EXPECT_FALSE(b.result.cracks.recorded);
  EXPECT_FALSE(fs::exists(xdmf_path_for(plain_->run_file())));
}

TEST_F(Snapshots, RunFileHoldsSnapshotsCracksAndAnXdmfBesideIt) {
  ASSERT_EQ(rc_with_, 0);
  const std::string file = with_->run_file();
  const RunRecord r = read_run_file(file);
  const SnapshotIndex ix = read_snapshot_index(file);
  // about 6 (0.75 K .. 1.5 K, evenly spaced) and the final state
  EXPECT_GE(ix.t.size(), 5u);
  EXPECT_LE(ix.t.size(), 10u);
  EXPECT_EQ(ix.t.front(), 0.0);
  EXPECT_EQ(ix.t.back(), r.result.t_end);
  EXPECT_EQ(ix.step.back(), r.result.steps);
  for (int64_t n : ix.rows) EXPECT_EQ(n, 60);
  const Snapshot last = read_snapshot(file, ix.t.size() - 1);
  EXPECT_TRUE(same_bits(last.x, r.result.deposit.x));  // the final snapshot is the deposit
  EXPECT_TRUE(same_bits(last.z0, r.result.deposit.z0));
  EXPECT_EQ(last.fragment, r.result.deposit.fragment);
  // the crack record: every broken bond, once, with its time bracketed
  const CrackRecord& c = r.result.cracks;
  ASSERT_TRUE(c.recorded);
  EXPECT_GT(r.result.bonds_broken, 0);
  EXPECT_EQ(static_cast<int64_t>(c.t.size()), r.result.bonds_broken);
  EXPECT_EQ(c.bonds_at_release, r.result.bonds_made);
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    EXPECT_LT(c.a[i], c.b[i]);
    EXPECT_LT(c.t_intact[i], c.t[i]);
    EXPECT_LE(c.t[i], r.result.t_end);
  }
  // the XDMF names this run file's datasets by its file name
  const std::string xdmf = talus_test::slurp(xdmf_path_for(file));
  const std::string name = fs::path(file).filename().string();
  EXPECT_NE(xdmf.find(name + ":/snapshots/000000/position"), std::string::npos) << xdmf.substr(0, 800);
  EXPECT_NE(xdmf.find("CollectionType=\"Temporal\""), std::string::npos);
  // the store copies the run's group (cracks included) but leaves the snapshots in the run file
  H5::H5File store(with_->store.string(), H5F_ACC_RDONLY);
  EXPECT_FALSE(store.nameExists("snapshots"));
  EXPECT_TRUE(store.nameExists("runs/" + r.run_id + "/cracks"));
}

TEST_F(Snapshots, KilledMidCollapseResumesWithTheSameSnapshotsAndCracks) {
  ASSERT_EQ(rc_fields_, 0);
  Store s = fresh("killed", true, true);  // with the contact forces and stress, which the checkpoint keeps too
  for (const char* point : {"collapse_tick:4", "checkpoint_written:3"}) {
    auto r = run_talus(run_args(s), s.dir.string(), {std::string("TALUS_TEST_KILL=") + point});
    EXPECT_TRUE(r.signalled) << point << ": " << r.out << r.err;
  }
  auto r = run_talus(run_args(s), s.dir.string());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("resumed from its checkpoint"), std::string::npos) << r.out;
  const std::string a = fields_->run_file(), b = s.run_file();
  const SnapshotIndex ia = read_snapshot_index(a), ib = read_snapshot_index(b);
  ASSERT_EQ(ia.t.size(), ib.t.size());
  ASSERT_TRUE(ib.contacts && ib.stress);
  for (std::size_t k = 0; k < ia.t.size(); ++k) expect_same_snapshot(read_snapshot(a, k), read_snapshot(b, k));
  const CrackRecord ca = read_run_file(a).result.cracks, cb = read_run_file(b).result.cracks;
  EXPECT_TRUE(same_bits(ca.t, cb.t));
  EXPECT_TRUE(same_bits(ca.t_intact, cb.t_intact));
  EXPECT_EQ(ca.a, cb.a);
  EXPECT_EQ(ca.b, cb.b);
}

namespace {
std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}
}  // namespace

TEST_F(Snapshots, ExportWritesXyzAndLammpsThatParseBack) {
  ASSERT_EQ(rc_with_, 0);
  const std::string file = with_->run_file();
  const SnapshotIndex ix = read_snapshot_index(file);
  {  // every snapshot as extended XYZ
    const std::string out = (with_->dir / "all.xyz").string();
    auto r = run_talus({"export", file, "--format", "xyz", "--all", "--out", out});
    ASSERT_EQ(r.rc, 0) << r.err;
    std::ifstream in(out);
    std::size_t frames = 0;
    for (std::string line; std::getline(in, line);) {
      const std::size_t n = std::stoul(line);
      std::string comment;
      std::getline(in, comment);
      const Snapshot s = read_snapshot(file, frames);
      ASSERT_EQ(n, s.id.size());
      EXPECT_NE(comment.find("Properties=id:I:1:pos:R:3:velo:R:3:radius:R:1"), std::string::npos) << comment;
      char t[64];
      std::snprintf(t, sizeof t, "Time=%.17g ", s.t);
      EXPECT_NE(comment.find(t), std::string::npos) << comment;
      for (std::size_t i = 0; i < n; ++i) {
        std::getline(in, line);
        const auto w = split_words(line);
        ASSERT_EQ(w.size(), 14u) << line;
        EXPECT_EQ(std::stoi(w[0]), s.id[i]);
        EXPECT_EQ(std::strtod(w[1].c_str(), nullptr), s.x[i]);  // %.17g: the same double
        EXPECT_EQ(std::strtod(w[3].c_str(), nullptr), s.z[i]);
        EXPECT_EQ(std::strtod(w[4].c_str(), nullptr), s.vx[i]);
        EXPECT_EQ(std::strtod(w[7].c_str(), nullptr), s.radius[i]);
        EXPECT_EQ(std::stoi(w[11]), s.fragment_size[i]);
      }
      ++frames;
    }
    EXPECT_EQ(frames, ix.t.size());
  }
  {  // one snapshot as a LAMMPS dump
    const std::string out = (with_->dir / "one.dump").string();
    auto r = run_talus({"export", file, "-f", "lammps", "--snapshot", "2", "-o", out});
    ASSERT_EQ(r.rc, 0) << r.err;
    const Snapshot s = read_snapshot(file, 2);
    std::ifstream in(out);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "ITEM: TIME");  // before TIMESTEP, where LAMMPS's read_dump looks for it
    std::getline(in, line);
    EXPECT_EQ(std::strtod(line.c_str(), nullptr), s.t);
    std::getline(in, line);
    EXPECT_EQ(line, "ITEM: TIMESTEP");
    std::getline(in, line);
    EXPECT_EQ(std::stoull(line), s.step);
    while (std::getline(in, line) && line != "ITEM: NUMBER OF ATOMS") {}
    std::getline(in, line);
    ASSERT_EQ(std::stoul(line), s.id.size());
    while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {}
    const auto cols = split_words(line);
    ASSERT_GE(cols.size(), 11u);
    EXPECT_EQ(cols[2], "id");
    EXPECT_EQ(cols[4], "x");
    EXPECT_EQ(cols[10], "radius");
    for (std::size_t i = 0; i < s.id.size(); ++i) {
      std::getline(in, line);
      const auto w = split_words(line);
      ASSERT_EQ(w.size(), cols.size() - 2) << line;
      EXPECT_EQ(std::stoi(w[0]), s.id[i] + 1);  // LAMMPS ids start at 1
      EXPECT_EQ(std::strtod(w[2].c_str(), nullptr), s.x[i]);
      EXPECT_EQ(std::strtod(w[4].c_str(), nullptr), s.z[i]);
      EXPECT_EQ(std::strtod(w[8].c_str(), nullptr), s.radius[i]);
    }
    EXPECT_FALSE(std::getline(in, line));  // one frame only
  }
}

// A run with snapshot_fields: its export carries the fields as the last columns, which parse back to the
// run file's doubles (pressure and shear stress from the three components, as the run file's).
TEST_F(Snapshots, ExportAddsTheContactForcesAndStressColumns) {
  ASSERT_EQ(rc_fields_, 0);
  const std::string file = fields_->run_file();
  const Snapshot s = read_snapshot(file, 3);
  H5::H5File h5(file, H5F_ACC_RDONLY);
  std::vector<double> pressure(s.id.size()), shear(s.id.size());
  h5.openDataSet("snapshots/000003/pressure").read(pressure.data(), H5::PredType::NATIVE_DOUBLE);
  h5.openDataSet("snapshots/000003/shear_stress").read(shear.data(), H5::PredType::NATIVE_DOUBLE);
  for (const char* plane : {"xz", "xy"}) {
    const bool xy = plane[1] == 'y';
    const std::string xyz = (fields_->dir / (std::string(plane) + ".xyz")).string();
    const std::string dump = (fields_->dir / (std::string(plane) + ".dump")).string();
    ASSERT_EQ(run_talus({"export", file, "--snapshot", "3", "--plane", plane, "-o", xyz}).rc, 0);
    ASSERT_EQ(run_talus({"export", file, "-f", "lammps", "--snapshot", "3", "--plane", plane, "-o", dump}).rc, 0);
    std::ifstream in(xyz);
    std::string line, comment;
    std::getline(in, line), std::getline(in, comment);
    EXPECT_NE(comment.find(std::string("broken:I:1:contact_force:R:3:contacts:I:1:stress_xx:R:1:") +
                           (xy ? "stress_xy:R:1:stress_yy:R:1" : "stress_xz:R:1:stress_zz:R:1") +
                           ":pressure:R:1:shear_stress:R:1 "),
              std::string::npos) << comment;
    for (std::size_t i = 0; i < s.id.size(); ++i) {
      std::getline(in, line);
      const auto w = split_words(line);
      ASSERT_EQ(w.size(), 23u) << line;
      EXPECT_EQ(std::strtod(w[14].c_str(), nullptr), s.contact_fx[i]);
      EXPECT_EQ(std::strtod(w[xy ? 15 : 16].c_str(), nullptr), s.contact_fz[i]);
      EXPECT_EQ(std::strtod(w[xy ? 16 : 15].c_str(), nullptr), 0.0);
      EXPECT_EQ(std::stoi(w[17]), s.contacts[i]);
      EXPECT_EQ(std::strtod(w[18].c_str(), nullptr), s.stress_xx[i]);
      EXPECT_EQ(std::strtod(w[19].c_str(), nullptr), s.stress_xz[i]);
      EXPECT_EQ(std::strtod(w[20].c_str(), nullptr), s.stress_zz[i]);
      EXPECT_EQ(std::strtod(w[21].c_str(), nullptr), pressure[i]);
      EXPECT_EQ(std::strtod(w[22].c_str(), nullptr), shear[i]);
    }
    std::ifstream d(dump);
    while (std::getline(d, line) && line.rfind("ITEM: ATOMS", 0) != 0) {}
    EXPECT_NE(line.find(std::string(" broken contact_fx contact_fy contact_fz contacts stress_xx ") +
                        (xy ? "stress_xy stress_yy" : "stress_xz stress_zz") + " pressure shear_stress"),
              std::string::npos) << line;
    std::getline(d, line);
    const auto w = split_words(line);
    ASSERT_EQ(w.size(), 24u) << line;  // type is a column of the dump, not of the xyz
    EXPECT_EQ(std::strtod(w[23].c_str(), nullptr), shear[0]);
  }
}

TEST_F(Snapshots, ExportRefusesBadInputAndWritesNothing) {
  ASSERT_EQ(rc_with_, 0);
  ASSERT_EQ(rc_plain_, 0);
  const std::string file = with_->run_file();
  const std::string before = talus_test::slurp(file);
  auto none = run_talus({"export", plain_->run_file(), "-o", (plain_->dir / "x.xyz").string()});
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.err.find("has no snapshots"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(plain_->dir / "x.xyz"));
  auto range = run_talus({"export", file, "--snapshot", "99", "-o", (with_->dir / "y.xyz").string()});
  EXPECT_EQ(range.rc, 2);
  EXPECT_NE(range.err.find("not 99"), std::string::npos) << range.err;
  EXPECT_FALSE(fs::exists(with_->dir / "y.xyz"));
  auto self = run_talus({"export", file, "-o", file});
  EXPECT_EQ(self.rc, 2);
  EXPECT_NE(self.err.find("the run file itself"), std::string::npos) << self.err;
  EXPECT_EQ(talus_test::slurp(file), before);
  {  // an existing output is kept unless --force
    const std::string out = (with_->dir / "kept.xyz").string();
    std::ofstream(out) << "mine\n";
    auto again = run_talus({"export", file, "-o", out});
    EXPECT_EQ(again.rc, 2);
    EXPECT_NE(again.err.find(out + " exists: give --force"), std::string::npos) << again.err;
    EXPECT_EQ(talus_test::slurp(out), "mine\n");
    auto forced = run_talus({"export", file, "-o", out, "--force"});
    EXPECT_EQ(forced.rc, 0) << forced.err;
    EXPECT_NE(talus_test::slurp(out), "mine\n");
  }
  auto missing = run_talus({"export", (with_->dir / "nope.h5").string()});
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
  // output parameters that cannot go together, or a word that is not one: refused before any work
  const struct {
    std::vector<std::string> sets;
    const char* says;
  } refused[] = {
      {{"snapshots=3", "snapshot_every_tff=1"}, "not both"},
      {{"snapshot_fields=stress"}, "set snapshots or snapshot_every_tff too"},
      {{"snapshots=3", "snapshot_fields=stresses"}, "state, contacts, stress or all"},
  };
  for (const auto& c : refused) {
    const std::string out = (with_->dir / "refused.h5").string();
    std::vector<std::string> args = {"simulate", "--out", out};
    for (const std::string& kv : c.sets) args.push_back("--set"), args.push_back(kv);
    auto r = run_talus(args);
    EXPECT_EQ(r.rc, 2) << c.says;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(SnapshotParams, ShippedCampaignsRecordNoSnapshotsNorCracks) {
  const fs::path dir = fs::path(TALUS_SOURCE_DIR) / "campaigns";
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const CampaignSpec c = load_campaign(e.path().string());
    for (const RunSpec& r : c.runs) EXPECT_FALSE(r.analysis.captures()) << e.path() << " " << r.label;
  }
  EXPECT_GE(files, 3);
}
