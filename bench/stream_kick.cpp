// bench/stream_kick: the first half kick's loop (14 arrays read, 8 written, plus the packed
// 64-byte line), over n particles, repeated. Run it alone and on both vCPUs at once to see whether two
// threads' kicks could slow each other through the memory system (docs/performance.md, sessions 4 and 6):
//
//   g++ -O3 -march=native -ffp-contract=off -fopenmp bench/stream_kick.cpp -o build/bench/stream_kick
//   taskset -c 0 build/bench/stream_kick 5000 40000 & taskset -c 1 build/bench/stream_kick 5000 40000; wait
//   build/bench/stream_kick 5000 20000 M     two threads in one process, n particles each (session 6):
//     M = 1 private arrays (each thread allocates and first touches its own), a barrier after each sweep
//     M = 2 private arrays, no barrier;  M = 3 one set of arrays for 2n, each thread its half, a barrier
// It prints the time per particle of each thread's sweeps (barrier waits left out), averaged over both.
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

// The kick's arrays for n particles.
struct Arrays {
  std::vector<double> x, z, th, vx, vz, w, ux, uz, fx, fz, tq, im, ii, xr, zr, r;
  std::vector<Line> pk;
  explicit Arrays(std::size_t n)
      : x(n, 1), z(n, 1), th(n), vx(n, 1), vz(n), w(n), ux(n), uz(n), fx(n, 1), fz(n, 1), tq(n, 1), im(n, 1e-3),
        ii(n, 1e-3), xr(n), zr(n), r(n, 0.5), pk(n) {}
  uint64_t sweep(std::size_t o, std::size_t n) {  // particles o .. o + n
    return kick(n, 1e-5, x.data() + o, z.data() + o, th.data() + o, vx.data() + o, vz.data() + o, w.data() + o,
                ux.data() + o, uz.data() + o, fx.data() + o, fz.data() + o, tq.data() + o, im.data() + o,
                ii.data() + o, xr.data() + o, zr.data() + o, r.data() + o, pk.data() + o);
  }
};

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::atol(argv[1]) : 10000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20000;
  const int mode = argc > 3 ? std::atoi(argv[3]) : 0;
  if (mode < 0 || mode > 3) {
    std::fprintf(stderr, "usage: stream_kick [n] [reps] [mode 0..3]\n");
    return 2;
  }
  uint64_t m = 0;
  double t = 0;
  if (mode == 0) {
    Arrays a(n);
    const double t0 = omp_get_wtime();
    for (int s = 0; s < reps; ++s) m ^= a.sweep(0, n);
    t = omp_get_wtime() - t0;
  } else {
    Arrays* shared = mode == 3 ? new Arrays(2 * n) : nullptr;
    double busy[2] = {0, 0};
#pragma omp parallel num_threads(2) reduction(^ : m)
    {
      const int th = omp_get_thread_num();
      Arrays* own = shared ? nullptr : new Arrays(n);  // allocated and first touched by this thread
      Arrays& a = shared ? *shared : *own;
      const std::size_t o = shared ? th * n : 0;
#pragma omp barrier
      for (int s = 0; s < reps; ++s) {
        const double b0 = omp_get_wtime();
        m ^= a.sweep(o, n);
        busy[th] += omp_get_wtime() - b0;
        if (mode != 2) {
#pragma omp barrier
        }
      }
      delete own;
    }
    delete shared;
    t = 0.5 * (busy[0] + busy[1]);
  }
  std::printf("mode %d, n %zu: %.3f ns per particle (%.3f s) check %llu\n", mode, n, t / reps / n * 1e9, t,
              (unsigned long long)(m & 1));
}
