#include "study/run/run_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

#include "engine/simulation.hpp"
#include "study/common/atomic_file.hpp"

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
  // The series' sample i as the stop rule measures an outcome (a series without fragments: they agree).
  const bool counted = s.fragments.size() == n;
  auto outcome = [&](std::size_t i) {
    OutcomeMeasures m;
    m.front = s.front[i];
    m.height = value(s.height, i);
    m.phi = value(s.phi, i);
    m.fragments = counted ? s.fragments[i] : 0;
    return m;
  };
  const OutcomeTolerances tol = OutcomeTolerances::of(p);
  const OutcomeMeasures now = outcome(last);
  std::size_t from = last;
  while (from > 0 && tol.agree(outcome(from - 1), now, L0, H0)) --from;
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

}  // namespace talus
