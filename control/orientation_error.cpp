#include "control/orientation_error.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace tandem::control {

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_world_desired,
                                  const Eigen::Matrix3d& R_world_actual, OrientationErrorForm form) noexcept {
  if (form == OrientationErrorForm::kKhatib) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) e += R_world_actual.col(k).cross(R_world_desired.col(k));
    return 0.5 * e;
  }
  const Eigen::Matrix3d R_err = R_world_desired * R_world_actual.transpose();
  Eigen::Quaterniond q(R_err);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation
  const Eigen::Vector3d eps = q.vec();
  const double s = eps.norm();
  // Below 1e-9 the axis is numerically undefined; 2ε is θu to third order.
  if (s < 1e-9) return 2.0 * eps;
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * eps;
}

}  // namespace tandem::control
