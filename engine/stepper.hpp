// Runs of velocity-Verlet steps in one parallel region, with a split barrier a step (docs/performance.md,
// "The step"). Each thread owns a contiguous range of the pair blocks (its share follows its speed,
// engine/load_balance.hpp) and the particles whose pairs those blocks hold. One step, per thread:
//
//   interior pairs  the law on its pairs whose two particles are its own and in no other thread's halo
//                   (~96 %), from its own packed lines and the springs of the step's start; each pair's
//                   force added to its two particles' sums in pair order, its energies to its block's lanes
//   wait            until every thread has arrived (below): their lines of this step are written, and
//                   the global decisions (rebuild? past the overlap limit? the end?) can be taken
//   boundary pairs  its halo (the pairs of other threads' blocks that reach its particles, computed
//                   again, which come first in pair order), its head's forces to the particles the halo
//                   reaches, the rest of its pairs; its blocks' sums
//   gather          each particle's force from its sum, the second half kick, and then
//                   (unless the run of steps ends here) the next step's first half kick and drift,
//                   written to the particle's packed line only (both kicks: engine/verlet.hpp)
//   arrive          an atomic counter: its lines, springs and block sums of the step are complete
//
// The interior pairs between arriving and waiting absorb the threads' step-to-step scatter. Lines,
// springs, bonds and block sums alternate between two copies by step parity, so that a thread a step
// ahead never overwrites what a slower one still reads. A rebuild found at the wait drops the interior
// pairs just computed (they wrote only next-step copies and the thread's own sums, which it clears); a
// new split of the work goes through full barriers after a gather.
//
// The state in Particles holds the end of a whole step wherever a run can stop (the end of a run, the
// overlap guard): one thread writes it there only (it knows the step's overlap before its gather), several
// threads at every gather (they do not), so that their arrays are a step late at every wait. Every value
// is computed by the same arithmetic in the same order as the step-by-step kernel before it, whatever the
// threads and their shares: the same bits. Where the time goes is recorded only into a StepProfile the
// caller attaches (engine/step_profile.hpp).
#pragma once
#include <atomic>
#include <cstdint>
#include <exception>
#include <vector>

#include "contact_law.hpp"
#include "load_balance.hpp"
#include "step_buffers.hpp"
#include "step_profile.hpp"
#include "step_view.hpp"

namespace talus {

struct PairStage;  // engine/pair_staging.hpp (its intrinsics stay in the stepper's own file)
struct StageOut;

// The stepper owns what only the stepping needs: its scratch buffers, the threads' split of the work
// and the load balance that sets it. What it steps is lent to it at each call (engine/step_view.hpp).
class Stepper {
 public:
  explicit Stepper(int threads = 1);
  void set_threads(int threads);  // and even shares
  int threads() const { return threads_; }

  // Up to n steps; stops after a step whose largest overlap exceeds overlap_limit. Returns the steps done.
  uint64_t advance(const StepView& v, uint64_t n, double overlap_limit);
  // The forces of the present state, on one thread and without moving anything: the start of a phase,
  // after grains were lost. Its pair law updates the springs and bonds as a step's would.
  void evaluate(const StepView& v);
  // The neighbour list anew from the present positions (the particles are reordered along the bins);
  // throws std::logic_error if view.keep_bonds and an intact bond went missing.
  void rebuild_pairs(const StepView& v);

  const LoadBalance& balance() const { return balance_; }
  LoadBalance& balance_mut() { return balance_; }  // tests: a pinned split
  const StepBuffers& buffers() const { return buf_; }  // the threads' split and halos (tests)
  // Pair q's overlap in the present state, as the pair law computes it: after a run of steps, that of its
  // last step (the lost-grain check reads it).
  static double pair_overlap(const Particles& p, const PairList& l, std::size_t q);
  // Instrumentation (engine/step_profile.hpp): the calls from now on add their times to `profile`, which
  // the caller keeps alive; nullptr (the default) records nothing. A copy of the stepper shares it.
  void set_profile(StepProfile* profile) { profile_ = profile; }

 private:
  struct alignas(64) Slot {  // one per thread and parity: the thread writes its own cache line
    uint64_t bits = 0;       // the largest squared displacement since the last rebuild, as bits
  };
  struct alignas(64) Arrival {  // a thread's count of the split barrier (a copy starts again at 0)
    std::atomic<uint64_t> v{0};
    Arrival() = default;
    Arrival(const Arrival&) {}
    Arrival& operator=(const Arrival&) { return *this; }
  };

