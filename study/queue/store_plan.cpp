#include "study/queue/store_plan.hpp"

#include "study/common/atomic_file.hpp"
#include "study/store/store.hpp"

namespace talus {

CostModel cost_model_of_store(const StorePaths& paths) {
  std::vector<CostSample> s;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string why;
    auto rec = try_read_run_file(paths.runs + "/" + name, false, &why);
    if (!rec || rec->status == RunStatus::failed) continue;  // a failed run's steps say nothing of a finished one's
    s.push_back({rec->engine, rec->result.settle_steps, rec->result.steps});
  }
  return CostModel(std::move(s));
}

std::pair<std::vector<PlannedRun>, std::string> plan_of_store(const std::vector<RunSpec>& runs,
                                                              const StorePaths& paths) {
  const CostModel model = cost_model_of_store(paths);
  auto plan = plan_runs(runs, model, [&](const std::string& col) { return file_exists(paths.settled_column(col)); });
  std::string line = describe_plan(plan, model);
  return {std::move(plan), std::move(line)};
}

}  // namespace talus
