#include "study/store/export_formats.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/grain_stress.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/snapshot_file.hpp"
#include "study/store/store.hpp"

namespace talus {

namespace {

void append(std::string& out, const char* fmt, auto... v) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, fmt, v...);
  out.append(buf, static_cast<std::size_t>(std::max(0, n)));
}

// The fields of snapshot_fields that `s` holds, as extra columns after the state's: their names (the xyz
// Properties' "name:R:1" or the dump's "name"), and one grain's values. In the x-y plane z becomes y.
std::string extra_names(const Snapshot& s, ExportFormat format, bool xy) {
  const bool xyz = format == ExportFormat::Xyz;
  std::string out;
  if (!s.contacts.empty())
    out += xyz ? ":contact_force:R:3:contacts:I:1" : " contact_fx contact_fy contact_fz contacts";
  if (!s.stress_xx.empty()) {
    const char* names[] = {"stress_xx", xy ? "stress_xy" : "stress_xz", xy ? "stress_yy" : "stress_zz", "pressure",
                           "shear_stress"};
    for (const char* name : names) out += xyz ? std::string(":") + name + ":R:1" : std::string(" ") + name;
  }
  return out;
}
void append_extra(std::string& out, const Snapshot& s, std::size_t i, bool xy) {
  if (!s.contacts.empty()) {
    const double fx = s.contact_fx[i], fz = s.contact_fz[i];
    append(out, " %.17g %.17g %.17g %d", fx, xy ? fz : 0.0, xy ? 0.0 : fz, s.contacts[i]);
  }
  if (!s.stress_xx.empty()) {
    const double xx = s.stress_xx[i], xz = s.stress_xz[i], zz = s.stress_zz[i];
    append(out, " %.17g %.17g %.17g %.17g %.17g", xx, xz, zz, in_plane_pressure(xx, zz), in_plane_shear(xx, xz, zz));
  }
}

}  // namespace

std::vector<int32_t> release_bonds_of(const Snapshot& first) {
  std::vector<int32_t> by_id;
  for (std::size_t i = 0; i < first.id.size(); ++i) {
    const auto id = static_cast<std::size_t>(first.id[i]);
    if (by_id.size() <= id) by_id.resize(id + 1, 0);
    by_id[id] = first.bonds[i];
  }
  return by_id;
}

std::string export_frame(const Snapshot& s, const std::vector<int32_t>& release_bonds, ExportFormat format,
                         ExportPlane plane) {
  const std::size_t n = s.id.size();
  auto broken = [&](std::size_t i) {
    const auto id = static_cast<std::size_t>(s.id[i]);
    return (id < release_bonds.size() ? release_bonds[id] : s.bonds[i]) - s.bonds[i];
  };
  const bool xy = plane == ExportPlane::Xy;
  // Each grain's position and velocity as 3-vectors in the chosen plane, and its spin about the normal.
  auto vec = [xy](double a, double b) { return xy ? std::array<double, 3>{a, b, 0} : std::array<double, 3>{a, 0, b}; };
  std::string out;
  out.reserve(200 * (n + 1));
  if (format == ExportFormat::Xyz) {
    append(out, "%zu\n", n);
    append(out,
           "Properties=id:I:1:pos:R:3:velo:R:3:radius:R:1:omega:R:1:z0:R:1:fragment:I:1:fragment_size:I:1:"
           "bonds:I:1:broken:I:1%s Time=%.17g step=%llu pbc=\"F F F\"\n",
           extra_names(s, format, xy).c_str(), s.t, static_cast<unsigned long long>(s.step));
    for (std::size_t i = 0; i < n; ++i) {
      const auto p = vec(s.x[i], s.z[i]), v = vec(s.vx[i], s.vz[i]);
      append(out, "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %d %d %d", s.id[i], p[0], p[1], p[2],
             v[0], v[1], v[2], s.radius[i], xy ? -s.omega[i] : s.omega[i], s.z0[i], s.fragment[i], s.fragment_size[i],
             s.bonds[i], broken(i));
      append_extra(out, s, i, xy);
      out += '\n';
    }
    return out;
  }
  // The box: every grain inside; the direction normal to the plane one grain thick and centred on 0 (the
  // collapse is 2-D; a 2-D LAMMPS box must straddle z = 0).
  double xlo = 0, xhi = 0, zlo = 0, zhi = 0, rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.radius[i];
    if (i == 0) xlo = s.x[i] - r, xhi = s.x[i] + r, zlo = s.z[i] - r, zhi = s.z[i] + r;
    xlo = std::min(xlo, s.x[i] - r), xhi = std::max(xhi, s.x[i] + r);
    zlo = std::min(zlo, s.z[i] - r), zhi = std::max(zhi, s.z[i] + r);
    rmax = std::max(rmax, r);
  }
  // ITEM: TIME comes before ITEM: TIMESTEP: LAMMPS's read_dump skips a TIME item only there.
  append(out, "ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%llu\nITEM: NUMBER OF ATOMS\n%zu\n", s.t,
         static_cast<unsigned long long>(s.step), n);
  if (xy)
    append(out, "ITEM: BOX BOUNDS ff ff pp\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", xlo, xhi, zlo, zhi, -rmax, rmax);
  else
    append(out, "ITEM: BOX BOUNDS ff ff ff\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", xlo, xhi, -rmax, rmax, zlo, zhi);
  append(out, "ITEM: ATOMS id type x y z vx vy vz radius %s z0 fragment fragment_size bonds broken%s\n",
         xy ? "omegaz" : "omegay", extra_names(s, format, xy).c_str());
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = vec(s.x[i], s.z[i]), v = vec(s.vx[i], s.vz[i]);
    append(out, "%d 1 %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %d %d %d", s.id[i] + 1, p[0], p[1],
           p[2], v[0], v[1], v[2], s.radius[i], xy ? -s.omega[i] : s.omega[i], s.z0[i], s.fragment[i],
           s.fragment_size[i], s.bonds[i], broken(i));
    append_extra(out, s, i, xy);
    out += '\n';
  }
  return out;
}

}  // namespace talus
