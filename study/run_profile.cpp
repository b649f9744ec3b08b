#include "study/run_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

#include "engine/simulation.hpp"
#include "study/cli_common.hpp"
#include "study/fsutil.hpp"

namespace talus {

const char* RunTimer::name(Phase p) {
  static const char* const names[kPhases] = {"setup", "wait",    "settle",      "release", "collapse",
                                             "tail",  "samples", "checkpoints", "store",   "other"};
  return p >= 0 && p < kPhases ? names[p] : "";
}

RunTimer::RunTimer(int64_t grains, int threads)
    : grains_(grains), threads_(std::max(1, threads)), threads_max_(threads_), since_(Clock::now()) {}

void RunTimer::close() {
  const auto now = Clock::now();
  const double dt = std::chrono::duration<double>(now - since_).count();
  wall_[phase_] += dt;
  core_[phase_] += dt * threads_;
  since_ = now;
}

void RunTimer::enter(Phase p) {
  close();
  phase_ = p;
}

void RunTimer::set_threads(int threads) {
  close();
  threads_ = std::max(1, threads);
  threads_max_ = std::max(threads_max_, threads_);
}

void RunTimer::count_steps(uint64_t steps) {
  const Phase stepping = phase_ == Settle ? Settle : Collapse;
  if (steps > mark_) steps_[stepping] += steps - mark_;
  mark_ = steps;
}

void RunTimer::mark(double t, uint64_t steps) {
  if (!marks_.empty() && marks_.back().t == t) return;
  marks_.push_back({t, wall_[Collapse], core_[Collapse], steps});
}

// The recorder's samples and the stop rule's measures, timed as the analysis's; they read the state only.
class TimedObserver : public Observer {
 public:
  TimedObserver(RunTimer& t, Observer* inner) : t_(t), inner_(inner) {}
  uint64_t next_sample(uint64_t step) const override { return inner_->next_sample(step); }
  void sample(const Simulation& sim) override {
    t_.count_steps(sim.steps());
    RunTimer::Scope s(t_, RunTimer::Samples);  // (closes the collapse's time to this sample)
    t_.mark(sim.time(), sim.steps());
    inner_->sample(sim);
  }
  void finish(const Simulation& sim, Outcome outcome) override {
    t_.count_steps(sim.steps());
    RunTimer::Scope s(t_, RunTimer::Samples);
    t_.mark(sim.time(), sim.steps());
    inner_->finish(sim, outcome);
  }
 private:
  RunTimer& t_;
  Observer* inner_;
};

class TimedProbe : public OutcomeProbe {
 public:
  TimedProbe(RunTimer& t, const OutcomeProbe* inner) : t_(t), inner_(inner) {}
  OutcomeMeasures measure(const Simulation& sim) const override {
    RunTimer::Scope s(t_, RunTimer::Samples);
    return inner_->measure(sim);
  }
 private:
  RunTimer& t_;
  const OutcomeProbe* inner_;
};

Observer* RunTimer::observe(Observer* inner) {
  observers_.push_back(std::make_unique<TimedObserver>(*this, inner));
  return observers_.back().get();
}
const OutcomeProbe* RunTimer::probe(const OutcomeProbe* inner) {
  probe_ = std::make_unique<TimedProbe>(*this, inner);
  return probe_.get();
}

// ---- saved with a checkpoint ---------------------------------------------------------------------
namespace {
constexpr char kMagic[8] = {'T', 'P', 'R', 'O', 'F', 'I', 'L', '1'};
template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
bool get(const std::string& in, std::size_t& pos, T& v) {
  if (pos + sizeof v > in.size()) return false;
  std::memcpy(&v, in.data() + pos, sizeof v);
  pos += sizeof v;
  return true;
}
}  // namespace

std::string RunTimer::save() {
  close();
  std::string out(kMagic, sizeof kMagic);
  put(out, int64_t(kPhases));
  for (int p = 0; p < kPhases; ++p) put(out, wall_[p]), put(out, core_[p]), put(out, steps_[p]);
  put(out, int64_t(threads_max_));
  put(out, uint64_t(marks_.size()));
  for (const auto& m : marks_) put(out, m.t), put(out, m.wall), put(out, m.core), put(out, m.steps);
  return out;
}

bool RunTimer::load(const std::string& in) {
  if (in.size() < sizeof kMagic || std::memcmp(in.data(), kMagic, sizeof kMagic) != 0) return false;
  std::size_t pos = sizeof kMagic;
  int64_t phases = 0, tmax = 0;
  uint64_t n = 0;
  double wall[kPhases], core[kPhases];
  uint64_t steps[kPhases];
  if (!get(in, pos, phases) || phases != kPhases) return false;
  for (int p = 0; p < kPhases; ++p)
    if (!get(in, pos, wall[p]) || !get(in, pos, core[p]) || !get(in, pos, steps[p])) return false;
  if (!get(in, pos, tmax) || !get(in, pos, n) || n > (in.size() - pos) / sizeof(Mark)) return false;
  std::vector<Mark> marks(n);
  for (auto& m : marks)
    if (!get(in, pos, m.t) || !get(in, pos, m.wall) || !get(in, pos, m.core) || !get(in, pos, m.steps)) return false;
  if (pos != in.size()) return false;
  close();  // (the time before the load is this invocation's setup)
  for (int p = 0; p < kPhases; ++p) wall_[p] += wall[p], core_[p] += core[p], steps_[p] += steps[p];
  threads_max_ = std::max<int>(threads_max_, static_cast<int>(tmax));
  marks_ = std::move(marks);
  return true;
}

// ---- the tail ---------------------------------------------------------------------------------
std::size_t outcome_settled_from(const TimeSeries& s, const Params& p, double L0, double H0) {
  const std::size_t n = s.t.size();
  if (n == 0) return 0;
  const std::size_t last = n - 1;
  auto value = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
  };
  auto within = [&](std::size_t i) {
    if (L0 > 0 && std::abs(s.front[i] - s.front[last]) > p.tol_eta * L0) return false;
    const double h = value(s.height, i), hl = value(s.height, last);
    if (H0 > 0 && std::abs(h - hl) > p.tol_height * H0) return false;
    const double f = value(s.phi, i), fl = value(s.phi, last);
    if (std::isnan(f) != std::isnan(fl)) return false;
    if (!std::isnan(f) && std::abs(f - fl) > p.tol_phi) return false;
    if (i < s.fragments.size()) {
      const double nf = std::max<double>(1.0, double(s.fragments[last]));
      if (std::abs(double(s.fragments[i] - s.fragments[last])) > p.tol_fragments * nf) return false;
    }
    return true;
  };
  std::size_t from = last;
  while (from > 0 && within(from - 1)) --from;
  return from;
}

