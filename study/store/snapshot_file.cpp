#include "study/store/snapshot_file.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <map>
#include <filesystem>

#include "engine/grain_stress.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/seal.hpp"
#include "study/store/store.hpp"

namespace talus {

namespace {

using H5::PredType;

std::string snapshot_name(std::size_t k) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

void put_attr_str(H5::H5Object& o, const std::string& name, const std::string& v) {
  H5::StrType t(PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR)).write(t, v);
}
template <class T>
void put_attr(H5::H5Object& o, const std::string& name, const T& v, const PredType& file, const PredType& mem) {
  o.createAttribute(name, file, H5::DataSpace(H5S_SCALAR)).write(mem, &v);
}

// A chunked, shuffled, deflated dataset of rows x cols (cols = 1: 1-D), with unit and description.
template <class T>
void put_data(H5::Group& g, const std::string& name, const T* data, hsize_t rows, hsize_t cols, const PredType& file,
              const PredType& mem, const std::string& unit, const std::string& description) {
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, cols};
  H5::DataSpace space(rank, dims);
  H5::DSetCreatPropList plist;
  if (rows > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, 65536), cols};
    plist.setChunk(rank, chunk);
    plist.setShuffle();
    plist.setDeflate(4);
  }
  H5::DataSet d = g.createDataSet(name, file, space, plist);
  if (rows > 0) d.write(data, mem);
  put_attr_str(d, "unit", unit);
  put_attr_str(d, "description", description);
}
template <class T>
void put_vec(H5::Group& g, const std::string& name, const std::vector<T>& v, const PredType& file,
             const PredType& mem, const std::string& unit, const std::string& description) {
  put_data(g, name, v.data(), v.size(), 1, file, mem, unit, description);
}
// (x, 0, z) rows: what viewers take as points and vectors.
std::vector<double> xyz(const std::vector<double>& x, const std::vector<double>& z) {
  std::vector<double> out(3 * x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) out[3 * i] = x[i], out[3 * i + 2] = z[i];
  return out;
}

template <class T>
std::vector<T> get_data(const H5::Group& g, const std::string& name, const PredType& mem, hsize_t* rows = nullptr) {
  H5::DataSet d = g.openDataSet(name);
  H5::DataSpace space = d.getSpace();
  const int rank = space.getSimpleExtentNdims();
  hsize_t dims[2] = {0, 1};
  space.getSimpleExtentDims(dims);
  if (rows) *rows = dims[0];
  std::vector<T> v(dims[0] * (rank == 2 ? dims[1] : 1));
  if (!v.empty()) d.read(v.data(), mem);
  return v;
}

const auto F64 = PredType::IEEE_F64LE, NF64 = PredType::NATIVE_DOUBLE;
const auto I32 = PredType::STD_I32LE, NI32 = PredType::NATIVE_INT32;
const auto U64 = PredType::STD_U64LE, NU64 = PredType::NATIVE_UINT64;
const auto I64 = PredType::STD_I64LE, NI64 = PredType::NATIVE_INT64;

}  // namespace

