// roofline: the ceilings of this machine for Talus's step, measured by micro-benchmarks, so that a
// kernel figure (`talus bench`) can be set against what the hardware allows (docs/performance.md, "Limits").
//
//   build/bench/roofline [--particles 10000] [--pairs-per-particle 2.21] [--seconds 0.3]
//
// It measures, on one thread:
//   1. read and write bandwidth with the working set in each memory level (16 KiB ... 1 GiB);
//   2. loads through an index (the pair loop's line loads, the gather's pair forces): in slot order, within
//      a short reach (as in a list sorted along the bins) and at random;
//   3. the vector units' rate for independent multiplies and adds (the law is built without fused
//      multiply-adds, docs/performance.md "Vector widths and determinism");
//   4. the step's own pieces, with the engine's code (engine/pair_staging.hpp) on a synthetic column of the
//      same size and pair count as the standard scene: the pair law alone on staged pairs that stay in L1
//      (its arithmetic ceiling), the staging alone, the two together over the whole list, and a gather.
// and prints each ceiling as particle-steps per second, beside the bytes a particle-step must move.
// Timings are best-of over repetitions: what the machine can do when nothing disturbs it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "engine/pair_staging.hpp"

using namespace talus;
using Clock = std::chrono::steady_clock;

namespace {

double g_sink = 0;  // results are summed here so that the compiler keeps the work

// Best time of one call of f over repetitions lasting about `seconds` in all (at least 3).
template <class F>
double best_time(F&& f, double seconds) {
  double best = 1e300, total = 0;
  for (int rep = 0; rep < 3 || total < seconds; ++rep) {
    const auto t0 = Clock::now();
    f();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    best = std::min(best, dt), total += dt;
    if (rep > 10000) break;
  }
  return best;
}

typedef double V8 __attribute__((vector_size(64)));

double read_bw(std::vector<double>& a, double seconds) {
  const std::size_t n = a.size();
  const std::size_t reps = std::max<std::size_t>(1, (64u << 20) / (n * 8));  // >= 64 MB read a call
  const double t = best_time(
      [&] {
        V8 s0 = {}, s1 = {}, s2 = {}, s3 = {};
        for (std::size_t r = 0; r < reps; ++r)
          for (std::size_t i = 0; i + 32 <= n; i += 32) {
            V8 x0, x1, x2, x3;
            std::memcpy(&x0, &a[i], 64), std::memcpy(&x1, &a[i + 8], 64);
            std::memcpy(&x2, &a[i + 16], 64), std::memcpy(&x3, &a[i + 24], 64);
            s0 += x0, s1 += x1, s2 += x2, s3 += x3;
          }
        const V8 s = s0 + s1 + s2 + s3;
        for (int l = 0; l < 8; ++l) g_sink += s[l];
      },
      seconds);
  return double(reps) * n * 8 / t;
}

double write_bw(std::vector<double>& a, double seconds) {
  const std::size_t n = a.size();
  const std::size_t reps = std::max<std::size_t>(1, (64u << 20) / (n * 8));
  double v = 1.0;
  const double t = best_time(
      [&] {
        for (std::size_t r = 0; r < reps; ++r) {
          v += 1.0;
          for (std::size_t i = 0; i < n; ++i) a[i] = v;
        }
        g_sink += a[n / 2];
      },
      seconds);
  return double(reps) * n * 8 / t;
}

// Indexed loads of 64-byte lines (the pair loop's) through idx, summed.
double gather_lines(const std::vector<PackedParticle>& lines, const std::vector<int32_t>& idx, double seconds) {
  const double t = best_time(
      [&] {
        V8 s = {};
        for (int32_t k : idx) {
          V8 x;
          std::memcpy(&x, &lines[k], 64);
          s += x;
        }
        for (int l = 0; l < 8; ++l) g_sink += s[l];
      },
      seconds);
  return idx.size() / t;
}

// Indexed loads of doubles (the gather's pair forces) through idx.
double gather_doubles(const std::vector<double>& a, const std::vector<int32_t>& idx, double seconds) {
  const double t = best_time(
      [&] {
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        std::size_t i = 0;
        for (; i + 4 <= idx.size(); i += 4) s0 += a[idx[i]], s1 += a[idx[i + 1]], s2 += a[idx[i + 2]], s3 += a[idx[i + 3]];
        for (; i < idx.size(); ++i) s0 += a[idx[i]];
        g_sink += s0 + s1 + s2 + s3;
      },
      seconds);
  return idx.size() / t;
}

// Independent vector multiplies and adds (no FMA: the engine is built with -ffp-contract=off).
double vector_flops(double seconds) {
  constexpr int kAcc = 12;
  const long iters = 2000000;
  const double t = best_time(
      [&] {
        V8 a[kAcc] = {}, m = {}, c = {};
        volatile double seed = 1e-12;  // unknown to the compiler: nothing folds
        for (int l = 0; l < 8; ++l) m[l] = 1.0 + seed * l, c[l] = seed * 1e3;
        for (int k = 0; k < kAcc; ++k)
          for (int l = 0; l < 8; ++l) a[k][l] = 1.0 + k + l;
        for (long i = 0; i < iters; ++i)
          for (int k = 0; k < kAcc; ++k) {
            a[k] = a[k] * m;
            a[k] = a[k] + c;
          }
        for (int k = 0; k < kAcc; ++k) g_sink += a[k][0];
      },
      seconds);
  return double(iters) * kAcc * 2 * 8 / t;
}

// A column in slot order like the standard scene's: a triangular lattice `width` grains wide, each grain
// paired with up to three forward neighbours, some dropped so that the list holds `ppp` pairs a particle.
struct Column {
  std::vector<PackedParticle> lines;
  std::vector<int32_t> first, second;
  std::vector<int32_t> start, inc;  // incidence: for each particle, its pairs (q << 1 | side), in pair order
  std::vector<double> xi;
  std::vector<uint8_t> bond;
};

Column make_column(int n, double ppp) {
  Column c;
  const int width = std::max(2, int(std::lround(std::sqrt(double(n)))));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  c.lines.resize(n);
  for (int k = 0; k < n; ++k) {
    const int row = k / width, col = k % width;
    const double r = 0.5 * (1.0 + 0.1 * u(rng));
    c.lines[k] = {col + 0.5 * (row % 2), row * 0.866, 1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng),
                  1e-2 * u(rng), r};
  }
  const double keep = std::min(1.0, ppp / 3.0);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int k = 0; k < n; ++k) {
    const int row = k / width, col = k % width;
    const int up = row % 2 ? col + 1 : col - 1;  // odd rows sit half a grain to the right
    const int nb[3] = {col + 1 < width ? k + 1 : -1, k + width, up >= 0 && up < width ? k + width - col + up : -1};
    for (int j : nb)
      if (j > k && j < n && u01(rng) < keep) c.first.push_back(k), c.second.push_back(j);
  }
  const std::size_t m = c.first.size();
  c.xi.assign(2 * m, 0.0), c.bond.assign(2 * m, 1);
  std::vector<std::vector<int32_t>> by(n);
  for (std::size_t q = 0; q < m; ++q) by[c.first[q]].push_back(int32_t(q << 1)), by[c.second[q]].push_back(int32_t(q << 1 | 1));
  c.start.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) {
    c.start[k + 1] = c.start[k] + int32_t(by[k].size());
    c.inc.insert(c.inc.end(), by[k].begin(), by[k].end());
  }
  return c;
}

