// A campaign file, parsed, validated and expanded into runs (docs/campaigns.md).
#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/common/ending.hpp"
#include "study/campaign/run_parameters.hpp"

namespace talus {

// Bad input: names the file, the line, the key and the fix. The CLI prints what() and exits 2.
// what() reads "FILE:LINE: key 'KEY': MESSAGE" (": LINE" left out when line is 0, "key 'KEY': " when key is "").
struct InputError : std::runtime_error {
  InputError(std::string file, int line, std::string key, std::string message);
  std::string file;
  int line;          // 1-based; 0 when the error is not tied to a line
  std::string key;
  std::string message;
};

struct CampaignSpec {
  std::string file;                 // path as given
  std::string text;                 // the file's full text (stored in the store)
  std::string hash;                 // 16 hex digits of xxh64(text)
  std::string name;
  std::string store;                // store path (default results/<name>.h5)
  int jobs = 0;                     // 0: choose (cores / threads)
  int threads = 1;                  // threads per run
  double checkpoint_minutes = 3.0;  // running jobs checkpoint this often
  std::vector<RunSpec> runs;        // expanded grid x zip + explicit runs, in a stable order

  // Added by study/campaign/campaign_file.cpp:
  std::string description;          // optional free text
  std::string fidelity = "reference";
  std::string order = "longest";    // the queue's order: "longest" expected first, or "listed" (study/queue/queue.hpp)
  bool store_given = false;         // false: store is the default results/<name>.h5, whose directory
                                    // `talus run` creates; true: its directory must exist (checked)
  std::vector<std::string> varied;  // parameters set in grid, zip or runs, in order of first appearance
  RunSpec base;                     // what every run starts from: the fidelity's settings, then defaults:
};

// Throws InputError. Checks everything before anything runs.
CampaignSpec load_campaign(const std::string& path);
CampaignSpec parse_campaign(const std::string& text, const std::string& file_label);

// "" when path can be a store (ends in .h5, its directory exists and is a directory), else the problem and
// its fix ("directory 'out' does not exist; create it with: mkdir -p out"). For `talus run --store`.
std::string check_store_path(const std::string& path);

// The validated campaign, or nothing after saying its InputError (file:line: key: message) on `io`.
std::optional<CampaignSpec> load_campaign_or_report(const std::string& path, const Console& io);

}  // namespace talus
