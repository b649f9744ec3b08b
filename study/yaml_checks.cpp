#include "yaml_checks.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <map>

#include "campaign_spec.hpp"

namespace talus::yaml {

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

static std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string w = lower(word);
  for (const auto& c : candidates)
    if (lower(c) == w) return c;
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(w, lower(c));
    if (d < best_d) best_d = d, best = c;
  }
  // A typo is a few edits, and fewer than half the word: "gird" -> "grid", but "x" is not "a".
  const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(3, (w.size() + 1) / 2));
  return best_d <= limit ? best : std::string();
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string c = closest(word, candidates);
  return c.empty() ? std::string() : "; did you mean '" + c + "'?";
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip text
  std::string s(buf, r.ptr);
  // "1e+10" -> "1e10", "1e-05" -> "1e-5"
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    bool neg = false;
    if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) neg = ex[0] == '-', ex.erase(0, 1);
    ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
    s = mant + "e" + (neg ? "-" : "") + ex;
  }
  return s;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "'" + n.Scalar() + "'";
}

void Reader::fail(int line, const std::string& key, const std::string& message) const {
  throw InputError(file_, line, key, message);
}

int Reader::value_line(const YAML::Node& key, const YAML::Node& value) {
  if (!value.IsDefined() || value.IsNull()) return line_of(key);
  const int l = line_of(value);
  return l > 0 ? l : line_of(key);
}

void Reader::check_unique_keys(const YAML::Node& n) const {
  if (n.IsSequence()) {
    for (const auto& item : n) check_unique_keys(item);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> seen;  // key -> line of its first appearance
  for (const auto& kv : n) {
    if (!kv.first.IsScalar())
      fail(line_of(kv.first), "", "a key must be a plain name, not " + describe(kv.first));
    const std::string& k = kv.first.Scalar();
    auto [it, fresh] = seen.emplace(k, line_of(kv.first));
    if (!fresh)
      fail(line_of(kv.first), k,
           "'" + k + "' appears twice in the same mapping (first on line " + std::to_string(it->second) +
               "); YAML would keep only one of them silently: remove one");
    check_unique_keys(kv.second);
  }
}

void Reader::check_known_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                              const std::string& what) const {
  for (const auto& kv : map) {
    const std::string& k = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(line_of(kv.first), k, "'" + k + "' is not a key of " + what + did_you_mean(k, allowed) + " (valid keys: " + list + ")");
  }
}

double Reader::number(const YAML::Node& key, const YAML::Node& value) const {
  const std::string k = key.IsScalar() ? key.Scalar() : "";
  const int line = value_line(key, value);
  if (!value.IsDefined() || value.IsNull()) fail(line, k, "'" + k + "' has no value; write a number");
  if (value.IsSequence()) fail(line, k, "expected one number, got a list");
  if (value.IsMap()) fail(line, k, "expected one number, got a mapping");
  double v = 0;
  const bool parsed = YAML::convert<double>::decode(value, v);
  if (value.Tag() != "?") {  // quoted ("10") or explicitly tagged (!!str 10): text, not a number
    fail(line, k, "expected a number, got the text \"" + value.Scalar() + "\"" +
                      (parsed ? "; remove the quotes" : ""));
  }
  if (!parsed) fail(line, k, "expected a number, got '" + value.Scalar() + "'");
  if (!std::isfinite(v)) fail(line, k, "'" + value.Scalar() + "' is not a finite number; write an ordinary value");
  return v;
}

long long Reader::integer(const YAML::Node& key, const YAML::Node& value, long long min, long long max) const {
  const double v = number(key, value);
  const std::string k = key.Scalar();
  const int line = value_line(key, value);
  if (v != std::floor(v)) fail(line, k, format_number(v) + " is not a whole number; write an integer");
  if (v < static_cast<double>(min) || v > static_cast<double>(max))
    fail(line, k, format_number(v) + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<long long>(v);
}

std::string Reader::text(const YAML::Node& key, const YAML::Node& value) const {
  const std::string k = key.Scalar();
  const int line = value_line(key, value);
  if (!value.IsDefined() || value.IsNull()) fail(line, k, "'" + k + "' has no value; write a text value");
  if (!value.IsScalar()) fail(line, k, "expected a text value, got " + describe(value));
  return value.Scalar();
}

bool Reader::boolean(const YAML::Node& key, const YAML::Node& value) const {
  const std::string k = key.Scalar();
  const int line = value_line(key, value);
  bool b = false;
  if (!value.IsScalar() || value.Tag() != "?" || !YAML::convert<bool>::decode(value, b))
    fail(line, k, "expected true or false, got " + describe(value));
  return b;
}

}  // namespace talus::yaml
