// Little helpers for the bitwise checkpoint streams (engine and analysis). Raw host-endian
// bytes: a checkpoint resumes on the machine (or machine kind) that wrote it.
#pragma once
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace talus::bin {

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void get(std::istream& i, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!i.read(reinterpret_cast<char*>(&v), sizeof(T))) throw std::runtime_error("checkpoint truncated");
}
template <class T>
void put(std::ostream& o, const std::vector<T>& v) {
  put(o, static_cast<uint64_t>(v.size()));
  if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& i, std::vector<T>& v) {
  uint64_t n = 0;
  get(i, n);
  if (n > (uint64_t(1) << 34)) throw std::runtime_error("checkpoint corrupt (vector size)");
  v.resize(n);
  if (n && !i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::runtime_error("checkpoint truncated");
}
inline void put(std::ostream& o, const std::string& s) {
  put(o, static_cast<uint64_t>(s.size()));
  o.write(s.data(), static_cast<std::streamsize>(s.size()));
}
inline void get(std::istream& i, std::string& s) {
  uint64_t n = 0;
  get(i, n);
  if (n > (uint64_t(1) << 30)) throw std::runtime_error("checkpoint corrupt (string size)");
  s.resize(n);
  if (n && !i.read(s.data(), static_cast<std::streamsize>(n))) throw std::runtime_error("checkpoint truncated");
}
// A tag at the start of each section catches a stream read against the wrong layout.
inline void put_tag(std::ostream& o, const char (&tag)[9]) { o.write(tag, 8); }
// Reads the next tag if it is `tag` (true); otherwise leaves the stream where it was (false).
inline bool next_tag_is(std::istream& i, const char (&tag)[9]) {
  const std::streampos at = i.tellg();
  char got[8];
  if (i.read(got, 8) && std::string(got, 8) == std::string(tag, 8)) return true;
  i.clear();
  i.seekg(at);
  return false;
}
inline void expect_tag(std::istream& i, const char (&tag)[9]) {
  char got[8];
  if (!i.read(got, 8) || std::string(got, 8) != std::string(tag, 8))
    throw std::runtime_error(std::string("checkpoint corrupt or of another version (expected section ") + tag + ")");
}

}  // namespace talus::bin