namespace {

uint64_t bond_key(int32_t a, int32_t b) {
  return uint64_t(static_cast<uint32_t>(std::min(a, b))) << 32 | static_cast<uint32_t>(std::max(a, b));
}

// The intact bonds of a snapshot, by the permanent ids of their grains, ascending.
std::vector<uint64_t> bond_keys(const Snapshot& s) {
  std::vector<uint64_t> keys;
  keys.reserve(s.bond_a.size());
  for (std::size_t q = 0; q < s.bond_a.size(); ++q) keys.push_back(bond_key(s.id[s.bond_a[q]], s.id[s.bond_b[q]]));
  std::sort(keys.begin(), keys.end());
  return keys;
}

// Whether the run recorded the fields of snapshot_fields (contacts; stress): then every snapshot has them,
// a snapshot of no grain with no rows.
bool has_contacts(const std::vector<Snapshot>& snaps) {
  return std::any_of(snaps.begin(), snaps.end(), [](const Snapshot& s) { return !s.contacts.empty(); });
}
bool has_stress(const std::vector<Snapshot>& snaps) {
  return std::any_of(snaps.begin(), snaps.end(), [](const Snapshot& s) { return !s.stress_xx.empty(); });
}

// The per-grain stress datasets of a snapshot, in their order in the viewer files.
constexpr const char* kStressFields[] = {"stress_xx", "stress_xz", "stress_zz", "pressure", "shear_stress"};

// Whether every snapshot carries its bond list (snapshots of a format-1 checkpoint have only the counts).
bool has_bond_lists(const std::vector<Snapshot>& snaps) {
  for (const Snapshot& s : snaps) {
    int64_t ends = 0;
    for (int32_t b : s.bonds) ends += b;
    if (ends != 2 * static_cast<int64_t>(s.bond_a.size()) || s.bond_a.size() != s.bond_b.size()) return false;
  }
  return !snaps.empty();
}

// The bonds of the first snapshot (release) that snapshot k no longer has, between two grains it still has:
// their rows in snapshot k (2 a bond) and when each broke (the crack record's time when it has the bond, else
// the time of the first snapshot without it).
struct Broken {
  std::vector<int32_t> rows;
  std::vector<double> t;
};
std::vector<Broken> broken_bonds(const std::vector<Snapshot>& snaps, const CrackRecord* cracks) {
  std::vector<Broken> out(snaps.size());
  if (!has_bond_lists(snaps)) return out;
  std::map<uint64_t, double> when;  // key -> time it broke
  if (cracks && cracks->recorded)
    for (std::size_t i = 0; i < cracks->t.size(); ++i) when.emplace(bond_key(cracks->a[i], cracks->b[i]), cracks->t[i]);
  const std::vector<uint64_t> release = bond_keys(snaps.front());
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const Snapshot& s = snaps[k];
    const std::vector<uint64_t> now = bond_keys(s);
    std::vector<uint64_t> gone;
    std::set_difference(release.begin(), release.end(), now.begin(), now.end(), std::back_inserter(gone));
    auto row_of = [&s](uint32_t id) {  // rows are by ascending id
      const auto it = std::lower_bound(s.id.begin(), s.id.end(), static_cast<int32_t>(id));
      return it != s.id.end() && *it == static_cast<int32_t>(id) ? static_cast<int32_t>(it - s.id.begin()) : -1;
    };
    for (uint64_t key : gone) {
      const double t = when.emplace(key, s.t).first->second;
      const int32_t ra = row_of(static_cast<uint32_t>(key >> 32)), rb = row_of(static_cast<uint32_t>(key & 0xffffffffu));
      if (ra < 0 || rb < 0) continue;  // a grain lost off the floor's end
      out[k].rows.push_back(ra), out[k].rows.push_back(rb), out[k].t.push_back(t);
    }
  }
  return out;
}

// The fields of snapshot_fields (engine/grain_stress.hpp, docs/physics.md "Grain stress and contact forces").
void write_contacts(H5::Group& g, const Snapshot& s) {
  const std::vector<double> f = xyz(s.contact_fx, s.contact_fz);
  put_data(g, "contact_force", f.data(), s.contacts.size(), 3, F64, NF64, "N",
           "net force (fx, 0, fz) of the grain's contacts (grains, wall and floor spheres) and bonds, without gravity");
  put_vec(g, "contacts", s.contacts, I32, NI32, "1",
          "touching partners of the grain, wall and floor spheres included (coordination number)");
}
void write_stress(H5::Group& g, const Snapshot& s) {
  const std::size_t n = s.stress_xx.size();
  std::vector<double> p(n), q(n);
  for (std::size_t i = 0; i < n; ++i)
    p[i] = in_plane_pressure(s.stress_xx[i], s.stress_zz[i]),
    q[i] = in_plane_shear(s.stress_xx[i], s.stress_xz[i], s.stress_zz[i]);
  const std::string love = "Love-Weber stress in the grain, compression positive, ";
  put_vec(g, "stress_xx", s.stress_xx, F64, NF64, "Pa", love + "xx: -(1/V) sum over contacts of l_x f_x, V the sphere's volume");
  put_vec(g, "stress_xz", s.stress_xz, F64, NF64, "Pa", love + "xz (symmetric part)");
  put_vec(g, "stress_zz", s.stress_zz, F64, NF64, "Pa", love + "zz");
  put_vec(g, "pressure", p, F64, NF64, "Pa", "mean in-plane normal stress (stress_xx + stress_zz) / 2, compression positive");
  put_vec(g, "shear_stress", q, F64, NF64, "Pa",
          "in-plane shear stress sqrt(((stress_xx - stress_zz) / 2)^2 + stress_xz^2), the radius of Mohr's circle");
}

}  // namespace

