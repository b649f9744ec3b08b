// Campaign YAML -> validated, expanded CampaignSpec (the user's guide is docs/campaigns.md).
//
// Everything is checked before a single run starts, in the order the file is read: syntax, duplicate keys,
// top-level keys, name, store, jobs, threads, checkpoint_minutes, fidelity, defaults, grid, zip, runs; then
// the expansion (cross-parameter checks, duplicate runs); last the store's directory on disk. The first
// problem found is thrown as an InputError naming the file, the line, the key and the fix.
#include "study/campaign/campaign_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "study/campaign/fidelity.hpp"
#include "study/campaign/run_limits.hpp"
#include "study/common/text.hpp"
#include "study/campaign/grid.hpp"
#include "study/campaign/strict_yaml.hpp"

namespace talus {

namespace fs = std::filesystem;
using yaml::format_number;
using yaml::line_of;

static std::string compose_error(const std::string& file, int line, const std::string& key,
                                 const std::string& message) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += "key '" + key + "': ";
  return s + message;
}

InputError::InputError(std::string file_, int line_, std::string key_, std::string message_)
    : std::runtime_error(compose_error(file_, line_, key_, message_)),
      file(std::move(file_)),
      line(line_),
      key(std::move(key_)),
      message(std::move(message_)) {}

namespace {

const std::vector<std::string> kTopKeys = {"name",     "description", "store",    "jobs",
                                           "threads",  "checkpoint_minutes", "fidelity", "defaults",
                                           "grid",     "zip",         "runs",     "order"};
const std::vector<std::string> kRangeKeys = {"from", "to", "num", "step", "log"};
constexpr std::int64_t kMaxValues = 10000;   // values of one grid key
constexpr std::size_t kMaxRuns = 100000;     // runs of one campaign

// The store's name alone (no file system): "" or the problem.
std::string check_store_name(const std::string& path) {
  if (path.empty()) return "the store path is empty; write e.g. store: results/my-study.h5";
  if (fs::path(path).filename() == ".h5")  // (a dot file: std::filesystem sees no extension)
    return "'" + path + "' has no name before .h5: name the file, e.g. store: " +
           (fs::path(path).parent_path() / "my-study.h5").string();
  if (fs::path(path).extension() != ".h5")
    return "'" + path + "' does not end in .h5: a store is one HDF5 file, e.g. store: results/my-study.h5";
  return "";
}

struct Entry {
  YAML::Node key, value;
  bool found = false;
};

// The entry of map named name, found by iterating (a non-const operator[] would insert it).
Entry entry(const YAML::Node& map, const std::string& name) {
  for (const auto& kv : map)
    if (kv.first.Scalar() == name) return {kv.first, kv.second, true};
  return {};
}

bool is_empty(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }

class Parser {
 public:
  Parser(const std::string& text, const std::string& file) : rd_(file) {
    spec_.file = file;
    spec_.text = text;
    spec_.hash = xxh64_hex(text);
  }

  CampaignSpec parse() {
    const YAML::Node root = load();
    read_top_level(root);
    read_defaults(root);
    read_grid(root);
    read_zip(root);
    read_runs(root);
    expand();
    if (spec_.store_given) {
      const std::string why = check_store_path(spec_.store);
      if (!why.empty()) rd_.fail(store_line_, "store", why);
    }
    return std::move(spec_);
  }

 private:
  struct Setting {
    const RunParam* param;
    double value;
    int line;
  };
  struct ExplicitRun {
    int line;
    std::vector<Setting> settings;
  };
  struct Place {  // where a parameter is varied
    std::string section;  // "grid" or "zip"
    int line;
  };

  yaml::Reader rd_;
  CampaignSpec spec_;
  int store_line_ = 0, grid_line_ = 0, zip_line_ = 0;
  std::vector<Setting> defaults_;
  int fidelity_line_ = 0;  // line of fidelity:, for messages about the parameters it sets
  std::vector<GridAxis> axes_;
  std::size_t grid_axes_ = 0;  // axes_[0, grid_axes_) come from grid, the rest from zip
  std::map<std::string, Place> varied_at_;
  std::vector<ExplicitRun> explicit_;

  [[noreturn]] void fail(int line, const std::string& key, const std::string& msg) const {
    rd_.fail(line, key, msg);
  }

