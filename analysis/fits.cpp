#include "analysis/fits.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool all_equal(std::span<const double> v) {
  for (double e : v)
    if (e != v[0]) return false;
  return true;
}

std::size_t distinct_count(std::span<const double> v) {
  std::vector<double> u(v.begin(), v.end());
  std::sort(u.begin(), u.end());
  return static_cast<std::size_t>(std::unique(u.begin(), u.end()) - u.begin());
}

// The covariance s^2 (J^T W J)^-1 of a least-squares fit, NaN where it is undefined (no degree of
// freedom left, or a singular normal matrix).
Eigen::MatrixXd covariance(const Eigen::MatrixXd& JtWJ, double residual, Eigen::Index points) {
  const Eigen::Index p = JtWJ.rows();
  Eigen::MatrixXd nan = Eigen::MatrixXd::Constant(p, p, kNaN);
  if (points <= p) return nan;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtWJ);
  if (!lu.isInvertible()) return nan;
  return residual / static_cast<double>(points - p) * lu.inverse();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// (a) power laws

double PowerLawFit::operator()(double x) const { return prefactor * std::pow(x, exponent); }

PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y, std::span<const double> weights) {
  require(x.size() == y.size(), "fit_power_law: x and y differ in length (" + std::to_string(x.size()) + " vs " +
                                    std::to_string(y.size()) + ")");
  require(weights.empty() || weights.size() == x.size(), "fit_power_law: weights and x differ in length");
  require(x.size() >= 2, "fit_power_law: needs at least 2 points for 2 parameters (prefactor, exponent), got " +
                             std::to_string(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    require(std::isfinite(x[i]) && x[i] > 0, "fit_power_law: x[" + std::to_string(i) + "] = " + std::to_string(x[i]) +
                                                 " is not > 0 (a power law is fitted in log space)");
    require(std::isfinite(y[i]) && y[i] > 0, "fit_power_law: y[" + std::to_string(i) + "] = " + std::to_string(y[i]) +
                                                 " is not > 0 (a power law is fitted in log space)");
    require(weights.empty() || (std::isfinite(weights[i]) && weights[i] > 0),
            "fit_power_law: weights must be finite and > 0");
  }
  require(!all_equal(x), "fit_power_law: all x are equal, so the exponent is undetermined");

  const Eigen::Index m = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd X(m, 2);
  Eigen::VectorXd Y(m), W(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    X(i, 0) = 1.0;
    X(i, 1) = std::log(x[i]);
    Y(i) = std::log(y[i]);
    W(i) = weights.empty() ? 1.0 : weights[i];
  }
  // Weighted least squares as ordinary least squares on rows scaled by sqrt(w); QR, not the
  // normal equations, for accuracy.
  const Eigen::VectorXd sw = W.cwiseSqrt();
  const Eigen::MatrixXd Xw = sw.asDiagonal() * X;
  const Eigen::VectorXd Yw = sw.asDiagonal() * Y;
  const Eigen::Vector2d b = Xw.colPivHouseholderQr().solve(Yw);
  const double residual = (Yw - Xw * b).squaredNorm();
  const Eigen::MatrixXd cov = covariance(Xw.transpose() * Xw, residual, m);

  PowerLawFit f;
  f.log_prefactor = b(0);
  f.log_prefactor_se = std::sqrt(cov(0, 0));
  f.prefactor = std::exp(b(0));
  f.prefactor_se = f.prefactor * f.log_prefactor_se;
  f.exponent = b(1);
  f.exponent_se = std::sqrt(cov(1, 1));
  f.residual = residual;
  f.points = m;
  return f;
}

RunoutLawFit fit_runout_law(std::span<const double> a, std::span<const double> eta, double split,
                            std::span<const double> weights) {
  require(a.size() == eta.size(), "fit_runout_law: a and eta differ in length");
  require(weights.empty() || weights.size() == a.size(), "fit_runout_law: weights and a differ in length");
  std::vector<double> la, le, lw, ha, he, hw;
  for (std::size_t i = 0; i < a.size(); ++i) {
    require(!std::isnan(a[i]), "fit_runout_law: a[" + std::to_string(i) + "] is NaN");
    const double w = weights.empty() ? 1.0 : weights[i];
    if (a[i] <= split) la.push_back(a[i]), le.push_back(eta[i]), lw.push_back(w);
    if (a[i] >= split) ha.push_back(a[i]), he.push_back(eta[i]), hw.push_back(w);
  }
  RunoutLawFit f;
  f.split = split;
  try {
    f.low = fit_power_law(la, le, weights.empty() ? std::span<const double>{} : std::span<const double>(lw));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("fit_runout_law, branch a <= ") + std::to_string(split) + ": " + e.what());
  }
  try {
    f.high = fit_power_law(ha, he, weights.empty() ? std::span<const double>{} : std::span<const double>(hw));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("fit_runout_law, branch a >= ") + std::to_string(split) + ": " + e.what());
  }
  return f;
}

// ---------------------------------------------------------------------------------------------
// (b) eta/eta0 = alpha + beta Phi^gamma

