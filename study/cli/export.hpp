// `talus export RUN.h5`: a run file's snapshots as extended XYZ (OVITO) or a LAMMPS dump
// (store/export_formats.hpp; docs/store.md, "Snapshots in other programs").
#pragma once
#include <string>

namespace talus {

struct ExportOptions {
  std::string run_file, format = "xyz", out, plane = "xz";
  std::string run_id;  // with a campaign store as run_file: which run (its run file <store>.d/runs/<id>.h5)
  int snapshot = -1;   // K, or negative counting from the end (-1: the last)
  bool all = false;    // every snapshot (the default when no --snapshot is given)
  bool force = false;  // overwrite an existing output file
};
// Writes the file atomically; exit code 0, or 2 with a message naming the file and the fix.
int cmd_export(const ExportOptions& o);

}  // namespace talus
