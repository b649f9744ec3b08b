// Whose a store is: `talus run` and `talus submit` refuse a store of another campaign before writing
// anything (docs/store.md). A damaged store of this campaign is not refused: it is a copy of its run
// files, and is rebuilt from them (by `talus run` at once, by the collate job of `talus submit`).
#pragma once
#include <string>

#include "study/campaign/campaign_file.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/store_paths.hpp"

namespace talus {

// "" when the store at `paths` is campaign `c`'s (or there is none yet), else the message of the
// refusal, naming the store and the fix. When the store is damaged but its folder is c's (it holds
// run files of c's runs, or, without any run file, its campaign.yaml says so), "" too, and
// `*damage` (when given) says what is damaged.
std::string check_store_owner(const CampaignSpec& c, const StorePaths& paths, std::string* damage = nullptr);

// For `talus collate` without a store to read the owner from: "" when <store>.d/runs/ is empty or holds
// a run file of one of c's runs (c being <store>.d/campaign.yaml's campaign), else the refusal. A copy of
// another campaign's text put there does not relabel the folder.
std::string check_folder_owner(const CampaignSpec& c, const StorePaths& paths);

}  // namespace talus
