#pragma once
// Spatial inertia of a rigid body (THEORY.md 1.2) stored as mass m, first
// moment h = m c and rotational inertia Ibar about the frame origin
// (Ibar = I_c + m ĉ ĉ^T); 10 numbers instead of a 6×6 matrix.
#include "dynamics/spatial/transform.hpp"

namespace tandem::dynamics {

struct Inertia {
  double m = 0.0;            ///< kg
  Vec3 h = Vec3::Zero();     ///< kg m: m * COM
  Mat3 Ibar = Mat3::Zero();  ///< kg m²: about the frame origin

  /// From mass, COM and rotational inertia about the COM (same axes).
  [[nodiscard]] static Inertia from_com(double mass, const Vec3& com, const Mat3& I_com) noexcept {
    const Mat3 c = skew(com);
    return {mass, mass * com, I_com - mass * c * c};
  }

  /// f = I v (motion -> force, same frame). RT-safe.
  [[nodiscard]] Vec6 operator*(const Vec6& v) const noexcept {
    Vec6 f;
    f.head<3>() = Ibar * v.head<3>() + h.cross(v.tail<3>());
    f.tail<3>() = m * v.tail<3>() - h.cross(v.head<3>());
    return f;
  }
  Inertia& operator+=(const Inertia& o) noexcept {
    m += o.m;
    h += o.h;
    Ibar += o.Ibar;
    return *this;
  }
  /// This inertia (given in frame B) expressed in frame A, with T = A_T_B:
  /// (B_X_A)^T I B_X_A. RT-safe.
  [[nodiscard]] Inertia to_parent(const Transform& T) const noexcept {
    const Vec3 hr = T.R * h;  // first moment about B's origin, A axes
    const Vec3& p = T.p;
    Inertia out;
    out.m = m;
    out.h = m * p + hr;
    // -m p̂p̂ - p̂ĥ - ĥp̂ with âb̂ = b aᵀ - (a·b) I: outer products, not 3×3 products.
    out.Ibar.noalias() = T.R * Ibar * T.R.transpose();
    out.Ibar.diagonal().array() += m * p.squaredNorm() + 2.0 * p.dot(hr);
    out.Ibar.noalias() -= (m * p + hr) * p.transpose();
    out.Ibar.noalias() -= p * hr.transpose();
    return out;
  }
  /// The 6×6 matrix. RT-safe.
  [[nodiscard]] Mat6 matrix() const noexcept {
    Mat6 M;
    const Mat3 H = skew(h);
    M << Ibar, H, H.transpose(), m * Mat3::Identity();
    return M;
  }
  [[nodiscard]] Vec3 com() const noexcept { return m > 0.0 ? Vec3(h / m) : Vec3::Zero(); }
  /// All zero (a virtual link such as the planar base's x and y stages): the
  /// diagonal suffices because a valid Ibar is positive semi-definite. RT-safe.
  [[nodiscard]] bool is_zero() const noexcept {
    return m == 0.0 && Ibar(0, 0) == 0.0 && Ibar(1, 1) == 0.0 && Ibar(2, 2) == 0.0;
  }
};

/// Spatial cross products (THEORY.md 1.2). RT-safe.
/// v × m (motion on motion).
[[nodiscard]] inline Vec6 cross_motion(const Vec6& v, const Vec6& m) noexcept {
  Vec6 out;
  out.head<3>() = v.head<3>().cross(m.head<3>());
  out.tail<3>() = v.tail<3>().cross(m.head<3>()) + v.head<3>().cross(m.tail<3>());
  return out;
}
/// v ×* f (motion on force) = -(v×)^T f.
[[nodiscard]] inline Vec6 cross_force(const Vec6& v, const Vec6& f) noexcept {
  Vec6 out;
  out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = v.head<3>().cross(f.tail<3>());
  return out;
}

}  // namespace tandem::dynamics
