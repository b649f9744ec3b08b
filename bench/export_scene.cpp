// bench/export_scene: writes the Talus standard bench scene (settled column from the bench
// cache, released: right wall removed) as a LAMMPS data file, plus a LAMMPS include file with
// the contact-law constants read from talus::Params, so that LAMMPS runs the very same state.
//
//   export_scene --particles N --bo B [--seed S --a A] --cache DIR --out PREFIX  ->  PREFIX.data, PREFIX.vars
//
// The cache is the one `talus bench` writes (default .cache/bench); a column not in it is settled here
// (as talus bench does) and added to it.
// Mapping: Talus (x, z) -> LAMMPS (x, y); Talus rotates about +y with a point velocity
// omega (r_z, -r_x), LAMMPS 2-D rotates about +z with omega_z (-r_y, r_x): omega_z = -omega.
// Atom types: 1 mobile, 2 floor, 3 left wall. Densities are rho_s, so that LAMMPS's masses are
// sphere masses (4/3 pi R^3 rho); the script checks that the total mass agrees.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/params.hpp"
#include "engine/simulation.hpp"
#include "study/common/atomic_file.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/run/settled_column.hpp"

using namespace talus;

int main(int argc, char** argv) {
  Params p;
  std::string cache = ".cache/bench", out = "build/bench/scene";
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i], v = argv[i + 1];
    if (k == "--particles") p.particles = std::atoll(v.c_str());
    else if (k == "--bo") p.bo = std::atof(v.c_str());
    else if (k == "--seed") p.seed = std::atoll(v.c_str());
    else if (k == "--a") p.a = std::atof(v.c_str());
    else if (k == "--cache") cache = v;
    else if (k == "--out") out = v;
    else {
      std::fprintf(stderr, "export_scene: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (std::string why = p.check(); !why.empty()) {
    std::fprintf(stderr, "export_scene: %s\n", why.c_str());
    return 2;
  }
  // The settled-column cache that `talus bench` uses (study/run/settled_column.hpp).
  const std::string id = settle_id(p), file = settled_column_path(cache, id);
  std::optional<Simulation> column = read_settled_column(file, id, 1, {});
  if (!column) {
    std::printf("export_scene: settling N = %lld, a = %g, seed = %lld (no %s yet)\n", (long long)p.particles, p.a,
                (long long)p.seed, file.c_str());
    Simulation fresh(p, 1);
    fresh.build_column();
    if (fresh.settle({}) != Outcome::AtRest) {
      std::fprintf(stderr, "export_scene: settling failed: %s\n", fresh.failure().c_str());
      return 1;
    }
    make_dirs(cache);
    column.emplace(keep_settled_column(fresh, file, id, 1, {}));
  }
  Simulation& sim = *column;
  sim.adopt_params(p);
  sim.release();
  const Particles& s = sim.particles();
  const Column& c = sim.column();

  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  std::size_t n_mobile = 0, n_floor = 0, n_wall = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    xlo = std::min(xlo, s.x[k] - s.radius[k]), xhi = std::max(xhi, s.x[k] + s.radius[k]);
    ylo = std::min(ylo, s.z[k] - s.radius[k]), yhi = std::max(yhi, s.z[k] + s.radius[k]);
    if (s.kind[k] == Kind::Mobile) ++n_mobile;
    else if (s.kind[k] == Kind::Floor) ++n_floor;
    else if (s.kind[k] == Kind::LeftWall) ++n_wall;
  }
  // Room for the collapse: above the column, and beyond the floor's ends.
  xlo -= 2.0, xhi += 2.0, ylo -= 2.0, yhi += 0.5 * (yhi - ylo) + 2.0;

  std::FILE* f = std::fopen((out + ".data").c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + out + ".data");
  std::fprintf(f, "Talus bench scene: N = %lld mobile, settled and released (a = %.4g, L0 = %.6g m, H0 = %.6g m)\n\n",
               (long long)p.particles, c.a, c.L0, c.H0);
  std::fprintf(f, "%zu atoms\n3 atom types\n\n", s.size());
  std::fprintf(f, "%.10g %.10g xlo xhi\n%.10g %.10g ylo yhi\n-0.5 0.5 zlo zhi\n\n", xlo, xhi, ylo, yhi);
  std::fprintf(f, "Atoms # sphere\n\n");
  // atom-ID atom-type diameter density x y z
  for (std::size_t k = 0; k < s.size(); ++k) {
    int type = s.kind[k] == Kind::Mobile ? 1 : s.kind[k] == Kind::Floor ? 2 : 3;
    std::fprintf(f, "%d %d %.17g %.17g %.17g %.17g 0\n", s.id[k] + 1, type, 2.0 * s.radius[k], p.density, s.x[k],
                 s.z[k]);
  }
  // Velocities: atom-ID vx vy vz wx wy wz (immobile atoms at rest)
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t k = 0; k < s.size(); ++k) {
    const bool mob = s.kind[k] == Kind::Mobile;
    std::fprintf(f, "%d %.17g %.17g 0 0 0 %.17g\n", s.id[k] + 1, mob ? s.vx[k] : 0.0, mob ? s.vz[k] : 0.0,
                 mob ? -s.omega[k] : 0.0);
  }
  std::fclose(f);

  double mass_mobile = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.kind[k] == Kind::Mobile) mass_mobile += s.mass[k];
  std::FILE* v = std::fopen((out + ".vars").c_str(), "w");
  if (!v) throw std::runtime_error("cannot write " + out + ".vars");
  std::fprintf(v, "# constants of the Talus scene (talus::Params), written by bench/export_scene\n");
  std::fprintf(v, "variable n_mobile equal %zu\n", n_mobile);
  std::fprintf(v, "variable n_floor equal %zu\nvariable n_wall equal %zu\n", n_floor, n_wall);
  std::fprintf(v, "variable kn equal %.17g\nvariable kt equal %.17g\n", p.kn, p.kt());
  std::fprintf(v, "variable gamma equal %.17g\nvariable mu equal %.17g\n", p.gamma(), p.friction);
  std::fprintf(v, "variable m0 equal %.17g\nvariable density equal %.17g\n", p.m0(), p.density);
  std::fprintf(v, "variable dt equal %.17g\nvariable skin equal %.17g\n", p.dt(), p.skin_length());
  std::fprintf(v, "variable g equal %.17g\nvariable mass_mobile equal %.17g\n", p.gravity, mass_mobile);
  std::fprintf(v, "variable L0 equal %.17g\nvariable H0 equal %.17g\n", c.L0, c.H0);
  std::fclose(v);
  std::printf("export_scene: %s.data (%zu mobile, %zu floor, %zu wall atoms; a = %.4g, L0 = %.5g m, "
              "H0 = %.5g m), %s.vars\n",
              out.c_str(), n_mobile, n_floor, n_wall, c.a, c.L0, c.H0, out.c_str());
  return 0;
}
