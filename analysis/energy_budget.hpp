// Closure of the energy budget of a collapse (docs/measurements.md). The engine accounts every term itself
// (Simulation::energy(): kinetic, potential m g z with z = 0 at the floor's top, elastic, bond,
// dissipated and broken since release); this only checks that their sum stays put.
//
// Reference: the sum is compared with the initial potential energy E_p(0) = sum m_i g z_i, not
// with the initial total. With z = 0 at the floor's top every mobile particle has z > 0, so
// E_p(0) is positive and of order N m0 g H0 / 2: a scale that never comes near zero, whereas a
// different zero of height could make total(0) arbitrarily small. (At release the other terms are
// tiny anyway: K = 0, elastic and bond energies of the settled column are ~1e-6 of E_p.)
#pragma once
#include <cstddef>

#include "analysis/run_result.hpp"

namespace talus {

struct EnergyBudget {
  double initial_total = 0;  // total(0) = sum of all terms at the first sample (release) [J]
  double reference = 0;      // E_p(0), the potential energy at release [J]
  double closure = 0;        // max over samples |total(t) - total(0)| / |E_p(0)|; NaN if undefined
};

// total(t) of sample k: kinetic + potential + elastic + bond + dissipated + broken (the order of
// Energy::total()).
double energy_total(const TimeSeries& s, std::size_t k);

// The budget over the whole series. NaN closure when the series is empty or E_p(0) == 0.
EnergyBudget energy_budget(const TimeSeries& s);

}  // namespace talus
