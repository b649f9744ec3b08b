// bench/follow_grain: follows one grain of a campaign checkpoint (the fastest, unless an id is given)
// while the run steps on: its position, velocity, spin and radius, what holds it (contacts, bonds, and
// the grains at the other end), and the run's energy budget (its total minus the total at load: what the
// integration gains or loses). It found the grain that swings for ever under a single bond
// (docs/physics.md, "Standing still on average").
//
//   (built with the project: bench/CMakeLists.txt)
//   build/bench/follow_grain <store>.d/checkpoints/<run_id>.ckpt [tau_ff to step, 1] [chunks, 20] [grain id]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "bench/state_file.hpp"
#include "engine/simulation.hpp"

using namespace talus;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: follow_grain FILE.ckpt [tau_ff to step, default 1] [chunks, default 20] [grain id]\n");
    return 2;
  }
  const std::string path = argv[1];
  const double more = argc > 2 ? std::atof(argv[2]) : 1.0;
  const int chunks = argc > 3 ? std::atoi(argv[3]) : 20;
  int grain = argc > 4 ? std::atoi(argv[4]) : -1;
  std::string id;
  Simulation sim = bench::load_state_file(path, 1, /*allow_settled=*/false, "follow_grain", &id);
  const double tau = sim.column().tau_ff, e0 = sim.energy().total();
  const Particles& q = sim.particles();
  if (grain < 0) {  // the fastest mobile grain now
    double best = -1;
    for (std::size_t k = 0; k < q.size(); ++k)
      if (q.mobile(k) && std::hypot(q.vx[k], q.vz[k]) > best) best = std::hypot(q.vx[k], q.vz[k]), grain = q.id[k];
  }
  std::printf("run %s at t = %.3f tau_ff (tau_ff = %.4g s), following grain %d\n", id.c_str(), sim.time() / tau, tau,
              grain);
  const uint64_t steps = std::max<uint64_t>(1, uint64_t(more * tau / sim.params().dt() / chunks));
  for (int c = 0; c < chunks; ++c) {
    sim.step(steps);
    std::size_t k = q.size();
    for (std::size_t j = 0; j < q.size(); ++j)
      if (q.id[j] == grain) k = j;
    if (k == q.size()) return std::fprintf(stderr, "follow_grain: no grain %d\n", grain), 1;
    std::string held;
    int touching = 0, bonds = 0;
    for (const bench::Hold& h : bench::what_holds(sim, k)) {
      touching += h.gap < 0, bonds += h.bonded;
      char buf[160];
      std::snprintf(buf, sizeof buf, " [%s grain %d at (%.3f, %.3f), R %.3f, gap %.2e]",
                    h.bonded ? "bond to" : "contact with", q.id[h.other], q.x[h.other], q.z[h.other],
                    q.radius[h.other], h.gap);
      held += buf;
    }
    std::printf("t %8.3f tau_ff: (%.3f, %.3f) v (%+.4f, %+.4f) m/s, spin %+.3f /s, R %.3f; %d contact(s), %d bond(s)%s; "
                "energy budget %+.3g J\n",
                sim.time() / tau, q.x[k], q.z[k], q.vx[k], q.vz[k], q.omega[k], q.radius[k], touching, bonds,
                held.c_str(), sim.energy().total() - e0);
  }
  return 0;
}