namespace {

// Phi^gamma and its derivative in gamma, with the limits at Phi = 0 (gamma > 0): 0 and 0.
struct PowerTerm {
  double value, d_gamma;
};
PowerTerm power_term(double phi, double gamma) {
  if (phi == 0) return {0.0, 0.0};
  const double v = std::pow(phi, gamma);
  return {v, v * std::log(phi)};
}

// The functor Eigen's Levenberg-Marquardt expects: residuals r_i = model(Phi_i) - ratio_i and
// their analytic Jacobian.
struct FragmentationResiduals {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  std::span<const double> phi, ratio;
  bool has_zero_phi = false;

  int inputs() const { return 3; }
  int values() const { return static_cast<int>(phi.size()); }

  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    if (has_zero_phi && !(p(2) > 0)) return -1;  // 0^gamma diverges: refuse the step
    for (std::size_t i = 0; i < phi.size(); ++i)
      r(static_cast<Eigen::Index>(i)) = p(0) + p(1) * power_term(phi[i], p(2)).value - ratio[i];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& J) const {
    if (has_zero_phi && !(p(2) > 0)) return -1;
    for (std::size_t i = 0; i < phi.size(); ++i) {
      const PowerTerm t = power_term(phi[i], p(2));
      const auto k = static_cast<Eigen::Index>(i);
      J(k, 0) = 1.0;
      J(k, 1) = t.value;
      J(k, 2) = p(1) * t.d_gamma;
    }
    return 0;
  }
};

}  // namespace

double FragmentationLawFit::operator()(double phi) const { return alpha + beta * power_term(phi, gamma).value; }

FragmentationLawFit fit_fragmentation_law(std::span<const double> phi, std::span<const double> ratio) {
  require(phi.size() == ratio.size(), "fit_fragmentation_law: phi and ratio differ in length (" +
                                          std::to_string(phi.size()) + " vs " + std::to_string(ratio.size()) + ")");
  require(phi.size() >= 3, "fit_fragmentation_law: needs at least 3 points for 3 parameters (alpha, beta, gamma), got " +
                               std::to_string(phi.size()));
  bool has_zero = false;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    require(std::isfinite(phi[i]) && phi[i] >= 0 && phi[i] <= 1,
            "fit_fragmentation_law: phi[" + std::to_string(i) + "] = " + std::to_string(phi[i]) +
                " is outside [0, 1] (runs with no displaced particle have Phi = NaN: leave them out)");
    require(std::isfinite(ratio[i]), "fit_fragmentation_law: ratio[" + std::to_string(i) + "] is not finite");
    has_zero = has_zero || phi[i] == 0;
  }
  require(!all_equal(phi), "fit_fragmentation_law: all phi are equal, so beta and gamma are undetermined");
  require(distinct_count(phi) >= 3,
          "fit_fragmentation_law: phi takes only 2 distinct values; 3 are needed to determine alpha, beta, gamma");

  FragmentationResiduals fn{phi, ratio, has_zero};
  const Eigen::Index m = static_cast<Eigen::Index>(phi.size());

  FragmentationLawFit best;
  bool found = false;
  double best_residual = std::numeric_limits<double>::infinity();
  for (double gamma0 : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    // For a fixed gamma the model is linear in (alpha, beta): solve that exactly as the start.
    Eigen::MatrixXd A(m, 2);
    Eigen::VectorXd y(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      A(i, 0) = 1.0;
      A(i, 1) = power_term(phi[static_cast<std::size_t>(i)], gamma0).value;
      y(i) = ratio[static_cast<std::size_t>(i)];
    }
    const Eigen::Vector2d ab = A.colPivHouseholderQr().solve(y);
    Eigen::VectorXd p(3);
    p << ab(0), ab(1), gamma0;

    Eigen::LevenbergMarquardt<FragmentationResiduals, double> lm(fn);
    lm.parameters.ftol = 1e-14;
    lm.parameters.xtol = 1e-14;
    lm.parameters.maxfev = 2000;
    const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(p);
    if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters ||
        status == Eigen::LevenbergMarquardtSpace::UserAsked || !p.allFinite())
      continue;
    Eigen::VectorXd r(m);
    if (fn(p, r) != 0) continue;
    const double residual = r.squaredNorm();
    if (residual < best_residual) {
      best_residual = residual;
      found = true;
      Eigen::MatrixXd J(m, 3);
      fn.df(p, J);
      const Eigen::MatrixXd cov = covariance(J.transpose() * J, residual, m);
      best.alpha = p(0);
      best.beta = p(1);
      best.gamma = p(2);
      best.alpha_se = std::sqrt(cov(0, 0));
      best.beta_se = std::sqrt(cov(1, 1));
      best.gamma_se = std::sqrt(cov(2, 2));
      best.residual = residual;
      best.rms = std::sqrt(residual / static_cast<double>(m));
      best.points = m;
      best.status = static_cast<int>(status);
      best.evaluations = lm.nfev;
    }
  }
  if (!found) throw std::runtime_error("fit_fragmentation_law: Levenberg-Marquardt did not converge from any start");
  return best;
}

// ---------------------------------------------------------------------------------------------

double fragmentation_law_paper(double phi) { return 0.4 + 0.6 * std::pow(phi, 3.2); }

}  // namespace talus
