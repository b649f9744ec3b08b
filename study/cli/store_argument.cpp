#include "study/cli/store_argument.hpp"

#include <cstdio>

#include "study/cli/exit_codes.hpp"
#include "study/common/atomic_file.hpp"

namespace talus {

using namespace cli;

std::optional<CampaignSpec> campaign_of_store(const StorePaths& paths, std::string* why) {
  std::string text, label;
  if (auto t = read_file(paths.campaign)) {
    text = *t;
    label = paths.campaign;
  } else if (file_exists(paths.store)) {
    try {
      text = read_store_summary(paths.store).campaign_text;
      label = paths.store + ":/campaign_text";
    } catch (const DamagedFile& e) {
      *why = std::string(e.what()) + "; without " + paths.campaign +
             " its campaign is not known: `talus run CAMPAIGN.yaml --store " + paths.store +
             "` (with its campaign file) rebuilds it from its run files";
      return std::nullopt;
    } catch (const std::exception& e) {
      *why = e.what();
      return std::nullopt;
    }
  } else {
    *why = "no store " + paths.store + " (and no " + paths.campaign + ")";
    return std::nullopt;
  }
  try {
    CampaignSpec c = parse_campaign(text, label);
    c.store = paths.store;
    return c;
  } catch (const InputError& e) {
    *why = std::string("the store's campaign text does not parse: ") + e.what();
    return std::nullopt;
  }
}

// What status, summary, collate and profile read: a store or a run file as given, or, for a campaign file
// (the name users type first, since it is what they ran), the store that campaign writes to. A campaign
// file that does not load is reported as talus run would report it.
std::optional<std::string> store_named_by(const std::string& arg) {
  const auto ends_with = [&](const std::string& tail) {
    return arg.size() > tail.size() && arg.compare(arg.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (!ends_with(".yaml") && !ends_with(".yml")) return arg;
  const std::optional<CampaignSpec> c = load_campaign_or_report(arg);
  if (!c) return std::nullopt;
  std::fprintf(stderr, "talus: %s is a campaign file; reading its store %s\n", arg.c_str(), c->store.c_str());
  return c->store;
}

std::optional<RunRecord> run_file_at(const std::string& path, std::string* why) {
  if (!file_exists(path)) {
    if (why) *why = "no file " + path;
    return std::nullopt;
  }
  return try_read_run_file(path, false, why);
}

}  // namespace talus
