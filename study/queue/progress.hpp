// What a long command shows while it works: runs done / total, each running run's phase and
// simulated time (in tau_ff) with its share of the phase's expected steps (settling too), the
// particle-steps per second of all jobs and an ETA for the whole command: the expected particle-steps
// left of every run, running ones included (study/campaign/cost_model.hpp), over the speed measured per job,
// scheduled on the jobs as the queue schedules them. On a terminal (a StatusOutput that redraws) the
// status line is redrawn twice a second; otherwise (a pipe, a log, a batch job) one line is written
// every `interval_s` seconds. Events (a run finished, failed, ...) go to the same output and, with a
// time stamp, to the log file beside the store. Where the output goes is cli/'s choice
// (cli/terminal.hpp): nothing here writes to a stream.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <map>
#include <vector>

#include "study/campaign/cost_model.hpp"
#include "study/run/job_progress.hpp"

namespace talus {

// Append-only log file with UTC time stamps; thread-safe. An empty path logs nowhere.
class Logger {
 public:
  // Throws std::runtime_error when `path` is a symbolic link or not a regular file.
  explicit Logger(const std::string& path = "");
  ~Logger();
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;
  void line(const std::string& text);
 private:
  std::mutex m_;
  int fd_ = -1;
};

// Where a Progress draws its status line and its events.
class StatusOutput {
 public:
  virtual ~StatusOutput() = default;
  // A terminal: the status line is redrawn in place twice a second; otherwise it is drawn every
  // interval_s, each time as a plain line.
  virtual bool redraws() const = 0;
  virtual void draw(const std::string& status) = 0;  // the status line (on a terminal, over the one before)
  virtual void erase() = 0;                           // the status line drawn, gone (a terminal)
  virtual void line(const std::string& text) = 0;     // an event's line (the status line erased first)
  virtual void flush() = 0;                           // what was written, out now
};

// How far one running run is. A phase's length is known for a held collapse (hold_tff), else estimated
// (study/campaign/cost_model.hpp): the stop rule, and settling's rest, end a phase when they see it end,
// later than the estimate as often as not. So no share reaches 1 while the run runs, none goes back, and
// a phase past its estimate says that its end is not known yet instead of a share past 100%.
struct RunShare {
  bool settling = false;
  double phase = 0;        // share of the phase done, in [0, 0.99]
  double whole = 0;        // share of the whole run (settling and collapse), in [0, 0.99]
  bool end_known = true;   // false: the phase has run past its estimate (or its estimate is none)
  bool held = false;       // a held collapse: its length is known exactly
};
RunShare run_share(const PlannedRun& r, const JobProgress& p);

class Progress {
 public:
  // total runs of the command, of which `already` were finished before it started; `out` nullptr draws
  // nowhere (the log still gets the events).
  Progress(int total, int already, int slots, Logger* log, StatusOutput* out, double interval_s = 10.0);
  ~Progress();  // stops the printer thread and ends the status line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // The runs this command is to run, in queue order, with their expected costs: the ETA and each
  // phase's share done come from it (without it: no ETA).
  void plan(std::vector<PlannedRun> runs);

  void update(int slot, const JobProgress& p);
  void idle(int slot);
  // A run ended: counts it and prints/logs `message`.
  void finished(int slot, bool failed, const std::string& message);
  // Prints and logs a message line (clearing the status line first).
  void event(const std::string& message);

  // A bar of the whole run in front of the status line (a command of one run, such as talus simulate:
  // settling and collapse in one bar, run_share's `whole`), and an ETA of "?" while the run is past its
  // estimate.
  void show_bar(bool on) {
    std::lock_guard<std::mutex> lock(m_);
    bar_ = on;
  }

  // The status line as it would be drawn now.
  std::string status_text();

 private:
  struct Slot {
    bool active = false;
    JobProgress p;
    uint64_t last_steps = 0;
    std::chrono::steady_clock::time_point last_time;
    double rate = 0;        // particle-steps/s of this slot
    std::chrono::steady_clock::time_point work_time;  // when work_steps was seen
    uint64_t work_steps = 0;                          // steps of the phase seen then
  };
  struct Planned {
    PlannedRun run;
    bool started = false, finished = false;
  };
  const Planned* planned(const std::string& run_id) const;  // needs m_
  std::string eta_text();      // needs m_
  void loop();
  std::string status_line();   // needs m_

  std::mutex m_;
  std::condition_variable cv_;
  bool quit_ = false;
  int total_, already_, done_ = 0, failed_ = 0;
  std::vector<Slot> slots_;
  Logger* log_;
  StatusOutput* out_;
  bool bar_ = false;
  static constexpr int kBarWidth = 20;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::vector<Planned> plan_;
  std::map<std::string, std::size_t> plan_index_;
  double work_ = 0, busy_s_ = 0;  // mobile particle-steps done since this command started, and the job-seconds they took
  std::thread printer_;
};

std::string format_duration(double seconds);  // "4m12s", "2h03m", "12.3s"

}  // namespace talus
