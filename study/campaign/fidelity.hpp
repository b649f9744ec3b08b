// `fidelity:` in a campaign: named sets of defaults that sit beneath the campaign's own `defaults:`
// (anything the campaign sets wins). `reference` is the paper's settings; `fast` is the cheaper setting
// whose error in eta and Phi stays inside the seed scatter of the reference in the convergence campaign
// (campaigns/convergence.yaml; the measurement, tolerance and speed-up are in docs/performance.md).
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace talus {

struct Fidelity {
  std::string name;
  std::vector<std::pair<std::string, double>> settings;  // run parameter -> value
  std::string summary;                                   // one line for messages and docs
};

const std::vector<Fidelity>& fidelities();
const Fidelity* find_fidelity(const std::string& name);

}  // namespace talus