  // The line of an empty list entry ("-" and nothing): yaml-cpp marks an empty node at the next token, so
  // look back from there for the "-" line, over blank and comment lines.
  int empty_item_line(const YAML::Node& item, int fallback) const {
    const int marked = line_of(item);
    if (marked <= 1) return fallback;
    std::vector<std::string> lines;
    std::istringstream in(spec_.text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    for (int n = std::min<int>(marked - 1, static_cast<int>(lines.size())); n >= 1; --n) {
      const std::string& l = lines[n - 1];
      const std::size_t c = l.find_first_not_of(" \t");
      if (c == std::string::npos || l[c] == '#') continue;
      return l[c] == '-' ? n : fallback;
    }
    return fallback;
  }

  void note_varied(const std::string& key) {
    for (const auto& v : spec_.varied)
      if (v == key) return;
    spec_.varied.push_back(key);
  }

  // ---- the document ------------------------------------------------------------------------------
  YAML::Node load() {
    rd_.check_text(spec_.text);
    if (spec_.text.find_first_not_of(" \t\r\n") == std::string::npos)
      fail(0, "", "the file is empty; a campaign needs at least a name and a grid or runs (see docs/campaigns.md)");
    YAML::Node root;
    try {
      const std::vector<YAML::Node> docs = YAML::LoadAll(spec_.text);
      if (docs.size() > 1)
        fail(line_of(docs[1]), "",
             "the file holds " + std::to_string(docs.size()) + " YAML documents (separated by ---); a campaign is "
             "one document: remove the --- line or split the file");
      if (!docs.empty()) root = docs.front();
      rd_.check_aliases(spec_.text);  // before any walk of the node tree: no cycle, no alias bomb
    } catch (const InputError&) {
      throw;
    } catch (const YAML::Exception& e) {
      // yaml-cpp often reports a tab in the indentation as some other error further on: name it first.
      std::istringstream lines(spec_.text);
      int n = 0;
      for (std::string l; std::getline(lines, l);) {
        ++n;
        const std::size_t indent = l.find_first_not_of(" \t");
        if (indent != std::string::npos && l[indent] != '#' && l.substr(0, indent).find('\t') != std::string::npos)
          fail(n, "", "YAML syntax error: the line is indented with a tab; YAML allows only spaces for indentation");
      }
      // yaml-cpp's words, and what they usually mean in a campaign file.
      static const std::vector<std::pair<std::string, std::string>> plain = {
          {"end of sequence flow not found", "a list opened with '[' is not closed with ']'"},
          {"end of map flow not found", "a mapping opened with '{' is not closed with '}'"},
          {"illegal map value", "a ':' where none can be: put a space after ':' in 'key: value', or quote a text that holds ':'"},
          {"end of map not found", "the indentation does not line up: keys of one mapping start in the same column"},
          {"end of sequence not found", "the indentation does not line up: items of one list start in the same column"},
          {"unknown token", "an unexpected character; quote text that starts with @, ` or %"},
      };
      std::string msg = e.msg;
      for (const auto& [words, meaning] : plain)
        if (e.msg == words) msg = meaning + " (yaml-cpp: " + words + ")";
      if (dynamic_cast<const YAML::DeepRecursion*>(&e))  // (yaml-cpp 0.7 says only "bad file")
        msg = "lists and mappings are nested too deep (yaml-cpp stops at " + std::to_string(
                  static_cast<const YAML::DeepRecursion&>(e).depth()) + " levels); a campaign needs four at most";
      fail(e.mark.is_null() ? 0 : e.mark.line + 1, "",
           "YAML syntax error at column " + std::to_string(e.mark.column + 1) + ": " + msg +
               "; the problem may be just before this point");
    }
    if (is_empty(root))
      fail(0, "", "the file is empty: it has only comments or blank lines; a campaign needs at least a name and "
                  "a grid or runs (see docs/campaigns.md)");
    if (!root.IsMap())
      fail(line_of(root), "",
           "a campaign is a mapping of keys (name: ..., grid: ...), not " + yaml::describe(root));
    rd_.check_unique_keys(root);
    return root;
  }

  // ---- name, store, jobs, threads, checkpoint_minutes, fidelity, description -------------------------
  void read_top_level(const YAML::Node& root) {
    for (const auto& kv : root) {
      const std::string& k = kv.first.Scalar();
      if (find_run_param(k) && std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end())
        fail(line_of(kv.first), k,
             "'" + k + "' is a run parameter, not a campaign key: put it under defaults: (one value for every run) or "
             "grid: (to vary it)");
    }
    rd_.check_known_keys(root, kTopKeys, "a campaign");

    const Entry name = entry(root, "name");
    if (!name.found)
      fail(0, "name",
           "the campaign has no name: every campaign needs a name of letters, digits, '-' and '_', e.g. name: my-study");
    spec_.name = rd_.text(name.key, name.value);
    const int name_line = rd_.value_line(name.key, name.value);
    if (spec_.name.empty() ||
        spec_.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") !=
            std::string::npos)
      fail(name_line, "name",
           "'" + spec_.name + "' may hold only letters, digits, '-' and '_' (it names the store file "
           "results/<name>.h5), e.g. name: paper-small");
    if (spec_.name.size() > 100) fail(name_line, "name", "the name is longer than 100 characters; choose a shorter name");

    if (const Entry e = entry(root, "description"); e.found) spec_.description = rd_.text(e.key, e.value);

    if (const Entry e = entry(root, "store"); e.found) {
      spec_.store = rd_.text(e.key, e.value);
      store_line_ = rd_.value_line(e.key, e.value);
      spec_.store_given = true;
      const std::string why = check_store_name(spec_.store);
      if (!why.empty()) fail(store_line_, "store", why);
    } else {
      spec_.store = "results/" + spec_.name + ".h5";
    }

    if (const Entry e = entry(root, "jobs"); e.found)
      spec_.jobs = read_count(e, "how many runs go at once; leave it out to let talus choose from the cores");
    if (const Entry e = entry(root, "threads"); e.found)
      spec_.threads = read_count(e, "the number of threads of each run");

    if (const Entry e = entry(root, "checkpoint_minutes"); e.found) {
      const double m = rd_.number(e.key, e.value);
      if (!(m >= 0) || m > 1e6)  // (the same range as --checkpoint-minutes, study/cli/commands.cpp)
        fail(rd_.value_line(e.key, e.value), "checkpoint_minutes",
             format_number(m) + " is not allowed: running jobs save a checkpoint this often, so it must be >= 0 "
             "(0: at every progress tick, about every 0.3 s) and at most 1e6, e.g. checkpoint_minutes: 3");
      spec_.checkpoint_minutes = m;
    }

    if (const Entry e = entry(root, "fidelity"); e.found) {
      const std::string f = rd_.text(e.key, e.value);
      const int line = rd_.value_line(e.key, e.value);
      if (!find_fidelity(f)) {
        std::vector<std::string> names;
        std::string list;
        for (const auto& x : fidelities()) names.push_back(x.name), list += (list.empty() ? "" : ", ") + x.name;
        fail(line, "fidelity", "'" + f + "' is not a fidelity" + yaml::did_you_mean(f, names) + " (valid: " + list + ")");
      }
      spec_.fidelity = f;
      fidelity_line_ = line;
    }

    if (const Entry e = entry(root, "order"); e.found) {  // the queue's order (study/queue/queue.hpp)
      const std::string o = rd_.text(e.key, e.value);
      if (o != "longest" && o != "listed")
        fail(rd_.value_line(e.key, e.value), "order",
             "'" + o + "' is not an order" + yaml::did_you_mean(o, {"longest", "listed"}) +
                 " (valid: longest, the longest expected runs first; listed, the campaign's order)");
      spec_.order = o;
    }
  }

  int read_count(const Entry& e, const std::string& meaning) {
    const std::string& k = e.key.Scalar();
    const double v = rd_.number(e.key, e.value);
    const int line = rd_.value_line(e.key, e.value);
    const std::string& text = e.value.Scalar();  // as written: a double may have rounded it
    if (v != std::floor(v)) fail(line, k, text + " is not a whole number; " + k + " is " + meaning);
    if (v < 1 || v > 100000)
      fail(line, k, text + " is not allowed: " + k + " must be at least 1 (and at most 100000); it is " +
                        meaning);
    return static_cast<int>(v);
  }

  // ---- parameters ----------------------------------------------------------------------------------
  const RunParam& param_key(const YAML::Node& key, const std::string& section) const {
    const std::string& k = key.Scalar();
    if (const RunParam* p = find_run_param(k)) return *p;
    std::string hint;
    if (const RunParam* p = param_of_alias(k)) hint = "; did you mean '" + p->name + "'?";
    if (hint.empty()) hint = yaml::did_you_mean(k, run_param_names());
    if (k == "<<")
      hint = "; YAML merge keys (<<: *anchor) are not supported by yaml-cpp 0.7: write the parameters out";
    else if (std::find(kTopKeys.begin(), kTopKeys.end(), k) != kTopKeys.end())
      hint += "; '" + k + "' is a campaign key: write it at the top level, not inside " + section + ":";
    else if (std::find(kRangeKeys.begin(), kRangeKeys.end(), k) != kRangeKeys.end())
      hint += "; a range is written under its parameter, e.g. bo: {from: 0, to: 100, num: 5}";
    fail(line_of(key), k, "'" + k + "' is not a run parameter" + hint + " (docs/campaigns.md lists them all)");
  }

  // A value must pass the parameter's own check (param_table() / analysis_param_table()); the message says
  // what the parameter is and what would be valid, and quotes the value as the file writes it (text) when
  // it comes from the file. An integer is judged on its exact text: yaml-cpp reads numbers as doubles, and
  // past 2^53 a double rounds (9007199254740993 would run as ...992 without a word).
  void check_value(const RunParam& p, double v, int line, const std::string& context = "",
                   const std::string& text = "") const {
    const std::string shown = text.empty() ? format_number(v) : text;
    const std::string what = p.description.empty() ? "'" + p.name + "'" : "'" + p.name + "' (" + p.description + ")";
    long double exact = v;
    if (p.integer && !text.empty()) {
      char* end = nullptr;
      errno = 0;
      const long double x = std::strtold(text.c_str(), &end);
      if (end == text.c_str() + text.size() && errno == 0 && std::isfinite(x)) exact = x;
    }
    const bool inexact = exact != static_cast<long double>(v);
    const std::string why = p.check(v);
    if (why.empty() && !inexact) return;
    if (p.integer && exact != std::floor(exact))
      fail(line, p.name, shown + " is not a whole number: " + what + " takes integers" + context);
    const bool below = p.min_open ? !(exact > p.min) : !(exact >= p.min);
    if (below || !(exact <= p.max)) {
      const std::string bound = below ? std::string(p.min_open ? "> " : ">= ") + format_number(p.min)
                                      : "<= " + format_number(p.max);
      fail(line, p.name,
           shown + " is outside its range " + p.range_text() + ": " + what + " must be " + bound + context);
    }
    fail(line, p.name, shown + " is not allowed for " + what + ": " + (why.empty() ? "it is not exact as a double" : why) + context);
  }

  // A parameter's value as the file writes it: a number, or for a model choice one of its words.
  double param_value(const RunParam& p, const YAML::Node& key, const YAML::Node& value) const {
    if (!p.choices) return rd_.number(key, value);
    double v = 0;
    const std::string text = value.IsScalar() ? value.Scalar() : "";
    if (!p.choice_value(text, v))
      fail(rd_.value_line(key, value), p.name,
           "'" + (value.IsScalar() ? text : yaml::describe(value)) + "' is not a value of '" + p.name + "'" +
               (value.IsScalar() ? yaml::did_you_mean(text, *p.choices) : "") + " (valid: " + p.range_text() + ")");
    return v;
  }

  // One value for one parameter (defaults and runs).
  Setting scalar_setting(const YAML::Node& key, const YAML::Node& value, const std::string& section) {
    const RunParam& p = param_key(key, section);
    const int line = rd_.value_line(key, value);
    if (value.IsSequence() || value.IsMap()) {
      const std::string got = value.IsSequence() ? "a list" : "a mapping";
      fail(line, p.name,
           (section == "defaults" ? "defaults take one value per parameter, got " : "a run takes one value per parameter, got ") +
               got + "; to vary '" + p.name + "', put " + (value.IsSequence() ? "the list" : "the range") +
               " under grid: (or zip:)");
    }
    const double v = param_value(p, key, value);
    check_value(p, v, line, "", p.choices ? "" : value.Scalar());
    return {&p, v, line};
  }

  void read_defaults(const YAML::Node& root) {
    const Entry e = entry(root, "defaults");
    if (!e.found || is_empty(e.value)) return;
    if (!e.value.IsMap())
      fail(rd_.value_line(e.key, e.value), "defaults",
           "defaults is a mapping of parameters to values, e.g. defaults: {particles: 2000, seed: 1}; got " +
               yaml::describe(e.value));
    for (const auto& kv : e.value) defaults_.push_back(scalar_setting(kv.first, kv.second, "defaults"));
  }

  // ---- grid and zip --------------------------------------------------------------------------------
  // The values of one grid or zip key: a list, or a range mapping.
  // In grid, a repeated value would repeat runs; in a zip group only a repeated position would (checked there).
  std::vector<GridValue> axis_values(const RunParam& p, const YAML::Node& key, const YAML::Node& value,
                                     const std::string& section) {
    const int line = rd_.value_line(key, value);
    std::vector<GridValue> values;
    if (is_empty(value))
      fail(line, p.name, "'" + p.name + "' has no values; write a list, e.g. [0, 10, 20], or a range, e.g. {from: 0, to: 1, num: 5}");
    if (value.IsScalar())
      fail(line, p.name,
           "a " + section + " entry needs a list of values or a range, got the single value " + value.Scalar() +
               "; to use one value for every run, put it in defaults: (or write [" + value.Scalar() + "])");
    if (value.IsSequence()) {
      if (value.size() == 0)
        fail(line, p.name, "the list is empty; give at least one value, or remove the key");
      if (static_cast<std::int64_t>(value.size()) > kMaxValues)
        fail(line, p.name, "'" + p.name + "' has " + std::to_string(value.size()) + " values, more than the limit of " +
                               std::to_string(kMaxValues));
      for (const auto& item : value) {
        const int l = line_of(item) > 0 ? line_of(item) : line;
        if (item.IsSequence() || item.IsMap())
          fail(l, p.name, "each value in the list must be one number, got " + yaml::describe(item));
        const double v = param_value(p, key, item);
        check_value(p, v, l, "", p.choices ? "" : item.Scalar());
        values.push_back({v, l});
      }
    } else if (p.choices) {
      fail(line, p.name, "'" + p.name + "' is a choice: list its words, e.g. [" + p.choices->front() + ", " +
                             p.choices->back() + "], not a range");
    } else {
      values = range_values(p, key, value);
    }
    if (section != "grid") return values;
    std::map<double, int> seen;  // value -> line (0 and -0 compare equal, as they should)
    for (const auto& gv : values) {
      auto [it, fresh] = seen.emplace(gv.value, gv.line);
      if (!fresh)
        fail(gv.line, p.name,
             format_number(gv.value) + " appears twice in the values of '" + p.name + "' (lines " +
                 std::to_string(it->second) + " and " + std::to_string(gv.line) +
                 "); every value makes runs, so remove one");
    }
    return values;
  }

  std::vector<GridValue> range_values(const RunParam& p, const YAML::Node& key, const YAML::Node& map) {
    const int line = rd_.value_line(key, map);
    const std::string& k = p.name;
    rd_.check_known_keys(map, kRangeKeys, "a range (from, to, num or step, and log: true for a log range)");
    const Entry from = entry(map, "from"), to = entry(map, "to"), num = entry(map, "num"),
                step = entry(map, "step"), log = entry(map, "log");
    if (!from.found || !to.found)
      fail(line, k, std::string("a range needs '") + (from.found ? "to" : "from") +
                        "': write {from: FIRST, to: LAST, num: COUNT} (both ends included)");
    const double f = rd_.number(from.key, from.value), t = rd_.number(to.key, to.value);
    const int from_line = rd_.value_line(from.key, from.value), to_line = rd_.value_line(to.key, to.value);
    check_value(p, f, from_line, " (the 'from' of the range)", from.value.Scalar());
    check_value(p, t, to_line, " (the 'to' of the range)", to.value.Scalar());
    const bool is_log = log.found && rd_.boolean(log.key, log.value);
    if (f > t)
      fail(from_line, k, "the range goes down from " + format_number(f) + " to " + format_number(t) +
                             "; write it ascending: {from: " + format_number(t) + ", to: " + format_number(f) + ", ...}");
    if (num.found && step.found)
      fail(rd_.value_line(step.key, step.value), k,
           "a range takes num (how many values) or step (their spacing), not both");

    std::vector<double> v;
    if (is_log) {
      if (step.found)
        fail(rd_.value_line(step.key, step.value), k, "a log range takes num (how many values), not step");
      if (!(f > 0))
        fail(from_line, k, "a log range needs from > 0, got " + format_number(f) +
                               "; start at a small positive value, e.g. from: 0.1");
      if (!num.found) fail(line, k, "a log range needs num, the number of values (both ends included)");
    }
    if (num.found) {
      const int nl = rd_.value_line(num.key, num.value);
      const double n = rd_.number(num.key, num.value);
      if (n != std::floor(n)) fail(nl, k, "num is " + format_number(n) + ", but it counts values: write a whole number");
      if (n < 2)
        fail(nl, k, "num is " + format_number(n) + ", but a range needs num >= 2 (both ends are included); for one "
                        "value write [" + format_number(f) + "] or put it in defaults:");
      if (n > kMaxValues)
        fail(nl, k, "num is " + format_number(n) + ", more than the limit of " + std::to_string(kMaxValues) + " values");
      if (f == t)
        fail(to_line, k, "from and to are both " + format_number(f) + ", so every value would be the same; write [" +
                             format_number(f) + "] for one value");
      v = is_log ? log_range(f, t, static_cast<std::int64_t>(n)) : linear_range(f, t, static_cast<std::int64_t>(n));
    } else if (step.found) {
      const int sl = rd_.value_line(step.key, step.value);
      const double s = rd_.number(step.key, step.value);
      if (!(s > 0)) fail(sl, k, "step must be > 0, got " + format_number(s));
      if (p.integer && s != std::floor(s))
        fail(sl, k, "step " + format_number(s) + " is not a whole number, but '" + k + "' takes integers");
      if (step_count(f, t, s) > kMaxValues)
        fail(sl, k, "this range has more than " + std::to_string(kMaxValues) + " values; use a larger step");
      v = step_range(f, t, s);
    } else if (p.integer) {
      if (step_count(f, t, 1) > kMaxValues)
        fail(line, k, "this range has more than " + std::to_string(kMaxValues) + " values; give a step");
      v = step_range(f, t, 1);
    } else {
      fail(line, k, "a range of '" + k + "' (a real parameter) needs num, the number of values with both ends "
                    "included, e.g. {from: " + format_number(f) + ", to: " + format_number(t) + ", num: 5}, or step");
    }
    std::vector<GridValue> out;
    for (double x : v) {
      check_value(p, x, line,
                  p.integer ? " (a value of this range; choose num so that (to - from)/(num - 1) is whole, or use step)"
                            : " (a value of this range)");
      out.push_back({x, line});
    }
    return out;
  }

  void claim(const RunParam& p, const YAML::Node& key, const std::string& section) {
    const auto it = varied_at_.find(p.name);
    if (it != varied_at_.end())
      fail(line_of(key), p.name,
           "'" + p.name + "' is varied twice: in " + (it->second.section == "grid" ? "grid" : "a zip group") +
               " (line " + std::to_string(it->second.line) + ") and in this " +
               (section == "grid" ? "grid" : "zip group") + "; a parameter can vary in one place only: keep one");
    varied_at_[p.name] = {section, line_of(key)};
    note_varied(p.name);
  }

  void read_grid(const YAML::Node& root) {
    const Entry e = entry(root, "grid");
    if (!e.found) return;
    grid_line_ = line_of(e.key);
    if (is_empty(e.value)) return;
    if (!e.value.IsMap())
      fail(rd_.value_line(e.key, e.value), "grid",
           "grid is a mapping of parameters to lists or ranges, e.g. grid: {bo: [0, 10], a: [1, 4]}; got " +
               yaml::describe(e.value));
    for (const auto& kv : e.value) {
      const RunParam& p = param_key(kv.first, "grid");
      GridAxis axis;
      axis.keys = {p.name};
      axis.values = {axis_values(p, kv.first, kv.second, "grid")};
      axis.line = line_of(kv.first);
      claim(p, kv.first, "grid");
      axes_.push_back(std::move(axis));
    }
    grid_axes_ = axes_.size();
  }

  void read_zip(const YAML::Node& root) {
    const Entry e = entry(root, "zip");
    if (!e.found) return;
    zip_line_ = line_of(e.key);
    if (is_empty(e.value)) return;
    if (!e.value.IsSequence())
      fail(rd_.value_line(e.key, e.value), "zip",
           std::string("zip is a list of groups, each a mapping of equal-length lists") +
               (e.value.IsMap() ? ": write '- ' before each group" : "") +
               ", e.g. zip: [{particles: [500, 2000], dt_factor: [0.02, 0.01]}]");
    for (const auto& group : e.value) {
      int gline = line_of(group) > 0 ? line_of(group) : zip_line_;
      if (is_empty(group)) gline = empty_item_line(group, gline);
      if (!group.IsMap())
        fail(gline, "zip", "each zip group is a mapping of parameters to lists, e.g. - {particles: [500, 2000], "
                           "dt_factor: [0.02, 0.01]}; got " + yaml::describe(group));
      if (group.size() == 0) fail(gline, "zip", "this zip group is empty; give it two or more lists, or remove it");
      GridAxis axis;
      axis.line = gline;
      int first_line = 0;
      for (const auto& kv : group) {
        const RunParam& p = param_key(kv.first, "zip");
        std::vector<GridValue> values = axis_values(p, kv.first, kv.second, "zip");
        claim(p, kv.first, "zip");
        if (!axis.keys.empty() && values.size() != axis.size())
          fail(line_of(kv.first), p.name,
               "'" + p.name + "' has " + std::to_string(values.size()) + " values but '" + axis.keys.front() + "' (line " +
                   std::to_string(first_line) + ") has " + std::to_string(axis.size()) +
                   "; the lists of a zip group vary together and must have the same length");
        if (axis.keys.empty()) first_line = line_of(kv.first);
        axis.keys.push_back(p.name);
        axis.values.push_back(std::move(values));
      }
      std::map<std::vector<double>, std::size_t> seen;  // a repeated tuple would make duplicate runs
      for (std::size_t i = 0; i < axis.size(); ++i) {
        std::vector<double> tuple;
        for (const auto& col : axis.values) tuple.push_back(col[i].value);
        auto [it, fresh] = seen.emplace(tuple, i);
        if (!fresh)
          fail(axis.values.front()[i].line, axis.keys.front(),
               "the zip group repeats the same values at positions " + std::to_string(it->second + 1) + " and " +
                   std::to_string(i + 1) + "; every position makes runs, so remove one");
      }
      axes_.push_back(std::move(axis));
    }
  }

  // ---- explicit runs -------------------------------------------------------------------------------
  void read_runs(const YAML::Node& root) {
    const Entry e = entry(root, "runs");
    if (!e.found || is_empty(e.value)) return;
    if (!e.value.IsSequence())
      fail(rd_.value_line(e.key, e.value), "runs",
           "runs is a list of runs, each a mapping of parameters, e.g. runs: [{bo: 40, a: 2.74}]; got " +
               yaml::describe(e.value));
    for (const auto& item : e.value) {
      int line = line_of(item) > 0 ? line_of(item) : line_of(e.key);
      if (is_empty(item)) line = empty_item_line(item, line);
      if (!item.IsMap())
        fail(line, "runs",
             "each run is a mapping of parameters, e.g. - {bo: 40, a: 2.74} ({} for the defaults alone); got " +
                 yaml::describe(item));
      ExplicitRun run{line, {}};
      for (const auto& kv : item) {
        run.settings.push_back(scalar_setting(kv.first, kv.second, "runs"));
        note_varied(run.settings.back().param->name);
      }
      explicit_.push_back(std::move(run));
    }
  }

  // ---- expansion -----------------------------------------------------------------------------------
  // Where each parameter of one run was set, for messages about the run as a whole.
  using Lines = std::unordered_map<std::string, int>;

  void finish_run(RunSpec& r, const Lines& lines, std::unordered_map<std::string, std::size_t>& ids,
                  const std::string& section) {
    std::string why = r.engine.check();
    if (why.empty()) why = r.analysis.check();
    if (why.empty())
      if (std::string cost = cost_problem(r.engine); !cost.empty())
        fail(r.line, section, "the run " + r.label + " is not possible: " + cost);
    if (!why.empty()) {
      std::string key = why.substr(0, why.find_first_of(" :"));
      int line = r.line;
      if (!find_run_param(key)) key.clear();
      else if (auto it = lines.find(key); it != lines.end()) line = it->second;
      fail(line, key, "the run " + r.label + " is not possible: " + why);
    }
    assign_id(r);
    auto [it, fresh] = ids.emplace(r.id, spec_.runs.size());
    if (!fresh) {
      const RunSpec& first = spec_.runs[it->second];
      fail(r.line, section,
           "the run " + r.label + " is the same as the run " + first.label + " (line " + std::to_string(first.line) +
               "): both resolve to the same parameters (run id " + r.id + "); remove one of them");
    }
    spec_.runs.push_back(std::move(r));
  }

  // "bo=10 a=2.74": the run's value of every parameter the campaign varies (grid, zip or runs), so that
  // two runs never share a label; "defaults" when the campaign varies nothing.
  std::string label_of(const RunSpec& r) const {
    std::string s;
    for (const auto& name : spec_.varied) {
      const RunParam* p = find_run_param(name);
      const double v = p->get(r);
      s += (s.empty() ? "" : " ") + name + "=" + (p->choices ? p->value_text(v) : format_number(v));
    }
    return s.empty() ? "defaults" : s;
  }

  void expand() {
    if (axes_.empty() && explicit_.empty())
      fail(grid_line_ > 0 ? grid_line_ : zip_line_, grid_line_ > 0 ? "grid" : (zip_line_ > 0 ? "zip" : ""),
           "nothing to run: the campaign has no grid values, zip groups or runs; add a grid, e.g. grid: {bo: [0, 10]}, "
           "or runs, e.g. runs: [{}] for one run with the defaults");
    const std::size_t grid_runs = axes_.empty() ? 0 : grid_size(axes_);
    if (grid_runs > kMaxRuns || grid_runs + explicit_.size() > kMaxRuns) {
      const std::string n = grid_runs == SIZE_MAX ? "too many" : std::to_string(grid_runs + explicit_.size());
      fail(grid_line_ > 0 ? grid_line_ : zip_line_, grid_line_ > 0 ? "grid" : "zip",
           "the campaign expands to " + n + " runs, more than the limit of " + std::to_string(kMaxRuns) +
               "; split it into several campaigns");
    }

    RunSpec base;
    Lines base_lines;
    for (const auto& [name, value] : find_fidelity(spec_.fidelity)->settings) {  // beneath defaults:
      find_run_param(name)->set(base, value);
      base_lines[name] = fidelity_line_;
    }
    for (const auto& s : defaults_) {
      // A default that sets what the fidelity sets would silently undo the fidelity (defaults: win), so the
      // campaign would run other settings than the ones it names. Runs, grid and zip may still vary it.
      for (const auto& [name, value] : find_fidelity(spec_.fidelity)->settings)
        if (name == s.param->name)
          fail(s.line, name,
               "defaults: sets " + name + ", which fidelity: " + spec_.fidelity + " (line " +
                   std::to_string(fidelity_line_) + ") sets to " + format_number(value) +
                   ": the default would undo the fidelity. Remove " + name + " from defaults: to run at " +
                   spec_.fidelity + " fidelity, or remove fidelity: " + spec_.fidelity);
      s.param->set(base, s.value);
      base_lines[s.param->name] = s.line;
    }
    spec_.base = base;
    std::unordered_map<std::string, std::size_t> ids;
    spec_.runs.reserve(grid_runs + explicit_.size());

    if (!axes_.empty()) {
      const int line = grid_axes_ > 0 ? grid_line_ : zip_line_;
      const std::string section = grid_axes_ > 0 ? "grid" : "zip";
      for (const GridPoint& point : expand_grid(axes_)) {
        RunSpec r = base;
        Lines lines = base_lines;
        for (const Assignment& a : point) {
          find_run_param(a.key)->set(r, a.value.value);
          lines[a.key] = a.value.line;
        }
        r.label = label_of(r);
        r.line = line;
        finish_run(r, lines, ids, section);
      }
    }
    for (const auto& run : explicit_) {
      RunSpec r = base;
      Lines lines = base_lines;
      for (const auto& s : run.settings) {
        s.param->set(r, s.value);
        lines[s.param->name] = s.line;
      }
      r.label = label_of(r);
      r.line = run.line;
      finish_run(r, lines, ids, "runs");
    }
  }
};

}  // namespace

std::string check_store_path(const std::string& path) {
  if (std::string why = check_store_name(path); !why.empty()) return why;
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) return "'" + path + "' is a directory; the store is a file, e.g. " + path + "/store.h5";
  const fs::path dir = p.parent_path();
  if (dir.empty()) return "";  // the current directory
  const auto st = fs::status(dir, ec);
  if (!fs::exists(st))
    return "the directory '" + dir.string() + "' of the store does not exist; create it with: mkdir -p " +
           shell_quote(dir.string());
  if (!fs::is_directory(st)) return "'" + dir.string() + "' is not a directory, so it cannot hold the store";
  return "";
}

CampaignSpec parse_campaign(const std::string& text, const std::string& file_label) {
  return Parser(text, file_label).parse();
}

CampaignSpec load_campaign(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st))
    throw InputError(path, 0, "", "the campaign file does not exist (ready-made ones are in campaigns/, e.g. "
                                  "campaigns/demo.yaml)");
  if (fs::is_directory(st)) throw InputError(path, 0, "", "this is a directory, not a campaign file");
  std::string why;
  const std::optional<std::string> text = read_input_file(path, kMaxInputBytes, &why);
  if (!text) throw InputError(path, 0, "", "the campaign file " + why);
  return parse_campaign(*text, path);
}

std::optional<CampaignSpec> load_campaign_or_report(const std::string& path, const Console& io) {
  try {
    return load_campaign(path);
  } catch (const InputError& e) {
    say_error(io, e.what());
    return std::nullopt;
  }
}

}  // namespace talus
