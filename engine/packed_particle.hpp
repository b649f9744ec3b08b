// One particle's values as the pair loop reads them, in one 64-byte line: the stepper writes it once a
// step (the fused kick, engine/verlet.hpp) and the staging loads it whole (engine/pair_staging.hpp). A
// header of its own so that what only writes the line needs none of the staging's intrinsics.
#pragma once

namespace talus {

struct alignas(64) PackedParticle {  // one cache line
  double x, z, vx, vz, ux, uz, w, r;  // position, half-step velocity, predicted velocity, ω, radius
};

}  // namespace talus
