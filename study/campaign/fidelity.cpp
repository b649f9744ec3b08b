#include "study/campaign/fidelity.hpp"

namespace talus {

const std::vector<Fidelity>& fidelities() {
  // Only what changes the cost and nothing a user asks for (N, a, Bo, the measurements). The convergence
  // campaign put dt_factor 0.05 inside the reference's seed scatter in eta and Phi at Bo = 0 and 30 (5x
  // fewer steps, 0.55 of the stable edge 0.09), at N = 2000 and again at the paper's N = 10000
  // (campaigns/paper-fidelity.yaml, three seeds each). Softer contacts (kn 1e9, a further 3.2x) moved eta out of
  // it and reach 1 % overlaps in tall columns (docs/stability.md), so kn stays the paper's.
  static const std::vector<Fidelity> all = {
      {"reference", {}, "the paper's settings (dt_factor 0.01, kn 1e10)"},
      {"fast", {{"dt_factor", 0.05}},
       "dt_factor 0.05 (kn 1e10 kept): 5x fewer steps; eta and Phi within the seed scatter of the reference "
       "at a = 2.74, Bo 0 and 30, N = 2000 and 10000; the energy budget closes to ~1 % instead of 0.04 % "
       "(docs/performance.md, docs/paper.md)"},
  };
  return all;
}

const Fidelity* find_fidelity(const std::string& name) {
  for (const auto& f : fidelities())
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace talus
