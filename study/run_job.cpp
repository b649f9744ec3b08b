#include "study/run_job.hpp"

#include <xxhash.h>

#include <chrono>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "analysis/capture.hpp"
#include "analysis/recorder.hpp"
#include "engine/simulation.hpp"
#include "study/core_share.hpp"
#include "study/run_profile.hpp"

namespace talus {

std::mutex& SettleLocks::of(const std::string& settle_id) {
  std::lock_guard<std::mutex> lock(m_);
  auto& p = locks_[settle_id];
  if (!p) p = std::make_unique<std::mutex>();
  return *p;
}

uint64_t tick_steps_for(int64_t particles) {
  const double target = 1.0e6;  // particle-steps per tick
  double n = std::max<double>(1.0, double(particles));
  return static_cast<uint64_t>(std::clamp(target / n, 20.0, 20000.0));
}

// A failed run has no deposit, so its final numbers do not exist, and a number that does not exist is
// NaN (docs/store.md), never 0, which reads as eta = 0. A run that failed before its column settled has
// no settled height either (H0, a, tau_ff); L0, the walls' distance, is set when the column is built.
// What was measured up to the failure stays: the series, t_end, steps, energy_closure and the counts.
static void blank_results_of_failed_run(RunResult& r, bool settled) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  r.L_inf = r.H_inf = r.eta = r.phi = r.eps_inf = nan;
  if (!settled) r.H0 = r.a = r.tau_ff = nan;
}

// ---- state files -----------------------------------------------------------------------------
namespace {
constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'S', 'T', '1'};

void put_u64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_blob(std::string& out, const std::string& s) {
  put_u64(out, s.size());
  out += s;
}
struct Cursor {
  const std::string& b;
  std::size_t pos = 0;
  bool ok = true;
  uint64_t u64() {
    if (pos + 8 > b.size()) return ok = false, 0;
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<unsigned char>(b[pos + i])) << (8 * i);
    pos += 8;
    return v;
  }
  std::string blob() {
    uint64_t n = u64();
    if (!ok || n > b.size() - pos) return ok = false, std::string();
    std::string s = b.substr(pos, n);
    pos += n;
    return s;
  }
};
}  // namespace

std::string pack_state(const StateFile& s) {
  std::string out(kMagic, sizeof kMagic);
  put_blob(out, s.kind);
  put_blob(out, s.id);
  uint64_t wall;
  std::memcpy(&wall, &s.wall_s, 8);
  put_u64(out, wall);
  put_blob(out, s.simulation);
  put_blob(out, s.recorder);
  if (!s.capture.empty() || !s.profile.empty()) put_blob(out, s.capture);
  if (!s.profile.empty()) put_blob(out, s.profile);
  put_u64(out, XXH64(out.data(), out.size(), 0));
  return out;
}

std::optional<StateFile> unpack_state(const std::string& bytes, const std::string& kind, const std::string& id,
                                      std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return std::nullopt;
  };
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return fail("not a Talus state file");
  Cursor tail{bytes, bytes.size() - 8};
  if (tail.u64() != XXH64(bytes.data(), bytes.size() - 8, 0)) return fail("checksum mismatch (torn or damaged file)");
  Cursor c{bytes, sizeof kMagic};
  StateFile s;
  s.kind = c.blob();
  s.id = c.blob();
  uint64_t wall = c.u64();
  std::memcpy(&s.wall_s, &wall, 8);
  s.simulation = c.blob();
  s.recorder = c.blob();
  if (c.ok && c.pos < bytes.size() - 8) s.capture = c.blob();
  if (c.ok && c.pos < bytes.size() - 8) s.profile = c.blob();
  if (!c.ok || c.pos != bytes.size() - 8) return fail("malformed state file");
  if (s.kind != kind) return fail("a " + s.kind + " file, not a " + kind + " file");
  if (s.id != id) return fail("belongs to " + s.id + ", not " + id);
  return s;
}

