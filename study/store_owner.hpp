// Whose a store is: `talus run` and `talus submit` refuse a store of another campaign before writing
// anything (docs/store.md). A damaged store of this campaign is not refused: it is a copy of its run
// files, and is rebuilt from them (by `talus run` at once, by the collate job of `talus submit`).
#pragma once
#include <string>

#include "study/campaign_spec.hpp"
#include "study/fsutil.hpp"

namespace talus {

// "" when the store at `paths` is campaign `c`'s (or there is none yet), else the message of the
// refusal, naming the store and the fix. When the store is damaged but its folder is c's (its
// campaign.yaml says so, or, without one, it holds run files of c's runs), "" too, and
// `*damage` (when given) says what is damaged.
std::string check_store_owner(const CampaignSpec& c, const StorePaths& paths, std::string* damage = nullptr);

}  // namespace talus
