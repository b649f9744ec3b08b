#include "study/run/run_job.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <new>
#include <optional>
#include <sstream>

#include "analysis/capture.hpp"
#include "analysis/recorder.hpp"
#include "engine/simulation.hpp"
#include "study/run/core_share.hpp"
#include "study/run/run_profile.hpp"
#include "study/run/settled_column.hpp"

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
  // (from one step a tick: a stop request is read within ~1e6 particle-steps at any N; how the runs of steps
  // are cut changes no bit of a run: analysis/capture.hpp, tests/engine/test_step_runs.cpp)
  return static_cast<uint64_t>(std::clamp(target / n, 1.0, 20000.0));
}

namespace {

using Clock = std::chrono::steady_clock;

// Where a run's column stands after the settling step.
enum class ColumnState { Ready, Interrupted, Failed };

// One run on its way: its simulation, the observers that measure it, its checkpoint, and the record
// it fills. run() goes through the steps in order: resume, settle (or take the cached column),
// collapse, record.
class Job {
 public:
  Job(const RunSpec& spec, const JobContext& ctx)
      : spec_(spec), ctx_(ctx), threads_(std::max(1, ctx.threads)),
        // The store's checkpoint of the run, or the one of talus simulate (beside its --out).
        ckpt_path_(ctx.paths ? ctx.paths->checkpoint(spec.id) : ctx.checkpoint_file),
        ckpt_interval_s_(std::max(0.0, ctx.checkpoint_minutes) * 60.0),
        timer_(spec.engine.particles, threads_), trial_(threads_), recorder_(spec.analysis) {
    RunRecord& rec = out_.record;
    rec.run_id = spec.id;
    rec.settle_id = settle_id(spec);
    rec.threads = ctx.threads;
    rec.engine = spec.engine;
    rec.analysis = spec.analysis;
    // Snapshots and the crack record, when asked for: output only, another observer beside the recorder.
    if (spec.analysis.captures()) capture_.emplace(spec.analysis);
    control_.tick_steps = tick_steps_for(spec.engine.particles);
    control_.on_tick = [this](const Simulation& s) { return on_tick(s); };
  }

  JobOutcome run() {
    bool settle_failed = false;
    try {
      resume_from_checkpoint();
      if (!sim_ || sim_->phase() == Phase::Settling) {
        const ColumnState column = settled_column();
        if (column == ColumnState::Interrupted) return interrupted();
        settle_failed = column == ColumnState::Failed;
      }
      if (!settle_failed && !collapse()) return interrupted();
      record_outcome(settle_failed);
    } catch (const NoSpace&) {
      throw;  // an environment fault: the run is not recorded, its last checkpoint stays, it runs again
    } catch (const std::bad_alloc&) {
      throw;  // the same: memory ran out, which says nothing of the run's physics
    } catch (const std::exception& e) {
      record_exception(e);
    }
    write_result();
    out_.end = JobEnd::Finished;
    return std::move(out_);
  }

 private:
  double wall() const { return wall_prior_ + std::chrono::duration<double>(Clock::now() - t_start_).count(); }

  JobOutcome interrupted() {
    out_.end = JobEnd::Interrupted;
    return std::move(out_);
  }

  void say(const std::string& event) const {
    if (ctx_.on_event) ctx_.on_event(event);
  }

  void checkpoint(const Simulation& s) {
    if (ckpt_path_.empty()) return;
    RunTimer::Scope timed(timer_, RunTimer::Checkpoints);
    StateFile st;
    st.kind = "checkpoint";
    st.id = spec_.id;
    st.wall_s = wall();
    st.simulation = simulation_bytes(s);
    if (s.phase() == Phase::Collapsing) {
      std::ostringstream r(std::ios::binary);
      recorder_.save(r);
      st.recorder = r.str();
      if (capture_) {
        std::ostringstream c(std::ios::binary);
        capture_->save(c);
        st.capture = c.str();
      }
    }
    st.profile = timer_.save();
    write_file_atomic(ckpt_path_, pack_state(st));
    kill_point("checkpoint_written");
  }

  void report_progress(const Simulation& s, bool settling) const {
    if (!ctx_.on_progress) return;
    JobProgress p;
    p.run_id = spec_.id;
    p.label = spec_.label;
    p.phase = settling ? "settling" : "collapse";
    p.time = s.time();
    p.tau_ff = settling ? 0.0 : s.column().tau_ff;
    p.steps = s.steps();
    p.particles = static_cast<int64_t>(s.particles().size());
    ctx_.on_progress(p);
  }

