#include "study/queue/queue.hpp"
#include "study/queue/store_plan.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <new>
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

std::vector<RunSpec> schedule_longest_first(std::vector<RunSpec> runs,
                                            const std::function<bool(const RunSpec&)>& has_checkpoint, int jobs,
                                            const CostModel& model,
                                            const std::function<bool(const std::string&)>& settled) {
  // A list schedule of the expected costs, as the queue will run it: the order in which the workers take
  // the runs is the order of the simulated starts. Columns are grouped so that each pick costs log(columns).
  const std::size_t n = runs.size();
  struct Column {
    std::vector<std::size_t> pending;  // its runs, longest collapse last (taken from the back)
    double settle = 0;                 // the expected cost of settling it
    double ready = 0;                  // when it is settled (once being settled)
    enum { Unsettled, Settling, Settled } state = Unsettled;
  };
  std::map<std::string, Column> columns;
  std::vector<double> collapse(n);
  std::vector<Column*> column_of(n);
  std::vector<std::size_t> resume;  // runs with a checkpoint, in the campaign's order
  for (std::size_t i = 0; i < n; ++i) {
    const RunCost c = model.expected(runs[i].engine);
    collapse[i] = c.collapse;
    const std::string id = settle_id(runs[i]);
    auto [it, fresh] = columns.try_emplace(id);
    Column& col = it->second;
    if (fresh) {
      col.settle = c.settle;
      if (settled && settled(id)) col.state = Column::Settled;
    }
    column_of[i] = &col;
    if (has_checkpoint && has_checkpoint(runs[i])) resume.push_back(i);
    else col.pending.push_back(i);
  }
  for (auto& [id, col] : columns)  // longest collapse first; equal ones in the campaign's order
    std::stable_sort(col.pending.begin(), col.pending.end(),
                     [&](std::size_t a, std::size_t b) { return collapse[a] < collapse[b] || (collapse[a] == collapse[b] && a > b); });

  // What the next run of a column would cost from its start: its collapse, and the settling if it settles.
  auto next_cost = [&](const Column* c) {
    const std::size_t i = c->pending.back();
    return collapse[i] + (c->state == Column::Unsettled ? c->settle : 0.0);
  };
  // ready: the columns whose next run can start at once, longest first (ties: the campaign's order);
  // waiting: the columns being settled, soonest ready first.
  auto longer = [&](const Column* a, const Column* b) {
    const double ca = next_cost(a), cb = next_cost(b);
    return ca < cb || (ca == cb && a->pending.back() > b->pending.back());
  };
  auto later = [](const Column* a, const Column* b) {
    return a->ready > b->ready || (a->ready == b->ready && a->pending.back() > b->pending.back());
  };
  std::priority_queue<Column*, std::vector<Column*>, decltype(longer)> ready(longer);
  std::priority_queue<Column*, std::vector<Column*>, decltype(later)> waiting(later);
  std::priority_queue<double, std::vector<double>, std::greater<double>> free_at;  // the workers
  for (int j = 0; j < std::max(1, jobs); ++j) free_at.push(0.0);

  std::vector<RunSpec> out;
  out.reserve(n);
  // The worker free first starts run i of column c at `start` (>= when it became free).
  auto take = [&](std::size_t i, Column* c, double start) {
    free_at.pop();
    double end = start + collapse[i];
    if (c->state == Column::Unsettled) {
      c->state = Column::Settling;
      c->ready = start + c->settle;
      end += c->settle;
    }
    free_at.push(end);
    out.push_back(std::move(runs[i]));
  };
  // Runs that resume go first; a column one of them may be settling is ready when it has settled.
  for (std::size_t i : resume) take(i, column_of[i], free_at.top());
  for (auto& [id, col] : columns)
    if (!col.pending.empty()) {
      if (col.state == Column::Settling) waiting.push(&col);
      else ready.push(&col);
    }
  while (!ready.empty() || !waiting.empty()) {
    const double t = free_at.top();
    for (; !waiting.empty() && waiting.top()->ready <= t; waiting.pop()) {
      waiting.top()->state = Column::Settled;
      ready.push(waiting.top());
    }
    Column* c;
    double start = t;
    if (!ready.empty()) {
      c = ready.top();
      ready.pop();
    } else {  // every column left is being settled: wait for the first one ready
      c = waiting.top();
      waiting.pop();
      c->state = Column::Settled;
      start = c->ready;
    }
    const std::size_t i = c->pending.back();
    c->pending.pop_back();
    take(i, c, start);
    if (!c->pending.empty()) {
      if (c->state == Column::Settling) waiting.push(c);
      else ready.push(c);
    }
  }
  return out;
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

QueueReport run_queue(const std::vector<RunSpec>& runs, int jobs, const JobContext& ctx, Progress& progress,
                      const std::function<void(const RunRecord&)>& on_finished) {
  QueueReport report;
  std::mutex m;        // guards next, report
  std::mutex finish_m; // serialises on_finished
  std::size_t next = 0;
  std::atomic<bool> halt{false};
  CoreShare share(jobs, ctx.threads);
  auto out_of_space = [&](const NoSpace& e) {
    std::lock_guard<std::mutex> lock(m);
    if (!report.no_space) report.no_space = e;
    halt.store(true);
  };
  auto worker = [&](int slot) {
    while (true) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(m);
        if (next >= runs.size() || ctx.should_stop() || halt.load()) return;
        i = next++;
        share.started(slot, runs[i].engine.particles);
        if (next >= runs.size()) share.drained();
      }
      struct Ended {  // however the run ends, its cores go back to the share
        CoreShare& share;
        int slot;
        ~Ended() { share.ended(slot); }
      } ended{share, slot};
      JobContext c = ctx;
      c.halt = &halt;
      c.threads_now = [&share, slot] { return share.threads_of(slot); };
      c.on_progress = [&progress, slot](const JobProgress& p) { progress.update(slot, p); };
      c.on_event = [&progress](const std::string& e) { progress.event(e); };
      JobOutcome o;
      try {
        o = run_job(runs[i], c);
      } catch (const NoSpace& e) {
        // Not the run's fault: it stays pending, with its last good checkpoint, and the queue stops.
        progress.idle(slot);
        progress.event("run " + runs[i].id + ": stopped: " + e.what());
        out_of_space(e);
        std::lock_guard<std::mutex> lock(m);
        ++report.interrupted;
        continue;
      } catch (const std::bad_alloc&) {
        // The same: memory ran out (another process, or a larger run than estimated), not the run's fault.
        progress.idle(slot);
        progress.event("run " + runs[i].id + ": stopped: out of memory; it stays pending, with its last checkpoint");
        std::lock_guard<std::mutex> lock(m);
        if (!report.no_memory) report.no_memory = "run " + runs[i].id + " (" + runs[i].label + ") ran out of memory";
        halt.store(true);
        ++report.interrupted;
        continue;
      } catch (const std::exception& e) {
        // Only writing the run file throws: the run is not recorded and runs again next time.
        progress.finished(slot, true, "run " + runs[i].id + ": cannot record its result: " + e.what());
        std::lock_guard<std::mutex> lock(m);
        ++report.failed;
        continue;
      }
      if (o.end == JobEnd::Interrupted) {
        progress.idle(slot);
        progress.event("run " + runs[i].id + ": stopped, checkpoint saved");
        std::lock_guard<std::mutex> lock(m);
        ++report.interrupted;
        continue;
      }
      const bool failed = o.record.status == RunStatus::failed;
      progress.finished(slot, failed, describe(o.record, runs[i].label));
      {
        std::lock_guard<std::mutex> lock(m);
        if (failed) ++report.failed;
        else if (o.record.status == RunStatus::stable) ++report.stable;
        else ++report.done;
      }
      if (on_finished) {
        std::lock_guard<std::mutex> lock(finish_m);
        try {
          on_finished(o.record);
        } catch (const NoSpace& e) {
          progress.event(std::string("stopping: ") + e.what());
          out_of_space(e);
        } catch (const std::exception& e) {
          progress.event(std::string("warning: ") + e.what());
        }
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, runs.size()))));
  std::vector<std::thread> workers;
  for (int s = 0; s < n; ++s) workers.emplace_back(worker, s);
  for (auto& w : workers) w.join();
  return report;
}

}  // namespace talus
