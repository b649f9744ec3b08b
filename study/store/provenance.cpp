#include "study/store/provenance.hpp"

#include <unistd.h>

#include "build_info.hpp"  // generated at build time (cmake/talus_version.cmake)
#include "study/common/text.hpp"

namespace talus {

std::string talus_version() {
  return std::string(build::kVersion) + " (git " + build::kGitDescribe + ")";
}

std::string version_text() {
  return "talus " + talus_version() + "\ncompiler: " + build::kCompiler + "\nbuild: " + build::kBuildType +
         ", flags: " + build::kFlags;
}

std::string host_name() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') return "unknown";
  return host;
}

std::vector<std::pair<std::string, std::string>> provenance_attributes() {
  return {{"talus_version", talus_version()},
          {"compiler", build::kCompiler},
          {"build_flags", std::string(build::kBuildType) + ": " + build::kFlags},
          {"host", host_name()},
          {"written", now_utc()}};
}

}  // namespace talus
