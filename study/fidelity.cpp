#include "study/fidelity.hpp"

namespace talus {

const std::vector<Fidelity>& fidelities() {
  // Only the time step and the stiffness: both change the cost per simulated second and nothing a user
  // asks for (N, a, Bo, the measurements). fast = 5x longer steps on 3.2x softer contacts, 16x fewer steps.
  static const std::vector<Fidelity> all = {
      {"reference", {}, "the paper's settings (dt_factor 0.01, kn 1e10)"},
      {"fast", {{"dt_factor", 0.05}, {"kn", 1.0e9}},
       "dt_factor 0.05, kn 1e9: 16x fewer steps; eta and Phi within the seed scatter of the reference "
       "(docs/performance.md)"},
  };
  return all;
}

const Fidelity* find_fidelity(const std::string& name) {
  for (const auto& f : fidelities())
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace talus
