// bench/stream_kick: the first half kick's loop (14 arrays read, 8 written, plus the packed
// 64-byte line), over n particles, repeated. Run it alone and on both vCPUs at once to see whether two
// threads' kicks could slow each other through the memory system (docs/performance.md, session 4):
//
//   g++ -O3 -march=native -ffp-contract=off -fopenmp bench/stream_kick.cpp -o build/bench/stream_kick
//   taskset -c 0 build/bench/stream_kick 5000 40000 & taskset -c 1 build/bench/stream_kick 5000 40000; wait
#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

struct alignas(64) Line { double v[8]; };

// The kick's signature and body (engine/integrator.cpp first_half_range): __restrict arrays, the packed
// line, the displacement maximum over the bits of d2. Vectorises like it (check with -fopt-info-vec).
uint64_t kick(std::size_t n, double dt, double* __restrict x, double* __restrict z, double* __restrict th,
              double* __restrict vx, double* __restrict vz, double* __restrict w, double* __restrict ux,
              double* __restrict uz, const double* __restrict fx, const double* __restrict fz,
              const double* __restrict tq, const double* __restrict im, const double* __restrict ii,
              const double* __restrict xr, const double* __restrict zr, const double* __restrict r,
              Line* __restrict pk) {
  const double h = 0.5 * dt;
  uint64_t m = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double uxk = vx[k] + dt * fx[k] * im[k], uzk = vz[k] + dt * fz[k] * im[k];
    ux[k] = uxk, uz[k] = uzk;
    const double vxk = vx[k] + h * fx[k] * im[k], vzk = vz[k] + h * fz[k] * im[k], wk = w[k] + h * tq[k] * ii[k];
    vx[k] = vxk, vz[k] = vzk, w[k] = wk;
    const double xk = x[k] + dt * vxk, zk = z[k] + dt * vzk;
    x[k] = xk, z[k] = zk, th[k] += dt * wk;
    pk[k] = {{xk, zk, vxk, vzk, uxk, uzk, wk, r[k]}};
    const double dx = xk - xr[k], dz = zk - zr[k], d2 = dx * dx + dz * dz;
    uint64_t bits;
    std::memcpy(&bits, &d2, sizeof bits);
    m = bits > m ? bits : m;
  }
  return m;
}

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::atol(argv[1]) : 10000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20000;
  std::vector<double> x(n, 1), z(n, 1), th(n), vx(n, 1), vz(n), w(n), ux(n), uz(n), fx(n, 1), fz(n, 1), tq(n, 1),
      im(n, 1e-3), ii(n, 1e-3), xr(n), zr(n), r(n, 0.5);
  std::vector<Line> pk(n);
  uint64_t m = 0;
  const double t0 = omp_get_wtime();
  for (int s = 0; s < reps; ++s)
    m ^= kick(n, 1e-5, x.data(), z.data(), th.data(), vx.data(), vz.data(), w.data(), ux.data(), uz.data(), fx.data(),
              fz.data(), tq.data(), im.data(), ii.data(), xr.data(), zr.data(), r.data(), pk.data());
  const double t = omp_get_wtime() - t0;
  std::printf("n %zu: %.3f ns per particle (%.3f s) check %g %llu\n", n, t / reps / n * 1e9, t, pk[n / 2].v[0],
              (unsigned long long)(m & 1));
}
