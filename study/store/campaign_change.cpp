#include "study/store/campaign_change.hpp"

#include <algorithm>
#include <set>

#include "study/store/store.hpp"
#include "study/campaign/strict_yaml.hpp"

namespace talus {

namespace {

// "bo=40 a=2.74, bo=50 a=2.74 and 3 more"
std::string some_labels(const std::vector<const RunSpec*>& runs) {
  std::string s;
  const std::size_t shown = std::min<std::size_t>(runs.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + runs[i]->label;
  if (runs.size() > shown) s += " and " + std::to_string(runs.size() - shown) + " more";
  return s;
}

}  // namespace

std::vector<std::string> describe_change(const CampaignSpec& before, const CampaignSpec& now) {
  std::vector<std::string> out;
  if (before.fidelity != now.fidelity) out.push_back("fidelity: " + before.fidelity + " -> " + now.fidelity);
  for (const RunParam& p : run_param_table()) {
    const double a = p.get(before.base), b = p.get(now.base);
    if (canonical_value(p, a) != canonical_value(p, b))
      out.push_back("defaults: " + p.name + " " + yaml::format_number(a) + " -> " + yaml::format_number(b));
  }
  std::set<std::string> old_ids, new_ids;
  for (const auto& r : before.runs) old_ids.insert(r.id);
  for (const auto& r : now.runs) new_ids.insert(r.id);
  std::vector<const RunSpec*> added, dropped;
  for (const auto& r : now.runs)
    if (!old_ids.count(r.id)) added.push_back(&r);
  for (const auto& r : before.runs)
    if (!new_ids.count(r.id)) dropped.push_back(&r);
  const bool base_changed = !out.empty();  // then a run keeps its label but not its parameters
  if (!added.empty()) out.push_back(std::to_string(added.size()) + " run(s) are new: " + some_labels(added));
  if (!dropped.empty())
    out.push_back(std::to_string(dropped.size()) + " run(s) of the earlier text are no longer in it: " +
                  some_labels(dropped) + (base_changed ? ", with the earlier defaults" : ""));
  if (out.empty()) out.push_back("the runs are the same (only comments, layout or keys that do not change a run)");
  return out;
}

std::vector<std::string> runs_outside(const StorePaths& paths, const CampaignSpec& now) {
  std::set<std::string> ids;
  for (const auto& r : now.runs) ids.insert(r.id);
  std::vector<std::string> out;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    const std::string id = name.substr(0, name.size() - 3);
    if (!ids.count(id)) out.push_back(id);
  }
  return out;
}

CampaignChange note_campaign_change(const StorePaths& paths, const CampaignSpec& now) {
  CampaignChange change;
  std::string earlier;
  if (auto t = read_file(paths.campaign)) {
    earlier = *t;
  } else if (file_exists(paths.store)) {
    try {
      earlier = read_store_summary(paths.store).campaign_text;
    } catch (const std::exception&) {
      return change;  // an unreadable store is rebuilt from the run files; nothing to compare with
    }
  } else {
    return change;  // a new store
  }
  if (earlier == now.text) return change;
  change.changed = true;
  change.earlier_copy = paths.dir + "/campaign-" + xxh64_hex(earlier) + ".yaml";
  if (!file_exists(change.earlier_copy)) write_file_atomic(change.earlier_copy, earlier);
  try {
    change.lines = describe_change(parse_campaign(earlier, change.earlier_copy), now);
  } catch (const InputError& e) {
    change.lines.push_back("(the earlier text no longer parses, so the change cannot be itemised: " +
                           std::string(e.what()) + ")");
  }
  return change;
}

}  // namespace talus