  void begin(const StepView& v);              // the view and the law's constants for this call
  void run(int t, int team);                  // one thread's part of advance(): its steps
  bool run_ends(uint64_t j, int cur) const;   // the phases of run(), in their order
  bool moved_half_skin(int cur, int team) const;
  bool rebuild_together(int t, int& cur, PhaseClock& clock);
  void note_step(int t, bool balanced, PhaseClock& clock, double kick);
  void split_anew(int t, PhaseClock& clock);
  void sync() const;                          // a barrier of the team (none for a team of one)
  PackedParticle* lines(int cur);             // the lines of parity cur (a team of one has one copy)
  void size_buffers();                        // after a rebuild: every buffer to the list's sizes
  void resplit();                             // the threads' ranges from the balance's shares
  void build_halo(int t);
  uint64_t kick_range(int t, int cur);        // the first half kick of a run of steps, from the arrays
  void pack_range(int t, int cur);            // the packed lines from the arrays (after a rebuild)
  enum class Adds : uint8_t { All, AfterHead, Own };  // which particles a pass of pairs adds its forces to
  void pairs(std::size_t lo, std::size_t end, int cur, int t, Adds adds);
  void stage_law(std::size_t s0, std::size_t s1, int cur, PairStage& st, StageOut& out);
  // staged_law's instance for the model choices of this call (one switch a stage of pairs, not a test a pair)
  void law_stage(const PairStage& st, std::size_t m, const double* xi_in, double* xi_out, const uint8_t* b_in,
                 uint8_t* b_out, StageOut& out, const double* ftl_in, double* ftl_out) const;
  void swap_state();                          // the pair state's two copies (after an odd number of steps)
  void add_to_lanes(std::size_t s0, std::size_t s1, const StageOut& out);
  void clear_lanes(int t);
  void block_sums(std::size_t b, int cur);    // a block's lanes, added in lane order
  void head_pairs_after_halo(int t);
  void clear_sums(int t);                     // its particles' force sums back to zero (a dropped step)
  void interior_pairs(int t, int cur);        // before the wait: pairs of its own particles only
  void boundary_pairs(int t, int cur);        // after it: the rest of its pairs, its halo, its block sums
  void arrive(int t, uint64_t v);             // the split barrier: thread t's writes up to here are done
  void wait_all(uint64_t v) const;            // every thread has arrived at v
  static int spin_limit(int team);            // rounds a waiting thread spins before it sleeps
  void halo_pairs(int t, int cur);
  // Its particles' step ends from their force sums: the next step's packed lines when `kick`, the state
  // arrays when `commit`. Returns the max squared displacement of the kicked, as bits.
  uint64_t gather(int t, int cur, bool kick, bool commit);
  void account(int par);       // adds a step's block sums to the view's totals (one thread)
  double overlap_of(int par) const;           // the largest overlap of a step's blocks
  void rebuild(int cur);                      // commits the packed lines, rebuilds, sizes (one thread)

  // Kept from call to call.
  int threads_ = 1;
  LoadBalance balance_;  // how the threads share the loops (speed only, never the bits)
  StepBuffers buf_;      // scratch between runs of steps
  StepProfile* profile_ = nullptr;

  // Set by each call.
  StepView v_;
  Particles* p_ = nullptr;  // v_.particles, v_.pairs
  PairList* pl_ = nullptr;
  ContactConstants c_{};
  TangentialLaw law_ = TangentialLaw::Spring;
  FrictionCap cap_ = FrictionCap::Contact;
  double dt_ = 0, h_ = 0;
  uint64_t step0_ = 0;   // the phase's steps when the run began
  double half_skin2_ = 0;  // (skin / 2)^2: a rebuild comes when a particle moved farther
  int team_ = 1;         // the threads that run it
  int spin_limit_ = 0;
  std::size_t nblk_ = 0;
  int final_cur_ = 0;    // which spring copy holds the state when the run ends
  double kick0_ = 0;     // thread 0's first half kick of the run [s]
  uint64_t done_limit_ = 0;      // advance(n): n
  double overlap_limit_ = 0;
  uint64_t done_ = 0;
  bool aborted_ = false;
  std::exception_ptr error_;
  std::vector<Slot> disp_[2];
  std::vector<Arrival> arrived_;
};

}  // namespace talus
