#include "study/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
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
  long t = std::lround(s);
  char buf[64];
  if (t < 3600) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  return buf;
}

Logger::Logger(const std::string& path) {
  if (!path.empty()) out_.open(path, std::ios::app);
}

void Logger::line(const std::string& text) {
  std::lock_guard<std::mutex> lock(m_);
  if (!out_) return;
  out_ << stamp() << " " << text << "\n";
  out_.flush();
}

bool Progress::stdout_is_tty() { return ::isatty(STDOUT_FILENO) == 1; }

Progress::Progress(int total, int already, int slots, Logger* log, bool tty, double interval_s)
    : total_(total), already_(already), slots_(static_cast<std::size_t>(std::max(1, slots))), log_(log), tty_(tty),
      interval_s_(interval_s), start_(std::chrono::steady_clock::now()) {
  printer_ = std::thread([this] { loop(); });
}

Progress::~Progress() {
  {
    std::lock_guard<std::mutex> lock(m_);
    quit_ = true;
    clear_line();
  }
  cv_.notify_all();
  printer_.join();
  std::fflush(stdout);
}

void Progress::update(int slot, const JobProgress& p) {
  std::lock_guard<std::mutex> lock(m_);
  Slot& s = slots_[static_cast<std::size_t>(slot)];
  auto now = std::chrono::steady_clock::now();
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
    slots_[static_cast<std::size_t>(slot)].active = false;
  }
  event(message);
}

void Progress::event(const std::string& message) {
  if (log_) log_->line(message);
  std::lock_guard<std::mutex> lock(m_);
  clear_line();
  std::printf("%s\n", message.c_str());
  std::fflush(stdout);
}

void Progress::clear_line() {
  if (tty_ && line_shown_) {
    std::printf("\r\033[K");
    line_shown_ = false;
  }
}

std::string Progress::status_line() {
  std::string s = "[" + std::to_string(already_ + done_) + "/" + std::to_string(total_) + " runs";
  if (failed_) s += ", " + std::to_string(failed_) + " failed";
  s += "]";
  double rate = 0;
  for (const auto& sl : slots_) {
    if (!sl.active) continue;
    rate += sl.rate;
    s += "  " + (sl.p.label.empty() ? sl.p.run_id.substr(0, 8) : sl.p.label) + ": " + sl.p.phase + " ";
    if (sl.p.tau_ff > 0) s += fmt("%.2f", sl.p.time / sl.p.tau_ff) + " tau_ff";
    else s += fmt("%.3g", sl.p.time) + " s";
  }
  s += "  " + fmt("%.3g", rate) + " particle-steps/s";
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  int remaining = total_ - already_ - done_;
  s += "  elapsed " + format_duration(elapsed);
  if (done_ > 0 && remaining > 0) s += "  ETA " + format_duration(elapsed / done_ * remaining);
  return s;
}

void Progress::loop() {
  std::unique_lock<std::mutex> lock(m_);
  auto next_plain = std::chrono::steady_clock::now() + std::chrono::duration<double>(interval_s_);
  while (!quit_) {
    cv_.wait_for(lock, std::chrono::milliseconds(tty_ ? 500 : 250));
    if (quit_) break;
    if (tty_) {
      std::string line = status_line();
      struct winsize ws {};
      if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 10 && line.size() >= ws.ws_col)
        line = line.substr(0, ws.ws_col - 1);  // one line, redrawn in place
      std::printf("\r\033[K%s", line.c_str());
      line_shown_ = true;
      std::fflush(stdout);
    } else if (std::chrono::steady_clock::now() >= next_plain) {
      std::printf("%s\n", status_line().c_str());
      std::fflush(stdout);
      next_plain = std::chrono::steady_clock::now() + std::chrono::duration<double>(interval_s_);
    }
  }
}

}  // namespace talus
