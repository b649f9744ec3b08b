// A run file's snapshots as text (`talus export`, cli/export.cpp) that particle viewers and tools read
// (docs/store.md, "Snapshots in other programs"):
//   xyz     extended XYZ, one frame a snapshot (OVITO, ASE): Properties=id:I:1:pos:R:3:velo:R:3:radius:R:1:...
//           ...:bonds:I:1:broken:I:1 (intact bonds of the grain, and its bonds broken since release)
//   lammps  a LAMMPS text dump (ITEM: TIME, ITEM: TIMESTEP, ... ITEM: ATOMS id type x y z vx vy vz radius ...),
//           as LAMMPS's `dump_modify time yes` writes it and its `read_dump` reads it; LAMMPS ids start at 1,
//           so id = permanent id + 1
// A run that recorded snapshot_fields adds their columns at the end of each row: contact_force:R:3 and
// contacts:I:1 (xyz) or contact_fx contact_fy contact_fz contacts (lammps); stress_xx stress_xz stress_zz
// pressure shear_stress [Pa] (in the x-y plane stress_xy and stress_yy).
// The collapse lies in the x-z plane (y = 0); `plane = xy` writes it in x-y (z = 0), the plane of a 2-D
// LAMMPS model (`dimension 2`). Reals are written with %.17g: they read back to the same doubles.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/run_result.hpp"

namespace talus {

enum class ExportFormat { Xyz, Lammps };
// Xz: (x, 0, z) as in the run file. Xy: (x, z, 0), and the spin about y becomes the spin about z, -omega
// (the frame (x, z, -y) is right-handed).
enum class ExportPlane { Xz, Xy };

// One frame of `s` in `format`. `release_bonds[id]` is the grain's count of bonds at release (the first
// snapshot's `bonds`, by permanent id): each grain's `broken` column is that count less its bonds now, the
// bonds of the grain broken since release (bonds are never made after it).
std::string export_frame(const Snapshot& s, const std::vector<int32_t>& release_bonds, ExportFormat format,
                         ExportPlane plane = ExportPlane::Xz);
// release_bonds of the first snapshot.
std::vector<int32_t> release_bonds_of(const Snapshot& first);


}  // namespace talus
