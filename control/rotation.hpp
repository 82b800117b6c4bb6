#pragma once
// Rotations as configuration files write them: URDF roll-pitch-yaw
// (R = Rz(yaw) Ry(pitch) Rx(roll)) and rotation vectors θu. Configuration
// time and RT-safe alike (no allocation).
#include <Eigen/Core>

namespace tandem::control {

/// R = Rz(rpy.z) Ry(rpy.y) Rx(rpy.x) (rad), the URDF convention.
[[nodiscard]] Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) noexcept;

/// exp(θ̂u) for the rotation vector θu (rad); the identity for a zero vector.
[[nodiscard]] Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& theta_u_rad) noexcept;

}  // namespace tandem::control
