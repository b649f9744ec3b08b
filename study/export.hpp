// `talus export RUN.h5`: a run file's snapshots as text that particle viewers and tools read
// (docs/store.md, "Snapshots in other programs"):
//   xyz     extended XYZ, one frame a snapshot (OVITO, ASE): Properties=id:I:1:pos:R:3:velo:R:3:radius:R:1:...
//   lammps  a LAMMPS text dump (ITEM: TIMESTEP ... ITEM: ATOMS id type x y z vx vy vz radius ...), which
//           OVITO and LAMMPS's own tools read; LAMMPS ids start at 1, so id = permanent id + 1
// Reals are written with %.17g: they read back to the same doubles.
#pragma once
#include <string>

#include "analysis/run_result.hpp"

namespace talus {

enum class ExportFormat { Xyz, Lammps };

// One frame of `s` in `format`.
std::string export_frame(const Snapshot& s, ExportFormat format);

struct ExportOptions {
  std::string run_file, format = "xyz", out;
  int snapshot = -1;  // K, or negative counting from the end (-1: the last)
  bool all = false;   // every snapshot (the default when no --snapshot is given)
};
// Writes the file atomically; exit code 0, or 2 with a message naming the file and the fix.
int cmd_export(const ExportOptions& o);

}  // namespace talus
