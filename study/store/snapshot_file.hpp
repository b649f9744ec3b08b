// Snapshots and the crack record in a run file (docs/store.md, "Snapshots and cracks"), and the XDMF
// file beside it that lets ParaView and VisIt open the snapshots as a time series.
//
//   /snapshots/                 attributes: count, particles (mobile grains at release), tau_ff [s]
//   /snapshots/t, /snapshots/step      one entry per snapshot
//   /snapshots/<k>/             k = 000000, 000001, ...: attributes t [s], t_tff, step; one row per grain
//                               present, by permanent id: id, position (n x 3: x, 0, z) [m], velocity (n x 3)
//                               [m/s], omega [rad/s], radius [m], z0 [m], fragment, fragment_size, bonds;
//                               on request (snapshot_fields) contact_force (n x 3) [N], contacts, stress_xx,
//                               stress_xz, stress_zz, pressure, shear_stress [Pa];
//                               bond_rows (m x 2: rows of the two grains of each intact bond), crack_rows
//                               (c x 2: of each bond broken since release), crack_t [s], crack_t_tff
//   /snapshots/walls/           the immobile spheres of the floor and walls: position (n x 3) [m], radius [m]
//   /runs/<run_id>/cracks/      t, t_intact [s], a, b (permanent ids): one entry per broken bond
//
// Every snapshot dataset is chunked and deflate-compressed (with the shuffle filter). /snapshots sits at
// the run file's root, not under /runs/<run_id>/: the campaign store copies each run's group and so
// leaves the bulky snapshots in the run files; the small crack record goes with the run.
// Every function here takes hdf5_mutex() itself.
#pragma once
#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/run_result.hpp"

namespace talus {

// Into an open run file being written (under the caller's hdf5_mutex()).
// `cracks` (the run's crack record, when recorded) gives each broken bond the time it broke; without it, a
// bond's time is that of the first snapshot that finds it broken.
void write_snapshots(H5::H5File& f, const std::vector<Snapshot>& snaps, double tau_ff,
                     const CrackRecord* cracks = nullptr);
void write_cracks(H5::Group& run, const CrackRecord& c);
// nullopt-like: c.recorded = false when the run group has no cracks/.
CrackRecord read_cracks(const H5::Group& run);

// What /snapshots of a run file holds, without the grains.
struct SnapshotIndex {
  std::vector<double> t;
  std::vector<uint64_t> step;
  std::vector<int64_t> rows;  // grains in each snapshot
  std::vector<int64_t> bond_rows, crack_rows;  // intact and broken bonds in each (empty: not recorded)
  int64_t walls = 0;                           // immobile spheres in /snapshots/walls
  bool contacts = false, stress = false;       // the fields of snapshot_fields that the snapshots hold
  double tau_ff = 0;
};
// "store" or "run", the root attribute `kind` of a Talus file (a file without it and with one run under /runs
// is a run file). Checks the seal first; throws StoreError, naming the file, for a missing, damaged or
// foreign file.
std::string talus_file_kind(const std::string& path);
// The id of the one run of a run file.
std::string run_id_of_run_file(const std::string& path);
// Throws StoreError when the file is no complete run file or has no snapshots (checks the seal first).
SnapshotIndex read_snapshot_index(const std::string& run_file);
Snapshot read_snapshot(const std::string& run_file, std::size_t k);

// The XDMF 2 text for a run file whose /snapshots are `index`; `h5_name` is how the XDMF names the run
// file (its file name: the two files sit side by side).
std::string xdmf_text(const std::string& h5_name, const SnapshotIndex& index);
// `run_file` with its extension replaced by .xdmf.
std::string xdmf_path_for(const std::string& run_file);
// The index of snapshots about to be written.
SnapshotIndex snapshot_index_of(const std::vector<Snapshot>& snaps, double tau_ff);
// Writes xdmf_path_for(run_file) atomically for a run file with these snapshots; with none, removes a
// stale one.
void write_xdmf_beside(const std::string& run_file, const SnapshotIndex& index);

}  // namespace talus
