// The bristle friction model of the tool tip (sim/tip_friction.hpp) on its
// own: it sticks below μ f_n, slides at exactly μ f_n, never exceeds it,
// stays in the tangent plane and lets go when the contact does.
#include "sim/tip_friction.hpp"

#include <gtest/gtest.h>

namespace tandem::sim {
namespace {

const Eigen::Vector3d kNormal(1.0, 0.0, 0.0);

TEST(TipFriction, SticksBelowTheConeAsASpring) {
  TipFriction f(BristleParams{0.4, 1e4, 0.0});
  // 0.1 mm of tangential travel at 10 N: the spring's 1 N is inside μ f_n = 4 N.
  Eigen::Vector3d force;
  for (int k = 0; k < 100; ++k) force = f.update(10.0, kNormal, Eigen::Vector3d(0, 1e-3, 0), 1e-3);
  EXPECT_FALSE(f.sliding());
  EXPECT_NEAR(force.y(), -1.0, 1e-9);
  EXPECT_NEAR(force.x(), 0.0, 1e-12);
}

TEST(TipFriction, SlidesAtMuTimesTheNormalForceAgainstTheMotion) {
  TipFriction f(BristleParams{0.4, 1e4, 100.0});
  const Eigen::Vector3d v(0.3, 0.25, -0.1);  // with a normal component, which friction ignores
  Eigen::Vector3d force;
  for (int k = 0; k < 200; ++k) force = f.update(10.0, kNormal, v, 5e-4);
  EXPECT_TRUE(f.sliding());
  EXPECT_NEAR(force.norm(), 4.0, 1e-9);
  EXPECT_NEAR(force.dot(kNormal), 0.0, 1e-12);
  const Eigen::Vector3d v_t(0.0, 0.25, -0.1);
  EXPECT_NEAR(force.normalized().dot(-v_t.normalized()), 1.0, 1e-9);
}

TEST(TipFriction, NeverExceedsTheConeEvenWithDamping) {
  TipFriction f(BristleParams{0.3, 1e5, 1e4});
  for (int k = 0; k < 1000; ++k) {
    const double s = (k % 7) - 3.0;
    const double f_n = 5.0 + (k % 5);
    const Eigen::Vector3d force = f.update(f_n, kNormal, Eigen::Vector3d(0.0, 0.01 * s, -0.02 * s), 5e-4);
    EXPECT_LE(force.norm(), 0.3 * f_n + 1e-9) << k;
  }
}

TEST(TipFriction, LetsGoWithTheContactAndStartsAgainUnloaded) {
  TipFriction f(BristleParams{0.4, 1e4, 0.0});
  for (int k = 0; k < 100; ++k) (void)f.update(10.0, kNormal, Eigen::Vector3d(0, 1e-2, 0), 1e-3);
  EXPECT_TRUE(f.update(0.0, kNormal, Eigen::Vector3d(0, 1e-2, 0), 1e-3).isZero());
  // Back in contact at rest: no memory of the old deflection.
  EXPECT_TRUE(f.update(10.0, kNormal, Eigen::Vector3d::Zero(), 1e-3).isZero());
  EXPECT_FALSE(f.sliding());
}

TEST(TipFriction, ZeroMuIsFrictionless) {
  TipFriction f(BristleParams{0.0, 1e4, 100.0});
  EXPECT_TRUE(f.update(10.0, kNormal, Eigen::Vector3d(0, 1, 0), 1e-3).isZero());
}

}  // namespace
}  // namespace tandem::sim
