// One phase of a run's profile by name (run/run_profile.hpp), for the profile tests; a failure when absent.
#pragma once
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/store/store.hpp"

namespace talus_test {

inline const talus::PhaseTime& phase(const std::vector<talus::PhaseTime>& p, const std::string& name) {
  for (const auto& x : p)
    if (x.phase == name) return x;
  static talus::PhaseTime none;
  ADD_FAILURE() << "no phase " << name;
  return none;
}

}  // namespace talus_test
