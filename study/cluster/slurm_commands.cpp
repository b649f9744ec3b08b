#include "study/cluster/slurm_commands.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include "study/common/text.hpp"

namespace fs = std::filesystem;

namespace talus {

// ---- external commands (sbatch, squeue, scancel, scontrol, sinfo) ----------------------------
std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream in(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(in, dir, ':');) {
    std::string p = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p;
  }
  return "";
}


// How long a SLURM client (sbatch, squeue, scontrol, sacct, sinfo, scancel) may take to answer:
// TALUS_SLURM_TIMEOUT seconds (a number > 0), else 30 s. A controller that does not answer makes
// the clients wait for ever; Talus stops waiting and says so.
namespace {
double client_timeout_s() {
  const char* v = std::getenv("TALUS_SLURM_TIMEOUT");
  if (v && *v) {
    char* end = nullptr;
    const double s = std::strtod(v, &end);
    if (end && *end == '\0' && s > 0 && s <= 86400) return s;
  }
  return 30.0;
}

using Clock = std::chrono::steady_clock;

// In the child: argv on the pipes' write ends, stdin from /dev/null, in a process group of its own (a
// timeout kills the client's children too).
[[noreturn]] void exec_child(const std::vector<std::string>& argv, int out_fd, int err_fd) {
  ::setpgid(0, 0);
  ::dup2(out_fd, 1);
  ::dup2(err_fd, 2);
  int nul = ::open("/dev/null", O_RDONLY);
  if (nul >= 0) ::dup2(nul, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execvp(args[0], args.data());
  std::string m = "cannot run " + argv[0] + ": " + std::strerror(errno) + "\n";
  ssize_t w = ::write(2, m.data(), m.size());
  (void)w;
  ::_exit(127);
}

// argv started with its output on two pipes: its pid and the pipes' read ends (*out_fd, *err_fd), or -1
// with the reason in *why.
pid_t start_child(const std::vector<std::string>& argv, int* out_fd, int* err_fd, std::string* why) {
  int po[2], pe[2];
  if (::pipe2(po, O_CLOEXEC) != 0) return *why = std::strerror(errno), -1;
  if (::pipe2(pe, O_CLOEXEC) != 0) {
    ::close(po[0]);
    ::close(po[1]);
    return *why = std::strerror(errno), -1;
  }
  std::fflush(nullptr);  // (every stream: the child would write what is buffered a second time)
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {po[0], po[1], pe[0], pe[1]}) ::close(fd);
    return *why = std::strerror(errno), -1;
  }
  if (pid == 0) exec_child(argv, po[1], pe[1]);
  ::setpgid(pid, pid);  // (also here: whichever runs first)
  ::close(po[1]);
  ::close(pe[1]);
  *out_fd = po[0];
  *err_fd = pe[0];
  return pid;
}

// Reads both pipes into r.out and r.err until they close or the deadline passes (r.timed_out); closes them.
void collect_output(int out_fd, int err_fd, Clock::time_point deadline, CommandResult& r) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      r.timed_out = true;
      break;
    }
    if (::poll(fds, 2, static_cast<int>(std::min<long long>(left.count(), 1000))) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
}

// Waits for the child until the deadline: true when it has exited (its exit code in r.status, or -1 when
// waitpid fails), false when it is still running.
bool reaped(pid_t pid, Clock::time_point deadline, CommandResult& r) {
  int st = 0;
  while (Clock::now() < deadline) {
    const pid_t w = ::waitpid(pid, &st, WNOHANG);
    if (w == pid) {
      r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      return true;
    }
    if (w < 0 && errno != EINTR) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The child and its group killed and reaped; r says it did not answer.
void stop_child(pid_t pid, const std::string& name, CommandResult& r) {
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  r.timed_out = true;
  r.status = -1;
  char secs[32];
  std::snprintf(secs, sizeof secs, "%g", client_timeout_s());
  r.err = name + " did not answer within " + secs +
          " s and was stopped (is the SLURM controller up? `scontrol ping` tells; TALUS_SLURM_TIMEOUT=SECONDS "
          "waits longer)";
}

}  // namespace

// Runs argv (no shell) and collects its stdout and stderr; after client_timeout_s() the command and
// its children (its own process group) are killed, and timed_out is set.
CommandResult run_command(const std::vector<std::string>& argv) {
  CommandResult r;
  int out_fd = -1, err_fd = -1;
  const pid_t pid = start_child(argv, &out_fd, &err_fd, &r.err);
  if (pid < 0) return r;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(client_timeout_s()));
  collect_output(out_fd, err_fd, deadline, r);
  // The pipes closed: it has exited, or will at once (or it closed them and hangs).
  if (!r.timed_out && reaped(pid, deadline, r)) return r;
  stop_child(pid, argv[0], r);
  return r;
}

std::string first_line(const std::string& s) {
  std::string t = trim(s);
  auto nl = t.find('\n');
  return nl == std::string::npos ? t : t.substr(0, nl);
}


std::string absolute_path(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

std::string self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("talus") : p.string();
}

}  // namespace talus
