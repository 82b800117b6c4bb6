#include "control/rotation.hpp"

#include <Eigen/Geometry>

namespace tandem::control {

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) noexcept {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& theta_u_rad) noexcept {
  const double angle = theta_u_rad.norm();
  if (!(angle > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, theta_u_rad / angle).toRotationMatrix();
}

}  // namespace tandem::control
