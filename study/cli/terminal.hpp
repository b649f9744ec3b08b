// The terminal's side of the output, the one place that knows stdout and stderr as streams: flushing
// stdout (a closed pipe is a stop request) and the status line of a Progress (queue/progress.hpp).
#pragma once
#include <cstdio>
#include <string>

#include "study/queue/progress.hpp"

namespace talus::cli {

// fflush(stdout); when stdout is a pipe whose reader has gone (EPIPE), a stop request (once, with a line
// on stderr): the running jobs checkpoint and the command exits 130, as on SIGTERM.
void flush_stdout();

// A Progress's output: its status line on `status` (stdout or stderr), redrawn in place and cut to the
// terminal's width when that is a terminal, plain lines otherwise; its events' lines on `lines` (by
// default the same stream).
class StreamStatus : public StatusOutput {
 public:
  explicit StreamStatus(std::FILE* status, std::FILE* lines = nullptr);
  bool redraws() const override { return tty_; }
  void draw(const std::string& status) override;
  void erase() override;
  void line(const std::string& text) override;
  void flush() override;

 private:
  void flush(std::FILE* stream);
  std::FILE* stream_;
  std::FILE* lines_;
  bool tty_;
  bool shown_ = false;  // a status line is on the screen
};

}  // namespace talus::cli
