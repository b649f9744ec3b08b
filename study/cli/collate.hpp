// `talus collate STORE [--drop-missing-runs]`: rebuilds the store from its run files (<store>.d/runs/*.h5),
// under its lock.
#pragma once
#include <string>

namespace talus {

int cmd_collate(const std::string& store, bool drop_missing);

}  // namespace talus
