// The HDF5 results store (docs/store.md): one file per finished run under
// <store>.d/runs/, each written completely and moved into place atomically (run_file.hpp), and the one
// store file <store>.h5 regenerated from them (collation.hpp; written to <store>.h5.tmp, renamed over it).
// The store holds the campaign text and hash, /runs/<run_id>/ for every finished run, the
// /summary table (one row per run, summary_table.hpp) and /fits. h5py or h5dump read it without Talus.
// This header is the store's public face: it includes the three, and reads a store file back.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "study/common/atomic_file.hpp"
#include "study/store/collation.hpp"
#include "study/store/run_file.hpp"
#include "study/store/store_paths.hpp"
#include "study/store/summary_table.hpp"

namespace talus {

// 2: strings are fixed-size, every dataset carries Fletcher32, the file is sealed (study/store/seal.hpp).
inline constexpr int kStoreFormatVersion = 2;

struct StoreSummary {
  std::string name, campaign_hash, campaign_text;
  int format_version = 0;
  std::vector<SummaryRow> rows;
  std::vector<FitRecord> fits;
};

// Reads the root attributes, /summary and /fits only (fast for any number of runs).
StoreSummary read_store_summary(const std::string& store_path);
// name and campaign_hash of an existing store, or nullopt if there is none / it is unreadable.
std::optional<std::pair<std::string, std::string>> read_store_identity(const std::string& store_path);

}  // namespace talus
