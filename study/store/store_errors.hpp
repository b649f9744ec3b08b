// What reading the store's files throws: a file that is no Talus file, a damaged one, one that is no result.
#pragma once
#include <stdexcept>

namespace talus {

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A file whose seal does not match its bytes (study/store/seal.hpp): flipped bits, a truncation.
struct DamagedFile : StoreError {
  using StoreError::StoreError;
};

// A whole, readable run file that is not a result: its run id is not that of the parameters it stores,
// or it is named after another run. Left where it is by the scans (not moved aside: it may be the run
// file of an earlier id scheme); its run is pending.
struct NotAResult : StoreError {
  using StoreError::StoreError;
};
// A run file without a seal (written before Talus sealed its files, or by another program, h5py say):
// not a result unless accept_unsealed_run_files(true) (`--accept-unsealed`, study/store/run_file.hpp),
// and then with a warning.
struct UnsealedFile : NotAResult {
  using NotAResult::NotAResult;
};

}  // namespace talus
