#include "study/store/seal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

namespace talus {

namespace {
constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'X', 'H', '1'};
constexpr char kHdf5Signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
constexpr std::size_t kSealBytes = 16;

uint64_t read_le64(const char* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}
std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}
}  // namespace

void seal(std::string& file) {
  if (file.size() < kSealUserBlock + 8 || std::memcmp(file.data() + kSealUserBlock, kHdf5Signature, 8) != 0)
    throw std::logic_error("seal: not an HDF5 file with a 512-byte user block");
  std::memcpy(file.data(), kMagic, 8);
  const uint64_t h = XXH64(file.data() + kSealBytes, file.size() - kSealBytes, 0);
  for (int i = 0; i < 8; ++i) file[8 + i] = static_cast<char>((h >> (8 * i)) & 0xff);
}

SealCheck check_seal(const std::string& path) {
  SealCheck c;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);  // (a FIFO: no wait for a writer)
  if (fd < 0) {
    c.why = std::string("cannot open: ") + std::strerror(errno);
    return c;
  }
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    c.why = "not a regular file";
    return c;
  }
  std::unique_ptr<XXH64_state_t, decltype(&XXH64_freeState)> state(XXH64_createState(), &XXH64_freeState);
  XXH64_reset(state.get(), 0);
  std::vector<char> buf(1 << 20);
  char head[kSealBytes];
  std::size_t have = 0, total = 0;
  bool read_error = false;
  while (true) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      read_error = true;
      c.why = std::string("cannot read: ") + std::strerror(errno);
      break;
    }
    if (n == 0) break;
    std::size_t off = 0;
    while (have < kSealBytes && off < std::size_t(n)) head[have++] = buf[off++];
    if (off < std::size_t(n)) XXH64_update(state.get(), buf.data() + off, std::size_t(n) - off);
    total += std::size_t(n);
  }
  ::close(fd);
  if (read_error) return c;
  if (have >= 8 && std::memcmp(head, kHdf5Signature, 8) == 0) {
    c.state = SealState::Unsealed;
    return c;
  }
  if (have < kSealBytes || std::memcmp(head, kMagic, 8) != 0) {
    c.why = total < kSealBytes ? "truncated (" + std::to_string(total) + " bytes)"
                               : "neither a Talus file (no seal) nor an HDF5 file";
    return c;
  }
  const uint64_t want = read_le64(head + 8), got = XXH64_digest(state.get());
  if (want != got) {
    c.why = "checksum mismatch (the file's seal is xxh64 " + hex(want) + ", its " + std::to_string(total) +
            " bytes hash to " + hex(got) + ")";
    return c;
  }
  c.state = SealState::Sealed;
  return c;
}

}  // namespace talus
