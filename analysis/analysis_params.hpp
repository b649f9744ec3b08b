// Parameters of the measurements (docs/measurements.md), named like the engine's for YAML and --set.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "../engine/params.hpp"
#include "../engine/stop_rule.hpp"

namespace talus {

// The words of snapshot_fields, by index: each index is a set of bits, one a group of fields.
constexpr int64_t kSnapshotState = 0, kSnapshotContacts = 1, kSnapshotStress = 2, kSnapshotAll = 3;

struct AnalysisParams {
  // A particle counts in F(s) and Phi, and in the displaced volume the stop rule reads (collapsed or
  // stable), if it moved more than this * R0: by default the engine's own (StopRule::kDisplacedRadii).
  double displaced_ratio = StopRule::kDisplacedRadii;
  double sample_dt_tff = 0.05;       // linear sampling interval, in tau_ff
  double log_start_tff = 0.01;       // first logarithmic sample, in tau_ff
  int64_t samples_per_decade = 20;   // logarithmic sampling density
  double contact_gap_ratio = 0.0;    // main mass: pairs with gap <= this * R0 count as contacts
                                     // (0 = docs/measurements.md, overlap >= 0; > 0 only to test the definition)
  // Output, not measurement (analysis/capture.hpp): what they record never changes a result's bits, and at
  // their default (0, off) they are left out of the run id (is_output_param), so that runs made before
  // they existed keep their ids.
  double snapshot_every_tff = 0;     // a snapshot of every grain every this many tau_ff (0: none)
  int64_t snapshots = 0;             // or about this many snapshots spread over the whole collapse (0: none)
  double crack_dt_tff = 0;           // record each broken bond, its time to within this many tau_ff (0: none)
  // What each snapshot holds beyond the state, a word of analysis_param_choices() held as its index, whose
  // bits are the fields: kSnapshotContacts (net contact force, contact count), kSnapshotStress (Love-Weber
  // stress: engine/grain_stress.hpp); kSnapshotState (0) is the state alone, kSnapshotAll both.
  int64_t snapshot_fields = 0;

  bool captures() const { return snapshot_every_tff > 0 || snapshots > 0 || crack_dt_tff > 0; }
  bool snapshot_contacts() const { return (snapshot_fields & kSnapshotContacts) != 0; }
  bool snapshot_stress() const { return (snapshot_fields & kSnapshotStress) != 0; }

  // Returns "" when all parameters are in range, else the first violation (like Params::check).
  std::string check() const;
};

const std::vector<ParamField<AnalysisParams>>& analysis_param_table();
const ParamField<AnalysisParams>* find_analysis_param(const std::string& name);  // nullptr if unknown
// A choice parameter's words, its value being the index of its word ("state", "stress", ...), or nullptr.
const std::vector<std::string>* analysis_param_choices(const std::string& name);
// True for the output parameters (snapshot_every_tff, snapshots, crack_dt_tff, snapshot_fields): written into the run id
// only when they differ from their default.
bool is_output_param(const std::string& name);

}  // namespace talus
