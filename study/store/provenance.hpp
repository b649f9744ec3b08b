// Where a file came from: the Talus build (version and `git describe` at build time, compiler and
// flags, from cmake/talus_version.cmake), the host that ran it and when. Every store and run file
// carries these as attributes (docs/store.md, "Provenance"); `talus --version` prints them.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace talus {

// "0.1.0 (git 58d6461)": the project version and the source tree it was built from.
std::string talus_version();
// The text of `talus --version`: the version, the compiler, the build type and flags.
std::string version_text();
// This machine's host name ("unknown" when it has none).
std::string host_name();
// The attributes a written file carries, in this order: talus_version, compiler, build_flags, host,
// written (UTC, ISO 8601).
std::vector<std::pair<std::string, std::string>> provenance_attributes();

}  // namespace talus
