#pragma once
// Orientation error for the operational-space task (THEORY.md 4.1). Both
// forms return a world-frame 3-vector e such that commanding ω ∝ e rotates R
// towards R_d.
#include <Eigen/Core>

namespace tandem::control {

enum class OrientationErrorForm {
  kAxisAngle,  ///< θu of R_d Rᵀ (default; exact, full gain up to θ → π)
  kKhatib,     ///< ½ Σ r_k × r_dk = sin θ u ([K87]; gain fades beyond 90°)
};

/// e_ω(R_d, R) with R_err = R_d Rᵀ; axis-angle via the unit quaternion of
/// R_err forced to η ≥ 0 (shortest rotation), so that R_d = exp(ê) R.
/// RT-safe.
[[nodiscard]] Eigen::Vector3d orientation_error(
    const Eigen::Matrix3d& R_world_desired, const Eigen::Matrix3d& R_world_actual,
    OrientationErrorForm form = OrientationErrorForm::kAxisAngle) noexcept;

}  // namespace tandem::control
