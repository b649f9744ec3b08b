// The HDF5 calls of the store's own files (run files, the store; store/*.cpp only): typed attributes and
// 1-D datasets with the types Talus uses, every dataset checksummed, strings fixed-size, and a file made
// in memory and sealed. Every call is made under hdf5_mutex() (study/store/hdf5_lock.hpp).
#pragma once
#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

#include "study/store/store_errors.hpp"

namespace talus::h5io {

using H5::PredType;

// Strings are fixed-size (null-padded UTF-8, one byte for ""): variable-length strings live in
// HDF5's global heap, whose reader crashes on damaged bytes. Files before the format change
// (variable-length strings) are still read.
H5::StrType vlen_str();
H5::StrType fixed_str(std::size_t size);
std::string unpad(const char* p, std::size_t n);
H5::DataSpace scalar_space();
// Every non-empty 1-D dataset is chunked with HDF5's Fletcher32 checksum: a reader without Talus
// (h5py) also gets an error, not a wrong number, from a damaged dataset.
H5::DSetCreatPropList checksummed(hsize_t n);

void put_str(H5::H5Object& o, const std::string& name, const std::string& v);
void put_f64(H5::H5Object& o, const std::string& name, double v);
void put_i64(H5::H5Object& o, const std::string& name, int64_t v);
void put_u64(H5::H5Object& o, const std::string& name, uint64_t v);
std::string get_str(const H5::H5Object& o, const std::string& name);
double get_f64(const H5::H5Object& o, const std::string& name);
int64_t get_i64(const H5::H5Object& o, const std::string& name);
uint64_t get_u64(const H5::H5Object& o, const std::string& name);

// talus_version, compiler, build_flags, host, written (study/store/provenance.hpp).
void put_provenance(H5::H5Object& o);
// A dataset's unit and description attributes.
void describe(H5::DataSet& d, const std::string& unit, const std::string& description);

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
                 const std::string& unit, const std::string& description);
std::vector<std::string> get_strings(const H5::Group& g, const std::string& name);
// The campaign text: one fixed-size string dataset.
void put_text(H5::H5File& f, const std::string& name, const std::string& text);
std::string get_text(const H5::H5File& f, const std::string& name);

// What an HDF5 exception says (its detail, else the function that threw).
std::string h5_message(const H5::Exception& e);

// An HDF5 file made in memory (the core driver, no backing file), with the seal's user block
// (study/store/seal.hpp). Its sealed image is then written with write_file_atomic: HDF5 never meets a
// failing write (a full disk made it crash), and the file on disk is whole, or absent, or old.
// An HDF5 file made in memory (the core driver, no backing file), with the seal's user block
// (study/store/seal.hpp). Its sealed image is then written with write_file_atomic: HDF5 never meets a
// failing write (a full disk made it crash), and the file on disk is whole, or absent, or old.
class MemoryFile {
 public:
  MemoryFile(const std::string& label, std::size_t increment);
  H5::H5File& file() { return file_; }
  // The sealed bytes of the file; closes it.
  std::string sealed_image();

 private:
  H5::H5File file_;
};

}  // namespace talus::h5io
