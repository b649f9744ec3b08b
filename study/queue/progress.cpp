#include "study/queue/progress.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <ctime>

namespace talus {

namespace {
std::string stamp() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}
std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

std::string format_duration(double s) {
  if (!(s >= 0) || std::isinf(s)) return "?";
  if (s < 60) return fmt("%.1fs", s);
  constexpr double kDay = 86400, kYear = 365.25 * kDay;
  if (s >= 100 * kYear) return "over 100 years";  // (and no integer overflow on the way)
  long t = std::lround(s);
  char buf[64];
  if (t < 3600) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else if (t < 2 * long(kDay)) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else std::snprintf(buf, sizeof buf, "%ldd%02ldh", t / long(kDay), (t % long(kDay)) / 3600);
  return buf;
}

Logger::Logger(const std::string& path) {
  if (path.empty()) return;
  // Appended to in place: never through a symbolic link (O_NOFOLLOW), only to a regular file (O_NONBLOCK:
  // a FIFO does not block the open).
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw std::runtime_error("the log " + path + " is a symbolic link: talus appends only to a regular file of its "
                             "own; remove the link");
  struct stat st;
  if (fd_ >= 0 && (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink > 1)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("the log " + path + " is not a regular file of its own (a FIFO, a device, or a file "
                             "with other hard links): move it away");
  }
}

Logger::~Logger() {
  if (fd_ >= 0) ::close(fd_);
}

void Logger::line(const std::string& text) {
  std::lock_guard<std::mutex> lock(m_);
  if (fd_ < 0) return;
  const std::string l = stamp() + " " + text + "\n";
  for (std::size_t done = 0; done < l.size();) {
    const ssize_t n = ::write(fd_, l.data() + done, l.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // (the log is informative: a full disk stops the runs elsewhere)
    done += static_cast<std::size_t>(n);
  }
}

Progress::Progress(int total, int already, int slots, Logger* log, StatusOutput* out, double interval_s)
    : total_(total), already_(already), slots_(static_cast<std::size_t>(std::max(1, slots))), log_(log), out_(out),
      interval_s_(interval_s), start_(std::chrono::steady_clock::now()) {
  printer_ = std::thread([this] { loop(); });
}

Progress::~Progress() {
  {
    std::lock_guard<std::mutex> lock(m_);
    quit_ = true;
  }
  cv_.notify_all();
  printer_.join();
  if (out_) {
    out_->erase();
    out_->flush();
  }
}

void Progress::plan(std::vector<PlannedRun> runs) {
  std::lock_guard<std::mutex> lock(m_);
  plan_.clear();
  plan_index_.clear();
  for (auto& r : runs) {
    plan_index_[r.id] = plan_.size();
    plan_.push_back({std::move(r), false, false});
  }
}

const Progress::Planned* Progress::planned(const std::string& run_id) const {
  auto it = plan_index_.find(run_id);
  return it == plan_index_.end() ? nullptr : &plan_[it->second];
}

void Progress::update(int slot, const JobProgress& p) {
  std::lock_guard<std::mutex> lock(m_);
  Slot& s = slots_[static_cast<std::size_t>(slot)];
  auto now = std::chrono::steady_clock::now();
  // The speed a job runs at, for the ETA: mobile particle-steps over the time between two ticks of one
  // phase of one run (the moments between runs and phases are not counted: they are short).
  auto it = plan_index_.find(p.run_id);
  if (it != plan_index_.end()) plan_[it->second].started = true;
  const bool same = s.active && s.p.run_id == p.run_id && s.p.phase == p.phase && p.steps >= s.work_steps;
  if (same) {
    const double n = it != plan_index_.end() ? double(plan_[it->second].run.particles) : double(p.particles);
    work_ += double(p.steps - s.work_steps) * n;
    busy_s_ += std::chrono::duration<double>(now - s.work_time).count();
  }
  s.work_steps = p.steps;
  s.work_time = now;
  if (!s.active || s.p.run_id != p.run_id || s.p.phase != p.phase || p.steps < s.last_steps) {
    s.last_steps = p.steps;
    s.last_time = now;
    s.rate = 0;
  } else {
    double dt = std::chrono::duration<double>(now - s.last_time).count();
    if (dt > 0.2) {
      s.rate = double(p.steps - s.last_steps) * double(p.particles) / dt;
      s.last_steps = p.steps;
      s.last_time = now;
    }
  }
  s.active = true;
  s.p = p;
}

void Progress::idle(int slot) {
  std::lock_guard<std::mutex> lock(m_);
  slots_[static_cast<std::size_t>(slot)].active = false;
}

void Progress::finished(int slot, bool failed, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(m_);
    ++done_;
    if (failed) ++failed_;
    Slot& s = slots_[static_cast<std::size_t>(slot)];
    auto it = plan_index_.find(s.p.run_id);
    if (it != plan_index_.end()) plan_[it->second].finished = true;
    s.active = false;
  }
  event(message);
}

void Progress::event(const std::string& message) {
  if (log_) log_->line(message);
  std::lock_guard<std::mutex> lock(m_);
  if (out_) out_->line(message);
}

RunShare run_share(const PlannedRun& r, const JobProgress& p) {
  RunShare share;
  share.settling = p.phase == "settling";
  const double settle = r.cost.settle > 0 ? r.cost.settle : r.settle_alone;
  const double done = double(p.steps) * double(r.particles);
  constexpr double kMost = 0.99;  // until the run has ended
  if (share.settling) {
    share.end_known = settle > 0 && done < settle;
    share.phase = settle > 0 ? std::min(kMost, done / settle) : 0.0;
  } else if (r.hold_tff > 0 && p.tau_ff > 0) {  // a held collapse: its end is known, in simulated time
    share.held = true;
    share.phase = std::min(kMost, p.time / (r.hold_tff * p.tau_ff));
  } else {
    share.end_known = r.cost.collapse > 0 && done < r.cost.collapse;
    share.phase = r.cost.collapse > 0 ? std::min(kMost, done / r.cost.collapse) : 0.0;
  }
  // The whole run: settling's estimate, then the collapse's; a settling that ends early skips ahead.
  const double total = settle + r.cost.collapse;
  if (total > 0)
    share.whole = std::min(kMost, share.settling ? share.phase * settle / total
                                                 : (settle + share.phase * r.cost.collapse) / total);
  return share;
}

// "ETA 4m12s" from the plan: what is left of every run (running ones from their steps), over the
// speed of one job measured since this command started, scheduled on the jobs in queue order (study/campaign/cost_model.cpp).
// Until the speed has been measured for a few seconds: "ETA ?". A run past its estimate has an end no
// one knows: a one-run command says "ETA ?" then, a campaign says how many of its runs the ETA guesses.
std::string Progress::eta_text() {
  if (plan_.empty()) return "";
  std::vector<double> running, pending;
  int past = 0;
  for (const auto& sl : slots_) {
    if (!sl.active) continue;
    if (const Planned* r = planned(sl.p.run_id)) {
      running.push_back(remaining_work(r->run, sl.p.phase == "settling", sl.p.steps));
      if (!run_share(r->run, sl.p).end_known) ++past;
    }
  }
  for (const auto& r : plan_)
    if (!r.started && !r.finished) pending.push_back(r.run.cost.total());
  if (past > 0 && bar_) return "ETA ?";
  const double left = finish_seconds(running, pending, static_cast<int>(slots_.size()), busy_s_ >= 2.0 ? work_ / busy_s_ : 0.0);
  std::string eta = "ETA ";  // (appended: GCC 12 warns falsely on "ETA " + ..., -Wrestrict)
  eta += format_duration(left);
  if (past > 0) eta += " (a guess: " + std::to_string(past) + " run(s) past the estimate)";
  return eta;
}

std::string Progress::status_text() {
  std::lock_guard<std::mutex> lock(m_);
  return status_line();
}

namespace {

// "(40%)", or, past the estimate, what ends the phase.
std::string share_words(const RunShare& share) {
  if (share.end_known) return fmt("(%.0f%%)", std::floor(100.0 * share.phase));
  return share.settling ? "(past its estimate: settling until the column is at rest)"
                        : "(past its estimate: until the stop rule ends it)";
}

// "[#########...........] 45%", or, past the estimate, the bar as far as it got and the phase that goes on.
std::string bar_of(const RunShare& share, int width) {
  const int filled = static_cast<int>(share.whole * width);
  std::string bar = "[";  // (appended: GCC 12 warns falsely on "[" + ..., -Wrestrict)
  bar += std::string(std::size_t(filled), '#') + std::string(std::size_t(width - filled), '.') + "] ";
  if (share.end_known) bar += fmt("%.0f", std::floor(100.0 * share.whole)) + "%";
  else bar += share.settling ? "settling" : "holding";
  return bar + "  ";
}

}  // namespace

std::string Progress::status_line() {
  std::string s = "[";  // (appended, not "[" + ...: GCC 12 warns falsely on that form, -Wrestrict)
  s += std::to_string(already_ + done_) + "/" + std::to_string(total_) + " runs";
  if (failed_) s += ", " + std::to_string(failed_) + " failed";
  s += "]";
  std::string bar;  // (a one-run command's bar, in front)
  double rate = 0;
  for (const auto& sl : slots_) {
    if (!sl.active) continue;
    rate += sl.rate;
    s += "  " + (sl.p.label.empty() ? sl.p.run_id.substr(0, 8) : sl.p.label) + ": " + sl.p.phase + " ";
    const Planned* r = planned(sl.p.run_id);
    const RunShare share = r ? run_share(r->run, sl.p) : RunShare{};
    if (sl.p.tau_ff > 0 && share.held) s += fmt("%.2f", sl.p.time / sl.p.tau_ff) + " of " + fmt("%g", r->run.hold_tff) + " tau_ff";
    else if (sl.p.tau_ff > 0) s += fmt("%.2f", sl.p.time / sl.p.tau_ff) + " tau_ff";
    else s += fmt("%.3g", sl.p.time) + " s";
    if (r) {
      s += ' ';
      s += share_words(share);
      if (bar_) bar = bar_of(share, kBarWidth);
    }
  }
  if (!bar.empty()) s.insert(0, bar);
  s += "  " + fmt("%.3g", rate) + " particle-steps/s";
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  s += "  elapsed " + format_duration(elapsed);
  if (std::string eta = eta_text(); !eta.empty()) s += "  " + eta;
  return s;
}

void Progress::loop() {
  std::unique_lock<std::mutex> lock(m_);
  auto next_plain = std::chrono::steady_clock::now() + std::chrono::duration<double>(interval_s_);
  while (!quit_) {
    const bool redraws = out_ && out_->redraws();
    cv_.wait_for(lock, std::chrono::milliseconds(redraws ? 500 : 250));
    if (quit_ || !out_) continue;
    if (redraws) {
      out_->draw(status_line());
    } else if (std::chrono::steady_clock::now() >= next_plain) {
      out_->draw(status_line());
      next_plain = std::chrono::steady_clock::now() + std::chrono::duration<double>(interval_s_);
    }
  }
}

}  // namespace talus
