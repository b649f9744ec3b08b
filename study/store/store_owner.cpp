#include "study/store/store_owner.hpp"

#include <exception>

#include "study/store/store.hpp"
#include "study/common/text.hpp"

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

// Whether <store>.d/runs/ holds a run file of one of c's runs (by name: the reader checks the rest).
bool has_run_file_of(const CampaignSpec& c, const StorePaths& paths) {
  for (const auto& r : c.runs)
    if (file_exists(paths.run_file(r.id))) return true;
  return false;
}
}  // namespace

std::string check_store_owner(const CampaignSpec& c, const StorePaths& paths, std::string* damage) {
  if (std::string why = not_a_regular_file(paths.store); !why.empty())  // a FIFO there is refused, not replaced
    return "store " + paths.store + " " + why;
  try {
    auto id = read_store_identity(paths.store);
    if (id && id->first != c.name)
      return "store " + paths.store + " belongs to campaign '" + id->first + "', not '" + c.name + "' (" + c.file +
             "); give another store with --store PATH or change `store:` in the campaign";
  } catch (const DamagedFile& e) {
    // Whose the folder is: its run files tell first (campaign.yaml is a plain copy anyone can replace).
    std::string owner;
    if (has_run_file_of(c, paths)) owner = c.name;
    else if (!list_files(paths.runs, ".h5").empty()) owner = "?";
    else owner = campaign_name_in(paths);
    if (owner != c.name)
      return std::string(e.what()) + "; " +
             (owner.empty() ? "there is no " + paths.campaign + " to tell whose it is, nor run files to rebuild it from"
              : owner == "?" ? "its folder " + paths.dir + " holds run files, none of them of campaign '" + c.name + "'"
                             : "its folder " + paths.dir + " belongs to campaign '" + owner + "', not '" + c.name + "'") +
             ": restore it from a copy, or give another store with --store PATH";
    if (damage) *damage = e.what();
  } catch (const StoreError& e) {
    return std::string(e.what()) + "; give another store with --store PATH";
  }
  return "";
}

std::string check_folder_owner(const CampaignSpec& c, const StorePaths& paths) {
  if (file_exists(paths.store) || has_run_file_of(c, paths)) return "";
  const auto files = list_files(paths.runs, ".h5");
  if (files.empty()) return "";
  return paths.campaign + " is campaign '" + c.name + "', but none of the " + std::to_string(files.size()) +
         " run file(s) in " + paths.runs + " is one of its runs, and there is no store " + paths.store +
         " to tell whose they are: put the store's own campaign text there (talus run CAMPAIGN.yaml --store " +
         shell_quote(paths.store) + " does), or collate another store";
}

}  // namespace talus
