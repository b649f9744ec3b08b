// What the stepping loop (engine/stepper.cpp) keeps from one run of steps to the next: the buffers
// that alternate by step parity, each thread's force sums and halo, and the threads' split.
// Only scratch: none of it is state a checkpoint needs (the state is in Particles and PairList).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "halo.hpp"
#include "packed_particle.hpp"

namespace talus {

// Pairs per block of the deterministic sums, and the unit of the threads' shares of the pair loop:
// small enough that the shares can follow the threads' speeds (the standard scene has 49 blocks),
// large enough for the vector loop.
constexpr std::size_t kBlock = 512;

// Lanes of a block's sums: lane l takes the block's pairs l, l + kLanes, ... in pair order
// (docs/performance.md, "Block sums"); the broken count in doubles too, exact below 2^53, so that all four
// sums share the lanes. (Plain arrays here: a vector type's alignment would depend on the target flags of
// each file that includes this header; engine/stepper.cpp loads them into vector registers.)
constexpr std::size_t kLanes = 8;
static_assert(kBlock % kLanes == 0, "a block's lanes start at its first pair");

struct alignas(64) BlockLanes {  // one block's sums of a step, lane by lane, as the pair loop adds them
  double diss[kLanes], broken[kLanes], maxov[kLanes], nbroke[kLanes];
};

struct BlockSums {  // per block of kBlock pairs, for one step
  std::vector<double> diss, broken, overlap;
  std::vector<int64_t> nbroke;
  void resize(std::size_t nblk) { diss.resize(nblk), broken.resize(nblk), overlap.resize(nblk), nbroke.resize(nblk); }
};

// A particle's force and torque lever summed so far in a step, one 32-byte vector so that a pair adds to
// each of its particles in one load, add and store (engine/stepper.cpp).
struct alignas(32) ForceSum {
  double fx, fz, ft, unused;  // (value-initialised: zero)
};

struct ThreadScratch {
  // Per slot, the force its pairs gave so far this step; only the thread's own particles are ever
  // written, and its gather sets them back to zero.
  std::vector<ForceSum> sum;
  // Its halo: the pairs of other threads' blocks that reach its particles, computed again by it, in pair order.
  Halo halo;
  // Its pairs from its first to interior_end reach only its own particles (none is in another's halo).
  std::size_t interior_end = 0;
  // Its particles below head_slot receive halo pairs, which come first in pair order: its pairs up to
  // head_end (all that touch them) add to those particles only after the halo, from `head`.
  int32_t head_slot = 0;
  std::size_t head_end = 0;
  std::vector<ForceSum> head;
};

struct StepBuffers {
  // The packed particle lines the pair loop reads; with several threads two copies, one read and
  // one written (the next step's) by step parity, so that no thread overwrites a line another still reads.
  std::vector<PackedParticle> lines[2];
  // The pairs' tangential springs and bond flags alternate between the pair list's arrays and these.
  std::vector<double> xi_alt;
  std::vector<uint8_t> bond_alt;
  std::vector<double> ftl_alt;  // the last tangential forces likewise (the paper's law only)
  BlockSums blk[2];
  std::vector<BlockLanes> lanes;  // the step's sums per block, before they are added lane by lane
  std::vector<ThreadScratch> thread;
  // Thread t's pair blocks are [split_q[t], split_q[t+1]), its particles [split_k[t], split_k[t+1]).
  std::vector<std::size_t> split_q;
  std::vector<int32_t> split_k;
};

}  // namespace talus