std::vector<PhaseTime> RunTimer::profile(const RunResult& r, const Params& p) {
  close();
  double wall[kPhases], core[kPhases], steps[kPhases];
  for (int q = 0; q < kPhases; ++q) wall[q] = wall_[q], core[q] = core_[q], steps[q] = double(steps_[q]);
  // The tail: from the sample at which the outcome settled for good to the end, of a run that ended.
  const std::size_t from = outcome_settled_from(r.series, p, r.L0, r.H0);
  if (from < r.series.t.size() && !marks_.empty() && r.failure.empty()) {
    const double t0 = r.series.t[from];
    auto m = std::lower_bound(marks_.begin(), marks_.end(), t0 * (1 - 1e-12),
                              [](const Mark& a, double t) { return a.t < t; });
    if (m != marks_.end()) {
      wall[Tail] = std::max(0.0, wall[Collapse] - m->wall), wall[Collapse] -= wall[Tail];
      core[Tail] = std::max(0.0, core[Collapse] - m->core), core[Collapse] -= core[Tail];
      const double s = double(m->steps);
      steps[Tail] = std::max(0.0, steps[Collapse] - s), steps[Collapse] -= steps[Tail];
    }
  }
  std::vector<PhaseTime> out;
  for (int q = 0; q < kPhases; ++q)
    out.push_back({name(Phase(q)), wall[q], core[q], steps[q] * double(grains_)});
  return out;
}

