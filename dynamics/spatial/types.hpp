#pragma once
// Fixed-size linear-algebra types of the dynamics library. Joint-space
// objects have a compile-time maximum size (kMaxDof) and the model's real n at
// run time: their storage lives inside the object, so no algorithm allocates.
#include <Eigen/Core>

namespace tandem::dynamics {

/// Compile-time maximum number of moving joints of a Model.
inline constexpr int kMaxDof = 16;
/// Largest operational task (6-D pose).
inline constexpr int kMaxTask = 6;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// n-vector, n <= kMaxDof (joint space).
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;
/// n×n joint-space matrix.
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxDof>;
/// 6×n frame Jacobian.
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxDof>;
/// m-vector, m <= 6 (task space).
using VecT = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTask, 1>;
/// m×m task-space matrix.
using MatT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxTask, kMaxTask>;
/// m×n task Jacobian.
using MatTX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxTask, kMaxDof>;
/// n×m generalized inverse.
using MatXT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxTask>;

/// Read-only view of a joint-space vector (any contiguous double vector binds without a copy).
using VecXRef = Eigen::Ref<const Eigen::VectorXd>;

/// THEORY.md 1.1: g0 = (0, 0, -9.81) m/s² in W.
inline constexpr double kGravity_m_s2 = 9.81;

}  // namespace tandem::dynamics
