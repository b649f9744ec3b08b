// Files on disk, and the two primitives that make it crash-safe: an atomic
// replace (write a temporary, fsync it, rename it over the target, fsync the directory)
// and a test hook that kills the process at a named point (for the resume tests).
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus {

// The filesystem has no room for a write (ENOSPC, EDQUOT, or fewer free bytes than the write needs):
// an environment fault, not a fault of the run. Nothing of the write is left behind, the file it
// was to replace keeps its old content, and the same command succeeds once space is freed.
struct NoSpace : std::runtime_error {
  NoSpace(const std::string& path, uint64_t needed, uint64_t free);  // (inodes: free_inodes of its folder)
  NoSpace(const std::string& path, uint64_t needed, uint64_t free, uint64_t inodes);
  std::string path;        // the file that could not be written
  uint64_t needed = 0;     // bytes the write needs
  uint64_t free = 0;       // bytes free for it on the filesystem when it failed
  uint64_t inodes = 0;     // inodes free there (0: out of inodes, which the message then names)
};
// "1.2 MB", "650 KB", "12 bytes"
std::string byte_size(uint64_t bytes);
// Bytes free for an unprivileged writer on the filesystem holding `path` (a file or a directory);
// UINT64_MAX when it cannot be told (no such directory).
uint64_t free_bytes(const std::string& path);

// Inodes (new files) an unprivileged writer may still make on the filesystem holding `path`;
// UINT64_MAX when it cannot be told or the filesystem does not count them (btrfs and others say 0 of 0).
uint64_t free_inodes(const std::string& path);

// A name for a temporary beside `final_path` that no other process or thread uses,
// ending in ".tmp" so that directory scans skip it.
std::string temp_path_for(const std::string& final_path);
// fsync(path) then rename(tmp, final_path) then fsync of the directory: after it returns the
// new content is durable; at any instant before, `final_path` holds its old content (or none).
void commit_file(const std::string& tmp, const std::string& final_path);
// Writes `bytes` to `path` atomically (temp_path_for + commit_file). Throws NoSpace, before writing
// anything, when the filesystem has fewer free bytes than the write needs, or when a write fails for
// lack of space; either way `path` keeps its old content and no temporary is left.
// `kill_before_commit` names a kill_point passed once the temporary is complete, before the rename.
void write_file_atomic(const std::string& path, const std::string& bytes, const char* kill_before_commit = nullptr);
// The bytes of the regular file at `path` (a symlink to one too); nullopt when there is none, it cannot
// be read, or it is not a regular file (a FIFO or a device is never opened for reading, so never waits).
std::optional<std::string> read_file(const std::string& path);
// "" when there is nothing at `path` or a regular file (or a link to one), else what is there ("is a FIFO
// (named pipe), not a regular file: ..."), for a refusal before anything opens it.
std::string not_a_regular_file(const std::string& path);
bool file_exists(const std::string& path);
void remove_file(const std::string& path);  // no error if missing
// Regular files in `dir` whose names end in `suffix` (sorted). Missing dir -> empty.
std::vector<std::string> list_files(const std::string& dir, const std::string& suffix);
// mkdir -p (NoSpace when the filesystem is full)
void make_dirs(const std::string& dir);
// Moves a damaged file out of the way: renames it to `<path>.corrupt` (or `<path>.corrupt.N` when that
// exists) and returns the new name ("" when the rename failed).
std::string set_aside(const std::string& path);

// Test hook (resume tests): if the environment variable TALUS_TEST_KILL is "NAME" or "NAME:K",
// the K-th (default first) call of kill_point("NAME") raises SIGKILL; "NAME:K:SIG" raises SIGHUP, SIGTERM
// or SIGINT instead (SIG = HUP, TERM, INT), or throws std::bad_alloc (SIG = NOMEM: memory ran out there).
// Costs one compare otherwise.
void kill_point(const char* name);

}  // namespace talus
