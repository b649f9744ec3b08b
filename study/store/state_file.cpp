#include "study/store/state_file.hpp"

#include <xxhash.h>

#include <cstring>
#include <sstream>

#include "study/common/atomic_file.hpp"

namespace talus {

namespace {
constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'S', 'T', '1'};

void put_u64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_blob(std::string& out, const std::string& s) {
  put_u64(out, s.size());
  out += s;
}
struct Cursor {
  const std::string& b;
  std::size_t pos = 0;
  bool ok = true;
  uint64_t u64() {
    if (pos + 8 > b.size()) return ok = false, 0;
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<unsigned char>(b[pos + i])) << (8 * i);
    pos += 8;
    return v;
  }
  std::string blob() {
    uint64_t n = u64();
    if (!ok || n > b.size() - pos) return ok = false, std::string();
    std::string s = b.substr(pos, n);
    pos += n;
    return s;
  }
};
}  // namespace

std::string pack_state(const StateFile& s) {
  std::string out(kMagic, sizeof kMagic);
  put_blob(out, s.kind);
  put_blob(out, s.id);
  uint64_t wall;
  std::memcpy(&wall, &s.wall_s, 8);
  put_u64(out, wall);
  put_blob(out, s.simulation);
  put_blob(out, s.recorder);
  if (!s.capture.empty() || !s.profile.empty()) put_blob(out, s.capture);
  if (!s.profile.empty()) put_blob(out, s.profile);
  put_u64(out, XXH64(out.data(), out.size(), 0));
  return out;
}

std::optional<StateFile> unpack_state(const std::string& bytes, const std::string& kind, const std::string& id,
                                      std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return std::nullopt;
  };
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return fail("not a Talus state file");
  Cursor tail{bytes, bytes.size() - 8};
  if (tail.u64() != XXH64(bytes.data(), bytes.size() - 8, 0)) return fail("checksum mismatch (torn or damaged file)");
  Cursor c{bytes, sizeof kMagic};
  StateFile s;
  s.kind = c.blob();
  s.id = c.blob();
  uint64_t wall = c.u64();
  std::memcpy(&s.wall_s, &wall, 8);
  s.simulation = c.blob();
  s.recorder = c.blob();
  if (c.ok && c.pos < bytes.size() - 8) s.capture = c.blob();
  if (c.ok && c.pos < bytes.size() - 8) s.profile = c.blob();
  if (!c.ok || c.pos != bytes.size() - 8) return fail("malformed state file");
  if (s.kind != kind) return fail("a " + s.kind + " file, not a " + kind + " file");
  if (s.id != id) return fail("belongs to " + s.id + ", not " + id);
  return s;
}

std::optional<StateFile> read_state_file(const std::string& path, const std::string& kind, const std::string& id,
                                         const std::function<void(const std::string&)>& on_event) {
  auto bytes = read_file(path);
  if (!bytes) {  // none there; or something that is not a file (a FIFO is never opened: it would block)
    if (std::string what = not_a_regular_file(path); !what.empty()) {
      if (on_event) on_event("ignoring " + path + ": it " + what.substr(0, what.find(':')) + "; removed");
      remove_file(path);
    }
    return std::nullopt;
  }
  std::string why;
  auto s = unpack_state(*bytes, kind, id, &why);
  if (!s) {
    if (on_event) on_event("ignoring " + path + ": " + why);
    remove_file(path);
  }
  return s;
}

std::string simulation_bytes(const Simulation& sim) {
  std::ostringstream out(std::ios::binary);
  sim.save(out);
  return out.str();
}

Simulation simulation_from_bytes(const std::string& bytes, int threads) {
  std::istringstream in(bytes, std::ios::binary);
  return Simulation::load(in, threads);
}

}  // namespace talus
