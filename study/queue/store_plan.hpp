// The cost model and the plan of a store's runs: what the finished run files of the store teach the
// cost model (campaign/cost_model.hpp), and which columns its cache already holds.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "study/campaign/cost_model.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/store/store_paths.hpp"

namespace talus {

// The cost model of the store's finished runs (done or stable; their run files' headers) and the prior.
CostModel cost_model_of_store(const StorePaths& paths);

// The plan of `runs` on a store (talus run, an array task of talus submit): the model learns from the
// store's finished runs, and a column cached in <store>.d/settled/ is settled already. With its line.
std::pair<std::vector<PlannedRun>, std::string> plan_of_store(const std::vector<RunSpec>& runs,
                                                              const StorePaths& paths);

}  // namespace talus
