// bench/snapshot_cost: what one snapshot costs (docs/store.md, "What a snapshot costs"), without and with the
// contact forces and stress side by side on the same states: the time to capture it (CaptureRecorder: the
// grains by id, their fragments and bonds; with snapshot_fields all, the pass of engine/grain_stress.hpp
// too), the time to write it into a run file (chunked, deflated), its bytes there, and its bytes in memory
// and in each checkpoint. The state
// is N grains of the paper's radii on a jittered grid, bonded to their neighbours (Bo = 50) and moving at
// random (about 1 m/s), stepped 200 steps: full-precision doubles, which compress as a collapse's do.
//
//   cmake --build build --target snapshot_cost
//   build/bench/snapshot_cost 2000 && build/bench/snapshot_cost 10000   [N [snapshots, default 20]]
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "analysis/capture.hpp"
#include "engine/rng.hpp"
#include "engine/simulation.hpp"
#include "study/store/snapshot_file.hpp"

using namespace talus;

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 2000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20;
  Params prm;
  prm.bo = 50;
  Simulation sim(prm);
  Particles& p = sim.particles_mut();
  const long nx = std::lround(std::sqrt(double(n)));
  uint64_t state = 12345;
  auto uniform = [&] {  // splitmix64 in [0, 1)
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull, z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1p-53;
  };
  for (long i = 0; i < n; ++i) {
    const double r = prm.radius * (1 + prm.polydispersity * (2 * uniform() - 1));
    p.add(1.16 * double(i % nx) + 0.01 * uniform(), 1.16 * double(i / nx) + 10 + 0.01 * uniform(), r, prm.density,
          Kind::Mobile);
    p.vx.back() = 2 * uniform() - 1, p.vz.back() = 2 * uniform() - 1;
  }
  sim.begin_free_run();
  // The same states captured twice, side by side: the state alone, and with the contact forces and stress
  // (snapshot_fields all, engine/grain_stress.hpp).
  AnalysisParams ap;
  ap.snapshot_every_tff = 1e-12;  // every step
  AnalysisParams ap_all = ap;
  ap_all.snapshot_fields = kSnapshotAll;
  struct Side {
    const char* name;
    CaptureRecorder cap;
    double capture = 0;
  } sides[] = {{"state", CaptureRecorder{ap}}, {"state + contacts + stress", CaptureRecorder{ap_all}}};
  for (Side& side : sides) side.cap.sample(sim);  // release: step 0
  for (int k = 0; k < reps; ++k) {
    sim.step(10);
    for (Side& side : sides) {
      const double t0 = omp_get_wtime();
      side.cap.sample(sim);
      side.capture += omp_get_wtime() - t0;
    }
  }
  std::printf("N %ld, bonds %lld, per snapshot:\n", n, (long long)sim.bonds_made());
  for (const Side& side : sides) {
    const std::string path = "snapshot_cost.h5";
    const double w0 = omp_get_wtime();
    {
      H5::H5File f(path, H5F_ACC_TRUNC);
      write_snapshots(f, side.cap.snapshots(), 1.0);
    }
    const double write = omp_get_wtime() - w0;
    const double count = double(side.cap.snapshots().size());
    const double bytes = double(std::filesystem::file_size(path)) / count;
    std::ostringstream ck;
    side.cap.save(ck);
    std::printf("  %-26s capture %.2f ms, write %.2f ms, %.0f bytes in the run file (%.1f per grain), "
                "%.0f bytes in memory and each checkpoint (%.1f per grain)\n",
                side.name, side.capture / reps * 1e3, write / count * 1e3, bytes, bytes / double(n),
                double(ck.str().size()) / count, double(ck.str().size()) / count / double(n));
    std::filesystem::remove(path);
  }
}
