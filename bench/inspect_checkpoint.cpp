// bench/inspect_checkpoint: why is a run still going, and where does its time go? Loads a campaign
// checkpoint (<store>.d/checkpoints/<run_id>.ckpt), or a settled column (<store>.d/settled/<id>.bin,
// released here), steps it on for a while and prints what the stop rule sees: the rms speed against its
// threshold, bonds broken, list rebuilds, and the fastest grains with where they are and what holds them
// (contacts, bonds); and the engine's time split (neighbour list, forces, first half kick) of each chunk.
// A settled column is released with the parameters it was saved with: those of the first run that
// settled it (runs that differ only after settling, e.g. in Bo, share the file), so its Bo may not be
// the one you want.
//
//   (built with the project: bench/CMakeLists.txt)
//   build/bench/inspect_checkpoint results/validation-brittle.d/checkpoints/cd4ff71365cf0d67.ckpt [tau_ff_more] [chunks] [threads]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "bench/state_file.hpp"
#include "engine/simulation.hpp"

using namespace talus;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: inspect_checkpoint FILE.ckpt|FILE.bin [tau_ff to step, default 5] [chunks, default 10] [threads, default 1]\n");
    return 2;
  }
  const std::string path = argv[1];
  const double more = argc > 2 ? std::atof(argv[2]) : 5.0;
  const int chunks = argc > 3 ? std::atoi(argv[3]) : 10;
  std::string id;
  Simulation sim = bench::load_state_file(path, argc > 4 ? std::atoi(argv[4]) : 1, /*allow_settled=*/true,
                                          "inspect_checkpoint", &id);
  if (sim.phase() == Phase::Settled) sim.release();
  const Params& p = sim.params();
  const double tau = sim.column().tau_ff, v_rest = p.rest_velocity * std::sqrt(p.gravity * p.radius);
  std::printf("run %s: Bo = %g, N = %lld, t = %.2f tau_ff, rest threshold %.3g m/s (rms)\n", id.c_str(), p.bo,
              (long long)p.particles, sim.time() / tau, v_rest);
  const uint64_t steps = uint64_t(more * tau / p.dt() / chunks);
  for (int c = 0; c < chunks; ++c) {
    StepProfile profile;  // the chunk's time split
    sim.stepper().set_profile(&profile);
    const int64_t before = sim.bonds_intact();
    const std::size_t rebuilds_before = sim.pairs().rebuilds();
    sim.step(steps);
    const Particles& q = sim.particles();
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < q.size(); ++k)
      if (q.mobile(k)) idx.push_back(k);
    auto speed = [&](std::size_t k) { return std::hypot(q.vx[k], q.vz[k]); };
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return speed(a) > speed(b); });
    int fast = 0;
    double v2 = 0;
    for (auto k : idx) fast += speed(k) > v_rest, v2 += speed(k) * speed(k);
    std::printf("t = %7.2f tau_ff: rms %.3g m/s, broke %lld bonds, %zu list rebuilds (a grain moved skin/2), %d grains "
                "faster than the threshold; fastest:",
                sim.time() / tau, std::sqrt(v2 / std::max<std::size_t>(1, idx.size())),
                (long long)(before - sim.bonds_intact()), sim.pairs().rebuilds() - rebuilds_before, fast);
    // and what holds each: its contacts and bonds (a grain hanging from a single bond swings undamped,
    // docs/physics.md "Standing still on average")
    for (std::size_t i = 0; i < std::min<std::size_t>(3, idx.size()); ++i) {
      const std::size_t k = idx[i];
      int touching = 0, bonds = 0;
      for (const bench::Hold& h : bench::what_holds(sim, k)) touching += h.gap < 0, bonds += h.bonded;
      std::printf(" %.3g m/s at (%.1f, %.1f) [id %d, %d contact(s), %d bond(s)]", speed(k), q.x[k], q.z[k], q.id[k],
                  touching, bonds);
    }
    sim.stepper().set_profile(nullptr);
    std::printf("\n   time: neighbour %.3f s, force %.3f s, integrate %.3f s over %llu steps\n", profile.neighbour,
                profile.force, profile.integrate, (unsigned long long)steps);
  }
  return 0;
}