void write_snapshots(H5::H5File& f, const std::vector<Snapshot>& snaps, double tau_ff, const CrackRecord* cracks) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Group root = f.createGroup("snapshots");
  put_attr(root, "count", static_cast<int64_t>(snaps.size()), I64, NI64);
  put_attr(root, "particles", static_cast<int64_t>(snaps.empty() ? 0 : snaps.front().id.size()), I64, NI64);
  put_attr(root, "tau_ff", tau_ff, F64, NF64);
  std::vector<double> t;
  std::vector<uint64_t> step;
  for (const Snapshot& s : snaps) t.push_back(s.t), step.push_back(s.step);
  put_vec(root, "t", t, F64, NF64, "s", "time of each snapshot since release");
  put_vec(root, "step", step, U64, NU64, "1", "collapse step of each snapshot");
  const bool bonds = has_bond_lists(snaps), contacts = has_contacts(snaps), stress = has_stress(snaps);
  const std::vector<Broken> broken = broken_bonds(snaps, cracks);
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const Snapshot& s = snaps[k];
    H5::Group g = root.createGroup(snapshot_name(k));
    put_attr(g, "t", s.t, F64, NF64);
    put_attr(g, "t_tff", tau_ff > 0 ? s.t / tau_ff : 0.0, F64, NF64);
    put_attr(g, "step", s.step, U64, NU64);
    const hsize_t n = s.id.size();
    put_vec(g, "id", s.id, I32, NI32, "1", "permanent particle id; rows ordered by id");
    const std::vector<double> pos = xyz(s.x, s.z), vel = xyz(s.vx, s.vz);
    put_data(g, "position", pos.data(), n, 3, F64, NF64, "m", "centre (x, y = 0, z): x from the left wall's inner face, z above the floor's top");
    put_data(g, "velocity", vel.data(), n, 3, F64, NF64, "m/s", "velocity (vx, 0, vz)");
    put_vec(g, "omega", s.omega, F64, NF64, "rad/s", "spin about y");
    put_vec(g, "radius", s.radius, F64, NF64, "m", "particle radius");
    put_vec(g, "z0", s.z0, F64, NF64, "m", "height at release (stratigraphy)");
    put_vec(g, "fragment", s.fragment, I32, NI32, "1", "fragment label at this instant (0..n-1; not kept across snapshots)");
    put_vec(g, "fragment_size", s.fragment_size, I32, NI32, "1", "particles in the grain's fragment");
    put_vec(g, "bonds", s.bonds, I32, NI32, "1", "intact bonds of the grain");
    if (contacts) write_contacts(g, s);
    if (stress) write_stress(g, s);
    if (!bonds) continue;
    std::vector<int32_t> rows;
    for (std::size_t q = 0; q < s.bond_a.size(); ++q) rows.push_back(s.bond_a[q]), rows.push_back(s.bond_b[q]);
    put_data(g, "bond_rows", rows.data(), s.bond_a.size(), 2, I32, NI32, "1",
             "intact bonds: the rows (in this snapshot) of their two grains, first < second");
    const Broken& b = broken[k];
    put_data(g, "crack_rows", b.rows.data(), b.t.size(), 2, I32, NI32, "1",
             "bonds of the release broken since: the rows (in this snapshot) of their two grains");
    put_vec(g, "crack_t", b.t, F64, NF64, "s",
            "when each broke: the crack record's time (crack_dt_tff) when recorded, else the first snapshot without it");
    std::vector<double> t_tff(b.t);
    for (double& v : t_tff) v = tau_ff > 0 ? v / tau_ff : 0.0;
    put_vec(g, "crack_t_tff", t_tff, F64, NF64, "1", "crack_t / tau_ff");
  }
  if (!snaps.empty() && !snaps.front().wall_x.empty()) {
    const Snapshot& s = snaps.front();
    H5::Group g = root.createGroup("walls");
    const std::vector<double> pos = xyz(s.wall_x, s.wall_z);
    put_data(g, "position", pos.data(), s.wall_x.size(), 3, F64, NF64, "m",
             "centres (x, 0, z) of the immobile spheres of the floor and the walls (at release; they do not move)");
    put_vec(g, "radius", s.wall_radius, F64, NF64, "m", "their radii");
  }
}

