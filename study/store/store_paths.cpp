#include "study/store/store_paths.hpp"

#include <filesystem>

#include "study/common/atomic_file.hpp"

namespace fs = std::filesystem;

namespace talus {

std::string settled_column_path(const std::string& dir, const std::string& settle_id) {
  return dir + "/" + settle_id + ".bin";
}

StorePaths StorePaths::of(const std::string& store_path) {
  StorePaths p;
  p.store = store_path;
  fs::path sp(store_path);
  p.stem = sp.extension() == ".h5" ? (sp.parent_path() / sp.stem()).string() : store_path;
  p.dir = p.stem + ".d";
  p.runs = p.dir + "/runs";
  p.checkpoints = p.dir + "/checkpoints";
  p.settled = p.dir + "/settled";
  p.lock = p.stem + ".lock";
  p.log = p.stem + ".log";
  p.store_tmp = store_path + ".tmp";
  p.campaign = p.dir + "/campaign.yaml";
  return p;
}

void StorePaths::create_dirs() const {
  const fs::path parent = fs::path(store).parent_path();
  make_dirs(parent.empty() ? std::string(".") : parent.string());
  make_dirs(runs);
  make_dirs(checkpoints);
  make_dirs(settled);
}

}  // namespace talus