  // Each tick: progress, a stop request (checkpoint, then pause), and the periodic checkpoint. The first
  // tick of a runner checkpoints at once: `talus status` then shows the run as running, and a kill soon
  // after the start does not lose the settling already done.
  bool on_tick(const Simulation& s) {
    timer_.count_steps(s.steps());
    RunTimer::Scope timed(timer_, RunTimer::Other);
    const bool settling = s.phase() == Phase::Settling;
    report_progress(s, settling);
    if (ctx_.should_stop()) {
      checkpoint(s);
      return false;
    }
    if (ctx_.threads_now) take_free_cores();
    if (!ckpt_path_.empty() &&
        (first_tick_ || std::chrono::duration<double>(Clock::now() - last_ckpt_).count() >= ckpt_interval_s_)) {
      checkpoint(s);
      last_ckpt_ = Clock::now();
    }
    first_tick_ = false;
    kill_point(settling ? "settle_tick" : "collapse_tick");
    return true;
  }

  // Between two runs of steps the run may change its thread count (the queue's share of the cores): the
  // same bits for any count (docs/performance.md, "Vector widths and determinism"). An offer is taken
  // only if it pays (study/run/core_share.hpp, ThreadTrial).
  void take_free_cores() {
    if (!sim_) return;
    const int want = trial_.at_tick(wall(), sim_->steps(), static_cast<int>(sim_->phase()), ctx_.threads_now());
    if (want == sim_->threads()) return;
    sim_->set_threads(want);
    timer_.set_threads(want);
    out_.record.threads = std::max(out_.record.threads, want);
    say("run " + spec_.id + ": " + trial_.why());
  }

  // 1. A checkpoint of this run? (One that does not load, e.g. written by another version of talus, is
  //    set aside and the run starts over: it is never a reason to fail the run.)
  void resume_from_checkpoint() {
    if (ckpt_path_.empty()) return;
    auto st = read_state_file(ckpt_path_, "checkpoint", spec_.id, ctx_.on_event);
    if (!st) return;
    try {
      sim_.emplace(simulation_from_bytes(st->simulation, threads_));
      if (sim_->phase() == Phase::Collapsing) restore_observers(*st);
      wall_prior_ = st->wall_s;
      timer_.load(st->profile);
      say("run " + spec_.id + ": resumed from its checkpoint (" +
          (sim_->phase() == Phase::Collapsing ? "collapse" : "settling") + ", t = " + std::to_string(sim_->time()) +
          " s)");
    } catch (const std::exception& e) {
      say("run " + spec_.id + ": ignoring its checkpoint, which does not load (" + e.what() + "); starting over");
      sim_.reset();
      recorder_ = CollapseRecorder(spec_.analysis);
      if (capture_) capture_.emplace(spec_.analysis);
      remove_file(ckpt_path_);
    }
  }

  void restore_observers(const StateFile& st) {
    std::istringstream r(st.recorder, std::ios::binary);
    recorder_.load(r);
    if (capture_) {
      std::istringstream c(st.capture, std::ios::binary);
      capture_->load(c);
    }
  }

  // 2. Take the settled column from the cache, or settle it (from the checkpoint's settling, if any)
  //    and cache it. Two jobs of one command never settle the same column at once.
  ColumnState settled_column() {
    const std::string& id = out_.record.settle_id;
    std::unique_lock<std::mutex> settle_lock;
    if (ctx_.settle_locks) {  // (the wait while another run settles the same column)
      RunTimer::Scope timed(timer_, RunTimer::Wait);
      settle_lock = std::unique_lock<std::mutex>(ctx_.settle_locks->of(id));
    }
    const std::string cache = ctx_.paths ? ctx_.paths->settled_column(id) : "";
    if (ctx_.paths)
      if (auto column = read_settled_column(cache, id, threads_, ctx_.on_event)) {
        sim_.emplace(std::move(*column));
        return ColumnState::Ready;
      }
    if (ctx_.should_stop()) return ColumnState::Interrupted;
    if (!sim_) {
      sim_.emplace(spec_.engine, threads_);
      sim_->build_column();
      say("run " + spec_.id + ": settling column " + id);
    }
    timer_.enter(RunTimer::Settle);
    timer_.begin_steps(sim_->steps());
    outcome_ = sim_->settle(control_);
    timer_.count_steps(sim_->steps());
    timer_.enter(RunTimer::Setup);
    if (outcome_ == Outcome::Paused) return ColumnState::Interrupted;
    if (outcome_ != Outcome::AtRest) return ColumnState::Failed;
    RunTimer::Scope timed(timer_, RunTimer::Store);
    sim_.emplace(keep_settled_column(*sim_, cache, id, threads_, ctx_.on_event));  // the same bits as a cached column
    return ColumnState::Ready;
  }

