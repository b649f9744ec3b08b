// The derived constants of docs/physics.md ("Contact law") against their closed forms (paper, Table 3 and A4/A6).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/params.hpp"

using namespace talus;

TEST(Params, PaperDefaults) {
  const Params p;
  EXPECT_NEAR(p.m0(), 1308.997, 1e-3);                 // 4/3 pi 0.5^3 2500
  EXPECT_NEAR(p.gamma(), 1.78e6, 0.01e6);              // Table 3: 1.8e6 N s/m
  EXPECT_NEAR(p.tau_c(), 1.1729e-3, 1e-6);             // A4
  const double b = p.beta();
  EXPECT_NEAR(std::exp(-M_PI * b / std::sqrt(1 - b * b)), 0.45, 1e-12);  // A6 gives back e
  EXPECT_NEAR(p.kt() / p.kn, 2.0 / 7.0, 1e-15);
  EXPECT_EQ(p.check(), "");
}

TEST(Params, TableCoversAndChecks) {
  Params p;
  const ParamInfo* bo = find_param("bo");
  ASSERT_NE(bo, nullptr);
  EXPECT_NE(bo->check(-1).find("outside its range"), std::string::npos);
  EXPECT_EQ(bo->check(30), "");
  EXPECT_NE(find_param("particles")->check(10.5).find("integer"), std::string::npos);
  EXPECT_NE(find_param("a")->check(0).find("outside"), std::string::npos);
  find_param("kn")->set(p, 1e9);
  EXPECT_EQ(p.kn, 1e9);
  EXPECT_EQ(find_param("nonsense"), nullptr);
}

TEST(Params, BondNumberPastTheOverlapEdgeIsRefused) {
  // A bond pulls its grains together until kn * overlap = C = Bo m0 g; the guard's limit is
  // max_overlap_ratio R0, so Bo_max = 0.1 R0 kn / (m0 g) = 0.1 * 0.5 * kn / (1309 * 9.81): 3894 at kn = 1e9.
  Params p;
  p.kn = 1e9;
  const double bo_max = p.max_overlap_ratio * p.radius * p.kn / (p.m0() * p.gravity);
  EXPECT_NEAR(bo_max, 3894, 1);
  p.bo = 0.99 * bo_max;
  EXPECT_EQ(p.check(), "");
  p.bo = 1.01 * bo_max;
  const std::string why = p.check();
  EXPECT_EQ(why.rfind("bo ", 0), 0u) << why;  // starts with the key, so campaigns point at the bo line
  EXPECT_NE(why.find("kn"), std::string::npos) << why;
  EXPECT_NE(why.find("lower bo below 3894"), std::string::npos) << why;
  p.kn = 1e10;  // ten times stiffer: the same Bo is fine
  EXPECT_EQ(p.check(), "");
}

TEST(Params, SettleSignatureIgnoresBondNumberOnly) {
  Params a, b;
  b.bo = 50;
  b.max_tff = 10;
  EXPECT_EQ(settle_signature(a), settle_signature(b));
  EXPECT_NE(canonical_text(a), canonical_text(b));
  b.seed = 2;
  EXPECT_NE(settle_signature(a), settle_signature(b));
}
