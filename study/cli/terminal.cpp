#include "study/cli/terminal.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>

#include "study/queue/stop_signals.hpp"

namespace talus::cli {

void flush_stdout() {
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed || errno != EPIPE) return;
  static std::atomic<bool> said{false};
  if (said.exchange(true)) return;
  std::clearerr(stdout);
  request_stop(SIGPIPE);
  std::fprintf(stderr,
               "talus: stdout is closed (the reader of its pipe has ended, e.g. `| head`): stopping; the running "
               "runs write their checkpoints and the same command resumes them\n");
}

StreamStatus::StreamStatus(std::FILE* status, std::FILE* lines)
    : stream_(status), lines_(lines ? lines : status), tty_(::isatty(::fileno(status)) == 1) {}

void StreamStatus::draw(const std::string& status) {
  if (!tty_) {
    std::fprintf(stream_, "%s\n", status.c_str());
    flush(stream_);
    return;
  }
  std::string shown = status;
  struct winsize ws {};
  if (::ioctl(::fileno(stream_), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 10 && shown.size() >= ws.ws_col)
    shown = shown.substr(0, ws.ws_col - 1);  // one line, redrawn in place
  std::fprintf(stream_, "\r\033[K%s", shown.c_str());
  shown_ = true;
  flush(stream_);
}

void StreamStatus::erase() {
  if (!tty_ || !shown_) return;
  std::fputs("\r\033[K", stream_);
  shown_ = false;
}

void StreamStatus::line(const std::string& text) {
  erase();
  flush(stream_);
  std::fprintf(lines_, "%s\n", text.c_str());
  flush(lines_);
}

void StreamStatus::flush() {
  flush(stream_);
  if (lines_ != stream_) flush(lines_);
}

void StreamStatus::flush(std::FILE* stream) {
  if (stream == stdout) flush_stdout();
  else std::fflush(stream);
}

}  // namespace talus::cli
