// Made-up run records, for the tests and benchmarks of the store that need run files without running
// anything.
#pragma once
#include "study/campaign/run_parameters.hpp"
#include "study/store/run_file.hpp"

namespace talus_test {

// The record's run id and settle id, those of its parameters, and status done: a finished run's file
// that reads back as a result (read_run_file checks the id against the parameters).
inline void name_as_done(talus::RunRecord& r) {
  talus::RunSpec spec;
  spec.engine = r.engine;
  spec.analysis = r.analysis;
  talus::assign_id(spec);
  r.run_id = spec.id;
  r.settle_id = talus::settle_id(spec);
  r.status = talus::RunStatus::done;
}

}  // namespace talus_test
