#include "study/store/store.hpp"

#include <H5Cpp.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <ctime>
#include <limits>
#include <map>
#include <set>

#include "study/campaign/campaign_file.hpp"
#include "study/store/provenance.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/store/seal.hpp"
#include "study/store/snapshot_file.hpp"
#include "study/common/text.hpp"

namespace talus {

std::recursive_mutex& hdf5_mutex() {
  static std::recursive_mutex m;
  return m;
}

namespace {

using H5::PredType;

// ---- small HDF5 helpers (the C++ API, with the types Talus uses) -------------------------
// Strings are fixed-size (null-padded UTF-8, one byte for ""): variable-length strings live in
// HDF5's global heap, whose reader crashes on damaged bytes. Files before the format change
// (variable-length strings) are still read.
H5::StrType vlen_str() {
  H5::StrType t(PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}
H5::StrType fixed_str(std::size_t size) {
  H5::StrType t(PredType::C_S1, std::max<std::size_t>(1, size));
  t.setCset(H5T_CSET_UTF8);
  t.setStrpad(H5T_STR_NULLPAD);
  return t;
}
std::string unpad(const char* p, std::size_t n) {
  while (n > 0 && p[n - 1] == '\0') --n;
  return std::string(p, n);
}
const H5::DataSpace scalar_space() { return H5::DataSpace(H5S_SCALAR); }

// Every non-empty 1-D dataset is chunked with HDF5's Fletcher32 checksum: a reader without Talus
// (h5py) also gets an error, not a wrong number, from a damaged dataset.
H5::DSetCreatPropList checksummed(hsize_t n) {
  H5::DSetCreatPropList p;
  if (n == 0) return p;  // nothing to check (and a chunk cannot be empty)
  const hsize_t chunk = std::min<hsize_t>(n, 1u << 16);
  p.setChunk(1, &chunk);
  p.setFletcher32();
  return p;
}

void put_str(H5::H5Object& o, const std::string& name, const std::string& v) {
  H5::StrType t = fixed_str(v.size());
  H5::Attribute a = o.createAttribute(name, t, scalar_space());
  std::string padded = v;
  padded.resize(t.getSize(), '\0');
  a.write(t, padded.data());
}
void put_f64(H5::H5Object& o, const std::string& name, double v) {
  o.createAttribute(name, PredType::IEEE_F64LE, scalar_space()).write(PredType::NATIVE_DOUBLE, &v);
}
void put_i64(H5::H5Object& o, const std::string& name, int64_t v) {
  o.createAttribute(name, PredType::STD_I64LE, scalar_space()).write(PredType::NATIVE_INT64, &v);
}
void put_u64(H5::H5Object& o, const std::string& name, uint64_t v) {
  o.createAttribute(name, PredType::STD_U64LE, scalar_space()).write(PredType::NATIVE_UINT64, &v);
}
std::string get_str(const H5::H5Object& o, const std::string& name) {
  H5::Attribute a = o.openAttribute(name);
  H5::StrType t = a.getStrType();
  std::string v;
  if (t.isVariableStr()) {
    a.read(t, v);
    return v;
  }
  std::vector<char> buf(t.getSize());
  a.read(t, buf.data());
  return unpad(buf.data(), buf.size());
}
double get_f64(const H5::H5Object& o, const std::string& name) {
  double v = 0;
  o.openAttribute(name).read(PredType::NATIVE_DOUBLE, &v);
  return v;
}
int64_t get_i64(const H5::H5Object& o, const std::string& name) {
  int64_t v = 0;
  o.openAttribute(name).read(PredType::NATIVE_INT64, &v);
  return v;
}
uint64_t get_u64(const H5::H5Object& o, const std::string& name) {
  uint64_t v = 0;
  o.openAttribute(name).read(PredType::NATIVE_UINT64, &v);
  return v;
}

// talus_version, compiler, build_flags, host, written (study/store/provenance.hpp).
void put_provenance(H5::H5Object& o) {
  for (const auto& [name, value] : provenance_attributes()) put_str(o, name, value);
}

void describe(H5::DataSet& d, const std::string& unit, const std::string& description) {
  put_str(d, "unit", unit);
  put_str(d, "description", description);
}

template <class T>
void put_vec(H5::Group& g, const std::string& name, const std::vector<T>& v, const PredType& file,
             const PredType& mem, const std::string& unit, const std::string& description) {
  hsize_t n = v.size();
  H5::DataSpace space(1, &n);
  H5::DataSet d = g.createDataSet(name, file, space, checksummed(n));
  if (n > 0) d.write(v.data(), mem);
  describe(d, unit, description);
}
template <class T>
std::vector<T> get_vec(const H5::Group& g, const std::string& name, const PredType& mem) {
  H5::DataSet d = g.openDataSet(name);
  H5::DataSpace space = d.getSpace();
  if (space.getSimpleExtentNdims() != 1) throw StoreError("dataset " + name + " is not 1-D");
  hsize_t n = 0;
  space.getSimpleExtentDims(&n);
  std::vector<T> v(n);
  if (n > 0) d.read(v.data(), mem);
  return v;
}
void put_strings(H5::Group& g, const std::string& name, const std::vector<std::string>& v,
                 const std::string& unit, const std::string& description) {
  hsize_t n = v.size();
  std::size_t width = 1;
  for (const auto& s : v) width = std::max(width, s.size());
  H5::DataSpace space(1, &n);
  H5::StrType t = fixed_str(width);
  H5::DataSet d = g.createDataSet(name, t, space, checksummed(n));
  std::string buf(n * width, '\0');
  for (hsize_t i = 0; i < n; ++i) std::memcpy(&buf[i * width], v[i].data(), v[i].size());
  if (n > 0) d.write(buf.data(), t);
  describe(d, unit, description);
}
std::vector<std::string> get_strings(const H5::Group& g, const std::string& name) {
  H5::DataSet d = g.openDataSet(name);
  H5::DataSpace space = d.getSpace();
  if (space.getSimpleExtentNdims() != 1) throw StoreError("dataset " + name + " is not 1-D");
  hsize_t n = 0;
  space.getSimpleExtentDims(&n);
  std::vector<std::string> out(n);
  if (n == 0) return out;
  H5::StrType ft = d.getStrType();
  if (!ft.isVariableStr()) {
    const std::size_t width = ft.getSize();
    std::vector<char> buf(n * width);
    d.read(buf.data(), ft);
    for (hsize_t i = 0; i < n; ++i) out[i] = unpad(&buf[i * width], width);
    return out;
  }
  H5::StrType t = vlen_str();
  std::vector<char*> buf(n, nullptr);
  d.read(buf.data(), t);
  for (hsize_t i = 0; i < n; ++i) out[i] = buf[i] ? buf[i] : "";
  H5Dvlen_reclaim(t.getId(), space.getId(), H5P_DEFAULT, buf.data());
  return out;
}
void put_text(H5::H5File& f, const std::string& name, const std::string& text) {
  H5::StrType t = fixed_str(text.size());
  H5::DataSet d = f.createDataSet(name, t, scalar_space());
  std::string padded = text;
  padded.resize(t.getSize(), '\0');
  d.write(padded.data(), t);
  describe(d, "", "the campaign YAML file as given to `talus run`");
}
std::string get_text(const H5::H5File& f, const std::string& name) {
  H5::DataSet d = f.openDataSet(name);
  H5::StrType t = d.getStrType();
  std::string v;
  if (t.isVariableStr()) {
    d.read(v, t);
    return v;
  }
  std::vector<char> buf(t.getSize());
  d.read(buf.data(), t);
  return unpad(buf.data(), buf.size());
}

// An HDF5 file made in memory (the core driver, no backing file), with the seal's user block
// (study/store/seal.hpp). Its sealed image is then written with write_file_atomic: HDF5 never meets a
// failing write (a full disk made it crash), and the file on disk is whole, or absent, or old.
class MemoryFile {
 public:
  MemoryFile(const std::string& label, std::size_t increment) {
    H5::FileAccPropList fapl;
    // (The 1.8 format's checksummed object headers would serve readers without Talus, but HDF5 1.10
    // gives an image of such a file with a stale superblock checksum.)
    H5Pset_fapl_core(fapl.getId(), increment, 0);
    H5::FileCreatPropList fcpl;
    fcpl.setUserblock(kSealUserBlock);
    fcpl.setIstorek(1);  // small chunk indexes: most datasets are one chunk (the default sizes a node for 64)
    file_ = H5::H5File(label, H5F_ACC_TRUNC, fcpl, fapl);
  }
  H5::H5File& file() { return file_; }
  // The sealed bytes of the file; closes it.
  std::string sealed_image() {
    if (H5Fflush(file_.getId(), H5F_SCOPE_LOCAL) < 0) throw StoreError("cannot flush an in-memory HDF5 file");
    const ssize_t n = H5Fget_file_image(file_.getId(), nullptr, 0);
    if (n <= 0) throw StoreError("cannot take the image of an in-memory HDF5 file");
    std::string bytes(kSealUserBlock + static_cast<std::size_t>(n), '\0');
    if (H5Fget_file_image(file_.getId(), bytes.data() + kSealUserBlock, static_cast<std::size_t>(n)) != n)
      throw StoreError("cannot take the image of an in-memory HDF5 file");
    file_.close();
    seal(bytes);
    return bytes;
  }

 private:
  H5::H5File file_;
};

// ---- the fields of a run ------------------------------------------------------------------
struct RealSeries { const char* name; std::vector<double> TimeSeries::*m; const char* unit; const char* desc; };
struct IntSeries { const char* name; std::vector<int64_t> TimeSeries::*m; const char* unit; const char* desc; };
const RealSeries kRealSeries[] = {
    {"t", &TimeSeries::t, "s", "time since release (t = 0 when the right wall is removed)"},
    {"front", &TimeSeries::front, "m", "front x_f(t) of the main mass, from the left wall's inner face"},
    {"eps", &TimeSeries::eps, "1", "epsilon(t): volume of fine fragments (s = 1) / volume of all mobile particles"},
    {"kinetic", &TimeSeries::kinetic, "J", "kinetic energy (translation + rotation) of mobile particles"},
    {"potential", &TimeSeries::potential, "J", "potential energy m g z of mobile particles, z = 0 at the floor's top"},
    {"elastic", &TimeSeries::elastic, "J", "elastic energy of contacts (normal and tangential springs)"},
    {"bond", &TimeSeries::bond, "J", "potential energy C * gap of intact bonds"},
    {"dissipated", &TimeSeries::dissipated, "J", "energy dissipated by dashpots and Coulomb sliding since release"},
    {"broken", &TimeSeries::broken, "J", "bond potential released by broken bonds since release"},
    {"height", &TimeSeries::height, "m", "H(t): largest z + R over mobile particles, above the floor's top"},
    {"phi", &TimeSeries::phi, "1", "Phi(t) of the particles displaced so far (NaN while none is)"},
    {"displaced", &TimeSeries::displaced, "1", "volume fraction of mobile particles displaced > displaced_ratio R0"},
};
const IntSeries kIntSeries[] = {
    {"bonds_intact", &TimeSeries::bonds_intact, "1", "number of intact bonds"},
    {"fragments", &TimeSeries::fragments, "1", "number of bond-connected fragments (singletons included)"},
    {"largest_fragment", &TimeSeries::largest_fragment, "1", "particles in the largest fragment"},
};

struct RealScalar { const char* name; double RunResult::*m; };
struct IntScalar { const char* name; int64_t RunResult::*m; };
struct UIntScalar { const char* name; uint64_t RunResult::*m; };
const RealScalar kRealScalars[] = {
    {"L0", &RunResult::L0}, {"H0", &RunResult::H0}, {"a", &RunResult::a}, {"tau_ff", &RunResult::tau_ff},
    {"L_inf", &RunResult::L_inf}, {"H_inf", &RunResult::H_inf}, {"eta", &RunResult::eta},
    {"phi", &RunResult::phi}, {"eps_inf", &RunResult::eps_inf}, {"t_end", &RunResult::t_end},
    {"energy_initial", &RunResult::energy_initial}, {"energy_closure", &RunResult::energy_closure},
};
const IntScalar kIntScalars[] = {
    {"fragments", &RunResult::fragments}, {"largest_fragment", &RunResult::largest_fragment},
    {"bonds_made", &RunResult::bonds_made}, {"bonds_broken", &RunResult::bonds_broken}, {"lost", &RunResult::lost},
};
const UIntScalar kUIntScalars[] = {{"steps", &RunResult::steps}, {"settle_steps", &RunResult::settle_steps}};

void write_run_group(H5::Group& runs, const RunRecord& r) {
  H5::Group g = runs.createGroup(r.run_id);
  put_str(g, "status", status_word(r.status));
  put_str(g, "outcome", r.result.outcome);
  put_str(g, "failure", r.result.failure);
  put_str(g, "ended_by", r.result.ended_by);
  if (!r.result.rule_log.empty()) put_str(g, "rule_log", r.result.rule_log);
  put_f64(g, "wall_s", r.wall_s);
  put_i64(g, "threads", r.threads);
  put_i64(g, "engine_revision", r.engine_revision);
  put_str(g, "run_id", r.run_id);
  put_str(g, "settle_id", r.settle_id);
  put_provenance(g);  // copied into the store with the group: each run says what build ran it

  H5::Group params = g.createGroup("params");
  for (const auto& f : param_table()) {
    if (f.integer) put_i64(params, f.name, static_cast<int64_t>(f.get(r.engine)));
    else put_f64(params, f.name, f.get(r.engine));
  }
  for (const auto& f : analysis_param_table()) {
    if (f.integer) put_i64(params, f.name, static_cast<int64_t>(f.get(r.analysis)));
    else put_f64(params, f.name, f.get(r.analysis));
  }

  H5::Group scalars = g.createGroup("scalars");
  for (const auto& s : kRealScalars) put_f64(scalars, s.name, r.result.*s.m);
  for (const auto& s : kIntScalars) put_i64(scalars, s.name, r.result.*s.m);
  for (const auto& s : kUIntScalars) put_u64(scalars, s.name, r.result.*s.m);

  H5::Group series = g.createGroup("series");
  for (const auto& s : kRealSeries)
    put_vec(series, s.name, r.result.series.*s.m, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, s.unit, s.desc);
  for (const auto& s : kIntSeries)
    put_vec(series, s.name, r.result.series.*s.m, PredType::STD_I64LE, PredType::NATIVE_INT64, s.unit, s.desc);

  const Deposit& d = r.result.deposit;
  H5::Group dep = g.createGroup("deposit");
  const auto I32 = PredType::STD_I32LE, NI32 = PredType::NATIVE_INT32;
  const auto F64 = PredType::IEEE_F64LE, NF64 = PredType::NATIVE_DOUBLE;
  const auto U8 = PredType::STD_U8LE, NU8 = PredType::NATIVE_UINT8;
  put_vec(dep, "id", d.id, I32, NI32, "1", "permanent particle id (0..N-1), rows ordered by id");
  put_vec(dep, "x", d.x, F64, NF64, "m", "final x of the particle centre, from the left wall's inner face");
  put_vec(dep, "z", d.z, F64, NF64, "m", "final height of the particle centre above the floor's top");
  put_vec(dep, "radius", d.radius, F64, NF64, "m", "particle radius");
  put_vec(dep, "z0", d.z0, F64, NF64, "m", "height at release (stratigraphy)");
  put_vec(dep, "fragment", d.fragment, I32, NI32, "1", "label of the particle's fragment (0..n_fragments-1)");
  put_vec(dep, "fragment_size", d.fragment_size, I32, NI32, "1", "particles in the particle's fragment");
  put_vec(dep, "displaced", d.displaced, U8, NU8, "bool",
          "1 if the particle moved more than displaced_ratio * R0 since release");
  put_vec(dep, "main_mass", d.main_mass, U8, NU8, "bool", "1 if the particle belongs to the main (largest contact) cluster");

  write_cracks(g, r.result.cracks);  // when recorded (crack_dt_tff > 0)

  if (!r.profile.empty()) {  // where the wall time went (study/run/run_profile.hpp)
    H5::Group prof = g.createGroup("profile");
    std::vector<std::string> phase;
    std::vector<double> wall, core, steps;
    for (const auto& p : r.profile)
      phase.push_back(p.phase), wall.push_back(p.wall_s), core.push_back(p.core_s), steps.push_back(p.particle_steps);
    put_strings(prof, "phase", phase, "1", "phase of the run (docs/store.md, profile/)");
    put_vec(prof, "wall_s", wall, F64, NF64, "s", "wall-clock seconds of the phase, summed over every start of the run");
    put_vec(prof, "core_s", core, F64, NF64, "s", "core-seconds of the phase: wall seconds x the run's threads");
    put_vec(prof, "particle_steps", steps, F64, NF64, "1", "mobile grains x steps done in the phase");
  }

  H5::Group grain = g.createGroup("grain");
  put_vec(grain, "s", r.result.grain.s, F64, NF64, "1", "fragment sizes present among displaced particles, ascending");
  put_vec(grain, "F", r.result.grain.F, F64, NF64, "1",
          "volume fraction of displaced particles whose fragment size is <= s");
}

RunRecord read_run_group(const H5::Group& g, bool with_data) {
  RunRecord r;
  const std::string status = get_str(g, "status");
  const std::optional<RunStatus> st = status_of_word(status);
  if (!st || (!is_result(*st) && *st != RunStatus::failed))
    throw StoreError("run status '" + status + "' is none of done, stable, failed");
  r.status = *st;
  r.result.outcome = get_str(g, "outcome");
  r.result.failure = get_str(g, "failure");
  if (g.attrExists("ended_by")) r.result.ended_by = get_str(g, "ended_by");  // (from format 1.1)
  if (g.attrExists("rule_log")) r.result.rule_log = get_str(g, "rule_log");
  r.wall_s = get_f64(g, "wall_s");
  r.threads = static_cast<int>(get_i64(g, "threads"));
  // absent from files of format 1.0 and 1.1 (store.hpp): those runs were made by revision 1
  r.engine_revision = g.attrExists("engine_revision") ? static_cast<int>(get_i64(g, "engine_revision")) : 1;
  r.run_id = get_str(g, "run_id");
  r.settle_id = get_str(g, "settle_id");

  H5::Group params = g.openGroup("params");
  for (const auto& f : param_table())
    if (params.attrExists(f.name)) f.set(r.engine, get_f64(params, f.name));
  for (const auto& f : analysis_param_table())
    if (params.attrExists(f.name)) f.set(r.analysis, get_f64(params, f.name));

  H5::Group scalars = g.openGroup("scalars");
  for (const auto& s : kRealScalars) r.result.*s.m = get_f64(scalars, s.name);
  for (const auto& s : kIntScalars) r.result.*s.m = get_i64(scalars, s.name);
  for (const auto& s : kUIntScalars) r.result.*s.m = get_u64(scalars, s.name);
  if (g.nameExists("profile")) {  // absent from run files written before it
    H5::Group prof = g.openGroup("profile");
    const auto phase = get_strings(prof, "phase");
    const auto wall = get_vec<double>(prof, "wall_s", PredType::NATIVE_DOUBLE);
    const auto core = get_vec<double>(prof, "core_s", PredType::NATIVE_DOUBLE);
    const auto steps = get_vec<double>(prof, "particle_steps", PredType::NATIVE_DOUBLE);
    if (wall.size() != phase.size() || core.size() != phase.size() || steps.size() != phase.size())
      throw StoreError("profile/ datasets of unequal lengths");
    for (std::size_t i = 0; i < phase.size(); ++i) r.profile.push_back({phase[i], wall[i], core[i], steps[i]});
  }
  if (!with_data) return r;

  H5::Group series = g.openGroup("series");
  for (const auto& s : kRealSeries)  // (height, phi, displaced: absent from files of engine revision <= 4)
    if (series.nameExists(s.name)) r.result.series.*s.m = get_vec<double>(series, s.name, PredType::NATIVE_DOUBLE);
  for (const auto& s : kIntSeries) r.result.series.*s.m = get_vec<int64_t>(series, s.name, PredType::NATIVE_INT64);
  Deposit& d = r.result.deposit;
  H5::Group dep = g.openGroup("deposit");
  d.id = get_vec<int32_t>(dep, "id", PredType::NATIVE_INT32);
  d.x = get_vec<double>(dep, "x", PredType::NATIVE_DOUBLE);
  d.z = get_vec<double>(dep, "z", PredType::NATIVE_DOUBLE);
  d.radius = get_vec<double>(dep, "radius", PredType::NATIVE_DOUBLE);
  d.z0 = get_vec<double>(dep, "z0", PredType::NATIVE_DOUBLE);
  d.fragment = get_vec<int32_t>(dep, "fragment", PredType::NATIVE_INT32);
  d.fragment_size = get_vec<int32_t>(dep, "fragment_size", PredType::NATIVE_INT32);
  d.displaced = get_vec<uint8_t>(dep, "displaced", PredType::NATIVE_UINT8);
  d.main_mass = get_vec<uint8_t>(dep, "main_mass", PredType::NATIVE_UINT8);
  H5::Group grain = g.openGroup("grain");
  r.result.grain.s = get_vec<double>(grain, "s", PredType::NATIVE_DOUBLE);
  r.result.grain.F = get_vec<double>(grain, "F", PredType::NATIVE_DOUBLE);
  r.result.cracks = read_cracks(g);
  return r;
}


std::string h5_message(const H5::Exception& e) {
  std::string m = e.getDetailMsg();
  return m.empty() ? e.getFuncName() : m;
}

// Opens `path` read-only; returns its /runs/<id> group name after checking it is a complete run file.
std::string check_run_file(const H5::H5File& f) {
  if (!f.attrExists("complete") || get_i64(f, "complete") != 1) throw StoreError("no 'complete' mark");
  if (!f.attrExists("format_version")) throw StoreError("no format_version");
  int64_t v = get_i64(f, "format_version");
  if (v > kRunFileFormatVersion)
    throw StoreError("format_version " + std::to_string(v) + " is newer than this talus (" +
                     std::to_string(kRunFileFormatVersion) + ")");
  H5::Group runs = f.openGroup("runs");
  if (runs.getNumObjs() != 1) throw StoreError("expected exactly one group in /runs");
  return runs.getObjnameByIdx(0);
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void write_run_file(const std::string& path, const RunRecord& r) {
  std::string image;
  {
    std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
    H5::Exception::dontPrint();
    try {
      MemoryFile m(temp_path_for(path), 256 * 1024);
      H5::H5File& f = m.file();
      put_i64(f, "format_version", kRunFileFormatVersion);
      put_str(f, "kind", "run");
      put_provenance(f);
      {
        H5::Group runs = f.createGroup("runs");
        write_run_group(runs, r);
      }
      if (!r.result.snapshots.empty()) write_snapshots(f, r.result.snapshots, r.result.tau_ff, &r.result.cracks);
      put_i64(f, "complete", 1);  // last: a reader trusts only files carrying it
      image = m.sealed_image();
    } catch (const H5::Exception& e) {
      throw StoreError("cannot write run file " + path + ": " + h5_message(e));
    }
  }
  // The image is written beside `path` and renamed over it (kill_point "run_file_tmp" in between).
  write_file_atomic(path, image, "run_file_tmp");
  // The viewers' index of the snapshots, beside the run file (after it: it names what is there).
  write_xdmf_beside(path, snapshot_index_of(r.result.snapshots, r.result.tau_ff));
}

std::optional<RunRecord> try_read_run_file(const std::string& path, bool with_data, std::string* why,
                                           bool* not_a_result) {
  if (not_a_result) *not_a_result = false;
  try {
    return read_run_file(path, with_data);
  } catch (const NotAResult& e) {
    if (why) *why = e.what();
    if (not_a_result) *not_a_result = true;
    return std::nullopt;
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return std::nullopt;
  }
}

namespace {
std::atomic<bool> g_accept_unsealed{false};
std::mutex g_warned_mutex;
std::set<std::string> g_warned;  // unsealed files already warned of (once per file and process)
std::function<void(const std::string&)> g_warn_unsealed;  // (under g_warned_mutex)

bool is_run_id(const std::string& s) {
  return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

// "" when the run's id is the one of the parameters it stores, else why it is not a result.
std::string id_problem(const RunRecord& r, const std::string& group, const std::string& path) {
  RunSpec spec;
  spec.engine = r.engine;
  spec.analysis = r.analysis;
  const std::string id = run_id(spec);
  if (group != r.run_id)
    return path + ": its group /runs/" + group + " says run_id " + r.run_id + ": not a Talus run file";
  if (id != r.run_id)
    return path + ": says it is run " + r.run_id + ", but its parameters are those of run " + id +
           ": not a result of run " + r.run_id;
  const std::string stem = std::filesystem::path(path).stem().string();
  if (std::filesystem::path(path).extension() == ".h5" && is_run_id(stem) && stem != r.run_id)
    return path + ": holds run " + r.run_id + ", not run " + stem + " (a run file is named by its run id)";
  return "";
}
}  // namespace

void accept_unsealed_run_files(bool yes, std::function<void(const std::string&)> warn) {
  std::lock_guard<std::mutex> w(g_warned_mutex);
  g_accept_unsealed = yes;
  g_warn_unsealed = std::move(warn);
}
bool unsealed_run_files_accepted() { return g_accept_unsealed; }

RunRecord read_run_file(const std::string& path, bool with_data) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  if (!file_exists(path)) throw StoreError(path + ": no such file");
  const SealCheck seal = check_seal(path);  // before HDF5 reads a byte of it
  if (seal.state == SealState::Damaged) throw DamagedFile(path + ": damaged run file: " + seal.why);
  if (seal.state == SealState::Unsealed) {
    if (!g_accept_unsealed)
      throw UnsealedFile(path + ": not sealed (written before Talus sealed its files, or by another program), so "
                         "its numbers cannot be checked: not read as a result. --accept-unsealed reads it anyway");
    std::lock_guard<std::mutex> w(g_warned_mutex);
    if (g_warned.insert(path).second && g_warn_unsealed)
      g_warn_unsealed(path + " is not sealed: read because of --accept-unsealed, its numbers unchecked");
  }
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    std::string id;
    try {
      id = check_run_file(f);
    } catch (const StoreError& e) {
      throw StoreError(path + ": not a complete Talus run file (" + e.what() + ")");
    }
    H5::Group runs = f.openGroup("runs");
    RunRecord r = read_run_group(runs.openGroup(id), with_data);
    if (std::string why = id_problem(r, id, path); !why.empty()) throw NotAResult(why);
    return r;
  } catch (const H5::Exception& e) {
    throw StoreError(path + ": not a complete Talus run file (" + h5_message(e) + ")");
  }
}

// ---- summary ------------------------------------------------------------------------------
const std::vector<SummaryColumn>& summary_columns() {
  using C = SummaryColumn;
#define TXT(field, unit, desc)                                                                          \
  C{C::Text, #field, unit, desc, [](const SummaryRow& r) { return r.field; }, nullptr, nullptr,          \
    [](SummaryRow& r, const std::string& v) { r.field = v; }, nullptr, nullptr}
#define INT(field, unit, desc)                                                                          \
  C{C::Int, #field, unit, desc, nullptr, [](const SummaryRow& r) { return static_cast<int64_t>(r.field); }, \
    nullptr, nullptr, [](SummaryRow& r, int64_t v) { r.field = v; }, nullptr}
#define REAL(field, unit, desc)                                                                         \
  C{C::Real, #field, unit, desc, nullptr, nullptr, [](const SummaryRow& r) { return r.field; }, nullptr,  \
    nullptr, [](SummaryRow& r, double v) { r.field = v; }}
  static const std::vector<SummaryColumn> cols = {
      TXT(run_id, "", "run id: 16 hex digits of xxh64 of the canonical resolved parameters"),
      C{C::Text, "status", "", "done | stable (the column never failed) | failed | pending",
        [](const SummaryRow& r) { return std::string(status_word(r.status)); }, nullptr, nullptr,
        [](SummaryRow& r, const std::string& v) { r.status = status_of_word(v).value_or(RunStatus::failed); },
        nullptr, nullptr},
      REAL(bo, "1", "Bond number Bo = C / (m0 g)"),
      REAL(a_target, "1", "target aspect ratio (parameter a)"),
      REAL(a, "1", "measured aspect ratio H0 / L0 of the settled column"),
      INT(particles, "1", "N, mobile particles"),
      INT(seed, "1", "seed of the radius stream"),
      REAL(L0, "m", "inner width between the walls"),
      REAL(H0, "m", "settled height above the floor"),
      REAL(L_inf, "m", "final runout: front of the main mass from the left wall's inner face"),
      REAL(H_inf, "m", "final height of the deposit"),
      REAL(eta, "1", "normalised runout (L_inf - L0) / L0"),
      REAL(phi, "1", "degree of fragmentation Phi = A / A0"),
      REAL(eps_inf, "1", "final volume fraction of fine fragments"),
      INT(steps, "1", "collapse steps"),
      REAL(wall_s, "s", "wall-clock time of the run"),
      TXT(outcome, "", "engine outcome: at_rest, stable, max_time, unstable, lost_particles, settle_failed, ..."),
      TXT(ended_by, "", "rule that ended the collapse (docs/stop_rule.md): rest | settled | standing | hold; empty "
                        "when failed (older runs: standing_on_average too)"),
      TXT(settle_id, "", "id of the settled column (shared by runs that differ only after settling)"),
      REAL(tau_ff, "s", "free-fall time sqrt(H0 / 2g)"),
      REAL(t_end, "s", "simulated time at the end of the collapse"),
      INT(fragments, "1", "final number of fragments"),
      INT(largest_fragment, "1", "particles in the largest final fragment"),
      INT(bonds_made, "1", "bonds made at release"),
      INT(bonds_broken, "1", "bonds broken during the collapse"),
      INT(lost, "1", "particles lost off the floor's end"),
      INT(threads, "1", "threads of the run"),
      INT(engine_revision, "1", "engine revision the run ran under (docs/store.md; 1 = before the release spring fix)"),
      REAL(energy_closure, "1", "max relative error of the energy budget over the run"),
      TXT(failure, "", "cause and fix, when failed"),
  };
#undef TXT
#undef INT
#undef REAL
  return cols;
}

SummaryRow summary_row(const RunRecord& r) {
  SummaryRow s;
  const RunResult& x = r.result;
  s.run_id = r.run_id;
  s.status = r.status;
  s.bo = r.engine.bo;
  s.a_target = r.engine.a;
  s.a = x.a;
  s.particles = r.engine.particles;
  s.seed = r.engine.seed;
  s.L0 = x.L0;
  s.H0 = x.H0;
  s.L_inf = x.L_inf;
  s.H_inf = x.H_inf;
  s.eta = x.eta;
  s.phi = x.phi;
  s.eps_inf = x.eps_inf;
  s.steps = static_cast<int64_t>(x.steps);
  s.wall_s = r.wall_s;
  s.outcome = x.outcome;
  s.ended_by = x.ended_by;
  s.settle_id = r.settle_id;
  s.tau_ff = x.tau_ff;
  s.t_end = x.t_end;
  s.fragments = x.fragments;
  s.largest_fragment = x.largest_fragment;
  s.bonds_made = x.bonds_made;
  s.bonds_broken = x.bonds_broken;
  s.lost = x.lost;
  s.threads = r.threads;
  s.engine_revision = r.engine_revision;
  s.energy_closure = x.energy_closure;
  s.failure = x.failure;
  if (r.status == RunStatus::failed) blank_results_of_failed_run(s, s.a > 0);  // (also of files that hold 0 there)
  return s;
}

SummaryRow pending_row(const std::string& run_id, const std::string& settle_id, const Params& p) {
  SummaryRow s;
  s.run_id = run_id;
  s.status = RunStatus::pending;
  s.settle_id = settle_id;
  s.bo = p.bo;
  s.a_target = p.a;
  s.particles = p.particles;
  s.seed = p.seed;
  s.a = s.L0 = s.H0 = s.L_inf = s.H_inf = s.eta = s.phi = s.eps_inf = s.wall_s = kNaN;
  s.tau_ff = s.t_end = s.energy_closure = kNaN;
  return s;
}

namespace {

void write_summary(H5::Group& root, const std::vector<SummaryRow>& rows) {
  H5::Group g = root.createGroup("summary");
  std::string order;
  for (const auto& c : summary_columns()) {
    order += (order.empty() ? "" : ",") + c.name;
    switch (c.kind) {
      case SummaryColumn::Text: {
        std::vector<std::string> v;
        for (const auto& r : rows) v.push_back(c.text(r));
        put_strings(g, c.name, v, c.unit, c.description);
        break;
      }
      case SummaryColumn::Int: {
        std::vector<int64_t> v;
        for (const auto& r : rows) v.push_back(c.integer(r));
        put_vec(g, c.name, v, PredType::STD_I64LE, PredType::NATIVE_INT64, c.unit, c.description);
        break;
      }
      case SummaryColumn::Real: {
        std::vector<double> v;
        for (const auto& r : rows) v.push_back(c.real(r));
        put_vec(g, c.name, v, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, c.unit, c.description);
        break;
      }
    }
  }
  put_str(g, "columns", order);
  put_i64(g, "rows", static_cast<int64_t>(rows.size()));
}

std::vector<SummaryRow> read_summary_group(const H5::Group& g) {
  int64_t n = get_i64(g, "rows");
  std::vector<SummaryRow> rows(static_cast<std::size_t>(n));
  for (const auto& c : summary_columns()) {
    if (!g.nameExists(c.name)) continue;
    auto check = [&](std::size_t m) {
      if (m != rows.size()) throw StoreError("/summary/" + c.name + " has " + std::to_string(m) + " rows, not " +
                                             std::to_string(rows.size()));
    };
    switch (c.kind) {
      case SummaryColumn::Text: {
        auto v = get_strings(g, c.name);
        check(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) c.set_text(rows[i], v[i]);
        break;
      }
      case SummaryColumn::Int: {
        auto v = get_vec<int64_t>(g, c.name, PredType::NATIVE_INT64);
        check(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) c.set_int(rows[i], v[i]);
        break;
      }
      case SummaryColumn::Real: {
        auto v = get_vec<double>(g, c.name, PredType::NATIVE_DOUBLE);
        check(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) c.set_real(rows[i], v[i]);
        break;
      }
    }
  }
  if (!g.nameExists("engine_revision"))  // a /summary of format 1.0 or 1.1 runs: they were revision 1
    for (SummaryRow& r : rows)
      if (r.status != RunStatus::pending) r.engine_revision = 1;
  return rows;
}

void write_fits(H5::Group& root, const std::vector<FitRecord>& fits) {
  H5::Group g = root.createGroup("fits");
  for (const auto& f : fits) {
    H5::Group fg = g.createGroup(f.name);
    put_str(fg, "formula", f.formula);
    put_str(fg, "status", f.status);
    put_i64(fg, "runs", f.runs);
    std::string names;
    for (const auto& [k, v] : f.values) {
      put_f64(fg, k, v);
      names += (names.empty() ? "" : ",") + k;
    }
    put_str(fg, "parameters", names);
  }
}

std::vector<FitRecord> read_fits(const H5::Group& g) {
  std::vector<FitRecord> out;
  for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
    FitRecord f;
    f.name = g.getObjnameByIdx(i);
    H5::Group fg = g.openGroup(f.name);
    f.formula = get_str(fg, "formula");
    f.status = get_str(fg, "status");
    f.runs = get_i64(fg, "runs");
    std::string names = get_str(fg, "parameters");
    std::size_t pos = 0;
    while (!names.empty() && pos <= names.size()) {
      std::size_t comma = names.find(',', pos);
      std::string k = names.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      f.values.emplace_back(k, get_f64(fg, k));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

namespace {
// The seal of a store, checked before HDF5 reads it: a damaged store is refused with a message.
void check_store_seal(const std::string& store_path) {
  const SealCheck seal = check_seal(store_path);
  if (seal.state == SealState::Damaged) throw DamagedFile(store_path + " is damaged: " + seal.why);
}
}  // namespace

std::optional<std::pair<std::string, std::string>> read_store_identity(const std::string& store_path) {
  if (!file_exists(store_path)) return std::nullopt;
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  check_store_seal(store_path);
  try {
    H5::H5File f(store_path, H5F_ACC_RDONLY);
    if (!f.attrExists("name") || !f.attrExists("campaign_hash"))
      throw StoreError(store_path + " is an HDF5 file but not a Talus store (no 'name' attribute)");
    return std::make_pair(get_str(f, "name"), get_str(f, "campaign_hash"));
  } catch (const H5::Exception& e) {
    throw StoreError(store_path + " is not a Talus store (" + h5_message(e) + ")");
  }
}

StoreSummary read_store_summary(const std::string& store_path) {
  if (!file_exists(store_path)) throw StoreError(store_path + ": no such store");
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  check_store_seal(store_path);
  try {
    H5::H5File f(store_path, H5F_ACC_RDONLY);
    StoreSummary s;
    if (!f.attrExists("name")) throw StoreError(store_path + " is not a Talus store (no 'name' attribute)");
    s.name = get_str(f, "name");
    s.campaign_hash = get_str(f, "campaign_hash");
    s.format_version = static_cast<int>(get_i64(f, "format_version"));
    if (s.format_version > kStoreFormatVersion)
      throw StoreError(store_path + ": format_version " + std::to_string(s.format_version) +
                       " is newer than this talus (" + std::to_string(kStoreFormatVersion) + ")");
    s.campaign_text = get_text(f, "campaign_text");
    s.rows = read_summary_group(f.openGroup("summary"));
    s.fits = read_fits(f.openGroup("fits"));
    return s;
  } catch (const H5::Exception& e) {
    throw StoreError(store_path + " is not a readable Talus store (" + h5_message(e) + ")");
  }
}

std::vector<std::string> restore_run_files(const StorePaths& paths, const std::string& name, std::string* note) {
  std::vector<std::string> restored;
  if (!file_exists(paths.store)) return restored;
  const SealCheck seal = check_seal(paths.store);
  if (seal.state == SealState::Damaged) return restored;  // nothing in it can be trusted
  if (seal.state == SealState::Unsealed && !g_accept_unsealed) {
    if (note) *note = paths.store + " is not sealed: its runs without a run file are not restored from it (give "
                      "--accept-unsealed to restore them)";
    return restored;
  }
  std::vector<std::pair<std::string, std::string>> images;  // (run file, sealed bytes)
  {
    std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
    H5::Exception::dontPrint();
    try {
      H5::H5File f(paths.store, H5F_ACC_RDONLY);
      if (!f.attrExists("name") || get_str(f, "name") != name || !f.nameExists("runs")) return restored;
      H5::Group runs = f.openGroup("runs");
      for (hsize_t i = 0; i < runs.getNumObjs(); ++i) {
        const std::string id = runs.getObjnameByIdx(i);
        struct stat st;
        if (!is_run_id(id) || ::lstat(paths.run_file(id).c_str(), &st) == 0) continue;  // there (or something is)
        try {
          const RunRecord r = read_run_group(runs.openGroup(id), false);
          if (!id_problem(r, id, paths.run_file(id)).empty()) continue;  // not a result: not restored
          MemoryFile m(temp_path_for(paths.run_file(id)), 256 * 1024);
          H5::H5File& out = m.file();
          put_i64(out, "format_version", kRunFileFormatVersion);
          put_str(out, "kind", "run");
          put_provenance(out);
          put_str(out, "restored_from", paths.store);  // (the store holds no snapshots: the file has none)
          {
            H5::Group dst = out.createGroup("runs");
            const std::string from = "runs/" + id;
            if (H5Ocopy(f.getId(), from.c_str(), dst.getId(), id.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) continue;
          }
          put_i64(out, "complete", 1);
          images.emplace_back(paths.run_file(id), m.sealed_image());
        } catch (const H5::Exception&) {
        } catch (const StoreError&) {
        }
      }
    } catch (const H5::Exception&) {
      return restored;
    }
  }
  if (!images.empty()) make_dirs(paths.runs);
  for (const auto& [file, bytes] : images) {
    write_file_atomic(file, bytes);
    restored.push_back(std::filesystem::path(file).stem().string());
  }
  return restored;
}

namespace {

// The run files of a store that read whole, by run id: their rows and their files. The others go into the
// report's skipped list, moved aside (an unsealed one is left where it is).
struct ReadRuns {
  std::map<std::string, SummaryRow> row_of;
  std::map<std::string, std::string> file_of;
};

void set_aside_into(CollateReport& report, const std::string& path, const std::string& why) {
  const std::string aside = set_aside(path);
  report.skipped.push_back(why + (aside.empty() ? "" : "; moved to " + aside));
}

ReadRuns read_run_files(const StorePaths& paths, CollateReport& report) {
  ReadRuns runs;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string path = paths.runs + "/" + name, why;
    bool unsealed = false;
    auto rec = try_read_run_file(path, false, &why, &unsealed);
    if (!rec && unsealed) {  // not a result, but left where it is (--accept-unsealed reads an unsealed one)
      report.skipped.push_back(why);
      continue;
    }
    if (!rec) {
      set_aside_into(report, path, why);
      continue;
    }
    runs.file_of[rec->run_id] = path;
    runs.row_of[rec->run_id] = summary_row(*rec);
  }
  return runs;
}

// Every run of the campaign in order. A run file of a run the campaign does not have (an earlier text's,
// docs/store.md "A campaign that changed") stays on disk but out of the store: not in /runs, /summary or
// the fits; it is listed in the report.
std::vector<std::string> campaign_order(const CampaignSpec& campaign, const ReadRuns& runs, CollateReport& report) {
  std::vector<std::string> order;
  std::set<std::string> seen;
  for (const auto& run : campaign.runs)
    if (seen.insert(run.id).second) order.push_back(run.id);
  for (const auto& [id, row] : runs.row_of)
    if (!seen.count(id)) report.outside.push_back(id);
  return order;
}

// /runs/<id> of every run in `order` that has a run file, copied from it; a file whose data do not copy
// is moved aside and its run left pending (under the HDF5 lock).
void copy_run_groups(H5::H5File& out, const std::vector<std::string>& order, ReadRuns& runs, CollateReport& report) {
  H5::Group group = out.createGroup("runs");
  for (const auto& id : order) {
    auto f = runs.file_of.find(id);
    if (f == runs.file_of.end()) continue;
    bool copied = false;
    try {
      H5::H5File src(f->second, H5F_ACC_RDONLY);
      const std::string from = "runs/" + id;
      copied = H5Ocopy(src.getId(), from.c_str(), group.getId(), id.c_str(), H5P_DEFAULT, H5P_DEFAULT) >= 0;
    } catch (const H5::Exception&) {
    }
    if (!copied) {  // a file written before the seal, damaged past what was read of it
      if (H5Lexists(group.getId(), id.c_str(), H5P_DEFAULT) > 0) H5Ldelete(group.getId(), id.c_str(), H5P_DEFAULT);
      set_aside_into(report, f->second, f->second + ": damaged run file: its data do not read");
      runs.row_of.erase(id);
      continue;
    }
    ++report.runs;
    kill_point("store_copy");
  }
}

// The rows of /summary in campaign order: a run's row, or a pending row for a run without a run file.
std::vector<SummaryRow> summary_rows(const CampaignSpec& campaign, const std::vector<std::string>& order,
                                     const ReadRuns& runs, CollateReport& report) {
  std::vector<SummaryRow> rows;
  std::map<std::string, const RunSpec*> spec_of;
  for (const auto& run : campaign.runs) spec_of.emplace(run.id, &run);
  for (const auto& id : order) {
    auto it = runs.row_of.find(id);
    if (it != runs.row_of.end()) {
      rows.push_back(it->second);
    } else if (auto sp = spec_of.find(id); sp != spec_of.end()) {
      rows.push_back(pending_row(id, settle_id(*sp->second), sp->second->engine));
      ++report.pending;
    }
  }
  return rows;
}

}  // namespace

CollateReport regenerate_store(const StorePaths& paths, const CampaignSpec& campaign,
                               const std::function<std::vector<FitRecord>(const std::vector<SummaryRow>&)>& fits) {
  CollateReport report;
  std::string image;
  {
    std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
    H5::Exception::dontPrint();
    ReadRuns runs = read_run_files(paths, report);
    const std::vector<std::string> order = campaign_order(campaign, runs, report);
    try {
      MemoryFile m(temp_path_for(paths.store), 1 << 20);
      H5::H5File& out = m.file();
      put_str(out, "name", campaign.name);
      put_str(out, "campaign_hash", campaign.hash);
      put_i64(out, "format_version", kStoreFormatVersion);
      put_str(out, "kind", "store");
      put_provenance(out);
      put_text(out, "campaign_text", campaign.text);
      copy_run_groups(out, order, runs, report);
      const std::vector<SummaryRow> rows = summary_rows(campaign, order, runs, report);
      write_summary(out, rows);
      write_fits(out, fits(rows));
      image = m.sealed_image();
    } catch (const H5::Exception& e) {
      throw StoreError("cannot write store " + paths.store + ": " + h5_message(e));
    }
  }
  write_file_atomic(paths.store, image);
  return report;
}

}  // namespace talus
