// The two fits recover known parameters from synthetic data, their standard errors match the
// scatter of repeated fits, and degenerate input is refused with a clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/fits.hpp"
#include "engine/params.hpp"

namespace talus {
namespace {

// A tiny 64-bit LCG (Knuth's MMIX constants) so that the noise is the same on every platform.
struct Lcg {
  uint64_t state;
  explicit Lcg(uint64_t seed) : state(seed * 2 + 1) {}
  double uniform() {  // [0, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  }
  double centred() { return 2.0 * uniform() - 1.0; }  // [-1, 1): variance 1/3
};

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument thrown)";
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double e : v) s += e;
  return s / static_cast<double>(v.size());
}
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double e : v) s += (e - m) * (e - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

TEST(PowerLawFit, ExactDataGivesExactParameters) {
  const std::vector<double> x{0.5, 1, 2, 4, 8};
  std::vector<double> y;
  for (double e : x) y.push_back(3.6 * std::pow(e, 0.7));
  const PowerLawFit f = fit_power_law(x, y);
  EXPECT_NEAR(f.prefactor, 3.6, 1e-12);
  EXPECT_NEAR(f.exponent, 0.7, 1e-12);
  EXPECT_LT(f.residual, 1e-24);
  EXPECT_NEAR(f(10.0), 3.6 * std::pow(10.0, 0.7), 1e-10);
}

TEST(RunoutLawFit, RecoversThePapersTwoLawsFromNoisyData) {
  // eta = 2.5 a (a <= 3) and 3.6 a^0.7 (a >= 3), times exp(0.05 u), u uniform in [-1, 1).
  Lcg rng(7);
  std::vector<double> a, eta;
  for (double e : {0.4, 0.6, 0.8, 1.0, 1.3, 1.6, 2.0, 2.4, 2.8, 3.5, 4.5, 6.0, 8.0, 11.0, 16.0, 22.0}) {
    a.push_back(e);
    eta.push_back((e <= 3 ? 2.5 * e : 3.6 * std::pow(e, 0.7)) * std::exp(0.05 * rng.centred()));
  }
  const RunoutLawFit f = fit_runout_law(a, eta);
  EXPECT_EQ(f.low.points, 9);
  EXPECT_EQ(f.high.points, 7);
  // Within 3 standard errors, and the errors are small but not zero.
  EXPECT_NEAR(f.low.exponent, 1.0, 3 * f.low.exponent_se);
  EXPECT_NEAR(f.low.prefactor, 2.5, 3 * f.low.prefactor_se);
  EXPECT_NEAR(f.high.exponent, 0.7, 3 * f.high.exponent_se);
  EXPECT_NEAR(f.high.prefactor, 3.6, 3 * f.high.prefactor_se);
  EXPECT_GT(f.low.exponent_se, 1e-3);
  EXPECT_LT(f.low.exponent_se, 0.1);
  EXPECT_GT(f.high.prefactor_se, 1e-3);
  EXPECT_LT(f.high.prefactor_se, 0.5);
}

TEST(PowerLawFit, StandardErrorsMatchTheScatterOfRepeatedFits) {
  // 400 data sets with independent noise: the reported standard error of the exponent must agree
  // with the observed spread of the fitted exponents (within 15%).
  const std::vector<double> x{0.5, 0.8, 1.2, 1.7, 2.3, 3.0, 4.0, 5.5, 7.0, 9.0};
  std::vector<double> exponents, reported;
  Lcg rng(11);
  for (int rep = 0; rep < 400; ++rep) {
    std::vector<double> y;
    for (double e : x) y.push_back(2.0 * std::pow(e, 1.3) * std::exp(0.1 * rng.centred()));
    const PowerLawFit f = fit_power_law(x, y);
    exponents.push_back(f.exponent);
    reported.push_back(f.exponent_se);
  }
  EXPECT_NEAR(mean(exponents), 1.3, 0.01);
  EXPECT_NEAR(mean(reported) / stddev(exponents), 1.0, 0.15);
}

TEST(PowerLawFit, WeightsShiftTheFitTowardsTrustedPoints) {
  // Four points on y = x and an outlier at x = 4; a tiny weight on the outlier recovers y = x.
  const std::vector<double> x{1, 2, 3, 4, 5}, y{1, 2, 3, 8, 5};
  const PowerLawFit plain = fit_power_law(x, y);
  const PowerLawFit weighted = fit_power_law(x, y, std::vector<double>{1, 1, 1, 1e-12, 1});
  EXPECT_GT(std::abs(plain.exponent - 1.0), 0.05);
  EXPECT_NEAR(weighted.exponent, 1.0, 1e-9);
  EXPECT_NEAR(weighted.prefactor, 1.0, 1e-9);
}

TEST(PowerLawFit, RefusesDegenerateInput) {
  EXPECT_NE(message_of([] { fit_power_law(std::vector<double>{1.0}, std::vector<double>{2.0}); })
                .find("at least 2 points"),
            std::string::npos);
  EXPECT_NE(message_of([] { fit_power_law(std::vector<double>{2, 2, 2}, std::vector<double>{1, 2, 3}); })
                .find("all x are equal"),
            std::string::npos);
  EXPECT_NE(message_of([] { fit_power_law(std::vector<double>{1, 2}, std::vector<double>{1, -2}); }).find("not > 0"),
            std::string::npos);
  // A branch of the runout law with too few points names the branch.
  EXPECT_NE(message_of([] { fit_runout_law(std::vector<double>{1, 2, 5}, std::vector<double>{2.5, 5, 11}); })
                .find("a >= 3"),
            std::string::npos);
}

TEST(PowerLawFit, TwoPointsFitExactlyWithUndefinedErrors) {
  const PowerLawFit f = fit_power_law(std::vector<double>{1, 4}, std::vector<double>{2, 16});
  EXPECT_NEAR(f.exponent, 1.5, 1e-12);
  EXPECT_NEAR(f.prefactor, 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(f.exponent_se));
}

std::vector<double> phi_grid() {
  std::vector<double> phi;
  for (int i = 0; i <= 24; ++i) phi.push_back(0.04 * i);  // 0 .. 0.96, includes Phi = 0
  phi.push_back(1.0);
  return phi;
}

TEST(FragmentationLawFit, ExactDataGivesExactParameters) {
  const std::vector<double> phi = phi_grid();
  std::vector<double> ratio;
  for (double p : phi) ratio.push_back(0.4 + 0.6 * std::pow(p, 3.2));
  const FragmentationLawFit f = fit_fragmentation_law(phi, ratio);
  EXPECT_NEAR(f.alpha, 0.4, 1e-8);
  EXPECT_NEAR(f.beta, 0.6, 1e-8);
  EXPECT_NEAR(f.gamma, 3.2, 1e-7);
  EXPECT_LT(f.rms, 1e-9);
  EXPECT_NEAR(f(0.5), fragmentation_law_paper(0.5), 1e-8);
}

TEST(FragmentationLawFit, RecoversParametersFromNoisyDataWithSensibleErrors) {
  const std::vector<double> phi = phi_grid();
  std::vector<double> alphas, betas, gammas, alpha_se, gamma_se;
  Lcg rng(3);
  for (int rep = 0; rep < 300; ++rep) {
    std::vector<double> ratio;
    for (double p : phi) ratio.push_back(0.4 + 0.6 * std::pow(p, 3.2) + 0.02 * rng.centred());
    const FragmentationLawFit f = fit_fragmentation_law(phi, ratio);
    if (rep == 0) {  // one fit: within 3 standard errors of the truth; rms about 0.02/sqrt(3)
      EXPECT_NEAR(f.alpha, 0.4, 3 * f.alpha_se);
      EXPECT_NEAR(f.beta, 0.6, 3 * f.beta_se);
      EXPECT_NEAR(f.gamma, 3.2, 3 * f.gamma_se);
      EXPECT_NEAR(f.rms, 0.02 / std::sqrt(3.0), 0.004);
      EXPECT_EQ(f.points, 26);
    }
    alphas.push_back(f.alpha), betas.push_back(f.beta), gammas.push_back(f.gamma);
    alpha_se.push_back(f.alpha_se), gamma_se.push_back(f.gamma_se);
  }
  EXPECT_NEAR(mean(alphas), 0.4, 0.005);
  EXPECT_NEAR(mean(betas), 0.6, 0.01);
  EXPECT_NEAR(mean(gammas), 3.2, 0.1);
  // Reported errors match the spread of the estimates (linearised errors: within 25%).
  EXPECT_NEAR(mean(alpha_se) / stddev(alphas), 1.0, 0.25);
  EXPECT_NEAR(mean(gamma_se) / stddev(gammas), 1.0, 0.25);
}

TEST(FragmentationLawFit, RefusesDegenerateInput) {
  EXPECT_NE(message_of([] {
              fit_fragmentation_law(std::vector<double>{0.2, 0.5}, std::vector<double>{0.4, 0.5});
            }).find("at least 3 points"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              fit_fragmentation_law(std::vector<double>{0.5, 0.5, 0.5, 0.5}, std::vector<double>{0.4, 0.5, 0.6, 0.5});
            }).find("all phi are equal"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              fit_fragmentation_law(std::vector<double>{0.2, 0.2, 0.8, 0.8}, std::vector<double>{0.4, 0.5, 0.8, 0.9});
            }).find("only 2 distinct"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              fit_fragmentation_law(std::vector<double>{0.2, NAN, 0.8}, std::vector<double>{0.4, 0.5, 0.8});
            }).find("outside [0, 1]"),
            std::string::npos);
}

TEST(PaperLaws, Values) {
  EXPECT_DOUBLE_EQ(eta0_paper(2.0), 5.0);
  EXPECT_DOUBLE_EQ(eta0_paper(3.0), 7.5);  // a = 3 takes the first branch (the second gives 7.46)
  EXPECT_DOUBLE_EQ(eta0_paper(4.0), 3.6 * std::pow(4.0, 0.7));
  EXPECT_DOUBLE_EQ(fragmentation_law_paper(1.0), 1.0);
  EXPECT_DOUBLE_EQ(fragmentation_law_paper(0.0), 0.4);
}

}  // namespace
}  // namespace talus
