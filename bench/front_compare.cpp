// bench/front_compare: the Talus side of the physics check against LAMMPS. Loads the bench scene's
// settled column (as export_scene does), releases it at Bo = 0 and steps it, printing at given times
// (in tau_ff) global measures that LAMMPS computes the same way (bench/lammps/front.in):
//   front = max(x + R) over mobile grains, <x>, <z> (mean centre), kinetic energy (translation + rotation).
//   front_compare --particles N [--seed S --a A] --cache DIR --times "0.25 0.5 1" [--zero-springs 1] [--dump PREFIX]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "engine/simulation.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/run/settled_column.hpp"

using namespace talus;

int main(int argc, char** argv) {
  Params p;
  std::string cache = ".cache/bench", times = "0.25 0.5 1";
  int threads = 1;
  bool zero_springs = false;
  std::string dump;           // when set: DUMP.<steps>.txt holds "id x z radius" of the mobile grains  // start with no tangential history, as LAMMPS does (it cannot read it)
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i], v = argv[i + 1];
    if (k == "--particles") p.particles = std::atoll(v.c_str());
    else if (k == "--cache") cache = v;
    else if (k == "--times") times = v;
    else if (k == "--threads") threads = std::atoi(v.c_str());
    else if (k == "--zero-springs") zero_springs = v == "1";
    else if (k == "--seed") p.seed = std::atoll(v.c_str());
    else if (k == "--a") p.a = std::atof(v.c_str());
    else if (k == "--dump") dump = v;
  }
  p.bo = 0;
  const std::string id = settle_id(p);
  std::optional<Simulation> column = read_settled_column(settled_column_path(cache, id), id, threads, {});
  if (!column) {
    std::fprintf(stderr, "front_compare: no settled column in %s: run `talus bench` first\n", cache.c_str());
    return 1;
  }
  Simulation& sim = *column;
  sim.adopt_params(p);
  sim.release();
  if (zero_springs) {
    // A test-bench change of the state (not of the physics): the step that follows recomputes the forces.
    for (double& xi : sim.pairs_mut().spring_mut()) xi = 0.0;
  }
  const double tff = sim.column().tau_ff, dt = p.dt();
  std::istringstream ts(times);
  double f;
  uint64_t done = 0;
  std::printf("# Talus: t/tau_ff steps front[m] mean_x[m] mean_z[m] KE[J]   (tau_ff = %.6g s, dt = %.6g s)\n", tff, dt);
  while (ts >> f) {
    const uint64_t target = static_cast<uint64_t>(std::llround(f * tff / dt));
    if (target > done) sim.step(target - done), done = target;
    const Particles& s = sim.particles();
    double front = -1e300, sx = 0, sz = 0, ke = 0;
    double n = 0;  // mobile mass: <x>, <z> are the centre of mass, as LAMMPS's xcm()
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (!s.mobile(k)) continue;
      front = std::max(front, s.x[k] + s.radius[k]);
      sx += s.mass[k] * s.x[k], sz += s.mass[k] * s.z[k], n += s.mass[k];
      ke += 0.5 * s.mass[k] * (s.vx[k] * s.vx[k] + s.vz[k] * s.vz[k]) +
            0.5 * s.omega[k] * s.omega[k] / s.inv_inertia[k];
    }
    if (!dump.empty()) {
      std::FILE* d = std::fopen((dump + "." + std::to_string(done) + ".txt").c_str(), "w");
      for (std::size_t k = 0; k < s.size(); ++k)
        if (s.mobile(k)) std::fprintf(d, "%d %.9g %.9g %.9g\n", s.id[k] + 1, s.x[k], s.z[k], s.radius[k]);
      std::fclose(d);
    }
    std::printf("TALUS %.4g %llu %.6g %.6g %.6g %.6g\n", f, (unsigned long long)done, front, sx / n, sz / n, ke);
    std::fflush(stdout);
  }
  return 0;
}
