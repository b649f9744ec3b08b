// `talus profile FILE`: where a run's wall time went, by phase, with each phase's particle-steps/s; or
// summed over a store's runs.
#pragma once
#include <string>

namespace talus {

int cmd_profile(const std::string& path);

}  // namespace talus
