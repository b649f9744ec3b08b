// The two empirical laws of the paper, fitted to a study's runs with their uncertainties:
//   (a) eta0(a): two power laws eta0 = k a^n split at a = 3 (paper eq. 8: 2.5 a for a <= 3 and
//       3.6 a^0.7 for a >= 3), fitted as the straight line ln eta = ln k + n ln a by (weighted)
//       linear least squares;
//   (b) eta/eta0 = alpha + beta Phi^gamma (paper eq. 10: 0.4, 0.6, 3.2), by non-linear least
//       squares with Eigen's Levenberg-Marquardt.
// Standard errors come from the covariance s^2 (J^T W J)^-1 with s^2 = (weighted) residual sum of
// squares / (points - parameters): the scatter of the data sets the error scale. With as many
// points as parameters s^2 is undefined and the standard errors are NaN. Degenerate input (too few
// points, all x equal, x or y outside the law's domain, NaN) throws std::invalid_argument.
#pragma once
#include <cstdint>
#include <span>

namespace talus {

struct PowerLawFit {          // y = prefactor * x^exponent
  double prefactor = 0, prefactor_se = 0;  // k and its standard error (k * se(ln k), delta method)
  double exponent = 0, exponent_se = 0;    // n and its standard error
  double log_prefactor = 0, log_prefactor_se = 0;  // ln k, the fitted intercept, and its error
  double residual = 0;        // weighted sum of squared residuals of ln y
  int64_t points = 0;
  double operator()(double x) const;
};

// Fits ln y = ln k + n ln x. `weights` (optional, same length, > 0) weigh the squared residuals of
// ln y, e.g. 1/var(ln y); empty means ordinary least squares. Needs >= 2 points, two distinct x,
// x > 0 and y > 0.
PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y,
                          std::span<const double> weights = {});

struct RunoutLawFit {          // eta0(a), two power laws split at `split`
  double split = 3.0;
  PowerLawFit low;             // fitted on the points with a <= split
  PowerLawFit high;            // fitted on the points with a >= split (a point at the split is in both)
  double operator()(double a) const { return a <= split ? low(a) : high(a); }
};
RunoutLawFit fit_runout_law(std::span<const double> a, std::span<const double> eta, double split = 3.0,
                            std::span<const double> weights = {});

struct FragmentationLawFit {  // eta/eta0 = alpha + beta * Phi^gamma
  double alpha = 0, alpha_se = 0;
  double beta = 0, beta_se = 0;
  double gamma = 0, gamma_se = 0;
  double residual = 0;         // sum of squared residuals of eta/eta0
  double rms = 0;              // sqrt(residual / points)
  int64_t points = 0;
  int status = 0;              // Eigen::LevenbergMarquardtSpace::Status of the accepted solution
  int64_t evaluations = 0;     // function evaluations of the accepted solution
  double operator()(double phi) const;
};
// Needs >= 3 points, >= 3 distinct Phi (a 3-parameter curve through 2 abscissae is not
// determined), 0 <= Phi <= 1 and finite ratios. Several starting exponents are tried (the
// linear problem in alpha, beta is solved exactly for each) and the best solution is kept, so the
// result does not hinge on one initial guess. Throws std::runtime_error if no start converges.
FragmentationLawFit fit_fragmentation_law(std::span<const double> phi, std::span<const double> ratio);

// The paper's law eq. 10, for comparison and plots. Its eq. 8, eta0(a), is eta0_paper in
// engine/params.hpp: the engine sizes the floor with it.
double fragmentation_law_paper(double phi);      // eta/eta0 = 0.4 + 0.6 Phi^3.2

}  // namespace talus
