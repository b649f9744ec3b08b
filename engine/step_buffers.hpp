// What the stepping loop (engine/stepper.cpp) keeps from one run of steps to the next: the buffers
// that alternate by step parity, each thread's own pair forces and halo, and the threads' split.
// Only scratch: none of it is state a checkpoint needs (the state is in Particles and PairList).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "halo.hpp"
#include "pair_staging.hpp"

namespace talus {

// Pairs per block of the deterministic sums, and the unit of the threads' shares of the pair loop:
// small enough that the shares can follow the threads' speeds (the standard scene has 49 blocks),
// large enough for the vector loop.
constexpr std::size_t kBlock = 512;

struct BlockSums {  // per block of kBlock pairs, for one step
  std::vector<double> diss, broken, overlap;
  std::vector<int64_t> nbroke;
  void resize(std::size_t nblk) { diss.resize(nblk), broken.resize(nblk), overlap.resize(nblk), nbroke.resize(nblk); }
};

struct ThreadScratch {
  // The pair forces this thread gathers: its blocks' (written there by its pair loop) and its halo's.
  std::vector<double> fx, fz, ft;
  // Its halo: the pairs of other threads' blocks that reach its particles, computed again by it.
  Halo halo;
  // Its pairs from its first to interior_end reach only its own particles (none is in another's halo).
  std::size_t interior_end = 0;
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
  // Per pair, the last step computed (overlap: the lost check). After a stop on the overlap limit they hold
  // the interior pairs of the step not taken: the run has failed by then, and nothing reads them.
  std::vector<double> pair_diss, pair_broken, pair_overlap;
  std::vector<ThreadScratch> thread;
  // Thread t's pair blocks are [split_q[t], split_q[t+1]), its particles [split_k[t], split_k[t+1]).
  std::vector<std::size_t> split_q;
  std::vector<int32_t> split_k;
};

}  // namespace talus
