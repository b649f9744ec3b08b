// What a run is expected to cost, in particle-steps (mobile grains x steps), before it runs: the ETA of
// `talus run`, `talus simulate` and `talus bench` (study/queue/progress.hpp), and what a scheduler can order
// runs by.
//
// A run's steps are a time over the time step: settling lasts some number of free-fall times of the
// grid's height (the engine settles until at rest, at least one tau), the collapse some number of free-
// fall times of the settled column (tau_ff = sqrt(H0 / 2g), engine/column.cpp), ended by the stop rule.
// Both numbers, in tau, are what the model estimates: from a prior (measured on the demo campaign, N =
// 500; a brittle column that its bonds' strength may hold up is expected to last the stand window) and from the finished runs of the store, weighted by how close each is to the run in log a, Bo
// and log N. The geometry (grid height, H0 from the packing) follows the engine's column build, so N, a,
// dt_factor and the protocol's settings enter as the engine uses them.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/params.hpp"

namespace talus {

struct RunSpec;

struct RunCost {
  double settle = 0, collapse = 0;  // expected particle-steps of settling the column and of the collapse
  double total() const { return settle + collapse; }
};

// A finished run's parameters and its measured steps.
struct CostSample {
  Params engine;
  uint64_t settle_steps = 0, collapse_steps = 0;
};

class CostModel {
 public:
  explicit CostModel(std::vector<CostSample> finished = {});

  RunCost expected(const Params& p) const;
  // The two times the estimate rests on, in free-fall times (settling: of the grid's height).
  double settle_tau(const Params& p) const;
  double collapse_tau(const Params& p) const;
  std::size_t samples() const { return samples_.size(); }

 private:
  std::vector<CostSample> samples_;
};

// The geometry the model reads a run by (engine/column.cpp): the grid's free-fall time, which settling
// is counted in, and the settled column's, which the collapse is counted in [s].
double grid_tau(const Params& p);
double column_tau(const Params& p);
// The prior's chance that a brittle column stands (and so lasts the stop rule's stand window), from its
// bonds' tensile strength over the stress at its base; 0 for a granular column.
double stand_chance(const Params& p);

// One run of a command's plan: its id and what is left of it to run.
struct PlannedRun {
  std::string id;
  int64_t particles = 0;  // N
  RunCost cost;           // settle = 0 when its column is settled already, or by an earlier run of the plan
  double settle_alone = 0;  // its settling's cost were it to settle its column itself
  double hold_tff = 0;      // a held run's collapse lasts exactly this many tau_ff; 0: the stop rule ends it
};

// The runs to run, in queue order, with their expected costs: a column is settled once, by the first run
// of the plan that needs it, unless `settled(settle_id)` says it is cached already.
std::vector<PlannedRun> plan_runs(const std::vector<RunSpec>& runs, const CostModel& model,
                                  const std::function<bool(const std::string&)>& settled);

// One line for the head of a command: the expected work of the plan and what the estimate rests on.
std::string describe_plan(const std::vector<PlannedRun>& plan, const CostModel& model);

// What is left of a planned run that has run `phase_steps` steps of its phase (settling or collapse):
// the expected rest of the phase, plus the whole collapse while it settles. A phase past its estimate is
// expected to run on as long again as it has overrun (at least a twentieth of the estimate): a run a
// little late ends soon, one far past it (a brittle column that stands and rings until the standing rule
// ends it) is not about to end. The demo's two ringing runs, at 186% and 239% of their estimate, had 4.3x
// and 2.3x their overrun left (both ended at 60 tau_ff): an ETA with such runs is still short.
double remaining_work(const PlannedRun& r, bool settling, uint64_t phase_steps);

// When `slots` workers, each doing `rate` particle-steps/s, finish: the busy ones their `running` work
// left, then the `pending` runs in queue order, each to the worker free first (the queue's order and
// rule: study/queue/queue.cpp). Seconds from now; 0 when nothing is left, infinity without a rate.
double finish_seconds(std::vector<double> running, const std::vector<double>& pending, int slots, double rate);

}  // namespace talus
