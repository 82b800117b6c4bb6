#pragma once
// Rigid transform = pose of a child frame B in a parent frame A (A_T_B: R, p),
// which is also the Plücker transform B_X_A of THEORY.md 1.2 with E = R^T and
// r = p. Storing the pose and applying the 3×3 blocks directly is cheaper than
// forming 6×6 matrices. All 6-vectors are angular first.
#include "dynamics/spatial/skew.hpp"

namespace tandem::dynamics {

struct Transform {
  Mat3 R = Mat3::Identity();  ///< A_R_B: B's axes in A coordinates
  Vec3 p = Vec3::Zero();      ///< A_p_B: B's origin in A coordinates

  [[nodiscard]] static Transform identity() noexcept { return {}; }

  /// A_T_B * B_T_C = A_T_C. RT-safe.
  [[nodiscard]] Transform operator*(const Transform& b) const noexcept { return {R * b.R, p + R * b.p}; }
  /// B_T_A. RT-safe.
  [[nodiscard]] Transform inverse() const noexcept { return {R.transpose(), -(R.transpose() * p)}; }
  /// Point given in B, returned in A. RT-safe.
  [[nodiscard]] Vec3 point_to_parent(const Vec3& x_B) const noexcept { return p + R * x_B; }

  /// B_X_A v: motion vector in A coordinates -> B coordinates. RT-safe.
  [[nodiscard]] Vec6 motion_to_child(const Vec6& v) const noexcept {
    Vec6 out;
    out.head<3>() = R.transpose() * v.head<3>();
    out.tail<3>() = R.transpose() * (v.tail<3>() - p.cross(v.head<3>()));
    return out;
  }
  /// A_X_B v: motion vector in B coordinates -> A coordinates. RT-safe.
  [[nodiscard]] Vec6 motion_to_parent(const Vec6& v) const noexcept {
    Vec6 out;
    out.head<3>() = R * v.head<3>();
    out.tail<3>() = R * v.tail<3>() + p.cross(out.head<3>());
    return out;
  }
  /// B_X_A^* f: force vector in A coordinates -> B coordinates. RT-safe.
  [[nodiscard]] Vec6 force_to_child(const Vec6& f) const noexcept {
    Vec6 out;
    out.head<3>() = R.transpose() * (f.head<3>() - p.cross(f.tail<3>()));
    out.tail<3>() = R.transpose() * f.tail<3>();
    return out;
  }
  /// (B_X_A)^T f = A_X_B^* f: force vector in B coordinates -> A coordinates. RT-safe.
  [[nodiscard]] Vec6 force_to_parent(const Vec6& f) const noexcept {
    Vec6 out;
    out.tail<3>() = R * f.tail<3>();
    out.head<3>() = R * f.head<3>() + p.cross(out.tail<3>());
    return out;
  }
  /// The 6×6 matrix B_X_A (tests and the recursive Λ⁻¹ only). RT-safe.
  [[nodiscard]] Mat6 motion_matrix_to_child() const noexcept {
    Mat6 X;
    const Mat3 E = R.transpose();
    X << E, Mat3::Zero(), -E * skew(p), E;
    return X;
  }
};

}  // namespace tandem::dynamics