// ---- one run -----------------------------------------------------------------------------
namespace {

using Clock = std::chrono::steady_clock;

std::string save_bytes(const Simulation& sim) {
  std::ostringstream out(std::ios::binary);
  sim.save(out);
  return out.str();
}
Simulation load_bytes(const std::string& bytes, int threads) {
  std::istringstream in(bytes, std::ios::binary);
  return Simulation::load(in, threads);
}

std::optional<StateFile> read_state(const std::string& path, const std::string& kind, const std::string& id,
                                    const JobContext& ctx) {
  auto bytes = read_file(path);
  if (!bytes) return std::nullopt;
  std::string why;
  auto s = unpack_state(*bytes, kind, id, &why);
  if (!s) {
    if (ctx.on_event) ctx.on_event("ignoring " + path + ": " + why);
    remove_file(path);
  }
  return s;
}

}  // namespace

JobOutcome run_job(const RunSpec& spec, const JobContext& ctx) {
  const auto t_start = Clock::now();
  double wall_prior = 0;
  auto wall = [&] { return wall_prior + std::chrono::duration<double>(Clock::now() - t_start).count(); };

  JobOutcome out;
  RunRecord& rec = out.record;
  rec.run_id = spec.id;
  rec.settle_id = settle_id(spec);
  rec.threads = ctx.threads;
  rec.engine = spec.engine;
  rec.analysis = spec.analysis;
  RunResult& res = rec.result;

  const int threads = std::max(1, ctx.threads);
  RunTimer timer(spec.engine.particles, threads);  // where the wall time goes (the run file's profile/)
  // The store's checkpoint of the run, or the one of talus simulate (beside its --out).
  const std::string ckpt_path = ctx.paths ? ctx.paths->checkpoint(spec.id) : ctx.checkpoint_file;
  CollapseRecorder recorder(spec.analysis);
  // Snapshots and the crack record, when asked for: output only, another observer beside the recorder.
  std::optional<CaptureRecorder> capture;
  if (spec.analysis.captures()) capture.emplace(spec.analysis);
  std::optional<Simulation> sim;
  bool have_sim_failure = false;
  Outcome outcome = Outcome::Paused;

  auto checkpoint = [&](const Simulation& s) {
    if (ckpt_path.empty()) return;
    RunTimer::Scope timed(timer, RunTimer::Checkpoints);
    StateFile st;
    st.kind = "checkpoint";
    st.id = spec.id;
    st.wall_s = wall();
    st.simulation = save_bytes(s);
    if (s.phase() == Phase::Collapsing) {
      std::ostringstream r(std::ios::binary);
      recorder.save(r);
      st.recorder = r.str();
      if (capture) {
        std::ostringstream c(std::ios::binary);
        capture->save(c);
        st.capture = c.str();
      }
    }
    st.profile = timer.save();
    write_file_atomic(ckpt_path, pack_state(st));
    kill_point("checkpoint_written");
  };

  // Between two runs of steps the run may change its thread count (the queue's share of the cores): the
  // same bits for any count (docs/performance.md, "Vector widths and determinism").
  // An offer is taken only if it pays (study/core_share.hpp, ThreadTrial).
  ThreadTrial trial(threads);
  auto take_free_cores = [&] {
    if (!sim) return;
    const int want = trial.at_tick(wall(), sim->steps(), static_cast<int>(sim->phase()), ctx.threads_now());
    if (want == sim->threads()) return;
    sim->set_threads(want);
    timer.set_threads(want);
    rec.threads = std::max(rec.threads, want);
    if (ctx.on_event) ctx.on_event("run " + spec.id + ": " + trial.why());
  };

  const double ckpt_interval = std::max(0.0, ctx.checkpoint_minutes) * 60.0;
  // The first tick of a session checkpoints at once: `talus status` then shows the run as running,
  // and a kill soon after the start does not lose the settling already done.
  bool first_tick = true;
  auto last_ckpt = Clock::now();
  RunControl control;
  control.tick_steps = tick_steps_for(spec.engine.particles);
  control.on_tick = [&](const Simulation& s) {
    timer.count_steps(s.steps());
    RunTimer::Scope timed(timer, RunTimer::Other);
    const bool settling = s.phase() == Phase::Settling;
    if (ctx.on_progress) {
      JobProgress p;
      p.run_id = spec.id;
      p.label = spec.label;
      p.phase = settling ? "settling" : "collapse";
      p.time = s.time();
      p.tau_ff = settling ? 0.0 : s.column().tau_ff;
      p.steps = s.steps();
      p.particles = static_cast<int64_t>(s.particles().size());
      ctx.on_progress(p);
    }
    if (ctx.should_stop()) {
      checkpoint(s);
      return false;
    }
    if (ctx.threads_now) take_free_cores();
    if (!ckpt_path.empty() && (first_tick || std::chrono::duration<double>(Clock::now() - last_ckpt).count() >= ckpt_interval)) {
      checkpoint(s);
      last_ckpt = Clock::now();
    }
    first_tick = false;
    kill_point(settling ? "settle_tick" : "collapse_tick");
    return true;
  };

  try {
    // 1. A checkpoint of this run? (One that does not load, e.g. written by another version of
    //    talus, is set aside and the run starts over: it is never a reason to fail the run.)
    if (!ckpt_path.empty()) {
      if (auto st = read_state(ckpt_path, "checkpoint", spec.id, ctx)) {
        try {
          sim.emplace(load_bytes(st->simulation, threads));
          if (sim->phase() == Phase::Collapsing) {
            std::istringstream r(st->recorder, std::ios::binary);
            recorder.load(r);
            if (capture) {
              std::istringstream c(st->capture, std::ios::binary);
              capture->load(c);
            }
          }
          wall_prior = st->wall_s;
          timer.load(st->profile);
          if (ctx.on_event)
            ctx.on_event("run " + spec.id + ": resumed from its checkpoint (" +
                         (sim->phase() == Phase::Collapsing ? "collapse" : "settling") + ", t = " +
                         std::to_string(sim->time()) + " s)");
        } catch (const std::exception& e) {
          if (ctx.on_event)
            ctx.on_event("run " + spec.id + ": ignoring its checkpoint, which does not load (" + e.what() +
                         "); starting over");
          sim.reset();
          recorder = CollapseRecorder(spec.analysis);
          if (capture) capture.emplace(spec.analysis);
          remove_file(ckpt_path);
        }
      }
    }

    // 2. Settle, or take the settled column from the cache.
    if (!sim || sim->phase() == Phase::Settling) {
      std::unique_lock<std::mutex> settle_lock;
      if (ctx.settle_locks) {  // (the wait while another run settles the same column)
        RunTimer::Scope timed(timer, RunTimer::Wait);
        settle_lock = std::unique_lock<std::mutex>(ctx.settle_locks->of(rec.settle_id));
      }
      const std::string cache = ctx.paths ? ctx.paths->settled_column(rec.settle_id) : "";
      std::optional<StateFile> cached;
      if (ctx.paths) cached = read_state(cache, "settled", rec.settle_id, ctx);
      if (cached) {
        try {
          sim.emplace(load_bytes(cached->simulation, threads));
        } catch (const std::exception& e) {
          if (ctx.on_event)
            ctx.on_event("ignoring settled column " + cache + ", which does not load (" + e.what() + ")");
          cached.reset();
          remove_file(cache);
        }
      }
      if (!cached) {
        if (ctx.should_stop()) return out.end = JobEnd::Interrupted, out;
        if (!sim) {
          sim.emplace(spec.engine, threads);
          sim->build_column();
          if (ctx.on_event) ctx.on_event("run " + spec.id + ": settling column " + rec.settle_id);
        }
        timer.enter(RunTimer::Settle);
        timer.begin_steps(sim->steps());
        outcome = sim->settle(control);
        timer.count_steps(sim->steps());
        timer.enter(RunTimer::Setup);
        if (outcome == Outcome::Paused) return out.end = JobEnd::Interrupted, out;
        if (outcome == Outcome::AtRest) {
          StateFile st;
          st.kind = "settled";
          st.id = rec.settle_id;
          st.simulation = save_bytes(*sim);
          if (ctx.paths) {
            // The cache only saves work: a failed write (e.g. two array tasks of talus submit on two
            // nodes writing the same column at once) must not fail the run, which goes on from its bytes.
            try {
              RunTimer::Scope timed(timer, RunTimer::Store);
              write_file_atomic(cache, pack_state(st));
            } catch (const NoSpace&) {
              throw;  // a full disk stops the campaign (the run stays pending), it does not fail the run
            } catch (const std::exception& e) {
              if (ctx.on_event) ctx.on_event("warning: the settled column was not cached: " + std::string(e.what()));
            }
            kill_point("settled_written");
          }
          sim.emplace(load_bytes(st.simulation, threads));  // the same bits as a cached column
        } else {
          have_sim_failure = true;
        }
      }
    }

    // 3. Release and collapse.
    if (!have_sim_failure) {
      // (the recorder through the timer, which times its samples: it forwards every call unchanged)
      if (sim->phase() == Phase::Settled) {
        timer.enter(RunTimer::Release);
        sim->adopt_params(spec.engine);
        sim->add_observer(timer.observe(&recorder));
        if (capture) sim->add_observer(timer.observe(&*capture));
        sim->release();
      } else {
        sim->add_observer(timer.observe(&recorder));
        if (capture) sim->add_observer(timer.observe(&*capture));
      }
      // the stop rule reads the outcome as the deposit measures it
      sim->set_outcome_probe(timer.probe(&recorder));
      rec.engine_revision = sim->engine_revision();  // a run resumed past its release keeps its own
      timer.enter(RunTimer::Collapse);
      timer.begin_steps(sim->steps());
      outcome = sim->collapse(control);
      timer.count_steps(sim->steps());
      timer.enter(RunTimer::Other);
      if (outcome == Outcome::Paused) return out.end = JobEnd::Interrupted, out;
      res = recorder.result();
      res.ended_by = sim->ended_by();
      res.rule_log = sim->rule_log();
      if (capture) res.snapshots = capture->snapshots(), res.cracks = capture->cracks();
    }
    res.outcome = outcome_name(outcome);
    if (res.failure.empty()) res.failure = sim->failure();
    if (have_sim_failure) {
      const Column& col = sim->column();
      res.L0 = col.L0;
      res.H0 = col.H0;
      res.a = col.a;
      res.tau_ff = col.tau_ff;
      res.settle_steps = sim->settle_steps();
      res.t_end = sim->time();
    }
    rec.status = status_of_outcome(res.outcome);
    if (rec.status == "failed") blank_results_of_failed_run(res, !have_sim_failure);
  } catch (const NoSpace&) {
    throw;  // an environment fault: the run is not recorded, its last checkpoint stays, it runs again
  } catch (const std::exception& e) {
    res = RunResult{};
    res.outcome = "exception";
    res.failure = std::string("the run threw: ") + e.what();
    rec.status = "failed";
    blank_results_of_failed_run(res, false);
    res.L0 = std::numeric_limits<double>::quiet_NaN();
  }
  rec.profile = timer.profile(res, spec.engine);
  rec.threads = std::max(rec.threads, timer.threads_max());
  rec.wall_s = wall();
  if (ctx.paths) {
    write_run_file(ctx.paths->run_file(spec.id), rec);
    kill_point("run_file_committed");
    remove_file(ckpt_path);
  }
  out.end = JobEnd::Finished;
  return out;
}

}  // namespace talus