  // 3. Release (unless resumed past it) and collapse: false when paused.
  bool collapse() {
    if (sim_->phase() == Phase::Settled) {
      timer_.enter(RunTimer::Release);
      sim_->adopt_params(spec_.engine);
      add_observers();
      sim_->release();
    } else {
      add_observers();
    }
    // the stop rule reads the outcome as the deposit measures it
    sim_->set_outcome_probe(timer_.probe(&recorder_));
    out_.record.engine_revision = sim_->engine_revision();  // a run resumed past its release keeps its own
    timer_.enter(RunTimer::Collapse);
    timer_.begin_steps(sim_->steps());
    outcome_ = sim_->collapse(control_);
    timer_.count_steps(sim_->steps());
    timer_.enter(RunTimer::Other);
    if (outcome_ == Outcome::Paused) return false;
    RunResult& res = out_.record.result;
    res = recorder_.result();
    res.ended_by = sim_->ended_by();
    res.rule_log = sim_->rule_log();
    if (capture_) res.snapshots = capture_->snapshots(), res.cracks = capture_->cracks();
    return true;
  }

  // (the recorder through the timer, which times its samples: it forwards every call unchanged)
  void add_observers() {
    sim_->add_observer(timer_.observe(&recorder_));
    if (capture_) sim_->add_observer(timer_.observe(&*capture_));
  }

  // 4. The outcome, and the status it gives. A column that failed to settle has only its sizes and times.
  void record_outcome(bool settle_failed) {
    RunRecord& rec = out_.record;
    RunResult& res = rec.result;
    res.outcome = outcome_name(outcome_);
    if (res.failure.empty()) res.failure = sim_->failure();
    if (settle_failed) {
      const Column& col = sim_->column();
      res.L0 = col.L0;
      res.H0 = col.H0;
      res.a = col.a;
      res.tau_ff = col.tau_ff;
      res.settle_steps = sim_->settle_steps();
      res.t_end = sim_->time();
    }
    rec.status = status_of_outcome(res.outcome);
    if (rec.status == RunStatus::failed) blank_results_of_failed_run(res, !settle_failed);
  }

  void record_exception(const std::exception& e) {
    RunResult& res = out_.record.result;
    res = RunResult{};
    res.outcome = "exception";
    res.failure = std::string("the run threw: ") + e.what();
    out_.record.status = RunStatus::failed;
    blank_results_of_failed_run(res, false);
    res.L0 = std::numeric_limits<double>::quiet_NaN();
  }

  // 5. The run file, then the checkpoint is no longer needed.
  void write_result() {
    out_.record.profile = timer_.profile(out_.record.result, spec_.engine);
    out_.record.threads = std::max(out_.record.threads, timer_.threads_max());
    out_.record.wall_s = wall();
    if (!ctx_.paths) return;
    write_run_file(ctx_.paths->run_file(spec_.id), out_.record);
    kill_point("run_file_committed");
    remove_file(ckpt_path_);
  }

  const RunSpec& spec_;
  const JobContext& ctx_;
  const int threads_;
  const std::string ckpt_path_;
  const double ckpt_interval_s_;
  const Clock::time_point t_start_ = Clock::now();
  double wall_prior_ = 0;  // wall seconds of the starts of this run before this one (from the checkpoint)
  bool first_tick_ = true;
  Clock::time_point last_ckpt_ = Clock::now();
  RunTimer timer_;     // where the wall time goes (the run file's profile/)
  ThreadTrial trial_;  // whether more threads, when offered, pay
  JobOutcome out_;
  CollapseRecorder recorder_;
  std::optional<CaptureRecorder> capture_;
  std::optional<Simulation> sim_;
  Outcome outcome_ = Outcome::Paused;
  RunControl control_;
};

}  // namespace

JobOutcome run_job(const RunSpec& spec, const JobContext& ctx) { return Job(spec, ctx).run(); }

}  // namespace talus