// ---- talus profile ------------------------------------------------------------------------------
namespace {
void print_table(const std::vector<PhaseTime>& phases, int runs) {
  double wall = 0, core = 0;
  for (const auto& p : phases) wall += p.wall_s, core += p.core_s;
  std::printf("%-12s %10s %7s %10s %12s %14s %14s\n", "phase", "wall s", "share", "core s", "particle-steps",
              "p-steps/s", "p-steps/core-s");
  for (const auto& p : phases) {
    const bool stepping = p.particle_steps > 0;
    char rate[32] = "-", per_core[32] = "-";
    if (stepping && p.wall_s > 0) std::snprintf(rate, sizeof rate, "%.3g", p.particle_steps / p.wall_s);
    if (stepping && p.core_s > 0) std::snprintf(per_core, sizeof per_core, "%.3g", p.particle_steps / p.core_s);
    std::printf("%-12s %10.2f %6.1f%% %10.2f %12.4g %14s %14s\n", p.phase.c_str(), p.wall_s,
                wall > 0 ? 100.0 * p.wall_s / wall : 0.0, p.core_s, p.particle_steps, rate, per_core);
  }
  std::printf("%-12s %10.2f %7s %10.2f   (%d run%s)\n", "total", wall, "", core, runs, runs == 1 ? "" : "s");
}
}  // namespace

int cmd_profile(const std::string& path) {
  using namespace cli;
  // A run file, or a store: then its run files (<store>.d/runs/), which hold the profiles.
  std::vector<std::string> files = {path};
  const StorePaths paths = StorePaths::of(path);
  std::string why;
  if (!try_read_run_file(path, false, &why) && std::filesystem::is_directory(paths.runs)) {
    files.clear();
    for (const auto& f : list_files(paths.runs, ".h5")) files.push_back(paths.runs + "/" + f);
  }
  std::map<std::string, PhaseTime> sum;
  std::vector<std::string> order;
  int runs = 0, without = 0;
  for (const auto& f : files) {
    auto rec = try_read_run_file(f, false, &why);
    if (!rec) {
      if (f == path) {
        error(f + ": " + why + "; give a run file (talus simulate --out, or <store>.d/runs/<run_id>.h5) or a store");
        return kExitInput;
      }
      continue;
    }
    if (rec->profile.empty()) {
      ++without;
      continue;
    }
    ++runs;
    if (f == path)
      std::printf("run %s (N %lld, a %g, bo %g): %s, %s, %.1f s, %d thread(s) at most\n", rec->run_id.c_str(),
                  (long long)rec->engine.particles, rec->engine.a, rec->engine.bo, rec->status.c_str(),
                  rec->result.ended_by.empty() ? rec->result.outcome.c_str() : rec->result.ended_by.c_str(),
                  rec->wall_s, rec->threads);
    for (const auto& p : rec->profile) {
      auto [it, fresh] = sum.try_emplace(p.phase, PhaseTime{p.phase});
      if (fresh) order.push_back(p.phase);
      it->second.wall_s += p.wall_s, it->second.core_s += p.core_s, it->second.particle_steps += p.particle_steps;
    }
  }
  if (files.empty() || files[0] != path) std::printf("store %s: the phases of its %d run(s), summed\n", path.c_str(), runs);
  if (runs == 0) {
    std::printf("no run with a profile%s (run files written before the profile have none)\n",
                without ? "" : " yet");
    return kExitOk;
  }
  std::vector<PhaseTime> phases;
  for (const auto& name : order) phases.push_back(sum[name]);
  print_table(phases, runs);
  if (without) std::printf("(%d run file(s) without a profile left out)\n", without);
  return kExitOk;
}

}  // namespace talus
