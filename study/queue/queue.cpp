#include "study/queue/queue.hpp"
#include "study/queue/store_plan.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <queue>
#include <thread>

#include "study/common/atomic_file.hpp"

namespace talus {

int default_jobs(int threads) {
  int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::max(1, cores) / std::max(1, threads));
}

std::vector<RunSpec> schedule(std::vector<RunSpec> runs, const std::function<bool(const RunSpec&)>& has_checkpoint,
                              int64_t spread) {
  // Slot of run i (in campaign order): i, unless its column's previous run sits less than `spread` places
  // before it; then that run's slot + spread, placed after any run that has this slot by right. spread = J
  // puts a column's next run J places after the previous one, which is about when that settling has
  // finished; spread >= runs.size() is "every column's first run before a second run of any".
  spread = std::clamp<int64_t>(spread, 1, std::max<int64_t>(1, static_cast<int64_t>(runs.size())));
  std::map<std::string, int64_t> last;  // settle id -> slot of its latest run
  std::vector<std::pair<std::pair<int, int64_t>, std::size_t>> key;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string col = settle_id(runs[i]);
    const auto it = last.find(col);
    const int64_t slot = it == last.end() ? int64_t(i) : std::max<int64_t>(int64_t(i), it->second + spread);
    const bool delayed = slot != int64_t(i);
    last[col] = slot;
    key.push_back({{has_checkpoint && has_checkpoint(runs[i]) ? 0 : 1, 2 * slot + (delayed ? 1 : 0)}, i});
  }
  std::stable_sort(key.begin(), key.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<RunSpec> out;
  for (const auto& k : key) out.push_back(std::move(runs[k.second]));
  return out;
}

namespace {

// A list schedule of the expected costs, as the queue will run it: the order in which the workers take
// the runs is the order of the simulated starts. Columns are grouped so that each pick costs log(columns).
class LongestFirst {
 public:
  LongestFirst(std::vector<RunSpec>& runs, const std::function<bool(const RunSpec&)>& has_checkpoint, int jobs,
               const CostModel& model, const std::function<bool(const std::string&)>& settled)
      : runs_(runs), collapse_(runs.size()), column_of_(runs.size()), ready_(Longer{this}), waiting_(Later{}) {
    group_into_columns(has_checkpoint, model, settled);
    for (int j = 0; j < std::max(1, jobs); ++j) free_at_.push(0.0);
  }

  std::vector<RunSpec> order() {
    out_.reserve(runs_.size());
    // Runs that resume go first; a column one of them may be settling is ready when it has settled.
    for (std::size_t i : resume_) take(i, column_of_[i], free_at_.top());
    for (auto& [id, col] : columns_)
      if (!col.pending.empty()) queue(&col);
    while (!ready_.empty() || !waiting_.empty()) {
      double start = 0;
      Column* c = next_column(&start);
      const std::size_t i = c->pending.back();
      c->pending.pop_back();
      take(i, c, start);
      if (!c->pending.empty()) queue(c);
    }
    return std::move(out_);
  }

 private:
  struct Column {
    std::vector<std::size_t> pending;  // its runs, longest collapse last (taken from the back)
    double settle = 0;                 // the expected cost of settling it
    double ready = 0;                  // when it is settled (once being settled)
    enum { Unsettled, Settling, Settled } state = Unsettled;
  };
  // ready: the columns whose next run can start at once, longest first (ties: the campaign's order);
  // waiting: the columns being settled, soonest ready first.
  struct Longer {
    const LongestFirst* s;
    bool operator()(const Column* a, const Column* b) const {
      const double ca = s->next_cost(a), cb = s->next_cost(b);
      return ca < cb || (ca == cb && a->pending.back() > b->pending.back());
    }
  };
  struct Later {
    bool operator()(const Column* a, const Column* b) const {
      return a->ready > b->ready || (a->ready == b->ready && a->pending.back() > b->pending.back());
    }
  };

  // Each run's expected collapse, and its column; the runs with a checkpoint apart, in the campaign's order.
  void group_into_columns(const std::function<bool(const RunSpec&)>& has_checkpoint, const CostModel& model,
                          const std::function<bool(const std::string&)>& settled) {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      const RunCost c = model.expected(runs_[i].engine);
      collapse_[i] = c.collapse;
      const std::string id = settle_id(runs_[i]);
      auto [it, fresh] = columns_.try_emplace(id);
      Column& col = it->second;
      if (fresh) {
        col.settle = c.settle;
        if (settled && settled(id)) col.state = Column::Settled;
      }
      column_of_[i] = &col;
      if (has_checkpoint && has_checkpoint(runs_[i])) resume_.push_back(i);
      else col.pending.push_back(i);
    }
    for (auto& [id, col] : columns_)  // longest collapse first; equal ones in the campaign's order
      std::stable_sort(col.pending.begin(), col.pending.end(), [&](std::size_t a, std::size_t b) {
        return collapse_[a] < collapse_[b] || (collapse_[a] == collapse_[b] && a > b);
      });
  }

