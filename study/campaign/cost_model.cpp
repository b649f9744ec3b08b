#include "study/campaign/cost_model.hpp"

#include "engine/column_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "study/common/atomic_file.hpp"
#include "study/campaign/run_parameters.hpp"

namespace talus {

namespace {

// The prior, in free-fall times, from the granular runs of the demo campaign (campaigns/demo.yaml, N =
// 500, a = 1-6, Bo = 0): settling took 2.5-3.9 grid free-fall times (about 4.8 s at every a), the
// collapse moved for 7-12 column free-fall times before its quiet_tff of rest. Brittle runs differ the
// most (a squat column that stands ends within quiet_tff, a ringing one lasts 50 tau_ff and more): the
// store's finished runs, weighted by their closeness in Bo, teach the model those.
constexpr double kPriorSettleTau = 3.2;
constexpr double kPriorMovingTau = 9.5;
// A brittle column may stand: then the stop rule ends it only after stand_window_tff without a broken
// bond, 3-4 times the prior's collapse. Whether it stands is read from the ratio of its bonds' tensile
// strength to the stress at its base, sigma_T / sigma_max (the paper's eq. 7 and Table 2: sigma_T =
// m0 g Bo / (pi R0^2), sigma_max = 0.8 rho_s g H0, so the ratio is (5/3) Bo R0 / H0). The held runs of
// campaigns/stop-rule.yaml (N = 2000, docs/stop_rule.md) bracket the edge: Bo_c in (10, 15] at a = 0.61 is
// a ratio in (0.25, 0.37], Bo_c in (30, 50] at a = 2.74 one in (0.34, 0.57]. So the prior takes a column
// as standing from a ratio of 0.37, with a logistic width of 0.25 in log ratio, and blends the two times
// geometrically. Wrong either way it only orders the queue and sets the first ETA: the finished runs
// correct it.
constexpr double kStandRatio = 0.37;
constexpr double kStandWidth = 0.25;
// How much the prior weighs against one finished run identical to the one estimated.
constexpr double kPriorWeight = 0.3;

// The grid the engine builds (engine/column_grid.hpp): its height [m].
double grid_height(const Params& p) { return column_grid(p).height(); }

// sigma_T / sigma_max of a column of the engine's build (H0 = packing x grid height).
double strength_ratio(const Params& p) {
  return (5.0 / 3.0) * p.bo * p.radius / (p.packing * grid_height(p));
}

// Closeness of two runs for the estimate: 1 for the same a, N (and Bo), falling with the distance.
double weight(const Params& p, const Params& q, bool with_bo) {
  const double da = std::log(p.a / q.a) / 1.0, dn = std::log(double(p.particles) / double(q.particles)) / 0.7;
  const double db = with_bo ? (p.bo - q.bo) / 15.0 : 0.0;
  return std::exp(-0.5 * (da * da + dn * dn + db * db));
}

// The weighted geometric mean of the prior and the samples' values.
double blend(double prior, const std::vector<std::pair<double, double>>& weighted) {
  double sw = kPriorWeight, sl = kPriorWeight * std::log(prior);
  for (const auto& [w, v] : weighted) sw += w, sl += w * std::log(std::max(v, 1e-3));
  return std::exp(sl / sw);
}

}  // namespace

double grid_tau(const Params& p) { return std::sqrt(grid_height(p) / (2.0 * p.gravity)); }
double column_tau(const Params& p) { return std::sqrt(p.packing * grid_height(p) / (2.0 * p.gravity)); }

double stand_chance(const Params& p) {
  if (!(p.bo > 0)) return 0.0;
  return 1.0 / (1.0 + std::exp(-std::log(strength_ratio(p) / kStandRatio) / kStandWidth));
}

CostModel::CostModel(std::vector<CostSample> finished) : samples_(std::move(finished)) {}

double CostModel::settle_tau(const Params& p) const {
  std::vector<std::pair<double, double>> w;
  for (const auto& s : samples_)
    if (s.settle_steps > 0) w.push_back({weight(p, s.engine, false), double(s.settle_steps) * s.engine.dt() / grid_tau(s.engine)});
  // settling lasts at least one free-fall time, at most settle_max_tff (then it fails)
  return std::clamp(blend(kPriorSettleTau, w), 1.0, std::max(1.0, p.settle_max_tff));
}

double CostModel::collapse_tau(const Params& p) const {
  if (p.hold_tff > 0) return p.hold_tff;  // a held run lasts its hold, whatever the stop rule (and max_tff)
  // What varies between runs is the time the grains move; quiet_tff of rest follow it (the stop rule).
  std::vector<std::pair<double, double>> w;
  for (const auto& s : samples_) {
    if (s.engine.hold_tff > 0) continue;  // its length is its hold: it says nothing of when the rule ends a run
    const double t = double(s.collapse_steps) * s.engine.dt() / column_tau(s.engine);
    w.push_back({weight(p, s.engine, true), std::max(0.1, t - s.engine.quiet_tff)});
  }
  const double standing = std::max(kPriorMovingTau, p.stand_window_tff - p.quiet_tff);
  const double q = stand_chance(p);
  const double prior = std::exp((1.0 - q) * std::log(kPriorMovingTau) + q * std::log(standing));
  return std::min(blend(prior, w) + p.quiet_tff, p.max_tff);
}

RunCost CostModel::expected(const Params& p) const {
  const double n = double(p.particles), dt = p.dt();
  RunCost c;
  c.settle = n * settle_tau(p) * grid_tau(p) / dt;
  c.collapse = n * collapse_tau(p) * column_tau(p) / dt;
  return c;
}

std::vector<PlannedRun> plan_runs(const std::vector<RunSpec>& runs, const CostModel& model,
                                  const std::function<bool(const std::string&)>& settled) {
  std::vector<PlannedRun> plan;
  std::set<std::string> columns;  // settled by an earlier run of the plan
  for (const auto& r : runs) {
    PlannedRun p{r.id, r.engine.particles, model.expected(r.engine), 0.0};
    p.settle_alone = p.cost.settle;
    p.hold_tff = r.engine.hold_tff;
    const std::string col = settle_id(r);
    if (!columns.insert(col).second || (settled && settled(col))) p.cost.settle = 0;
    plan.push_back(std::move(p));
  }
  return plan;
}

std::string describe_plan(const std::vector<PlannedRun>& plan, const CostModel& model) {
  double settle = 0, total = 0;
  int columns = 0;
  for (const auto& r : plan) {
    settle += r.cost.settle, total += r.cost.total();
    if (r.cost.settle > 0) ++columns;
  }
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "expected work: %.3g particle-steps for %zu run(s), %.0f%% of it settling %d column(s); estimated "
                "from %zu finished run(s) %s",
                total, plan.size(), total > 0 ? 100.0 * settle / total : 0.0, columns, model.samples(),
                model.samples() ? "of the store and the prior" : "(none yet: the prior alone)");
  return buf;
}

double remaining_work(const PlannedRun& r, bool settling, uint64_t phase_steps) {
  const double done = double(phase_steps) * double(r.particles);
  auto rest = [done](double expected) {
    return done < expected ? expected - done : std::max(done - expected, 0.05 * expected);
  };
  if (settling) return rest(r.cost.settle > 0 ? r.cost.settle : r.settle_alone) + r.cost.collapse;
  return rest(r.cost.collapse);
}

double finish_seconds(std::vector<double> running, const std::vector<double>& pending, int slots, double rate) {
  double left = 0;
  for (double w : running) left += w;
  for (double w : pending) left += w;
  if (left <= 0) return 0;
  if (!(rate > 0)) return std::numeric_limits<double>::infinity();
  running.resize(std::max<std::size_t>(running.size(), static_cast<std::size_t>(std::max(1, slots))), 0.0);
  for (double w : pending) *std::min_element(running.begin(), running.end()) += w;
  return *std::max_element(running.begin(), running.end()) / rate;
}

}  // namespace talus
