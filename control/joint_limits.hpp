#pragma once
// Joint-level safety limits applied to the commanded torque every cycle
// (DESIGN.md "Safety"): hard torque clamps, velocity and position guards.
// A violation of a hard position or velocity limit is reported; the
// executive maps it to the safe stop.
#include <Eigen/Core>
#include <cstdint>

namespace tandem::control {

struct JointLimits {
  Eigen::VectorXd q_min;  ///< rad or m
  Eigen::VectorXd q_max;
  Eigen::VectorXd qd_max;         ///< |q̇| hard limit
  Eigen::VectorXd tau_max;        ///< |Γ| clamp (N m or N)
  double soft_margin = 0.05;      ///< rad/m inside the position limits where the guard starts
  double soft_stiffness = 200.0;  ///< N m per rad of penetration into the margin (per joint inertia 1)
  double soft_damping = 20.0;
};

/// Result flags of one check (bit per condition, per-joint detail in the masks).
struct LimitReport {
  std::uint32_t position_violation = 0;  ///< bit j: q_j outside [q_min, q_max]
  std::uint32_t velocity_violation = 0;  ///< bit j: |q̇_j| > qd_max
  std::uint32_t torque_clamped = 0;      ///< bit j: Γ_j was clamped
  std::uint32_t in_soft_zone = 0;        ///< bit j: the position guard pushed back
  [[nodiscard]] bool fault() const noexcept { return (position_violation | velocity_violation) != 0; }
};

/// Applies the soft position guard (a spring-damper pushing out of the
/// margin, scaled by the joint's diagonal inertia A_jj so it acts like an
/// acceleration), then clamps each Γ_j to ±tau_max_j. n ≤ 32. RT-safe.
[[nodiscard]] LimitReport apply_joint_limits(const JointLimits& limits,
                                             const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& qd,
                                             const Eigen::Ref<const Eigen::VectorXd>& A_diag,
                                             Eigen::Ref<Eigen::VectorXd> tau) noexcept;

}  // namespace tandem::control
