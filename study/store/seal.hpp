// The checksum every HDF5 file of Talus carries (run files and stores, docs/store.md "Checksums").
// HDF5 leaves the first bytes of a file with a user block to the application and every HDF5 reader
// (h5py, h5dump, MATLAB) skips them; Talus writes its files with a 512-byte user block whose first
// 16 bytes are the seal: the magic "TALUSXH1", then the XXH64 (seed 0, little-endian) of every byte
// after those 16, to the end of the file. A reader checks the seal before HDF5 reads a byte, so a
// damaged file is refused with a message and never reaches HDF5's parsers (which can crash on
// damaged metadata), and no flipped bit anywhere in the file goes unnoticed.
#pragma once
#include <cstddef>
#include <string>

namespace talus {

inline constexpr std::size_t kSealUserBlock = 512;  // the user block of a sealed file (HDF5's minimum)

// Seals `file`: its first kSealUserBlock bytes are the user block (zeros), the rest the image of an
// HDF5 file made with that user block (H5Fget_file_image gives the image without the block).
void seal(std::string& file);

enum class SealState {
  Sealed,    // the seal is there and matches every byte
  Unsealed,  // a plain HDF5 file (written before Talus sealed its files, or by another program): unchecked
  Damaged,   // neither: the seal does not match, the file is truncated, or it is not HDF5 at all
};
struct SealCheck {
  SealState state = SealState::Damaged;
  std::string why;  // for Damaged: what does not match
};
// Reads the whole file once. A missing or unreadable file is Damaged with the system's reason.
SealCheck check_seal(const std::string& path);

}  // namespace talus
