// Runs the real `talus` binary (TALUS_BIN, from CMake) in a child process: fork + exec, with
// stdout and stderr captured in files, an optional working directory and extra environment.
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "scratch.hpp"  // slurp

namespace talus_test {

struct Exec {
  int rc = -1;          // exit code, or 128 + signal
  bool signalled = false;
  std::string out, err;
};

// Starts talus; returns the child's pid. stdout/stderr go to out_file/err_file. `unprivileged`: as the
// user `nobody` when the test runs as root (root writes into a chmod 555 folder regardless); rc 127 when
// talus could not be started as that user.
inline pid_t spawn_talus(const std::vector<std::string>& args, const std::string& cwd, const std::string& out_file,
                         const std::string& err_file, const std::vector<std::string>& env = {},
                         bool unprivileged = false) {
  pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
  int o = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (o < 0 || e < 0) ::_exit(126);
  ::dup2(o, 1);
  ::dup2(e, 2);
  for (const auto& kv : env) ::putenv(const_cast<char*>(kv.c_str()));
  if (unprivileged && ::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(127);
  std::vector<char*> argv;
  static std::string bin = TALUS_BIN;
  argv.push_back(bin.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(bin.c_str(), argv.data());
  ::_exit(127);
}

inline Exec wait_talus(pid_t pid, const std::string& out_file, const std::string& err_file) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  Exec r;
  if (WIFEXITED(status)) r.rc = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.rc = 128 + WTERMSIG(status), r.signalled = true;
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

inline Exec run_talus(const std::vector<std::string>& args, const std::string& cwd = "",
                      const std::vector<std::string>& env = {}, bool unprivileged = false) {
  static int n = 0;
  auto dir = std::filesystem::temp_directory_path() / ("talus_exec_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string out = (dir / ("out" + std::to_string(n))).string(), err = (dir / ("err" + std::to_string(n))).string();
  ++n;
  return wait_talus(spawn_talus(args, cwd, out, err, env, unprivileged), out, err);
}

}  // namespace talus_test
