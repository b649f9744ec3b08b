// Small text helpers shared by the study commands: the UTC time stamp of logs, stores and lock files,
// quoting for the shell commands Talus prints or writes, and whitespace trimming.
#pragma once
#include <string>

namespace talus {

std::string now_utc();                         // "2026-12-13T14:00:00Z"
std::string shell_quote(const std::string& s);  // a word for a POSIX shell: as is when safe, else '...'
std::string trim(const std::string& s);        // without leading and trailing blanks and newlines

}  // namespace talus
