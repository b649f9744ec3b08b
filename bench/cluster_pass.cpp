// Cost of one cluster pass on 10 000 particles (a 100 x 100 triangular packing whose neighbours
// overlap slightly, with the pairs a Verlet list would hold): the recorder does one contact and one
// bond pass per sample, so this must stay a small fraction of a step (~0.5 ms at 10 000 particles).
#include <benchmark/benchmark.h>

#include <vector>

#include "analysis/clusters.hpp"

namespace {

struct Packing {
  std::vector<double> x, z, r;
  std::vector<int32_t> first, second;
  std::vector<uint8_t> member, bonded;
  Packing() {
    const int nx = 100, nz = 100;
    for (int j = 0; j < nz; ++j)
      for (int i = 0; i < nx; ++i) {
        x.push_back(i * 0.999 + (j % 2) * 0.4995);
        z.push_back(j * 0.999 * 0.8660254037844386);
        r.push_back(0.5);
      }
    for (int j = 0; j < nz; ++j)
      for (int i = 0; i < nx; ++i)
        for (int dj = 0; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int k = j * nx + i, jj = j + dj, ii = i + di;
            if (jj >= nz || ii < 0 || ii >= nx || jj * nx + ii <= k) continue;
            const int kk = jj * nx + ii;
            const double dx = x[kk] - x[k], dz = z[kk] - z[k];
            if (dx * dx + dz * dz < 1.2 * 1.2) first.push_back(k), second.push_back(kk);
          }
    member.assign(x.size(), 1);
    for (std::size_t p = 0; p < first.size(); ++p) bonded.push_back(p % 3 != 0);
  }
};
const Packing& packing() {
  static const Packing p;
  return p;
}

void BM_ContactClusters(benchmark::State& state) {
  const Packing& p = packing();
  for (auto _ : state) benchmark::DoNotOptimize(talus::contact_clusters(p.x, p.z, p.r, p.member, p.first, p.second));
}
void BM_BondClusters(benchmark::State& state) {
  const Packing& p = packing();
  for (auto _ : state) benchmark::DoNotOptimize(talus::bond_clusters(p.member, p.first, p.second, p.bonded));
}
BENCHMARK(BM_ContactClusters)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BondClusters)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
