// Frame conventions of THEORY.md 1.2 and 10 (last paragraph).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "dynamics/spatial/inertia.hpp"

namespace tandem::dynamics {
namespace {

Transform random_transform(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Transform T;
  T.R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  T.p = Vec3(u(rng), u(rng), u(rng));
  return T;
}
Vec6 random6(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = u(rng);
  return v;
}

TEST(Spatial, TransformComposedWithInverseIsIdentity) {
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Transform T = random_transform(rng);
    const Transform I = T * T.inverse();
    EXPECT_LT((I.R - Mat3::Identity()).norm(), 1e-14);
    EXPECT_LT(I.p.norm(), 1e-14);
    const Vec6 v = random6(rng);
    EXPECT_LT((T.motion_to_parent(T.motion_to_child(v)) - v).norm(), 1e-13);
    EXPECT_LT((T.force_to_parent(T.force_to_child(v)) - v).norm(), 1e-13);
  }
}

TEST(Spatial, ForceMotionDuality) {
  // (X* f)·(X v) = f·v: power is frame independent.
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    const Transform T = random_transform(rng);
    const Vec6 v = random6(rng), f = random6(rng);
    EXPECT_NEAR(T.force_to_child(f).dot(T.motion_to_child(v)), f.dot(v), 1e-12);
    // The 6×6 matrix agrees with the 3×3 form, and X* = X^-T.
    EXPECT_LT((T.motion_matrix_to_child() * v - T.motion_to_child(v)).norm(), 1e-13);
    EXPECT_LT((T.motion_matrix_to_child().transpose() * f - T.force_to_parent(f)).norm(), 1e-13);
  }
}

TEST(Spatial, AngularFirstLayoutOfKnownTwist) {
  // Pure rotation ω = 2 rad/s about the vertical axis through (1, 0, 0): the body
  // point at the origin moves with v_O = ω × (O - c) = 2 e_z × (-e_x) = -2 e_y.
  const Vec3 w(0, 0, 2), c(1, 0, 0);
  Vec6 twist;
  twist << w, -w.cross(c);
  EXPECT_EQ(twist[2], 2.0);
  EXPECT_NEAR(twist[4], -2.0, 1e-15);
  // Seen from a frame at c (same orientation), the twist is a pure rotation.
  Transform T_O_c;
  T_O_c.p = c;
  const Vec6 at_c = T_O_c.motion_to_child(twist);
  EXPECT_LT(at_c.tail<3>().norm(), 1e-15);
  EXPECT_LT((at_c.head<3>() - w).norm(), 1e-15);
}

TEST(Spatial, InertiaMatchesTheoryMatrixAndTransforms) {
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Vec3 c(0.1, -0.2, 0.3);
    Mat3 Ic;
    Ic << 0.3, 0.01, 0.02, 0.01, 0.4, 0.03, 0.02, 0.03, 0.5;
    const Inertia I = Inertia::from_com(2.0, c, Ic);
    Mat6 M;
    M << Ic + 2.0 * skew(c) * skew(c).transpose(), 2.0 * skew(c), 2.0 * skew(c).transpose(),
        2.0 * Mat3::Identity();
    EXPECT_LT((I.matrix() - M).norm(), 1e-14);
    const Transform T = random_transform(rng);  // T = A_T_B, I given in B
    const Mat6 X = T.motion_matrix_to_child();  // B_X_A
    EXPECT_LT((I.to_parent(T).matrix() - X.transpose() * M * X).norm(), 1e-13);
    const Vec6 v = random6(rng);
    EXPECT_LT((I * v - M * v).norm(), 1e-13);
    // v ×* = -(v ×)^T
    const Vec6 a = random6(rng), f = random6(rng);
    EXPECT_NEAR(cross_force(v, f).dot(a), -f.dot(cross_motion(v, a)), 1e-12);
  }
}

}  // namespace
}  // namespace tandem::dynamics
