#include "study/store/collation.hpp"

#include <sys/stat.h>

#include <filesystem>

#include "study/common/atomic_file.hpp"
#include "study/store/hdf5_io.hpp"
#include "study/store/seal.hpp"
#include "study/store/store_groups.hpp"

namespace talus {

using namespace h5io;

std::vector<std::string> restore_run_files(const StorePaths& paths, const std::string& name, std::string* note) {
  std::vector<std::string> restored;
  if (!file_exists(paths.store)) return restored;
  const SealCheck seal = check_seal(paths.store);
  if (seal.state == SealState::Damaged) return restored;  // nothing in it can be trusted
  if (seal.state == SealState::Unsealed && !unsealed_run_files_accepted()) {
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
          start_run_file(out);
          put_str(out, "restored_from", paths.store);  // (the store holds no snapshots: the file has none)
          {
            H5::Group dst = out.createGroup("runs");
            const std::string from = "runs/" + id;
            if (H5Ocopy(f.getId(), from.c_str(), dst.getId(), id.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) continue;
          }
          mark_run_file_complete(out);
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

}  // namespace talus
