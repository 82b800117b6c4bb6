// The force integral and the friction feed-forward of
// control/contact_compensation.hpp on their own: a wipe on a board whose
// normal is world x (force axis), sliding in y–z (motion axes).
#include "control/contact_compensation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::control {
namespace {

Mat6 board_motion_axes() {
  return motion_selection(Mat3::Identity(), (Vec6() << 1, 1, 1, 0, 1, 1).finished());
}
Vec6 linear(double x, double y, double z) {
  return (Vec6() << 0, 0, 0, x, y, z).finished();
}

TEST(ForceIntegral, IntegratesOnlyTheForceAxesInContact) {
  const Mat6 Om = board_motion_axes();
  const Mat6 Ob = Mat6::Identity() - Om;
  ForceIntegral fi;
  // In contact at 9 N for 10 N desired, with a tangential reading it must ignore.
  for (int k = 0; k < 100; ++k) (void)fi.update(linear(10, 0, 0), linear(9, 3, 0), Ob, 10.0, 1e-3);
  EXPECT_NEAR(fi.value()(3), 10.0 * 1e-3 * 100 * 1.0, 1e-9);
  EXPECT_EQ(fi.value()(4), 0.0);
  EXPECT_TRUE(fi.value().head<3>().isZero());
}

TEST(ForceIntegral, DoesNotWindUpInFreeSpaceAndIsClamped) {
  const Mat6 Ob = Mat6::Identity() - board_motion_axes();
  ForceIntegral fi;
  // Approaching: nothing sensed (below a fifth of f_d): no integration.
  for (int k = 0; k < 1000; ++k) (void)fi.update(linear(10, 0, 0), linear(1.5, 0, 0), Ob, 10.0, 1e-3);
  EXPECT_TRUE(fi.value().isZero());
  // In contact with a large error for long: at most half of |f_d|.
  for (int k = 0; k < 100000; ++k) (void)fi.update(linear(10, 0, 0), linear(2.5, 0, 0), Ob, 10.0, 1e-3);
  EXPECT_NEAR(fi.value()(3), 5.0, 1e-12);
  // Lifted off: it fades (time constant 0.1 s) instead of waiting for the next contact.
  for (int k = 0; k < 1000; ++k) (void)fi.update(linear(10, 0, 0), linear(0, 0, 0), Ob, 10.0, 1e-3);
  EXPECT_LT(fi.value().norm(), 0.01);
  // K_fi = 0 switches it off at once.
  for (int k = 0; k < 100; ++k) (void)fi.update(linear(10, 0, 0), linear(2.5, 0, 0), Ob, 10.0, 1e-3);
  EXPECT_TRUE(fi.update(linear(10, 0, 0), linear(9, 0, 0), Ob, 0.0, 1e-3).isZero());
}

TEST(FrictionFeedForward, EstimatesMuWhileSlidingAndPushesAlongTheDesiredMotion) {
  const Mat6 Om = board_motion_axes();
  FrictionFeedForward ff;
  // Sliding along +y at 0.2 m/s, 10 N normal, 4 N friction reading.
  const Vec6 sensed = linear(10, 4, 0);
  for (int k = 0; k < 3000; ++k)
    (void)ff.update(linear(10, 0, 0), sensed, linear(0, 0.2, 0), linear(0, 0.2, 0), Om, 1.0, 1e-3);
  EXPECT_NEAR(ff.mu_hat(), 0.4, 1e-4);
  // Fed forward along the desired direction, μ̂ f_d (nearly: v_d ≫ 1 cm/s).
  const Vec6 F = ff.value();
  EXPECT_NEAR(F(4), 4.0 * 0.2 / std::hypot(0.2, FrictionFeedForward::kSlideSpeed_m_s), 1e-3);
  EXPECT_NEAR(F(3), 0.0, 1e-12);
  EXPECT_TRUE(F.head<3>().isZero());
  // A reversal: zero at v_d = 0, the other way after.
  EXPECT_TRUE(ff.update(linear(10, 0, 0), sensed, linear(0, 0.2, 0), Vec6::Zero(), Om, 1.0, 1e-3).isZero());
  EXPECT_LT(ff.update(linear(10, 0, 0), sensed, linear(0, 0.2, 0), linear(0, -0.2, 0), Om, 1.0, 1e-3)(4),
            -3.5);
  // Half of it with fraction 0.5, none with 0.
  EXPECT_NEAR(ff.update(linear(10, 0, 0), sensed, linear(0, 0.2, 0), linear(0, 0.2, 0), Om, 0.5, 1e-3)(4),
              0.5 * F(4), 1e-3);
  EXPECT_TRUE(
      ff.update(linear(10, 0, 0), sensed, linear(0, 0.2, 0), linear(0, 0.2, 0), Om, 0.0, 1e-3).isZero());
  // Lifted off (nothing sensed along the normal): μ̂ is kept, nothing pushed.
  EXPECT_TRUE(ff.update(linear(10, 0, 0), Vec6::Zero(), linear(0, 0.2, 0), linear(0, 0.2, 0), Om, 1.0, 1e-3)
                  .isZero());
  EXPECT_NEAR(ff.mu_hat(), 0.4, 1e-3);
}

TEST(FrictionFeedForward, AStuckTipTeachesNothing) {
  const Mat6 Om = board_motion_axes();
  FrictionFeedForward ff;
  // At rest the tangential reading is whatever the law pushes: μ̂ stays 0.
  for (int k = 0; k < 3000; ++k)
    (void)ff.update(linear(10, 0, 0), linear(10, 6, 0), linear(0, 0.001, 0), linear(0, 0.2, 0), Om, 1.0,
                    1e-3);
  EXPECT_EQ(ff.mu_hat(), 0.0);
  // Nor does free space (nothing sensed along the normal).
  for (int k = 0; k < 3000; ++k)
    (void)ff.update(linear(10, 0, 0), linear(0.5, 2, 0), linear(0, 0.2, 0), linear(0, 0.2, 0), Om, 1.0, 1e-3);
  EXPECT_EQ(ff.mu_hat(), 0.0);
}

}  // namespace
}  // namespace tandem::control