void write_cracks(H5::Group& run, const CrackRecord& c) {
  if (!c.recorded) return;
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Group g = run.createGroup("cracks");
  put_attr(g, "dt_check", c.dt_check, F64, NF64);
  put_attr(g, "bonds_at_release", c.bonds_at_release, I64, NI64);
  put_attr(g, "count", static_cast<int64_t>(c.t.size()), I64, NI64);
  put_vec(g, "t", c.t, F64, NF64, "s", "first check that found the bond broken (it broke in (t_intact, t])");
  put_vec(g, "t_intact", c.t_intact, F64, NF64, "s", "last check that found the bond intact");
  put_vec(g, "a", c.a, I32, NI32, "1", "permanent id of the bond's first grain (a < b)");
  put_vec(g, "b", c.b, I32, NI32, "1", "permanent id of the bond's second grain");
}

CrackRecord read_cracks(const H5::Group& run) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  CrackRecord c;
  if (!run.nameExists("cracks")) return c;
  H5::Group g = run.openGroup("cracks");
  c.recorded = true;
  g.openAttribute("dt_check").read(NF64, &c.dt_check);
  g.openAttribute("bonds_at_release").read(NI64, &c.bonds_at_release);
  c.t = get_data<double>(g, "t", NF64);
  c.t_intact = get_data<double>(g, "t_intact", NF64);
  c.a = get_data<int32_t>(g, "a", NI32);
  c.b = get_data<int32_t>(g, "b", NI32);
  return c;
}

namespace {

H5::H5File open_run_file(const std::string& path) {
  if (!file_exists(path)) throw StoreError(path + ": no such file");
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    int64_t complete = 0;
    if (!f.attrExists("complete")) throw StoreError(path + ": not a complete Talus run file (no 'complete' mark)");
    f.openAttribute("complete").read(NI64, &complete);
    if (complete != 1) throw StoreError(path + ": not a complete Talus run file");
    return f;
  } catch (const H5::Exception& e) {
    throw StoreError(path + ": not an HDF5 run file (" + e.getDetailMsg() + ")");
  }
}

void check_sealed(const std::string& path) {
  if (!file_exists(path)) throw StoreError(path + ": no such file");
  const SealCheck seal = check_seal(path);  // before HDF5 reads a byte of it
  if (seal.state == SealState::Damaged) throw DamagedFile(path + ": damaged file: " + seal.why);
}

std::string read_str_attr(const H5::H5Object& o, const std::string& name) {
  H5::Attribute a = o.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v.substr(0, v.find('\0'));
}

}  // namespace

std::string talus_file_kind(const std::string& path) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  check_sealed(path);
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    if (f.attrExists("kind")) return read_str_attr(f, "kind");
    if (!f.nameExists("runs")) throw StoreError(path + ": HDF5, but not a Talus store or run file (no /runs)");
    return f.openGroup("runs").getNumObjs() == 1 ? "run" : "store";
  } catch (const H5::Exception& e) {
    throw StoreError(path + ": not a Talus HDF5 file (" + e.getDetailMsg() + ")");
  }
}

std::string run_id_of_run_file(const std::string& path) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::Group runs = f.openGroup("runs");
    return runs.getNumObjs() == 1 ? runs.getObjnameByIdx(0) : "";
  } catch (const H5::Exception& e) {
    throw StoreError(path + ": not a Talus run file (" + e.getDetailMsg() + ")");
  }
}

