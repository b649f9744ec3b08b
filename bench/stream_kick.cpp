// bench/stream_kick: a loop shaped like the first half kick (15 arrays read, 9 written, plus the packed
// 64-byte line), over n particles, repeated. Run it alone and on both vCPUs at once to see whether two
// threads' kicks could slow each other through the memory system (docs/performance.md, session 4):
//
//   g++ -O3 -march=native -ffp-contract=off -fopenmp bench/stream_kick.cpp -o build/bench/stream_kick
//   taskset -c 0 build/bench/stream_kick 5000 40000 & taskset -c 1 build/bench/stream_kick 5000 40000; wait
#include <omp.h>
#include <cstdio>
#include <cstdlib>
#include <vector>
struct alignas(64) L { double a[8]; };
int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? atol(argv[1]) : 10000;
  const int reps = argc > 2 ? atoi(argv[2]) : 20000;
  std::vector<double> x(n, 1), z(n, 1), th(n), vx(n, 1), vz(n), w(n), ux(n), uz(n), fx(n, 1), fz(n, 1), tq(n, 1),
      im(n, 1e-3), ii(n, 1e-3), xr(n), zr(n), r(n, 0.5);
  std::vector<L> pk(n);
  const double dt = 1e-5, h = 0.5 * dt;
  double t0 = omp_get_wtime();
  for (int s = 0; s < reps; ++s) {
    for (std::size_t k = 0; k < n; ++k) {
      const double uxk = vx[k] + dt * fx[k] * im[k], uzk = vz[k] + dt * fz[k] * im[k];
      ux[k] = uxk, uz[k] = uzk;
      const double vxk = vx[k] + h * fx[k] * im[k], vzk = vz[k] + h * fz[k] * im[k], wk = w[k] + h * tq[k] * ii[k];
      vx[k] = vxk, vz[k] = vzk, w[k] = wk;
      const double xk = x[k] + dt * vxk, zk = z[k] + dt * vzk;
      x[k] = xk, z[k] = zk, th[k] += dt * wk;
      pk[k] = {{xk, zk, vxk, vzk, uxk, uzk, wk, r[k]}};
    }
  }
  double t = omp_get_wtime() - t0;
  printf("n %zu: %.3f ns per particle (%.3f s) chk %g\n", n, t / reps / n * 1e9, t, pk[n / 2].a[0]);
}