  // What the next run of a column would cost from its start: its collapse, and the settling if it settles.
  double next_cost(const Column* c) const {
    const std::size_t i = c->pending.back();
    return collapse_[i] + (c->state == Column::Unsettled ? c->settle : 0.0);
  }

  void queue(Column* c) {
    if (c->state == Column::Settling) waiting_.push(c);
    else ready_.push(c);
  }

  // The column the worker free first takes a run of, and when it starts it.
  Column* next_column(double* start) {
    const double t = free_at_.top();
    for (; !waiting_.empty() && waiting_.top()->ready <= t; waiting_.pop()) {
      waiting_.top()->state = Column::Settled;
      ready_.push(waiting_.top());
    }
    *start = t;
    Column* c;
    if (!ready_.empty()) {
      c = ready_.top();
      ready_.pop();
    } else {  // every column left is being settled: wait for the first one ready
      c = waiting_.top();
      waiting_.pop();
      c->state = Column::Settled;
      *start = c->ready;
    }
    return c;
  }

  // The worker free first starts run i of column c at `start` (>= when it became free).
  void take(std::size_t i, Column* c, double start) {
    free_at_.pop();
    double end = start + collapse_[i];
    if (c->state == Column::Unsettled) {
      c->state = Column::Settling;
      c->ready = start + c->settle;
      end += c->settle;
    }
    free_at_.push(end);
    out_.push_back(std::move(runs_[i]));
  }

  std::vector<RunSpec>& runs_;
  std::map<std::string, Column> columns_;
  std::vector<double> collapse_;
  std::vector<Column*> column_of_;
  std::vector<std::size_t> resume_;  // runs with a checkpoint, in the campaign's order
  std::priority_queue<Column*, std::vector<Column*>, Longer> ready_;
  std::priority_queue<Column*, std::vector<Column*>, Later> waiting_;
  std::priority_queue<double, std::vector<double>, std::greater<double>> free_at_;  // the workers
  std::vector<RunSpec> out_;
};

}  // namespace

std::vector<RunSpec> schedule_longest_first(std::vector<RunSpec> runs,
                                            const std::function<bool(const RunSpec&)>& has_checkpoint, int jobs,
                                            const CostModel& model,
                                            const std::function<bool(const std::string&)>& settled) {
  return LongestFirst(runs, has_checkpoint, jobs, model, settled).order();
}

std::vector<RunSpec> queue_order(std::vector<RunSpec> todo, const StorePaths& paths, int jobs, bool listed) {
  auto has_checkpoint = [&](const RunSpec& r) { return file_exists(paths.checkpoint(r.id)); };
  if (listed) return schedule(std::move(todo), has_checkpoint, jobs);
  return schedule_longest_first(std::move(todo), has_checkpoint, jobs, cost_model_of_store(paths),
                                [&](const std::string& col) { return file_exists(paths.settled_column(col)); });
}

namespace {
// "run ID (bo=10 a=2.74) done in ...": the run's label names every parameter its campaign varies.
std::string describe(const RunRecord& r, const std::string& label) {
  char buf[256];  // (the numbers only: a label and a failure are as long as they are)
  const RunResult& x = r.result;
  std::string line = "run " + r.run_id + (label.empty() ? "" : " (" + label + ")");
  if (r.status == RunStatus::failed) {
    std::snprintf(buf, sizeof buf, " FAILED (%s) after %.1f s: ", x.outcome.c_str(), r.wall_s);
    line += buf + x.failure;
  } else {
    std::snprintf(buf, sizeof buf, " in %.1f s: a = %.3g, eta = %.4g, phi = %.3g, t_end = %.3g s", r.wall_s, x.a, x.eta,
                  x.phi, x.t_end);
    line += std::string(" ") + status_word(r.status) + buf;
  }
  if (r.status != RunStatus::failed && x.lost > 0)  // a run that loses grains says so (docs/physics.md, "Lost grains")
    line += "; " + std::to_string(x.lost) + " lone grain(s) lost off the floor: counted in 'lost', left out of "
            "the deposit";
  return line;
}
}  // namespace

namespace {

// The workers of run_queue: each takes the next run, runs it, and counts how it ended.
class Workers {
 public:
  Workers(const std::vector<RunSpec>& runs, int jobs, const JobContext& ctx, Progress& progress,
          const std::function<void(const RunRecord&)>& on_finished)
      : runs_(runs), ctx_(ctx), progress_(progress), on_finished_(on_finished), share_(jobs, ctx.threads) {}

