#include "study/common/text.hpp"

#include <sstream>

#include <cstdio>
#include <ctime>

namespace talus {

std::string now_utc() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

namespace {
bool is_control(unsigned char ch) { return ch < 0x20 || ch == 0x7f; }
}  // namespace

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-+./:=,@%") ==
                        std::string::npos)
    return s;
  if (control_byte_in(s).empty()) {
    std::string out = "'";
    for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return out + "'";
  }
  std::string out = "$'";
  for (char c : s) {
    const auto ch = static_cast<unsigned char>(c);
    if (ch == '\\' || ch == '\'') {
      out += '\\';
      out += c;
    } else if (is_control(ch)) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", unsigned(ch));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string control_byte_in(const std::string& s) {
  for (char c : s) {
    const auto ch = static_cast<unsigned char>(c);
    if (!is_control(ch)) continue;
    if (ch == '\n') return "a newline";
    if (ch == '\r') return "a carriage return";
    if (ch == '\t') return "a tab";
    char buf[16];
    std::snprintf(buf, sizeof buf, "byte 0x%02x", unsigned(ch));
    return buf;
  }
  return "";
}

std::string trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace talus
