#include "study/campaign/strict_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "study/campaign/campaign_file.hpp"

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

namespace {

// The first byte of s that is not text, with what it is, or npos: a byte that does not start a valid
// UTF-8 character, or a control character other than tab, line feed and carriage return.
// Hand-written UTF-8 check (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF): neither
// yaml-cpp nor the standard library validates, and the library that does (ICU) is far too big for this.
std::size_t first_non_text(const std::string& s, std::string* what) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  char hex[8];
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    std::snprintf(hex, sizeof hex, "0x%02x", c);
    if (c < 0x80) {
      if (c == 0) {
        *what = "a NUL byte (0x00)";
        return i;
      }
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
        *what = std::string("the control character ") + hex;
        return i;
      }
      ++i;
      continue;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0, min = 0;
    if (c >= 0xc2 && c <= 0xdf) len = 2, cp = c & 0x1f, min = 0x80;
    else if (c >= 0xe0 && c <= 0xef) len = 3, cp = c & 0x0f, min = 0x800;
    else if (c >= 0xf0 && c <= 0xf4) len = 4, cp = c & 0x07, min = 0x10000;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      ok = (b[i + k] & 0xc0) == 0x80;
      cp = (cp << 6) | (b[i + k] & 0x3f);
    }
    if (!(ok && cp >= min && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff))) {
      *what = std::string("the byte ") + hex;
      return i;
    }
    i += len;
  }
  return std::string::npos;
}

}  // namespace

void Reader::check_text(const std::string& text) const {
  std::string what;
  const std::size_t at = first_non_text(text, &what);
  if (at == std::string::npos) return;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::size_t bol = text.rfind('\n', at == 0 ? 0 : at - 1);
  const std::size_t column = at == 0 || bol == std::string::npos ? at + 1 : at - bol;
  const std::string where = " at column " + std::to_string(column);
  if (what.rfind("the byte", 0) == 0)
    fail(line, "", "the file is not valid UTF-8: " + what + where +
                       " does not start a UTF-8 character (was the file saved as Latin-1?); save it as UTF-8");
  fail(line, "", "the file holds " + what + where + "; a campaign is plain text" +
                     (what[0] == 'a' ? " (is this a binary file, or one saved as UTF-16?)" : "") +
                     ": YAML allows no control character but tab and line breaks, so remove it");
}

namespace {

// Sizes each anchored node as its aliases would expand it, on yaml-cpp's parse events (anchors are
// numbered 1, 2, ... in order of appearance within a document).
class AliasCounter : public YAML::EventHandler {
 public:
  explicit AliasCounter(const Reader& rd) : rd_(rd) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnAnchor(const YAML::Mark&, const std::string& name) override { names_.push_back(name); }
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { leaf(m, a); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }

  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    for (const Open& o : stack_)
      if (o.anchor == a)
        rd_.fail(line(m), "", "the alias " + alias(a) + " is inside the node it names (" + anchor(a) + ", line " +
                                  std::to_string(o.line) + "): a value cannot hold itself; write the values out");
    const auto it = size_.find(a);
    const long long n = it == size_.end() ? 1 : it->second;  // (yaml-cpp refuses an unknown anchor itself)
    added_ += n;
    if (added_ > kAliasNodeBudget)
      rd_.fail(line(m), "",
               "aliases expand this file by more than " + std::to_string(kAliasNodeBudget) + " YAML nodes (here " +
                   alias(a) + " stands for " + std::to_string(n) + " of them); aliases of lists of aliases multiply: "
                   "write the values out, or use a grid range ({from: ..., to: ..., num: ...})");
    add(n);
  }

 private:
  struct Open {
    YAML::anchor_t anchor;
    long long nodes;
    int line;
  };
  const Reader& rd_;
  std::vector<Open> stack_;
  std::map<YAML::anchor_t, long long> size_;
  std::vector<std::string> names_;
  long long added_ = 0;

