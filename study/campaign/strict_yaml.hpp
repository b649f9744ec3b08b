// Reading a campaign's YAML strictly: every failure is an InputError that names the file, the line and the
// key (docs/campaigns.md, "Errors"). yaml-cpp parses; this adds what yaml-cpp 0.7 does not check:
// duplicate keys, quoted numbers, NaN/inf, and "did you mean" suggestions.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

namespace talus::yaml {

// 1-based line of a node, 0 when yaml-cpp has no position for it.
int line_of(const YAML::Node& n);

// Levenshtein distance (hand-written: neither yaml-cpp nor the standard library has one; 15 lines).
std::size_t edit_distance(std::string_view a, std::string_view b);
// The candidate closest to word (case-insensitive match first, then edit distance), or "" when none is
// close enough to be a plausible typo.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);
// "; did you mean 'grid'?" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Shortest text that reads back as the same double, with a plain exponent: 0.45, 2000, 1e10, 1e-3.
std::string format_number(double v);

// What a node is, for messages: "a list", "a mapping", "nothing", "'abc'".
std::string describe(const YAML::Node& n);

// Nodes that aliases may add to a file (each use of *a counts every node of &a's value): past this the
// file is refused before any walk, so an alias bomb costs milliseconds (docs/campaigns.md, "Values").
inline constexpr long long kAliasNodeBudget = 100000;
// A mapping or list nested deeper than this is refused (a campaign nests four levels at most).
inline constexpr int kMaxNesting = 64;

// Reads one document's nodes, throwing InputError(file, line, key, message) on any problem.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const;
  // The line of value, or of its key when the value is empty (yaml-cpp marks an empty value at the next token).
  static int value_line(const YAML::Node& key, const YAML::Node& value);

  // The file is text: valid UTF-8 (the store keeps it in a UTF-8 string) and no control character but
  // tab, line feed and carriage return (a NUL byte, for one, is refused here with its line and column).
  void check_text(const std::string& text) const;
  // Aliases, checked on yaml-cpp's parse events before the node tree is walked: an alias inside the
  // node it names (a cycle, which yaml-cpp 0.7 builds as a cyclic node graph) is refused, and so are
  // aliases that expand the file by more than kAliasNodeBudget nodes. Throws YAML::Exception on syntax.
  void check_aliases(const std::string& text) const;

  // Every mapping in the tree (recursively) has distinct keys, and every key is a plain scalar.
  // yaml-cpp 0.7 keeps both entries of a repeated key (node["k"] returns the first), so this scans them.
  // Nesting deeper than kMaxNesting is refused (a guard: check_aliases has already refused cycles).
  void check_unique_keys(const YAML::Node& n, int depth = 0) const;
  // Every key of map is one of allowed; what names the mapping in messages ("a campaign", "a range").
  void check_known_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                        const std::string& what) const;

  // A number written as a plain YAML scalar: not quoted, not a list, finite.
  double number(const YAML::Node& key, const YAML::Node& value) const;
  // A whole number in [min, max].
  long long integer(const YAML::Node& key, const YAML::Node& value, long long min, long long max) const;
  // A plain or quoted string scalar.
  std::string text(const YAML::Node& key, const YAML::Node& value) const;
  // true/false.
  bool boolean(const YAML::Node& key, const YAML::Node& value) const;

 private:
  std::string file_;
};

}  // namespace talus::yaml
