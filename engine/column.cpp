// The scene of docs/physics.md ("The protocol"): a grid of polydisperse grains between two walls of
// immobile spheres on a floor of immobile spheres; bonding and the release of the right wall.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "column_grid.hpp"
#include "rng.hpp"
#include "simulation.hpp"

namespace talus {

ColumnGrid column_grid(const Params& p) {
  ColumnGrid g;
  g.d = 2.0 * p.radius * (1.0 + p.polydispersity);
  const int64_t N = std::max<int64_t>(1, p.particles);
  // The grid's rows shrink by `packing` when the grains settle: aim the grid at the settled a.
  const double grid_ratio = p.a / p.packing;
  g.nx = std::min(std::max<int64_t>(1, std::llround(std::sqrt(double(N) / grid_ratio))), N);
  g.nz = (N + g.nx - 1) / g.nx;
  return g;
}

void Simulation::build_column() {
  if (phase_ != Phase::Empty) throw std::logic_error("build_column: the scene is already built");
  const double R0 = params_.radius;
  const int64_t N = params_.particles;
  const ColumnGrid grid = column_grid(params_);
  const int64_t nx = grid.nx, nz = grid.nz;
  const double d = grid.d;
  column_.nx = nx, column_.nz = nz;
  column_.L0 = grid.width();
  column_.floor_end = column_.L0 * (1.0 + params_.floor_margin * eta0_paper(params_.a)) + 10.0 * R0;

  Rng rng(static_cast<uint64_t>(params_.seed));
  const double rlo = R0 * (1.0 - params_.polydispersity), rhi = R0 * (1.0 + params_.polydispersity);
  for (int64_t k = 0; k < N; ++k) {
    const int64_t ix = k % nx, iz = k / nx;
    p_.add(0.5 * d + double(ix) * d, 0.5 * d + double(iz) * d, rng.uniform(rlo, rhi), params_.density, Kind::Mobile);
  }
  // Immobile spheres of radius R0, touching: floor top at z = 0, wall inner faces at 0 and L0.
  const double wall_top = double(nz) * d + 2.0 * R0;
  for (double xf = -3.0 * R0; xf <= column_.floor_end + R0; xf += 2.0 * R0)
    p_.add(xf, -R0, R0, params_.density, Kind::Floor);
  for (double zw = R0; zw <= wall_top; zw += 2.0 * R0) {
    p_.add(-R0, zw, R0, params_.density, Kind::LeftWall);
    p_.add(column_.L0 + R0, zw, R0, params_.density, Kind::RightWall);
  }
  column_.H0 = grid.height();  // until settled
  column_.tau_ff = std::sqrt(column_.H0 / (2.0 * params_.gravity));
  range_ = 0.0;  // settling: contacts only
  phase_ = Phase::Settling;
  steps_ = 0, time_ = 0;
  e_dissipated_ = e_broken_ = 0;
  rebuild_pairs();
  p_.reset_prediction();
  compute_forces();
  e_ref_ = energy().total();
}

void Simulation::release() {
  if (phase_ != Phase::Settled) throw std::logic_error("release: the column is not settled");
  released_revision_ = kEngineRevision;
  if (params_.release == kReleaseAfterRest) {  // bond inside the walls; collapse() waits for rest, then releases
    range_ = interaction_range();
    rebuild_pairs();
    bond();
    phase_ = Phase::Resting;
    time_ = 0, steps_ = 0;
    p_.reset_prediction();
    compute_forces();
    e_dissipated_ = e_broken_ = 0;
    bonds_broken_ = 0;
    e_ref_ = energy().total();
    return;
  }
  remove_right_wall();
  begin_free_run();
}

void Simulation::remove_right_wall() {
  std::vector<uint8_t> keep(p_.size());
  for (std::size_t k = 0; k < p_.size(); ++k) keep[k] = p_.kind[k] != Kind::RightWall;
  p_.compact(keep);
  pairs_.compact(keep);  // the list must name the same particles: the next rebuild carries their springs
  double h0 = 0;
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.mobile(k)) h0 = std::max(h0, p_.z[k] + p_.radius[k]);
  column_.H0 = h0;
  column_.a = h0 / column_.L0;
  column_.tau_ff = std::sqrt(h0 / (2.0 * params_.gravity));
}

void Simulation::begin_free_run() {
  range_ = interaction_range();
  rebuild_pairs();
  bond();
  start_collapse();
}

void Simulation::bond() {
  bonds_made_ = params_.bo > 0.0 ? static_cast<int64_t>(pairs_.make_bonds(p_, params_.bond_range())) : 0;
  model_on_ = true;
  if (params_.tangential_law == kPaperLaw) {
    // The spring of each contact becomes its slip length, |xi|, so that the force's magnitude carries on; the
    // force of the last step, k_t xi, starts the law's energy accounting (docs/physics.md, "Model choices"),
    // with no dashpot force (the settled column is at rest).
    std::vector<double>& xi = pairs_.spring_mut();
    std::vector<double> ft(2 * xi.size(), 0.0);
    for (std::size_t q = 0; q < xi.size(); ++q) ft[2 * q] = params_.kt() * xi[q], xi[q] = std::fabs(xi[q]);
    pairs_.set_last_force(std::move(ft));
  }
}

void Simulation::start_collapse() {
  p_.x0 = p_.x, p_.z0 = p_.z;
  time_ = 0, steps_ = 0;
  const bool after_rest = phase_ == Phase::Resting;  // its bonds broken while resting stay counted
  phase_ = Phase::Collapsing;
  p_.reset_prediction();
  compute_forces();
  e_dissipated_ = e_broken_ = 0;  // the budget starts here: the force call above does not count
  if (!after_rest) bonds_broken_ = 0;
  e_ref_ = energy().total();
  // (a hand-made scene with no column has L0 = H0 = 0: the rule then skips the front and height)
  stop_ = StopRule(params_, column_.tau_ff > 0 ? column_.tau_ff : 1.0, column_.L0, column_.H0);
  stop_.set_corner(corner_grains());
  ended_by_ = StopReason::None;
  next_obs_.clear();
}

double Simulation::interaction_range() const {
  return (phase_ == Phase::Settling || params_.bo <= 0.0) ? 0.0 : params_.bond_range();
}

}  // namespace talus
