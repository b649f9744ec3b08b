// bench/omp_sync_cost: what one synchronisation costs on this machine, two threads (docs/notes/performance-log.md,
// 2026-12-13, 20–22 h): a libgomp barrier, a libgomp fork/join (an empty parallel region), and a barrier of one
// atomic counter and a sense flag for comparison (spins only: not for a shared machine).
//
//   (built with the project: bench/CMakeLists.txt)
//   OMP_WAIT_POLICY=active build/bench/omp_sync_cost; OMP_WAIT_POLICY=passive build/bench/omp_sync_cost
#include <omp.h>

#include <atomic>
#include <cstdio>

int main() {
  constexpr int kRounds = 20000;
  const double t0 = omp_get_wtime();
#pragma omp parallel num_threads(2)
  for (int i = 0; i < kRounds; ++i) {
#pragma omp barrier
  }
  const double t1 = omp_get_wtime();
  for (int i = 0; i < kRounds; ++i) {
#pragma omp parallel num_threads(2)
    { asm volatile(""); }
  }
  const double t2 = omp_get_wtime();
  std::atomic<int> count{0}, sense{0};
#pragma omp parallel num_threads(2)
  {
    int mine = 0;
    for (int i = 0; i < kRounds; ++i) {
      mine ^= 1;
      if (count.fetch_add(1) == 1) {
        count.store(0);
        sense.store(mine);
      } else {
        while (sense.load() != mine) {
        }
      }
    }
  }
  const double t3 = omp_get_wtime();
  std::printf("libgomp barrier %.2f us, libgomp fork/join %.2f us, atomic barrier %.2f us (two threads)\n",
              (t1 - t0) / kRounds * 1e6, (t2 - t1) / kRounds * 1e6, (t3 - t2) / kRounds * 1e6);
}
