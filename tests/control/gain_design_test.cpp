#include "control/gain_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::control {
namespace {

TEST(GainDesign, TheoryDefaults) {
  // THEORY.md 4.1: ω_n = 20 rad/s, ζ = 1 -> k_p = 400, k_v = 40.
  const PdGains g = design_pd(20.0, 1.0);
  EXPECT_DOUBLE_EQ(g.kp_1_s2, 400.0);
  EXPECT_DOUBLE_EQ(g.kv_1_s, 40.0);
}

TEST(GainDesign, CriticalDampingGivesDoubleRoot) {
  // s² + k_v s + k_p has discriminant k_v² - 4 k_p = 0 for ζ = 1.
  for (double w : {1.0, 5.0, 37.5}) {
    const PdGains g = design_pd(w, 1.0);
    EXPECT_NEAR(g.kv_1_s * g.kv_1_s - 4.0 * g.kp_1_s2, 0.0, 1e-9 * g.kp_1_s2);
  }
}

}  // namespace
}  // namespace tandem::control
