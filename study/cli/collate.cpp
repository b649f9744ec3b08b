#include "study/cli/collate.hpp"

#include <cstdio>

#include "study/cli/exit_codes.hpp"
#include "study/cli/run.hpp"
#include "study/cli/store_argument.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/text.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"
#include "study/store/store_owner.hpp"
#include "study/store/summary.hpp"

namespace talus {

using namespace cli;

int cmd_collate(const std::string& store, bool drop_missing) {
  const StorePaths paths = StorePaths::of(store);
  if (std::string why = not_a_regular_file(paths.store); !why.empty()) {
    error("store " + paths.store + ": " + why);
    return kExitInput;
  }
  std::string why;
  auto c = campaign_of_store(paths, &why);
  if (!c) {
    error(why);
    return kExitInput;
  }
  // Whose the store is: the sealed store says it; without one, the run files do (a campaign.yaml copied
  // from another store does not relabel it).
  if (std::string w = check_store_owner(*c, paths); !w.empty())
    return refuse(c->file == paths.campaign ? w + " (" + paths.campaign + " is not the store's campaign text: put the "
                                                      "store's own back, e.g. talus run ITS_CAMPAIGN.yaml --store " +
                                                      shell_quote(paths.store) + ")"
                                            : w);
  if (std::string w = check_folder_owner(*c, paths); !w.empty()) return refuse(w);
  if (std::string w = store_write_problem(paths); !w.empty()) return refuse(w);
  std::optional<StoreLock> lock;
  if (!lock_or_report(lock, paths.lock, paths.store, paths.dir)) return kExitInput;
  CollateReport rep;
  try {
    if (!drop_missing) {
      std::string note;
      const auto restored = restore_run_files(paths, c->name, &note);
      if (!restored.empty())
        std::printf("restored %zu run file(s) from the store, whose runs had none in %s (--drop-missing-runs drops "
                    "such runs instead)\n", restored.size(), paths.runs.c_str());
      if (!note.empty()) error("warning: " + note);
    }
    rep = regenerate_store(paths, *c, compute_fits);
  } catch (const NoSpace& e) {
    error(std::string(e.what()) + ". The store is as it was; free some space there, then collate again");
    return kExitNoSpace;
  }
  std::printf("collated %d run file(s) into %s (%d pending)\n", rep.runs, paths.store.c_str(), rep.pending);
  if (!rep.outside.empty())
    std::printf("left out: %zu run file(s) of runs not in the campaign text (kept in %s)\n", rep.outside.size(),
                paths.runs.c_str());
  // A run file that did not read lost its run's result: the run is pending again (exit 1).
  for (const auto& s : rep.skipped) error("skipped " + s + " (talus run runs it again)");
  return rep.skipped.empty() ? kExitOk : kExitFailed;
}

}  // namespace talus