struct Args {
  int particles = 10000;
  double ppp = 2.21;
  double seconds = 0.3;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "roofline: %s needs a value\n", s.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (s == "--particles") a.particles = std::atoi(next());
    else if (s == "--pairs-per-particle") a.ppp = std::atof(next());
    else if (s == "--seconds") a.seconds = std::atof(next());
    else {
      std::fprintf(stderr, "roofline: unknown option %s (--particles N, --pairs-per-particle P, --seconds S)\n", s.c_str());
      std::exit(2);
    }
  }
  if (a.particles < 100 || !(a.ppp > 0) || !(a.seconds > 0)) {
    std::fprintf(stderr, "roofline: --particles >= 100, --pairs-per-particle > 0 and --seconds > 0\n");
    std::exit(2);
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  const double sec = args.seconds;
#ifdef __AVX512F__
  const char* isa = "AVX-512";
#elif defined(__AVX__)
  const char* isa = "AVX";
#else
  const char* isa = "scalar";
#endif
  std::printf("roofline: one thread, %s build; best of repetitions\n\n", isa);

  std::printf("1. bandwidth by working set\n   %10s %12s %12s\n", "set", "read GB/s", "write GB/s");
  std::vector<std::pair<double, double>> bw;  // (set bytes, min(read, write) B/s)
  for (std::size_t kib : {16, 256, 2048, 16384, 131072, 1048576}) {
    std::vector<double> a(kib * 1024 / 8, 1.0);
    const double r = read_bw(a, sec), w = write_bw(a, sec);
    bw.push_back({kib * 1024.0, std::min(r, w)});
    std::printf("   %7zu KiB %12.1f %12.1f\n", kib, r / 1e9, w / 1e9);
  }

  const int n = args.particles;
  Column col = make_column(n, args.ppp);
  const std::size_t m = col.first.size();
  std::printf("\n2. indexed loads (%d lines of 64 B = %.0f KiB; %zu indices)\n", n, n * 64 / 1024.0, 2 * m);
  {
    std::vector<int32_t> seq(2 * m), near(2 * m), rnd(2 * m);
    std::mt19937_64 rng(3);
    for (std::size_t q = 0; q < m; ++q) near[2 * q] = col.first[q], near[2 * q + 1] = col.second[q];
    for (std::size_t i = 0; i < 2 * m; ++i) seq[i] = int32_t(i * n / (2 * m)), rnd[i] = int32_t(rng() % n);
    std::printf("   64 B lines, slot order        %8.1f M/s\n", gather_lines(col.lines, seq, sec) / 1e6);
    std::printf("   64 B lines, the pair list's   %8.1f M/s\n", gather_lines(col.lines, near, sec) / 1e6);
    std::printf("   64 B lines, random            %8.1f M/s\n", gather_lines(col.lines, rnd, sec) / 1e6);
    std::vector<double> f(m, 1.0);
    std::vector<int32_t> inc(col.inc.size());
    for (std::size_t e = 0; e < inc.size(); ++e) inc[e] = col.inc[e] >> 1;
    std::vector<int32_t> big(inc.size());
    std::vector<double> fbig(16u << 20, 1.0);  // 128 MB: past every cache
    for (std::size_t e = 0; e < big.size(); ++e) big[e] = int32_t(rng() % fbig.size());
    std::printf("   doubles, the incidence's      %8.1f M/s\n", gather_doubles(f, inc, sec) / 1e6);
    std::printf("   doubles, random in 128 MB     %8.1f M/s\n", gather_doubles(fbig, big, sec) / 1e6);
  }

  const double flops = vector_flops(sec);
  std::printf("\n3. vector multiply + add, independent: %.1f GFLOP/s\n", flops / 1e9);

  std::printf("\n4. the step's pieces (engine/pair_staging.hpp), %d particles, %zu pairs (%.2f a particle)\n", n, m,
              double(m) / n);
  const ContactConstants cc = {1e10, 2.857e9, 1.78e6, 0.6, 1e4, 0.125, 1.17e-5, 1.0 / 2.857e9};
  std::vector<double> fx(m), fz(m), ft(m), diss(m), broken(m), ov(m);
  PairStage st;
  // (a) the law alone, on kStagePairs staged pairs that stay in L1
  stage_pairs(col.lines.data(), col.first.data(), col.second.data(), 0, std::min(m, kStagePairs), st);
  const std::size_t blk = std::min(m, kStagePairs);
  const int laps = 4000;
  const double t_law = best_time(
                           [&] {
                             for (int l = 0; l < laps; ++l) {
                               std::fill(col.bond.begin(), col.bond.begin() + blk, uint8_t(1));
                               staged_law(cc, st, 0, blk, col.xi.data(), col.xi.data() + m, col.bond.data(),
                                          col.bond.data() + m, fx.data(), fz.data(), ft.data(), diss.data(),
                                          broken.data(), ov.data());
                             }
                             g_sink += fx[0];
                           },
                           sec) /
                       (double(laps) * blk);
  // (b) the staging alone over the whole list
  const double t_stage = best_time(
                             [&] {
                               for (std::size_t s0 = 0; s0 < m; s0 += kStagePairs) {
                                 stage_pairs(col.lines.data(), col.first.data(), col.second.data(), s0,
                                             std::min(m, s0 + kStagePairs), st);
                                 g_sink += st.dx[0];
                               }
                             },
                             sec) /
                         m;
  // (c) both over the whole list: the pair phase
  const double t_pairs = best_time(
                             [&] {
                               for (std::size_t s0 = 0; s0 < m; s0 += kStagePairs) {
                                 const std::size_t s1 = std::min(m, s0 + kStagePairs);
                                 stage_pairs(col.lines.data(), col.first.data(), col.second.data(), s0, s1, st);
                                 staged_law(cc, st, s0, s1, col.xi.data(), col.xi.data() + m, col.bond.data(),
                                            col.bond.data() + m, fx.data(), fz.data(), ft.data(), diss.data(),
                                            broken.data(), ov.data());
                               }
                               g_sink += fx[m / 2];
                             },
                             sec) /
                         m;
  // (d) a gather: each particle's forces from its pairs in pair order, and a kick written to its line
  std::vector<PackedParticle> next(col.lines);
  const double t_gather = best_time(
                              [&] {
                                for (int k = 0; k < n; ++k) {
                                  double sx = 0, sz = 0, stq = 0;
                                  for (int32_t e = col.start[k]; e < col.start[k + 1]; ++e) {
                                    const int32_t q = col.inc[e] >> 1;
                                    if (col.inc[e] & 1) sx -= fx[q], sz -= fz[q];
                                    else sx += fx[q], sz += fz[q];
                                    stq += ft[q];
                                  }
                                  PackedParticle c = col.lines[k];
                                  c.vx += 1e-6 * sx, c.vz += 1e-6 * (sz - 9.81), c.w += 1e-6 * stq;
                                  c.x += 1e-6 * c.vx, c.z += 1e-6 * c.vz;
                                  next[k] = c;
                                }
                                g_sink += next[n / 2].x;
                              },
                              sec) /
                          n;
  // The present kernel's pieces (engine/stepper.cpp): (e) staging + law over the whole list with each stage's
  // forces added to the two particles' sums in pair order (one 32-byte vector a particle) from the stage in L1,
  // and (f) the gather from the sums: each particle's sum read and cleared, a kick written to its line.
  typedef double Force4 __attribute__((vector_size(32)));
  std::vector<Force4> sums(n, Force4{});
  StageOut so;
  const double t_adds = best_time(
                            [&] {
                              for (std::size_t s0 = 0; s0 < m; s0 += kStagePairs) {
                                const std::size_t s1 = std::min(m, s0 + kStagePairs);
                                stage_pairs(col.lines.data(), col.first.data(), col.second.data(), s0, s1, st);
                                staged_law(cc, st, 0, s1 - s0, col.xi.data() + s0, col.xi.data() + m + s0,
                                           col.bond.data() + s0, col.bond.data() + m + s0, so.fx, so.fz, so.ft,
                                           so.diss, so.broken, so.ov);
                                for (std::size_t q = s0; q < s1; ++q) {
                                  const std::size_t o = q - s0;
                                  sums[col.first[q]] += Force4{so.fx[o], so.fz[o], so.ft[o], 0.0};
                                  sums[col.second[q]] += Force4{-so.fx[o], -so.fz[o], so.ft[o], 0.0};
                                }
                              }
                              g_sink += sums[n / 2][0];
                            },
                            sec) /
                        m;
  const double t_gather_sums = best_time(
                                   [&] {
                                     for (int k = 0; k < n; ++k) {
                                       const Force4 f = sums[k];
                                       sums[k] = Force4{};
                                       PackedParticle c = col.lines[k];
                                       c.vx += 1e-6 * f[0], c.vz += 1e-6 * (f[1] - 9.81), c.w += 1e-6 * f[2];
                                       c.x += 1e-6 * c.vx, c.z += 1e-6 * c.vz;
                                       next[k] = c;
                                     }
                                     g_sink += next[n / 2].x;
                                   },
                                   sec) /
                               n;
  const double ppp = double(m) / n;
  std::printf("   law alone, staged in L1     %6.2f ns a pair\n", t_law * 1e9);
  std::printf("   staging alone               %6.2f ns a pair\n", t_stage * 1e9);
  std::printf("   staging + law, whole list   %6.2f ns a pair\n", t_pairs * 1e9);
  std::printf("   gather + kick               %6.2f ns a particle\n", t_gather * 1e9);
  std::printf("   staging + law + adds to the sums %6.2f ns a pair   (the present kernel's pair phase)\n",
              t_adds * 1e9);
  std::printf("   gather from the sums + kick      %6.2f ns a particle (its gather)\n", t_gather_sums * 1e9);
  const double t_ps = ppp * t_pairs + t_gather;
  const double t_now = ppp * t_adds + t_gather_sums;
  std::printf("\nceilings, particle-steps/s at %.2f pairs a particle:\n", ppp);
  std::printf("   the law's arithmetic alone            %8.3g\n", 1.0 / (ppp * t_law));
  std::printf("   pair phase + gather, no step overhead %8.3g   (per-pair force arrays)\n", 1.0 / t_ps);
  std::printf("   the present kernel's pieces           %8.3g   (forces added to the sums)\n", 1.0 / t_now);
  // What a particle-step moves in the present kernel, by array (docs/performance.md "Limits"): per pair the
  // two indices (8 B), the spring and bond read and written (18 B); per particle its line written and read
  // (128 B), its force sum read and cleared (64 B), what the gather reads and writes (mass r 1/m 1/I x_ref
  // z_ref, the angle read and written: 64 B). (The kernel before it also wrote and read per-pair forces,
  // energies and overlaps and read the incidence, 104 B a pair, and wrote the state arrays, 72 B a particle:
  // about 540 B a particle-step.)
  const double bytes = ppp * (8 + 18) + (128 + 64 + 64);
  // The working set: what one step of one thread touches (its lines, its sums, the arrays it reads, the
  // springs and bonds in two copies, the pairs' slots).
  const double set = n * (64 + 32 + 7 * 8) + m * (8 + 2 * 9);
  double level_bw = bw.back().second;
  for (const auto& [b, v] : bw)
    if (b >= set) {
      level_bw = v;
      break;
    }
  std::printf("   memory: %.0f B a particle-step, working set %.1f MiB, at its level's %.1f GB/s %8.3g\n", bytes,
              set / (1 << 20), level_bw / 1e9, level_bw / bytes);
  std::printf("   (sink %g)\n", g_sink > 0 ? 1.0 : 0.0);
  return 0;
}
