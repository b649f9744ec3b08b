#include "study/store_owner.hpp"

#include <exception>

#include "study/store.hpp"

namespace talus {

namespace {
// The name of the campaign whose folder <store>.d is (its campaign.yaml), or "" when it has none.
std::string campaign_name_in(const StorePaths& paths) {
  auto text = read_file(paths.campaign);
  if (!text) return "";
  try {
    return parse_campaign(*text, paths.campaign).name;
  } catch (const std::exception&) {
    return "";
  }
}
}  // namespace

std::string check_store_owner(const CampaignSpec& c, const StorePaths& paths, std::string* damage) {
  try {
    auto id = read_store_identity(paths.store);
    if (id && id->first != c.name)
      return "store " + paths.store + " belongs to campaign '" + id->first + "', not '" + c.name + "' (" + c.file +
             "); give another store with --store PATH or change `store:` in the campaign";
  } catch (const DamagedFile& e) {
    std::string owner = campaign_name_in(paths);
    if (owner.empty())  // no campaign.yaml beside it: its run files tell
      for (const auto& r : c.runs)
        if (file_exists(paths.run_file(r.id))) owner = c.name;
    if (owner != c.name)
      return std::string(e.what()) + "; " +
             (owner.empty() ? "there is no " + paths.campaign + " to tell whose it is, nor run files to rebuild it from"
                            : "its folder " + paths.dir + " belongs to campaign '" + owner + "', not '" + c.name + "'") +
             ": restore it from a copy, or give another store with --store PATH";
    if (damage) *damage = e.what();
  } catch (const StoreError& e) {
    return std::string(e.what()) + "; give another store with --store PATH";
  }
  return "";
}

}  // namespace talus
