#include "study/common/wait_policy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace talus {

namespace {
constexpr const char* kChosenMark = "TALUS_CHOSE_GOMP_SPINCOUNT";  // set with it: the choice was Talus's
}

void choose_wait_policy(char** argv) {
  if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY")) return;  // the user's choice
  if (::setenv("GOMP_SPINCOUNT", kTalusSpinCount, 1) != 0 || ::setenv(kChosenMark, "1", 1) != 0) return;
  // The binary's own path, not /proc/self/exe: the process keeps its name ("talus" in ps, top, pgrep).
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return;
  self[n] = '\0';
  ::execv(self, argv);  // returns only on failure: go on without libgomp's count
}

std::string wait_policy_text() {
  const char* count = std::getenv("GOMP_SPINCOUNT");
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  if (count && std::getenv(kChosenMark))
    return std::string("a waiting thread spins ") + count +
           " rounds, then sleeps (GOMP_SPINCOUNT, set by talus; set GOMP_SPINCOUNT or OMP_WAIT_POLICY to choose)";
  if (!count && !policy) return "waiting threads: libgomp's default (talus could not set GOMP_SPINCOUNT)";
  std::string s = "waiting threads as you set them:";
  if (count) s += std::string(" GOMP_SPINCOUNT=") + count;
  if (policy) s += std::string(" OMP_WAIT_POLICY=") + policy;
  return s;
}

}  // namespace talus
