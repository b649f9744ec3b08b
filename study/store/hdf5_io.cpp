#include "study/store/hdf5_io.hpp"

#include <algorithm>
#include <cstring>

#include "study/store/hdf5_lock.hpp"
#include "study/store/provenance.hpp"
#include "study/store/seal.hpp"

namespace talus {

std::recursive_mutex& hdf5_mutex() {
  static std::recursive_mutex m;
  return m;
}

}  // namespace talus

namespace talus::h5io {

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
H5::DataSpace scalar_space() { return H5::DataSpace(H5S_SCALAR); }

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

void put_provenance(H5::H5Object& o) {
  for (const auto& [name, value] : provenance_attributes()) put_str(o, name, value);
}

void describe(H5::DataSet& d, const std::string& unit, const std::string& description) {
  put_str(d, "unit", unit);
  put_str(d, "description", description);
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

std::string h5_message(const H5::Exception& e) {
  std::string m = e.getDetailMsg();
  return m.empty() ? e.getFuncName() : m;
}

MemoryFile::MemoryFile(const std::string& label, std::size_t increment) {
  H5::FileAccPropList fapl;
  // (The 1.8 format's checksummed object headers would serve readers without Talus, but HDF5 1.10
  // gives an image of such a file with a stale superblock checksum.)
  H5Pset_fapl_core(fapl.getId(), increment, 0);
  H5::FileCreatPropList fcpl;
  fcpl.setUserblock(kSealUserBlock);
  fcpl.setIstorek(1);  // small chunk indexes: most datasets are one chunk (the default sizes a node for 64)
  file_ = H5::H5File(label, H5F_ACC_TRUNC, fcpl, fapl);
}

std::string MemoryFile::sealed_image() {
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

}  // namespace talus::h5io
