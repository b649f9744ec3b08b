#include "study/store/run_file.hpp"

#include <atomic>
#include <filesystem>
#include <mutex>
#include <set>

#include "study/campaign/run_parameters.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/hdf5_io.hpp"
#include "study/store/seal.hpp"
#include "study/store/snapshot_file.hpp"
#include "study/store/store_groups.hpp"

namespace talus {

using namespace h5io;

namespace {

// Opens `path` read-only; returns its /runs/<id> group name after checking it is a complete run file.
std::string check_run_file(const H5::H5File& f) {
  if (!f.attrExists("complete") || get_i64(f, "complete") != 1) throw StoreError("no 'complete' mark");
  if (!f.attrExists("format_version")) throw StoreError("no format_version");
  int64_t v = get_i64(f, "format_version");
  if (v > kRunFileFormatVersion)
    throw StoreError("format_version " + std::to_string(v) + " is newer than this talus (" +
                     std::to_string(kRunFileFormatVersion) + ")");
  H5::Group runs = f.openGroup("runs");
  if (runs.getNumObjs() != 1) throw StoreError("expected exactly one group in /runs");
  return runs.getObjnameByIdx(0);
}

std::atomic<bool> g_accept_unsealed{false};
std::mutex g_warned_mutex;
std::set<std::string> g_warned;  // unsealed files already warned of (once per file and process)
std::function<void(const std::string&)> g_warn_unsealed;  // (under g_warned_mutex)

}  // namespace

void start_run_file(H5::H5File& f) {
  put_i64(f, "format_version", kRunFileFormatVersion);
  put_str(f, "kind", "run");
  put_provenance(f);
}

void mark_run_file_complete(H5::H5File& f) { put_i64(f, "complete", 1); }

bool is_run_id(const std::string& s) {
  return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

std::string id_problem(const RunRecord& r, const std::string& group, const std::string& path) {
  RunSpec spec;
  spec.engine = r.engine;
  spec.analysis = r.analysis;
  const std::string id = run_id(spec);
  if (group != r.run_id)
    return path + ": its group /runs/" + group + " says run_id " + r.run_id + ": not a Talus run file";
  if (id != r.run_id)
    return path + ": says it is run " + r.run_id + ", but its parameters are those of run " + id +
           ": not a result of run " + r.run_id;
  const std::string stem = std::filesystem::path(path).stem().string();
  if (std::filesystem::path(path).extension() == ".h5" && is_run_id(stem) && stem != r.run_id)
    return path + ": holds run " + r.run_id + ", not run " + stem + " (a run file is named by its run id)";
  return "";
}

void accept_unsealed_run_files(bool yes, std::function<void(const std::string&)> warn) {
  std::lock_guard<std::mutex> w(g_warned_mutex);
  g_accept_unsealed = yes;
  g_warn_unsealed = std::move(warn);
}
bool unsealed_run_files_accepted() { return g_accept_unsealed; }

RunRecord read_run_file(const std::string& path, bool with_data) {
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  if (!file_exists(path)) throw StoreError(path + ": no such file");
  const SealCheck seal = check_seal(path);  // before HDF5 reads a byte of it
  if (seal.state == SealState::Damaged) throw DamagedFile(path + ": damaged run file: " + seal.why);
  if (seal.state == SealState::Unsealed) {
    if (!g_accept_unsealed)
      throw UnsealedFile(path + ": not sealed (written before Talus sealed its files, or by another program), so "
                         "its numbers cannot be checked: not read as a result. --accept-unsealed reads it anyway");
    std::lock_guard<std::mutex> w(g_warned_mutex);
    if (g_warned.insert(path).second && g_warn_unsealed)
      g_warn_unsealed(path + " is not sealed: read because of --accept-unsealed, its numbers unchecked");
  }
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    std::string id;
    try {
      id = check_run_file(f);
    } catch (const StoreError& e) {
      throw StoreError(path + ": not a complete Talus run file (" + e.what() + ")");
    }
    H5::Group runs = f.openGroup("runs");
    RunRecord r = read_run_group(runs.openGroup(id), with_data);
    if (std::string why = id_problem(r, id, path); !why.empty()) throw NotAResult(why);
    return r;
  } catch (const H5::Exception& e) {
    throw StoreError(path + ": not a complete Talus run file (" + h5_message(e) + ")");
  }
}

void write_run_file(const std::string& path, const RunRecord& r) {
  std::string image;
  {
    std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
    H5::Exception::dontPrint();
    try {
      MemoryFile m(temp_path_for(path), 256 * 1024);
      H5::H5File& f = m.file();
      start_run_file(f);
      {
        H5::Group runs = f.createGroup("runs");
        write_run_group(runs, r);
      }
      if (!r.result.snapshots.empty()) write_snapshots(f, r.result.snapshots, r.result.tau_ff, &r.result.cracks);
      mark_run_file_complete(f);
      image = m.sealed_image();
    } catch (const H5::Exception& e) {
      throw StoreError("cannot write run file " + path + ": " + h5_message(e));
    }
  }
  // The image is written beside `path` and renamed over it (kill_point "run_file_tmp" in between).
  write_file_atomic(path, image, "run_file_tmp");
  // The viewers' index of the snapshots, beside the run file (after it: it names what is there).
  write_xdmf_beside(path, snapshot_index_of(r.result.snapshots, r.result.tau_ff));
}

std::optional<RunRecord> try_read_run_file(const std::string& path, bool with_data, std::string* why,
                                           bool* not_a_result) {
  if (not_a_result) *not_a_result = false;
  try {
    return read_run_file(path, with_data);
  } catch (const NotAResult& e) {
    if (why) *why = e.what();
    if (not_a_result) *not_a_result = true;
    return std::nullopt;
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return std::nullopt;
  }
}

}  // namespace talus
