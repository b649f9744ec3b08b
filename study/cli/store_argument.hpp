// What status, summary, collate and profile read: a store, a run file, or a campaign file naming its store.
#pragma once
#include <optional>
#include <string>

#include "study/campaign/campaign_file.hpp"
#include "study/store/store.hpp"

namespace talus {

// The store or run file as given, or, for a campaign file (the name users type first, since it is what
// they ran), the store that campaign writes to. A campaign file that does not load is reported as talus
// run would report it (nothing then).
std::optional<std::string> store_named_by(const std::string& arg);

// The campaign of a store: its <store>.d/campaign.yaml, else the store's /campaign_text; nothing, and
// why in *why, when neither reads.
std::optional<CampaignSpec> campaign_of_store(const StorePaths& paths, std::string* why);

// The run of `path` when it is a complete run file (its header only), else nullopt and why in *why.
std::optional<RunRecord> run_file_at(const std::string& path, std::string* why);

}  // namespace talus
