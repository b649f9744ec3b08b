// bench/rebuild_time: the time of one neighbour-list rebuild (binning, pairs, carrying springs and bonds
// over by id, incidence) on a released settled column, averaged over 200 rebuilds (docs/performance.md,
// "The pair list"). The column is a settled column of `talus bench`'s cache (.cache/bench/*.bin) or of a
// store (<store>.d/settled/*.bin). Built against an engine from before commit 36daeb9 it reads only files
// written before it (a later file has a REVISION section the older reader does not know).
//
//   (built with the project: bench/CMakeLists.txt; against another commit's engine, build that commit)
//   taskset -c 1 build/bench/rebuild_time .cache/bench/<settle_id>.bin
#include <omp.h>

#include <cstdio>

#include "state_file.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: rebuild_time SETTLED.bin\n");
    return 2;
  }
  talus::Simulation sim = talus::bench::load_state_file(argv[1], 1, true, "rebuild_time");
  sim.release();
  sim.step(500);  // into the collapse: the list has springs and, with Bo > 0, bonds
  constexpr int kReps = 200;
  const double range = sim.params().bo > 0.0 ? sim.params().bond_range() : 0.0;
  const double t0 = omp_get_wtime();
  for (int i = 0; i < kReps; ++i) sim.pairs_mut().rebuild(sim.particles_mut(), range, sim.pairs().skin(), true);
  std::printf("rebuild: %.1f us (N %zu, pairs %zu)\n", (omp_get_wtime() - t0) / kReps * 1e6, sim.particles().size(),
              sim.pairs().size());
}
