#pragma once
// Cross-product matrix (THEORY.md 1.2: â b = a × b).
#include "dynamics/spatial/types.hpp"

namespace tandem::dynamics {

/// skew(a) b = a × b. RT-safe.
[[nodiscard]] Mat3 skew(const Vec3& a) noexcept;

/// Inverse of skew for a skew-symmetric matrix (uses the antisymmetric part).
/// RT-safe.
[[nodiscard]] Vec3 unskew(const Mat3& m) noexcept;

}  // namespace tandem::dynamics
