#include "control/op_space_law.hpp"

#include <cmath>
#include <numbers>

#include "control/orientation_error.hpp"

namespace tandem::control {
namespace {

void saturate(Eigen::Ref<Vec3> v, double max_norm) noexcept {
  const double n = v.norm();
  if (n > max_norm && n > 0.0) v *= max_norm / n;
}

}  // namespace

Vec6 motion_command(const TaskTarget& target, const TaskState& state, const MotionGains& gains,
                    Vec6* pose_error) noexcept {
  Vec6 e;
  e.head<3>() = orientation_error(target.R_world, state.R_world);
  e.tail<3>() = target.p_world_m - state.p_world_m;
  Vec6 f = target.xddot + gains.kv_1_s.cwiseProduct(target.xdot - state.xdot) + gains.kp_1_s2.cwiseProduct(e);
  saturate(f.head<3>(), gains.max_ang_accel_rad_s2);
  saturate(f.tail<3>(), gains.max_lin_accel_m_s2);
  if (pose_error != nullptr) *pose_error = e;
  return f;
}

Mat6 motion_selection(const Mat3& R_world_task, const Vec6& motion_axes) noexcept {
  // S maps world to task coordinates: S = R_world_taskᵀ.
  const Mat3 S = R_world_task.transpose();
  Mat6 Omega = Mat6::Zero();
  Omega.topLeftCorner<3, 3>() = S.transpose() * motion_axes.head<3>().asDiagonal() * S;
  Omega.bottomRightCorner<3, 3>() = S.transpose() * motion_axes.tail<3>().asDiagonal() * S;
  return Omega;
}

Vec6 force_command(const Vec6& f_desired, const Vec6& f_sensed, const Vec6& xdot,
                   const Eigen::Ref<const Mat6>& Lambda, const Mat6& Omega_bar,
                   const ForceGains& gains) noexcept {
  return f_desired + gains.kf * (f_desired - f_sensed) - gains.kvf_1_s * (Lambda * (Omega_bar * xdot));
}

Vec6 unified_task_force(const Eigen::Ref<const Mat6>& Lambda, const Eigen::Ref<const Vec6>& mu,
                        const Eigen::Ref<const Vec6>& p, const Mat6& Omega, const Mat6& Omega_bar,
                        const Vec6& f_star, const Vec6& F_force) noexcept {
  return Lambda * (Omega * f_star) + Omega_bar * F_force + mu + p;
}

void task_torque(const RefMat& J, const Vec6& F, const RefMat& Jbar, const RefVec& Gamma0,
                 OutVec tau) noexcept {
  Vec6 F_total = F;
  F_total.noalias() -= Jbar.transpose() * Gamma0;
  tau = Gamma0;
  tau.noalias() += J.transpose() * F_total;
}

void posture_acceleration(const RefVec& q, const RefVec& qd, const RefVec& q0, const RefVec& qd_ref,
                          const RefVec& qdd_ref, const RefVec& kp, const RefVec& kv, OutVec phi0) noexcept {
  phi0 = qdd_ref + kv.cwiseProduct(qd_ref - qd) + kp.cwiseProduct(q0 - q);
}

void posture_torque(const RefMat& A, const RefVec& phi0, const RefVec& b, const RefVec& g,
                    OutVec Gamma0) noexcept {
  Gamma0.noalias() = A * phi0;
  Gamma0 += b + g;
}

void WrenchFilter::set_cutoff(double cutoff_hz, double dt_s) noexcept {
  // Exact discretization of ẏ = ω_c (u - y) with u held over the sample.
  alpha_ = cutoff_hz > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * dt_s) : 1.0;
}

const Vec6& WrenchFilter::update(const Vec6& f) noexcept {
  y_ += alpha_ * (f - y_);
  return y_;
}

}  // namespace tandem::control
