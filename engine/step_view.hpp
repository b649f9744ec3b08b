// What the stepper steps (engine/stepper.hpp): the state it reads and writes, lent to it for one call
// by its owner (Simulation::view() in engine/simulation.cpp). The stepper keeps nothing of it between
// calls: its own are the scratch buffers, the threads' split and the load balance.
#pragma once
#include <cstdint>

#include "contact_law.hpp"
#include "pair_list.hpp"
#include "params.hpp"
#include "particles.hpp"

namespace talus {

struct StepView {
  const Params* params = nullptr;   // the contact law's constants, dt, gravity, skin
  // the model choices in force (engine/contact_law.hpp): the spring and the contact cap until bonding
  TangentialLaw law = TangentialLaw::Spring;
  FrictionCap cap = FrictionCap::Contact;
  Particles* particles = nullptr;   // the state, advanced in place (and reordered by a rebuild)
  PairList* pairs = nullptr;        // the neighbour list with the pairs' springs and bonds
  double range = 0;                 // the listed interaction range beyond contact [m] (R_c once bonded)
  bool keep_bonds = false;          // a rebuild must find every intact bond again (the collapse) ...
  int64_t bonds_made = 0;           // ... of the bonds made, all but *bonds_broken
  // The phase's steps and time [s]: the stepper adds the steps it did, also when it throws (the state is
  // then that of the last step done); the balance's windows are counted in these steps.
  uint64_t* steps = nullptr;
  double* time = nullptr;
  // What the steps add to, in step order and block order: the energy dissipated and released by
  // broken bonds [J], the bonds broken; and the largest overlap of the last step [m].
  double* dissipated = nullptr;
  double* broken = nullptr;
  int64_t* bonds_broken = nullptr;
  double* max_overlap = nullptr;
};

}  // namespace talus