  void work(int slot) {
    std::size_t i;
    while (next_run(slot, &i)) {
      struct Ended {  // however the run ends, its cores go back to the share
        CoreShare& share;
        int slot;
        ~Ended() { share.ended(slot); }
      } ended{share_, slot};
      if (auto record = run_one(slot, i)) after_run(*record);
    }
  }

  QueueReport report() const { return report_; }

 private:
  // The next run for the worker in `slot`; false when none is left, or the queue stops.
  bool next_run(int slot, std::size_t* i) {
    std::lock_guard<std::mutex> lock(m_);
    if (next_ >= runs_.size() || ctx_.should_stop() || halt_.load()) return false;
    *i = next_++;
    share_.started(slot, runs_[*i].engine.particles);
    if (next_ >= runs_.size()) share_.drained();
    return true;
  }

  JobContext context_of(int slot) {
    JobContext c = ctx_;
    c.halt = &halt_;
    c.threads_now = [this, slot] { return share_.threads_of(slot); };
    c.on_progress = [this, slot](const JobProgress& p) { progress_.update(slot, p); };
    c.on_event = [this](const std::string& e) { progress_.event(e); };
    return c;
  }

  // Runs run i; its record when it finished (done, stable or failed), else nothing, counted either way.
  std::optional<RunRecord> run_one(int slot, std::size_t i) {
    const RunSpec& run = runs_[i];
    JobOutcome o;
    try {
      o = run_job(run, context_of(slot));
    } catch (const NoSpace& e) {
      // Not the run's fault: it stays pending, with its last good checkpoint, and the queue stops.
      progress_.idle(slot);
      progress_.event("run " + run.id + ": stopped: " + e.what());
      out_of_space(e);
      std::lock_guard<std::mutex> lock(m_);
      ++report_.interrupted;
      return std::nullopt;
    } catch (const std::bad_alloc&) {
      // The same: memory ran out (another process, or a larger run than estimated), not the run's fault.
      progress_.idle(slot);
      progress_.event("run " + run.id + ": stopped: out of memory; it stays pending, with its last checkpoint");
      std::lock_guard<std::mutex> lock(m_);
      if (!report_.no_memory) report_.no_memory = "run " + run.id + " (" + run.label + ") ran out of memory";
      halt_.store(true);
      ++report_.interrupted;
      return std::nullopt;
    } catch (const std::exception& e) {
      // Only writing the run file throws: the run is not recorded and runs again next time.
      progress_.finished(slot, true, "run " + run.id + ": cannot record its result: " + e.what());
      std::lock_guard<std::mutex> lock(m_);
      ++report_.failed;
      return std::nullopt;
    }
    if (o.end == JobEnd::Interrupted) {
      progress_.idle(slot);
      progress_.event("run " + run.id + ": stopped, checkpoint saved");
      std::lock_guard<std::mutex> lock(m_);
      ++report_.interrupted;
      return std::nullopt;
    }
    const bool failed = o.record.status == RunStatus::failed;
    progress_.finished(slot, failed, describe(o.record, run.label));
    std::lock_guard<std::mutex> lock(m_);
    if (failed) ++report_.failed;
    else if (o.record.status == RunStatus::stable) ++report_.stable;
    else ++report_.done;
    return std::move(o.record);
  }

  // on_finished, one at a time; a full disk there stops the queue too.
  void after_run(const RunRecord& record) {
    if (!on_finished_) return;
    std::lock_guard<std::mutex> lock(finish_m_);
    try {
      on_finished_(record);
    } catch (const NoSpace& e) {
      progress_.event(std::string("stopping: ") + e.what());
      out_of_space(e);
    } catch (const std::exception& e) {
      progress_.event(std::string("warning: ") + e.what());
    }
  }

  void out_of_space(const NoSpace& e) {
    std::lock_guard<std::mutex> lock(m_);
    if (!report_.no_space) report_.no_space = e;
    halt_.store(true);
  }

  const std::vector<RunSpec>& runs_;
  const JobContext& ctx_;
  Progress& progress_;
  const std::function<void(const RunRecord&)>& on_finished_;
  CoreShare share_;
  QueueReport report_;
  std::mutex m_;         // guards next_, report_
  std::mutex finish_m_;  // serialises on_finished
  std::size_t next_ = 0;
  std::atomic<bool> halt_{false};
};

}  // namespace

QueueReport run_queue(const std::vector<RunSpec>& runs, int jobs, const JobContext& ctx, Progress& progress,
                      const std::function<void(const RunRecord&)>& on_finished) {
  Workers w(runs, jobs, ctx, progress, on_finished);
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, runs.size()))));
  std::vector<std::thread> workers;
  for (int s = 0; s < n; ++s) workers.emplace_back([&w, s] { w.work(s); });
  for (auto& t : workers) t.join();
  return w.report();
}

}  // namespace talus