  static int line(const YAML::Mark& m) { return m.is_null() ? 0 : m.line + 1; }
  std::string name(YAML::anchor_t a) const { return a >= 1 && a <= names_.size() ? names_[a - 1] : ""; }
  // (insert, not "*" + name: GCC 12 at -O3 warns falsely about the latter, -Wrestrict, its bug 105329)
  std::string alias(YAML::anchor_t a) const {
    std::string n = name(a);
    return n.empty() ? "an alias" : n.insert(0, 1, '*');
  }
  std::string anchor(YAML::anchor_t a) const {
    std::string n = name(a);
    return n.empty() ? "its anchor" : n.insert(0, 1, '&');
  }
  void add(long long n) {
    if (!stack_.empty()) stack_.back().nodes += n;
  }
  void leaf(const YAML::Mark&, YAML::anchor_t a) {
    if (a != YAML::NullAnchor) size_[a] = 1;
    add(1);
  }
  void open(const YAML::Mark& m, YAML::anchor_t a) {
    if (static_cast<int>(stack_.size()) >= kMaxNesting)
      rd_.fail(line(m), "", "lists and mappings are nested more than " + std::to_string(kMaxNesting) +
                                " levels deep; a campaign needs four at most");
    stack_.push_back({a, 1, line(m)});
  }
  void close() {
    const Open o = stack_.back();
    stack_.pop_back();
    if (o.anchor != YAML::NullAnchor) size_[o.anchor] = o.nodes;
    add(o.nodes);
  }
};

}  // namespace

void Reader::check_aliases(const std::string& text) const {
  std::istringstream in(text);
  YAML::Parser parser(in);
  AliasCounter counter(*this);
  parser.HandleNextDocument(counter);  // the first document: a campaign is one (checked before)
}

void Reader::check_unique_keys(const YAML::Node& n, int depth) const {
  if (depth > kMaxNesting)
    fail(line_of(n), "", "lists and mappings are nested more than " + std::to_string(kMaxNesting) +
                             " levels deep; a campaign needs four at most");
  if (n.IsSequence()) {
    for (const auto& item : n) check_unique_keys(item, depth + 1);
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
    check_unique_keys(kv.second, depth + 1);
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
  if (value.Tag() == "!")  // quoted ("10"): text, not a number
    fail(line, k, "expected a number, got the text \"" + value.Scalar() + "\"" +
                      (parsed ? "; remove the quotes" : ""));
  if (value.Tag() != "?") {  // explicitly tagged (!!float 3, !!str 10, !custom 1)
    std::string tag = value.Tag();
    if (tag.rfind("tag:yaml.org,2002:", 0) == 0) tag = "!!" + tag.substr(18);
    fail(line, k, "the value has the YAML tag " + tag + ", which talus does not read: write the plain number" +
                      (parsed ? ", " + k + ": " + value.Scalar() : ""));
  }
  if (!parsed) fail(line, k, "expected a number, got '" + value.Scalar() + "'");
  if (!std::isfinite(v)) fail(line, k, "'" + value.Scalar() + "' is not a finite number; write an ordinary value");
  // Past the range of a double: 1e-400 would be read as 0 (another run than the one written), 1e-310 with
  // fewer digits than written. --set refuses both the same way.
  double exact = 0;
  const std::string& text = value.Scalar();
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), exact);
  if (ec == std::errc::result_out_of_range)
    fail(line, k, "'" + text + "' is too close to 0 to be a double (it would be read as " + format_number(v) +
                      "): write 0, or a value of magnitude at least 2.3e-308");
  (void)ptr;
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
  std::string what;  // the file is text (check_text), but an escape such as "\0" or "\x07" is not
  if (first_non_text(value.Scalar(), &what) != std::string::npos)
    fail(line, k, "the text holds " + what + (what.rfind("the byte", 0) == 0 ? ", which is not UTF-8" : "") +
                      " (from an escape such as \\0 or \\x07); remove it");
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
