// Files of a store on disk, and the two primitives that make it crash-safe: an atomic
// replace (write a temporary, fsync it, rename it over the target, fsync the directory)
// and a test hook that kills the process at a named point (for the resume tests).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace talus {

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
  std::string settled_column(const std::string& settle_id) const { return settled + "/" + settle_id + ".bin"; }
  void create_dirs() const;  // mkdir -p of dir, runs, checkpoints, settled and the store's directory
};

// A name for a temporary beside `final_path` that no other process or thread uses,
// ending in ".tmp" so that directory scans skip it.
std::string temp_path_for(const std::string& final_path);
// fsync(path) then rename(tmp, final_path) then fsync of the directory: after it returns the
// new content is durable; at any instant before, `final_path` holds its old content (or none).
void commit_file(const std::string& tmp, const std::string& final_path);
// Writes `bytes` to `path` atomically (temp_path_for + commit_file).
void write_file_atomic(const std::string& path, const std::string& bytes);
std::optional<std::string> read_file(const std::string& path);
bool file_exists(const std::string& path);
void remove_file(const std::string& path);  // no error if missing
// Regular files in `dir` whose names end in `suffix` (sorted). Missing dir -> empty.
std::vector<std::string> list_files(const std::string& dir, const std::string& suffix);
// mkdir -p
void make_dirs(const std::string& dir);

// Test hook (resume tests): if the environment variable TALUS_TEST_KILL is "NAME" or "NAME:K",
// the K-th (default first) call of kill_point("NAME") raises SIGKILL. Costs one compare otherwise.
void kill_point(const char* name);

}  // namespace talus
