#include "study/cli/export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "study/cli/exit_codes.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/output_path.hpp"
#include "study/store/export_formats.hpp"
#include "study/store/snapshot_file.hpp"
#include "study/store/store.hpp"

namespace talus {

using namespace cli;

namespace {

// The run file to export: `o.run_file` itself, or for a campaign store the run file of `--run ID`.
// "" and a message (naming the store's run files that have snapshots) when there is none.
std::string run_file_to_export(const ExportOptions& o, std::string* why) {
  namespace fs = std::filesystem;
  const std::string kind = talus_file_kind(o.run_file);  // throws StoreError for a damaged or foreign file
  if (kind != "store") {
    if (!o.run_id.empty() && o.run_id != run_id_of_run_file(o.run_file)) {
      *why = o.run_file + " is the run file of run " + run_id_of_run_file(o.run_file) + ", not " + o.run_id +
             "; drop --run, or give the store that holds run " + o.run_id;
      return "";
    }
    return o.run_file;
  }
  const StorePaths paths = StorePaths::of(o.run_file);
  if (!o.run_id.empty()) {
    const bool id_ok = o.run_id.size() == 16 && o.run_id.find_first_not_of("0123456789abcdef") == std::string::npos;
    const std::string file = id_ok ? paths.run_file(o.run_id) : "";
    if (id_ok && file_exists(file)) return file;
    *why = o.run_file + " is a campaign store and has no run file " +
           (id_ok ? file : "for --run '" + o.run_id + "' (a run id is 16 hex digits)") +
           "; `talus summary " + o.run_file + "` lists its runs";
    return "";
  }
  // A store's run with snapshots has an XDMF file beside its run file (docs/store.md).
  std::vector<std::string> with;
  std::error_code ec;
  for (fs::directory_iterator it(paths.runs, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".xdmf") with.push_back(it->path().stem().string());
  std::sort(with.begin(), with.end());
  std::string list;
  for (std::size_t i = 0; i < with.size() && i < 5; ++i) list += (i ? ", " : "") + with[i];
  if (with.size() > 5) list += ", ...";
  *why = o.run_file + " is a campaign store: its snapshots are in its run files (" + paths.runs + "/<run_id>.h5). " +
         (with.empty() ? "None of its runs recorded snapshots: set snapshots: K in the campaign's defaults"
                       : "Give --run ID (runs with snapshots: " + list + "), or the run file itself, e.g. talus export " +
                             paths.run_file(with.front()));
  return "";
}

}  // namespace

int cmd_export(const ExportOptions& o) {
  namespace fs = std::filesystem;
  const ExportFormat format = o.format == "lammps" ? ExportFormat::Lammps : ExportFormat::Xyz;
  const ExportPlane plane = o.plane == "xy" ? ExportPlane::Xy : ExportPlane::Xz;
  std::string run_file;
  SnapshotIndex ix;
  try {
    std::string why;
    run_file = run_file_to_export(o, &why);
    if (run_file.empty()) {
      error("export: " + why);
      return kExitInput;
    }
    ix = read_snapshot_index(run_file);
  } catch (const StoreError& e) {
    error(std::string("export: ") + e.what());
    return kExitInput;
  }
  const long count = static_cast<long>(ix.t.size());
  long first = 0, last = count - 1;
  if (!o.all) {
    const long k = o.snapshot < 0 ? count + o.snapshot : o.snapshot;
    if (k < 0 || k >= count) {
      error("export: " + run_file + " has snapshots 0.." + std::to_string(count - 1) + " (or -1 for the last), not " +
            std::to_string(o.snapshot));
      return kExitInput;
    }
    first = last = k;
  }
  const std::string out = !o.out.empty() ? o.out
                          : fs::path(run_file).replace_extension(format == ExportFormat::Xyz ? ".xyz" : ".dump").string();
  std::error_code ec;
  if (fs::exists(out, ec) && fs::equivalent(out, run_file, ec)) {
    error("export: --out " + out + " is the run file itself; name another file");
    return kExitInput;
  }
  if (const std::string bad = check_output_file(out, format == ExportFormat::Xyz ? "run.xyz" : "run.dump");
      !bad.empty()) {
    error("export: --out " + out + " " + bad);
    return kExitInput;
  }
  if (std::string why = not_a_regular_file(out); !why.empty()) {  // a device or FIFO is never replaced
    error("export: --out " + out + " " + why);
    return kExitInput;
  }
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    error("export: --out " + out + ": no directory " + parent.string() + "; create it first");
    return kExitInput;
  }
  if (fs::exists(out, ec) && !o.force) {
    error("export: " + out + " exists: give --force to overwrite it, or another --out");
    return kExitInput;
  }
  const std::string tmp = temp_path_for(out);
  try {
    {
      std::ofstream f(tmp, std::ios::binary);
      if (!f) throw StoreError("cannot write " + tmp);
      const std::vector<int32_t> release = release_bonds_of(read_snapshot(run_file, 0));
      for (long k = first; k <= last; ++k)
        f << export_frame(read_snapshot(run_file, static_cast<std::size_t>(k)), release, format, plane);
      if (!f.flush()) throw StoreError("cannot write " + tmp + " (disk full?)");
    }
    commit_file(tmp, out);
  } catch (const std::exception& e) {
    remove_file(tmp);
    error(std::string("export: ") + e.what());
    return kExitInput;
  }
  std::printf("talus export: %ld snapshot(s) of %s -> %s (%s, %s plane)\n", last - first + 1, run_file.c_str(),
              out.c_str(), format == ExportFormat::Xyz ? "extended XYZ" : "LAMMPS dump", plane == ExportPlane::Xy ? "x-y" : "x-z");
  return kExitOk;
}

}  // namespace talus