SnapshotIndex read_snapshot_index(const std::string& run_file) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  check_sealed(run_file);
  H5::H5File f = open_run_file(run_file);
  if (!f.nameExists("snapshots"))
    throw StoreError(run_file + " has no snapshots: run it with --set snapshot_every_tff=0.5 (or snapshots=100)");
  try {
    H5::Group g = f.openGroup("snapshots");
    SnapshotIndex ix;
    ix.t = get_data<double>(g, "t", NF64);
    ix.step = get_data<uint64_t>(g, "step", NU64);
    g.openAttribute("tau_ff").read(NF64, &ix.tau_ff);
    auto rows_of = [](const H5::Group& grp, const char* name) {
      hsize_t dims[2] = {0, 0};
      grp.openDataSet(name).getSpace().getSimpleExtentDims(dims);
      return static_cast<int64_t>(dims[0]);
    };
    for (std::size_t k = 0; k < ix.t.size(); ++k) {
      H5::Group s = g.openGroup(snapshot_name(k));
      ix.rows.push_back(rows_of(s, "id"));
      if (s.nameExists("bond_rows") && s.nameExists("crack_rows"))
        ix.bond_rows.push_back(rows_of(s, "bond_rows")), ix.crack_rows.push_back(rows_of(s, "crack_rows"));
    }
    if (ix.bond_rows.size() != ix.t.size()) ix.bond_rows.clear(), ix.crack_rows.clear();
    if (!ix.t.empty()) {
      const H5::Group first = g.openGroup(snapshot_name(0));
      ix.contacts = first.nameExists("contact_force") && first.nameExists("contacts");
      ix.stress = first.nameExists("stress_xx") && first.nameExists("stress_xz") && first.nameExists("stress_zz");
    }
    if (g.nameExists("walls")) ix.walls = rows_of(g.openGroup("walls"), "radius");
    return ix;
  } catch (const H5::Exception& e) {
    throw StoreError(run_file + ": unreadable /snapshots (" + e.getDetailMsg() + ")");
  }
}

Snapshot read_snapshot(const std::string& run_file, std::size_t k) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  H5::H5File f = open_run_file(run_file);
  try {
    H5::Group root = f.openGroup("snapshots");
    const std::string name = snapshot_name(k);
    if (!root.nameExists(name))
      throw StoreError(run_file + " has no snapshot " + std::to_string(k));
    H5::Group g = root.openGroup(name);
    Snapshot s;
    g.openAttribute("t").read(NF64, &s.t);
    g.openAttribute("step").read(NU64, &s.step);
    s.id = get_data<int32_t>(g, "id", NI32);
    const std::vector<double> pos = get_data<double>(g, "position", NF64), vel = get_data<double>(g, "velocity", NF64);
    const std::size_t n = s.id.size();
    if (pos.size() != 3 * n || vel.size() != 3 * n) throw StoreError(run_file + ": snapshot " + name + " is malformed");
    s.x.resize(n), s.z.resize(n), s.vx.resize(n), s.vz.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.x[i] = pos[3 * i], s.z[i] = pos[3 * i + 2], s.vx[i] = vel[3 * i], s.vz[i] = vel[3 * i + 2];
    s.omega = get_data<double>(g, "omega", NF64);
    s.radius = get_data<double>(g, "radius", NF64);
    s.z0 = get_data<double>(g, "z0", NF64);
    s.fragment = get_data<int32_t>(g, "fragment", NI32);
    s.fragment_size = get_data<int32_t>(g, "fragment_size", NI32);
    s.bonds = get_data<int32_t>(g, "bonds", NI32);
    if (g.nameExists("contact_force") && g.nameExists("contacts")) {
      const std::vector<double> f = get_data<double>(g, "contact_force", NF64);
      s.contacts = get_data<int32_t>(g, "contacts", NI32);
      if (f.size() != 3 * n || s.contacts.size() != n) throw StoreError(run_file + ": snapshot " + name + " is malformed");
      s.contact_fx.resize(n), s.contact_fz.resize(n);
      for (std::size_t i = 0; i < n; ++i) s.contact_fx[i] = f[3 * i], s.contact_fz[i] = f[3 * i + 2];
    }
    if (g.nameExists("stress_xx")) {
      s.stress_xx = get_data<double>(g, "stress_xx", NF64);
      s.stress_xz = get_data<double>(g, "stress_xz", NF64);
      s.stress_zz = get_data<double>(g, "stress_zz", NF64);
      if (s.stress_xx.size() != n || s.stress_xz.size() != n || s.stress_zz.size() != n)
        throw StoreError(run_file + ": snapshot " + name + " is malformed");
    }
    return s;
  } catch (const H5::Exception& e) {
    throw StoreError(run_file + ": unreadable snapshot " + std::to_string(k) + " (" + e.getDetailMsg() + ")");
  }
}

