// bench/profile_bench: `talus bench` without the command line, for valgrind --tool=callgrind.
// Valgrind 3.19 cannot decode AVX-512, so profile a build without it (the AVX2 kernel):
//   cmake -S . -B build-avx2 -DCMAKE_CXX_FLAGS=-mno-avx512f && cmake --build build-avx2 --target profile_bench
//   valgrind --tool=callgrind build-avx2/bench/profile_bench 10000 10     (and 50: the difference is 40 steps)
//   profile_bench N STEPS [CACHE_DIR]
#include <cstdio>
#include <cstdlib>

#include "study/run/bench_column.hpp"

int main(int argc, char** argv) {
  talus::Params p;
  p.particles = argc > 1 ? std::atoll(argv[1]) : 10000;
  p.bo = 0;
  const unsigned long long steps = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 20;
  const talus::BenchResult b = talus::run_bench(p, steps, 1, argc > 3 ? argv[3] : ".cache/bench");
  std::printf("profile_bench: N = %lld, %llu steps, %.4g particle-steps/s, %.3f pairs/particle\n",
              (long long)b.particles, steps, b.particle_steps_per_s, b.pairs_per_particle);
  return 0;
}
