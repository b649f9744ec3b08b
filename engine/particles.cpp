#include "particles.hpp"

namespace talus {

namespace {
constexpr double kPi = 3.14159265358979323846;

template <class T>
void permute_slots(std::vector<T>& v, const std::vector<int32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}

// Applies f to every per-particle array, so that add/compact/permute can never miss one.
template <class P, class F>
void for_each_array(P& p, F&& f) {
  f(p.x), f(p.z), f(p.vx), f(p.vz), f(p.theta), f(p.omega);
  f(p.fx), f(p.fz), f(p.torque);
  f(p.vx_pred), f(p.vz_pred);
  f(p.radius), f(p.mass), f(p.inv_mass), f(p.inv_inertia);
  f(p.x0), f(p.z0);
  f(p.kind), f(p.id);
}
}  // namespace

void Particles::add(double xpos, double zpos, double r, double rho, Kind k) {
  const double m = 4.0 / 3.0 * kPi * r * r * r * rho;
  const bool mob = k == Kind::Mobile;
  const auto next_id = static_cast<int32_t>(id.size());
  x.push_back(xpos), z.push_back(zpos), vx.push_back(0), vz.push_back(0);
  theta.push_back(0), omega.push_back(0), fx.push_back(0), fz.push_back(0), torque.push_back(0);
  vx_pred.push_back(0), vz_pred.push_back(0);
  radius.push_back(r), mass.push_back(m);
  inv_mass.push_back(mob ? 1.0 / m : 0.0);
  inv_inertia.push_back(mob ? 1.0 / (0.4 * m * r * r) : 0.0);
  x0.push_back(xpos), z0.push_back(zpos);
  kind.push_back(k), id.push_back(next_id);
}

void Particles::compact(const std::vector<uint8_t>& keep) {
  for_each_array(*this, [&](auto& v) { keep_slots(v, keep); });
}

void Particles::permute(const std::vector<int32_t>& order) {
  // Every allocation first: past them nothing throws, so a failed permute leaves every array as it was.
  std::vector<double> td(order.size());
  std::vector<Kind> tk(order.size());
  std::vector<int32_t> ti(order.size());
  for_each_array(*this, [&](auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, double>)
      permute_slots(v, order, td);
    else if constexpr (std::is_same_v<T, Kind>)
      permute_slots(v, order, tk);
    else
      permute_slots(v, order, ti);
  });
}

}  // namespace talus
