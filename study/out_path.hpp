// The check every command makes before it works on a file it will write (talus simulate --out, talus
// bench --trace): a bad path costs nothing and writes nothing, instead of failing after the run.
#pragma once
#include <string>

namespace talus {

// "" when a file can be written at `path`, else why not and how to mend it: an empty path, a
// directory (or a path ending in '/'), a folder that does not exist, a folder that cannot be written
// (found by creating and removing a probe file in it: permissions, a read-only or full filesystem).
// `example` names the kind of file in the messages ("run.h5", "trace.csv").
std::string check_output_file(const std::string& path, const std::string& example);

}  // namespace talus
