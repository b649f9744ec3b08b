// The observer that keeps what a viewer needs of a collapse (docs/store.md, "Snapshots and cracks"):
// snapshots of every grain (analysis params snapshot_every_tff, or a count `snapshots`; with the contact
// forces and stress of engine/grain_stress.hpp when snapshot_fields asks for them) and the crack
// record, every bond that broke with its two grains and when (crack_dt_tff). It only reads the state,
// at steps of its own schedule: splitting the engine's runs of steps there changes no bit of the run
// (the stepper gives the same bits however its runs are cut). Its whole state is saved with a
// checkpoint, so a resumed run keeps the same snapshots and cracks as an uninterrupted one.
//
// Cracks are found by comparing the intact bonds, by permanent id, between two checks crack_dt_tff
// apart (only when the engine's count of intact bonds changed): no code in the stepping loop, hence no
// cost there; the price is that a break's time is known to within crack_dt_tff.
//
// A count K of snapshots: the collapse's length is not known in advance, so snapshots are taken every
// k steps (k from 0.01 tau_ff) and, whenever 2K are kept, every other one is dropped and k doubled; at
// the end the set is halved once more if that brings it closer to K. The kept snapshots are evenly
// spaced in time, between 0.75 K and 1.5 K of them, and the final state is always added.
#pragma once
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "analysis/run_result.hpp"
#include "engine/observer.hpp"

namespace talus {

class CaptureRecorder : public Observer {
 public:
  explicit CaptureRecorder(const AnalysisParams& params);

  uint64_t next_sample(uint64_t step) const override;
  void sample(const Simulation& sim) override;
  void finish(const Simulation& sim, Outcome outcome) override;

  bool finished() const { return finished_; }
  const std::vector<Snapshot>& snapshots() const { return snaps_; }
  const CrackRecord& cracks() const { return cracks_; }
  uint64_t snapshot_interval() const { return every_; }  // steps between two kept snapshots

  // Binary, bitwise state (like CollapseRecorder::save). load() throws std::runtime_error on a truncated
  // or foreign stream, or if the saved output parameters differ from this recorder's.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  void learn_schedule(const Simulation& sim);
  void take_snapshot(const Simulation& sim);
  // The fields of snapshot_fields, for the grains of the rows of `s` (their slots), into `s`.
  void add_loads(const Simulation& sim, const std::vector<int32_t>& slot, Snapshot& s) const;
  void thin();  // keeps every other snapshot, from the first
  void check_cracks(const Simulation& sim);
  bool snapshots_on() const { return params_.snapshot_every_tff > 0 || params_.snapshots > 0; }

  AnalysisParams params_;
  bool scheduled_ = false;
  double dt_ = 0, tau_ff_ = 0;      // [s]
  uint64_t every_ = 0;              // steps between snapshots (0: none)
  uint64_t crack_every_ = 0;        // steps between crack checks (0: none)
  uint64_t last_step_ = 0;          // the last step sampled
  bool sampled_ = false;            // some step sampled
  std::vector<Snapshot> snaps_;
  CrackRecord cracks_;
  std::vector<uint64_t> intact_;    // intact bonds at the last check, as (id_a << 32 | id_b), ascending
  double intact_t_ = 0;             // [s] time of that check
  int64_t intact_count_ = -1;       // the engine's count then
  bool finished_ = false;
};

}  // namespace talus
