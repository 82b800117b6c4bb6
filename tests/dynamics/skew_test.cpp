#include "dynamics/spatial/skew.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace tandem::dynamics {
namespace {

TEST(Skew, MatchesCrossProduct) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng));
    const Vec3 b(u(rng), u(rng), u(rng));
    EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-14);
    EXPECT_LT((skew(a) + skew(a).transpose()).norm(), 1e-15);
    EXPECT_LT((unskew(skew(a)) - a).norm(), 1e-15);
  }
}

}  // namespace
}  // namespace tandem::dynamics
