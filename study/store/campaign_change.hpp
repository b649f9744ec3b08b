// A store belongs to one campaign text (docs/store.md, "A campaign that changed"). When `talus run`
// (or `talus submit`) is given a text other than the one the store was last run with, this says what
// changed and keeps the earlier text beside the store; runs of the earlier text that the new one does
// not have keep their run files but are left out of /summary and the fits (study/store/collation.cpp).
#pragma once
#include <string>
#include <vector>

#include "study/campaign/campaign_file.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/store_paths.hpp"

namespace talus {

// What differs between two parsed campaigns, one line each: the fidelity, each parameter of the
// defaults (old -> new), the runs added and the runs dropped; a line saying the runs are the same
// when only comments, order or other keys changed.
std::vector<std::string> describe_change(const CampaignSpec& before, const CampaignSpec& now);

// Ids of the store's run files (<store>.d/runs/<id>.h5) that `now` does not have, sorted.
std::vector<std::string> runs_outside(const StorePaths& paths, const CampaignSpec& now);

struct CampaignChange {
  bool changed = false;            // now's text differs from the store's last one
  std::string earlier_copy;        // where the earlier text is kept (<store>.d/campaign-<hash>.yaml)
  std::vector<std::string> lines;  // what changed (describe_change), for stdout and the log
};

// Compares now's text with the store's last one (<store>.d/campaign.yaml, else the store's
// /campaign_text) and, when they differ, keeps a copy of the earlier text and describes the change.
// Call before <store>.d/campaign.yaml is overwritten.
CampaignChange note_campaign_change(const StorePaths& paths, const CampaignSpec& now);

}  // namespace talus
