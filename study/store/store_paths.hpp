// The layout of a store on disk: every path of it in one place (docs/store.md).
#pragma once
#include <string>

namespace talus {

// A settled column's file in the folder `dir` (run/settled_column.hpp keeps and reads it).
std::string settled_column_path(const std::string& dir, const std::string& settle_id);

// Where everything of one store lives (docs/store.md). For store "results/x.h5":
//   results/x.h5          the store (regenerated from the run files)
//   results/x.h5.tmp      the store being regenerated (renamed over results/x.h5)
//   results/x.lock        held (flock) by the one `talus run` working on the store
//   results/x.log         log of every `talus run` on the store
//   results/x.d/campaign.yaml            the campaign text of the last `talus run`
//   results/x.d/runs/<run_id>.h5         one finished run (the truth; the store is a copy)
//   results/x.d/checkpoints/<run_id>.ckpt  a running run's last checkpoint
//   results/x.d/settled/<settle_id>.bin    a settled column, shared by every Bo
struct StorePaths {
  std::string store, stem, dir, runs, checkpoints, settled, lock, log, store_tmp, campaign;
  static StorePaths of(const std::string& store_path);
  std::string run_file(const std::string& run_id) const { return runs + "/" + run_id + ".h5"; }
  std::string checkpoint(const std::string& run_id) const { return checkpoints + "/" + run_id + ".ckpt"; }
  std::string settled_column(const std::string& settle_id) const { return settled_column_path(settled, settle_id); }
  void create_dirs() const;  // mkdir -p of dir, runs, checkpoints, settled and the store's directory
};

}  // namespace talus
