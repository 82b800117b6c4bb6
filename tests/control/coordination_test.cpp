#include "control/coordination.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "control/joint_limits.hpp"

namespace tandem::control {
namespace {

TEST(Coordination, FeedforwardCopiesHandPlanarMotionWithinLimits) {
  Eigen::VectorXd qd_ref = Eigen::VectorXd::Zero(9), qdd_ref = Eigen::VectorXd::Zero(9);
  const BaseLimits lim{1.0, 300.0, 150.0};  // a_max = 2 m/s²
  base_feedforward({0.3, -0.1, 0.7}, {0.5, 0.0, 9.0}, lim, qd_ref, qdd_ref);
  EXPECT_DOUBLE_EQ(qd_ref(0), 0.3);
  EXPECT_DOUBLE_EQ(qd_ref(1), -0.1);
  EXPECT_DOUBLE_EQ(qdd_ref(0), 0.5);
  EXPECT_EQ(qd_ref.tail<7>().norm(), 0.0);  // vertical hand motion is not the base's job
  base_feedforward({3.0, 4.0, 0.0}, {0.0, 5.0, 0.0}, lim, qd_ref, qdd_ref);
  EXPECT_NEAR(qd_ref.head<2>().norm(), 1.0, 1e-15);
  EXPECT_NEAR(qd_ref(0) / qd_ref(1), 0.75, 1e-15);  // direction kept
  EXPECT_NEAR(qdd_ref(1), 2.0, 1e-15);
}

// The twist feed-forward moves the vehicle as one rigid body with the hand's
// planar twist: without yaw it is the translation feed-forward; a hand that
// turns in place makes the base orbit it (v_b = −ω × r, centripetal a_b =
// ω² r) and turn at the hand's rate; the yaw rate is clamped to the base's.
TEST(Coordination, TwistFeedforwardMovesTheVehicleAsOneRigidBody) {
  const BaseLimits lim;
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(9), qdd = Eigen::VectorXd::Zero(9);
  Eigen::VectorXd qd1 = qd, qdd1 = qdd;
  const Eigen::Vector3d v(0.2, -0.1, 0.05), a(0.3, 0.2, 0.0);
  base_feedforward(v, a, lim, qd1, qdd1);
  base_twist_feedforward(v, a, 0.0, 0.0, Eigen::Vector2d(0.7, -0.1), lim, qd, qdd);
  EXPECT_TRUE(qd.isApprox(qd1));
  EXPECT_TRUE(qdd.isApprox(qdd1));

  // The hand 0.8 m ahead (world x) of the base, standing still, yawing at 0.5 rad/s.
  const Eigen::Vector2d r(0.8, 0.0);
  base_twist_feedforward(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.5, 0.0, r, lim, qd, qdd);
  EXPECT_NEAR(qd(0), 0.0, 1e-12);
  EXPECT_NEAR(qd(1), -0.5 * 0.8, 1e-12);  // −ω × r
  EXPECT_NEAR(qd(2), 0.5, 1e-12);
  EXPECT_NEAR(qdd(0), 0.25 * 0.8, 1e-12);  // towards the hand: ω² r
  EXPECT_NEAR(qdd(1), 0.0, 1e-12);
  EXPECT_TRUE(qd.tail(6).isZero());

  base_twist_feedforward(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 4.0, 0.0, r, lim, qd, qdd);
  EXPECT_EQ(qd(2), lim.max_yaw_rate_rad_s);
}

TEST(Coordination, HeadingTargetPutsWristAtNominalAzimuth) {
  // THEORY 6.1: for q_n the wrist is at about (0.60, -0.15) m from the shoulder: ψ₀ ≈ -0.245 rad.
  const double psi0 = std::atan2(-0.15, 0.60);
  EXPECT_NEAR(psi0, -0.245, 1e-3);
  // Base at (1, 2) heading 0; wrist straight ahead of it along +x in the world:
  // the base should turn by -ψ₀ so the wrist sits at azimuth ψ₀ in B.
  const double th = base_heading_target({2.0, 2.0, 1.5}, 1.0, 2.0, 0.0, psi0);
  EXPECT_NEAR(th, -psi0, 1e-12);
  // Unwrapped next to the current heading: from θ_b = 2π + 0.1 the same
  // geometry asks for 2π - ψ₀, not -ψ₀.
  const double th2 = base_heading_target({2.0, 2.0, 1.5}, 1.0, 2.0, 2.0 * std::numbers::pi + 0.1, psi0);
  EXPECT_NEAR(th2, 2.0 * std::numbers::pi - psi0, 1e-12);
  EXPECT_NEAR(wrap_angle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-15);
}

JointLimits limits3() {
  JointLimits l;
  l.q_min = Eigen::Vector3d(-1.0, -2.0, -std::numeric_limits<double>::infinity());
  l.q_max = Eigen::Vector3d(1.0, 2.0, std::numeric_limits<double>::infinity());
  l.qd_max = Eigen::Vector3d::Constant(2.0);
  l.tau_max = Eigen::Vector3d(50.0, 10.0, 5.0);
  return l;
}

TEST(JointLimits, ClampsTorqueAndReportsViolations) {
  const JointLimits l = limits3();
  Eigen::VectorXd tau = Eigen::Vector3d(80.0, -3.0, -7.0);
  const Eigen::VectorXd q = Eigen::Vector3d(0.0, 0.0, 100.0);  // continuous joint 2: no position limit
  const Eigen::VectorXd qd = Eigen::Vector3d(0.0, -2.5, 0.0);
  const Eigen::VectorXd A = Eigen::Vector3d::Ones();
  const LimitReport r = apply_joint_limits(l, q, qd, A, tau);
  EXPECT_EQ(tau(0), 50.0);
  EXPECT_EQ(tau(1), -3.0);
  EXPECT_EQ(tau(2), -5.0);
  EXPECT_EQ(r.torque_clamped, 0b101u);
  EXPECT_EQ(r.velocity_violation, 0b010u);
  EXPECT_EQ(r.position_violation, 0u);
  EXPECT_EQ(r.in_soft_zone, 0u);
  EXPECT_TRUE(r.fault());
}

TEST(JointLimits, SoftGuardPushesOutOfTheMargin) {
  const JointLimits l = limits3();
  const Eigen::VectorXd A = Eigen::Vector3d(2.0, 1.0, 1.0);
  Eigen::VectorXd tau = Eigen::Vector3d::Zero();
  // Joint 0 at 0.98 (inside the 0.05 margin below q_max = 1), moving up.
  const LimitReport r =
      apply_joint_limits(l, Eigen::Vector3d(0.98, 0.0, 0.0), Eigen::Vector3d(0.1, 0.0, 0.0), A, tau);
  EXPECT_EQ(r.in_soft_zone, 0b001u);
  EXPECT_NEAR(tau(0), 2.0 * (-200.0 * 0.03 - 20.0 * 0.1), 1e-12);
  EXPECT_FALSE(r.fault());
  tau.setZero();
  const LimitReport out =
      apply_joint_limits(l, Eigen::Vector3d(0.0, -2.1, 0.0), Eigen::Vector3d::Zero(), A, tau);
  EXPECT_EQ(out.position_violation, 0b010u);
  EXPECT_GT(tau(1), 0.0);
}

}  // namespace
}  // namespace tandem::control
