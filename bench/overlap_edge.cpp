// bench/overlap_edge: the stiffness edge of docs/stability.md. Settles one column per k_n (Bo = 0, the
// paper's values otherwise) and prints the largest overlap between a mobile grain and anything, in R0,
// the height at which it sits, and delta * k_n (constant if the forces are set by the weight alone).
// The overlap at the base of a column at rest is its weight on the contacts over k_n, so the k_n at
// which it reaches 1 % of R0 follows from one settled column per height.
//
//   (built with the project: bench/CMakeLists.txt)
//   build/bench/overlap_edge --particles 10000 --a 16.1 --kn 1e8,1e9
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "engine/simulation.hpp"

using namespace talus;

int main(int argc, char** argv) {
  long long n = 2000;
  double a = 16.1;
  int threads = 1;
  std::vector<double> kns = {1e8, 1e9};
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--particles")) n = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--a")) a = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--kn")) {
      kns.clear();
      std::stringstream ss(argv[i + 1]);
      for (std::string t; std::getline(ss, t, ',');) kns.push_back(std::atof(t.c_str()));
    } else {
      std::fprintf(stderr, "usage: overlap_edge [--particles N] [--a A] [--kn K1,K2,...] [--threads T]\n");
      return 2;
    }
  }
  std::printf("# N = %lld, a = %g (target), Bo = 0; overlaps of the settled column\n", n, a);
  std::printf("# %-9s %-10s %8s %10s %12s %12s  %s\n", "kn", "outcome", "H0/R0", "max d/R0", "z/H0 of max",
              "d*kn [N]", "failure");
  for (double kn : kns) {
    Params p;
    p.particles = n, p.a = a, p.kn = kn, p.bo = 0;
    const std::string why = p.check();
    if (!why.empty()) {
      std::fprintf(stderr, "overlap_edge: %s\n", why.c_str());
      return 2;
    }
    Simulation sim(p, threads);
    sim.build_column();
    const Outcome o = sim.settle({});
    const Particles& q = sim.particles();
    const PairList& pl = sim.pairs();
    double worst = 0, z_worst = 0;
    for (std::size_t k = 0; k < pl.size(); ++k) {
      const int32_t i = pl.first()[k], j = pl.second()[k];
      if (!q.mobile(i) && !q.mobile(j)) continue;
      const double d = q.radius[i] + q.radius[j] - std::hypot(q.x[i] - q.x[j], q.z[i] - q.z[j]);
      if (d > worst) worst = d, z_worst = 0.5 * (q.z[i] + q.z[j]);
    }
    double H0 = 0;  // the settled height, max(z + R) over the mobile grains (Column::H0 is set at release)
    for (std::size_t k = 0; k < q.size(); ++k)
      if (q.mobile(k)) H0 = std::max(H0, q.z[k] + q.radius[k]);
    const double R0 = p.radius;
    std::printf("  %-9.3g %-10s %8.1f %10.4g %12.3f %12.4g  %s\n", kn, outcome_name(o), H0 / R0, worst / R0, H0 > 0 ? z_worst / H0 : 0.0, worst * kn, sim.failure().c_str());
    std::fflush(stdout);
  }
  return 0;
}