namespace {
std::string xml_escaped(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}
}  // namespace

SnapshotIndex snapshot_index_of(const std::vector<Snapshot>& snaps, double tau_ff) {
  SnapshotIndex ix;
  ix.tau_ff = tau_ff;
  for (const Snapshot& s : snaps)
    ix.t.push_back(s.t), ix.step.push_back(s.step), ix.rows.push_back(static_cast<int64_t>(s.id.size()));
  if (has_bond_lists(snaps)) {
    const std::vector<Broken> broken = broken_bonds(snaps, nullptr);
    for (std::size_t k = 0; k < snaps.size(); ++k)
      ix.bond_rows.push_back(static_cast<int64_t>(snaps[k].bond_a.size())),
          ix.crack_rows.push_back(static_cast<int64_t>(broken[k].t.size()));
  }
  if (!snaps.empty()) {
    ix.walls = static_cast<int64_t>(snaps.front().wall_x.size());
    ix.contacts = has_contacts(snaps);
    ix.stress = has_stress(snaps);
  }
  return ix;
}

namespace {

// The pieces of the XDMF text, each a string of XML: the data items that point into the run file, the
// attributes that hold them, and the head of one time step of a grid.
struct XdmfWriter {
  const std::string h5;  // the run file's name, escaped
  const SnapshotIndex& ix;

