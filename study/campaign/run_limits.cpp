#include "study/campaign/run_limits.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <thread>

#include "study/campaign/cost_model.hpp"

namespace talus {

std::optional<std::string> read_input_file(const std::string& path, std::uintmax_t max_bytes, std::string* why) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    *why = std::string("cannot be read: ") + std::strerror(errno);
    return std::nullopt;
  }
  if (!S_ISREG(st.st_mode)) {  // (a FIFO would block, /dev/zero never ends)
    *why = std::string("is ") +
           (S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
            : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)             ? "a device"
                                                                      : "not a regular file") +
           ", not a file: give the path of a regular file";
    return std::nullopt;
  }
  const std::string too_big = "is larger than the limit of " + format_bytes(double(max_bytes)) +
                              " for a file read whole; is it the right file?";
  if (std::uintmax_t(st.st_size) > max_bytes) {
    *why = too_big + " (it has " + format_bytes(double(st.st_size)) + ")";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = std::string("cannot be read: ") + std::strerror(errno);
    return std::nullopt;
  }
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {  // bounded: the file may grow while it is read
    text.append(buf, std::size_t(in.gcount()));
    if (text.size() > max_bytes) {
      *why = too_big;
      return std::nullopt;
    }
  }
  return text;
}

std::string format_bytes(double b) {
  char buf[64];
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 1000 && u < 6) b /= 1000, ++u;
  if (u == 0) std::snprintf(buf, sizeof buf, "%.0f bytes", b);
  else std::snprintf(buf, sizeof buf, "%.3g %s", b, units[u]);
  return buf;
}

std::string cost_problem(const Params& p) {
  const RunCost c = CostModel().expected(p);
  const double total = c.total();
  const double steps_per_tau = std::min(grid_tau(p), column_tau(p)) / p.dt();
  char buf[600];
  if (!(steps_per_tau >= kMinStepsPerFreeFall)) {
    std::snprintf(buf, sizeof buf,
                  "the time step dt = %.3g s is %.3g of the column's free-fall time %.3g s (at most 1/%g): grains "
                  "would fall through their contacts within a few steps; raise kn or lower dt_factor (dt = "
                  "dt_factor x tau_c, tau_c = pi sqrt(m0/kn)/sqrt(1 - beta^2), docs/physics.md)",
                  p.dt(), 1.0 / steps_per_tau, std::min(grid_tau(p), column_tau(p)), kMinStepsPerFreeFall);
    return buf;
  }
  if (!(total <= kMaxRunParticleSteps)) {
    std::snprintf(buf, sizeof buf,
                  "the run is expected to cost %.3g particle-steps (%.3g steps of dt = %.3g s over a free-fall time "
                  "of %.3g s), past the limit of %.3g for one run: lower particles, raise dt_factor (or lower kn), "
                  "or shorten max_tff / hold_tff",
                  total, total / double(p.particles), p.dt(), column_tau(p), kMaxRunParticleSteps);
    return buf;
  }
  return "";
}

namespace {
// Measured with /usr/bin/time -f %M on `talus simulate` (N = 500 and 2000, 2026-12-25): 17.9 and 19.8 MB,
// so about 1.2 KB a grain over the program's own 17 MB; rounded up. Snapshots: 500 grains with 2000
// snapshots took 290 MB more, about 290 bytes a grain and snapshot (72 in the snapshot, the rest their
// copies in the checkpoint and the run file as they are written).
constexpr double kBaseBytes = 32e6, kBytesPerGrain = 2000, kBytesPerSnapshotGrain = 300;
}  // namespace

MemoryEstimate estimate_memory(const RunSpec& r) {
  const Params& p = r.engine;
  const AnalysisParams& a = r.analysis;
  MemoryEstimate m;
  const double n = double(p.particles);
  m.state = kBaseBytes + kBytesPerGrain * n;
  if (a.snapshot_every_tff > 0 || a.snapshots > 0) {
    const CostModel prior;
    const double tau = prior.collapse_tau(p);                      // the collapse's expected length, in tau_ff
    const double steps = tau * column_tau(p) / p.dt();              // its steps: at most one snapshot a step
    double count = a.snapshots > 0 ? 1.5 * double(a.snapshots) + 1 : tau / a.snapshot_every_tff + 1;
    if (a.snapshot_every_tff > 0 && a.snapshots > 0) count = std::max(count, tau / a.snapshot_every_tff + 1);
    m.snapshot_count = std::min(count, steps + 1);
    m.snapshots = m.snapshot_count * n * kBytesPerSnapshotGrain;
  }
  return m;
}

double available_memory() {
  double avail = 0;
  std::ifstream in("/proc/meminfo");
  for (std::string key; in >> key;) {
    double kb = 0;
    std::string unit;
    in >> kb >> unit;
    if (key == "MemAvailable:") {
      avail = kb * 1024.0;
      break;
    }
  }
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    avail = avail > 0 ? std::min(avail, double(rl.rlim_cur)) : double(rl.rlim_cur);
  return avail;
}

std::string memory_problem(const std::vector<RunSpec>& runs, int jobs, double available) {
  if (runs.empty() || !(available > 0)) return "";
  std::vector<std::pair<double, const RunSpec*>> need;
  for (const auto& r : runs) need.push_back({estimate_memory(r).total(), &r});
  std::sort(need.begin(), need.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  const std::size_t at_once = std::min<std::size_t>(need.size(), std::size_t(std::max(1, jobs)));
  double sum = 0;
  for (std::size_t i = 0; i < at_once; ++i) sum += need[i].first;
  if (sum <= available) return "";
  const RunSpec& r = *need.front().second;
  const MemoryEstimate m = estimate_memory(r);
  std::string s = "run " + r.id + (r.label.empty() ? "" : " (" + r.label + ")") + " needs about " +
                  format_bytes(m.total()) + " of memory";
  char buf[200];
  if (m.snapshots > 0) {
    std::snprintf(buf, sizeof buf, " (%.3g snapshots of %lld grains: %s)", m.snapshot_count,
                  (long long)r.engine.particles, format_bytes(m.snapshots).c_str());
    s += buf;
  }
  if (at_once > 1) s += ", and the " + std::to_string(at_once) + " largest runs at once " + format_bytes(sum);
  s += ", more than the " + format_bytes(available) + " this machine has available; ";
  if (m.snapshots > m.state)
    s += "take fewer snapshots: raise snapshot_every_tff, or give snapshots: K (about K snapshots over the collapse)";
  else if (at_once > 1 && need.front().first <= available)
    s += "run fewer at once (--jobs " + std::to_string(std::max<std::size_t>(1, at_once - 1)) + ")";
  else
    s += "lower particles";
  return s;
}

int machine_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace talus
