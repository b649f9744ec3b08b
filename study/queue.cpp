#include "study/queue.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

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
std::string describe(const RunRecord& r) {
  char buf[512];
  const RunResult& x = r.result;
  if (r.status == "failed")
    std::snprintf(buf, sizeof buf, "run %s (bo %g, a %g, N %lld, seed %lld) FAILED (%s) after %.1f s: %s",
                  r.run_id.c_str(), r.engine.bo, r.engine.a, (long long)r.engine.particles,
                  (long long)r.engine.seed, x.outcome.c_str(), r.wall_s, x.failure.c_str());
  else
    std::snprintf(buf, sizeof buf,
                  "run %s (bo %g, a %g, N %lld, seed %lld) %s in %.1f s: a = %.3g, eta = %.4g, phi = %.3g, "
                  "t_end = %.3g s",
                  r.run_id.c_str(), r.engine.bo, r.engine.a, (long long)r.engine.particles,
                  (long long)r.engine.seed, r.status.c_str(), r.wall_s, x.a, x.eta, x.phi, x.t_end);
  std::string line = buf;
  if (r.status != "failed" && x.lost > 0)  // a run that loses grains says so (docs/physics.md, "Lost grains")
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
      }
      JobContext c = ctx;
      c.halt = &halt;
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
      const bool failed = o.record.status == "failed";
      progress.finished(slot, failed, describe(o.record));
      {
        std::lock_guard<std::mutex> lock(m);
        if (failed) ++report.failed;
        else if (o.record.status == "stable") ++report.stable;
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