  std::string item(const std::string& dims, const char* number, int precision, const std::string& path) const {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "<DataItem Dimensions=\"%s\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s</DataItem>",
                  dims.c_str(), number, precision, path.c_str());
    return buf;
  }
  static std::string attribute(const char* name, const char* type, const char* center, const std::string& data_item) {
    return std::string("    <Attribute Name=\"") + name + "\" AttributeType=\"" + type + "\" Center=\"" + center +
           "\">" + data_item + "</Attribute>\n";
  }
  std::string path_of(std::size_t k) const { return h5 + ":/snapshots/" + snapshot_name(k) + "/"; }
  // A time step of one grid, its time also as field data t_tff.
  std::string grid_head(const char* what, std::size_t k) const {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "   <Grid Name=\"%s_%s\" GridType=\"Uniform\">\n"
                  "    <Time Value=\"%.17g\"/>\n"
                  "    <Attribute Name=\"t_tff\" AttributeType=\"Scalar\" Center=\"Grid\">"
                  "<DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">%.17g</DataItem></Attribute>\n",
                  what, snapshot_name(k).c_str(), ix.t[k], ix.tau_ff > 0 ? ix.t[k] / ix.tau_ff : 0.0);
    return buf;
  }
  std::string geometry(std::size_t k) const {
    return "    <Geometry GeometryType=\"XYZ\">" + item(std::to_string(ix.rows[k]) + " 3", "Float", 8, path_of(k) + "position") +
           "</Geometry>\n";
  }

  std::string head() const {
    return "<?xml version=\"1.0\" ?>\n"
           "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
           "<!-- Written by talus: the snapshots of " + h5 + " (docs/store.md). Open it in ParaView with its \"XDMF Reader\"\n"
           "     (this is an XDMF 2 file of several grids, which the Xdmf3 readers merge), or in VisIt. Grids: grains (points:\n"
           "     scale sphere glyphs by 'radius'), bonds (the intact bonds as lines), cracks (the bonds broken since release,\n"
           "     with the time each broke), each a time series; walls (the immobile spheres of the floor and walls).\n"
           "     Times are in seconds; each grid's field data t_tff is t / tau_ff. -->\n"
           "<Xdmf Version=\"2.0\">\n <Domain>\n";
  }

  // The grains: points with every per-grain field of the snapshot.
  std::string grains() const {
    struct Field { const char* name; const char* type; const char* number; int precision; bool vector; };
    std::vector<Field> fields = {
        {"radius", "Scalar", "Float", 8, false},       {"velocity", "Vector", "Float", 8, true},
        {"omega", "Scalar", "Float", 8, false},        {"z0", "Scalar", "Float", 8, false},
        {"fragment_size", "Scalar", "Int", 4, false},  {"fragment", "Scalar", "Int", 4, false},
        {"bonds", "Scalar", "Int", 4, false},          {"id", "Scalar", "Int", 4, false},
    };
    if (ix.contacts)
      fields.insert(fields.end(), {{"contact_force", "Vector", "Float", 8, true}, {"contacts", "Scalar", "Int", 4, false}});
    if (ix.stress)
      for (const char* name : kStressFields) fields.push_back({name, "Scalar", "Float", 8, false});
    std::string s = "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < ix.t.size(); ++k) {
      const std::string n = std::to_string(ix.rows[k]);
      s += grid_head("grains", k);
      s += "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\"/>\n" + geometry(k);
      for (const Field& f : fields)
        s += attribute(f.name, f.type, "Node", item(n + (f.vector ? " 3" : ""), f.number, f.precision, path_of(k) + f.name));
      s += "   </Grid>\n";
    }
    return s + "  </Grid>\n";
  }

  // The intact bonds (cracks false) or the broken ones: lines between the grains' centres, the grains' own
  // points joined by the rows of each bond.
  std::string bond_lines(bool cracks) const {
    const char* what = cracks ? "cracks" : "bonds";
    std::string s = std::string("  <Grid Name=\"") + what + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < ix.t.size(); ++k) {
      const std::string m = std::to_string(cracks ? ix.crack_rows[k] : ix.bond_rows[k]);
      s += grid_head(what, k);
      s += "    <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + m + "\" NodesPerElement=\"2\"";
      if (m == "0") {  // no such bond (yet): an empty topology, which the XDMF Reader takes without data
        s += "/>\n" + geometry(k) + "   </Grid>\n";
        continue;
      }
      s += '>';  // (appended alone: GCC 12 warns wrongly of an overlap in ">" + std::string here)
      s += item(m + " 2", "Int", 4, path_of(k) + (cracks ? "crack_rows" : "bond_rows")) + "</Topology>\n";
      s += geometry(k);
      if (cracks) {
        s += attribute("t_broken", "Scalar", "Cell", item(m, "Float", 8, path_of(k) + "crack_t"));
        s += attribute("t_broken_tff", "Scalar", "Cell", item(m, "Float", 8, path_of(k) + "crack_t_tff"));
      }
      s += "   </Grid>\n";
    }
    return s + "  </Grid>\n";
  }

  std::string walls() const {
    const std::string w = std::to_string(ix.walls);
    return "  <Grid Name=\"walls\" GridType=\"Uniform\">\n"
           "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + w + "\" NodesPerElement=\"1\"/>\n"
           "    <Geometry GeometryType=\"XYZ\">" + item(w + " 3", "Float", 8, h5 + ":/snapshots/walls/position") +
           "</Geometry>\n" + attribute("radius", "Scalar", "Node", item(w, "Float", 8, h5 + ":/snapshots/walls/radius")) +
           "  </Grid>\n";
  }
};

}  // namespace

std::string xdmf_text(const std::string& h5_file_name, const SnapshotIndex& ix) {
  const XdmfWriter x{xml_escaped(h5_file_name), ix};
  std::string s = x.head() + x.grains();
  if (ix.bond_rows.size() == ix.t.size() && !ix.t.empty()) s += x.bond_lines(false) + x.bond_lines(true);
  if (ix.walls > 0) s += x.walls();
  return s + " </Domain>\n</Xdmf>\n";
}

std::string xdmf_path_for(const std::string& run_file) {
  return std::filesystem::path(run_file).replace_extension(".xdmf").string();
}

void write_xdmf_beside(const std::string& run_file, const SnapshotIndex& index) {
  const std::string path = xdmf_path_for(run_file);
  if (index.t.empty()) return remove_file(path);
  write_file_atomic(path, xdmf_text(std::filesystem::path(run_file).filename().string(), index));
}

}  // namespace talus
