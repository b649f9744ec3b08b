#include "study/export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "study/cli_common.hpp"
#include "study/fsutil.hpp"
#include "study/snapshot_file.hpp"
#include "study/store.hpp"

namespace talus {

namespace {

void append(std::string& out, const char* fmt, auto... v) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, fmt, v...);
  out.append(buf, static_cast<std::size_t>(std::max(0, n)));
}

}  // namespace

std::string export_frame(const Snapshot& s, ExportFormat format) {
  const std::size_t n = s.id.size();
  std::string out;
  out.reserve(200 * (n + 1));
  if (format == ExportFormat::Xyz) {
    append(out, "%zu\n", n);
    append(out,
           "Properties=id:I:1:pos:R:3:velo:R:3:radius:R:1:omega:R:1:z0:R:1:fragment:I:1:fragment_size:I:1:"
           "bonds:I:1 Time=%.17g step=%llu pbc=\"F F F\"\n",
           s.t, static_cast<unsigned long long>(s.step));
    for (std::size_t i = 0; i < n; ++i)
      append(out, "%d %.17g 0 %.17g %.17g 0 %.17g %.17g %.17g %.17g %d %d %d\n", s.id[i], s.x[i], s.z[i], s.vx[i],
             s.vz[i], s.radius[i], s.omega[i], s.z0[i], s.fragment[i], s.fragment_size[i], s.bonds[i]);
    return out;
  }
  // The box: every grain inside, y one grain thick (the collapse is 2-D).
  double xlo = 0, xhi = 0, zlo = 0, zhi = 0, rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.radius[i];
    if (i == 0) xlo = s.x[i] - r, xhi = s.x[i] + r, zlo = s.z[i] - r, zhi = s.z[i] + r;
    xlo = std::min(xlo, s.x[i] - r), xhi = std::max(xhi, s.x[i] + r);
    zlo = std::min(zlo, s.z[i] - r), zhi = std::max(zhi, s.z[i] + r);
    rmax = std::max(rmax, r);
  }
  append(out, "ITEM: TIMESTEP\n%llu\nITEM: TIME\n%.17g\nITEM: NUMBER OF ATOMS\n%zu\n",
         static_cast<unsigned long long>(s.step), s.t, n);
  append(out, "ITEM: BOX BOUNDS ff ff ff\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", xlo, xhi, -rmax, rmax, zlo, zhi);
  out += "ITEM: ATOMS id type x y z vx vy vz radius omegay z0 fragment fragment_size bonds\n";
  for (std::size_t i = 0; i < n; ++i)
    append(out, "%d 1 %.17g 0 %.17g %.17g 0 %.17g %.17g %.17g %.17g %d %d %d\n", s.id[i] + 1, s.x[i], s.z[i], s.vx[i],
           s.vz[i], s.radius[i], s.omega[i], s.z0[i], s.fragment[i], s.fragment_size[i], s.bonds[i]);
  return out;
}

int cmd_export(const ExportOptions& o) {
  using namespace cli;
  namespace fs = std::filesystem;
  const ExportFormat format = o.format == "lammps" ? ExportFormat::Lammps : ExportFormat::Xyz;
  SnapshotIndex ix;
  try {
    ix = read_snapshot_index(o.run_file);
  } catch (const StoreError& e) {
    error(std::string("export: ") + e.what());
    return kExitInput;
  }
  const long count = static_cast<long>(ix.t.size());
  long first = 0, last = count - 1;
  if (!o.all) {
    const long k = o.snapshot < 0 ? count + o.snapshot : o.snapshot;
    if (k < 0 || k >= count) {
      error("export: " + o.run_file + " has snapshots 0.." + std::to_string(count - 1) + " (or -1 for the last), not " +
            std::to_string(o.snapshot));
      return kExitInput;
    }
    first = last = k;
  }
  const std::string out = !o.out.empty() ? o.out
                          : fs::path(o.run_file).replace_extension(format == ExportFormat::Xyz ? ".xyz" : ".dump").string();
  std::error_code ec;
  if (fs::exists(out, ec) && fs::equivalent(out, o.run_file, ec)) {
    error("export: --out " + out + " is the run file itself; name another file");
    return kExitInput;
  }
  if (fs::is_directory(out, ec)) {
    error("export: --out " + out + " is a directory; name a file in it, e.g. " + (fs::path(out) / "run.xyz").string());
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
  const std::string tmp = temp_path_for(out);
  try {
    {
      std::ofstream f(tmp, std::ios::binary);
      if (!f) throw StoreError("cannot write " + tmp);
      for (long k = first; k <= last; ++k) f << export_frame(read_snapshot(o.run_file, static_cast<std::size_t>(k)), format);
      if (!f.flush()) throw StoreError("cannot write " + tmp + " (disk full?)");
    }
    commit_file(tmp, out);
  } catch (const std::exception& e) {
    remove_file(tmp);
    error(std::string("export: ") + e.what());
    return kExitInput;
  }
  std::printf("talus export: %ld snapshot(s) of %s -> %s (%s)\n", last - first + 1, o.run_file.c_str(), out.c_str(),
              format == ExportFormat::Xyz ? "extended XYZ" : "LAMMPS dump");
  return kExitOk;
}

}  // namespace talus
