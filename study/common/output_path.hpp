// The check every command makes before it works on a file it will write (talus simulate --out, talus
// bench --trace, talus export --out): a bad path costs nothing and writes nothing, instead of failing
// after the run.
#pragma once
#include <string>

namespace talus {

// Bytes a name may grow by in the files talus writes beside an output (<out>.ckpt, <out>.lock and the
// temporaries <file>.<pid>-<n>.tmp of the atomic writes).
inline constexpr long kOutputSuffixRoom = 32;

// "" when a file can be written at `path`, else why not and how to mend it: an empty path, a
// directory (or a path ending in '/'), something there that is not a regular file (a device, a FIFO,
// a socket: never replaced), a folder that does not exist, a name too long for its filesystem once
// talus's suffixes are added, a folder that cannot be written (found by creating and removing a probe
// file in it: permissions, a read-only or full filesystem). `example` names the kind of file in the
// messages ("run.h5", "trace.csv").
std::string check_output_file(const std::string& path, const std::string& example);

}  // namespace talus
