#include "control/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tandem::control {

double wrap_angle(double a_rad) noexcept {
  const double two_pi = 2.0 * std::numbers::pi;
  double w = std::fmod(a_rad + std::numbers::pi, two_pi);
  if (w <= 0.0) w += two_pi;
  return w - std::numbers::pi;
}

void base_feedforward(const Eigen::Vector3d& v_hand_desired_m_s, const Eigen::Vector3d& a_hand_desired_m_s2,
                      const BaseLimits& limits, Eigen::Ref<Eigen::VectorXd> qd_ref,
                      Eigen::Ref<Eigen::VectorXd> qdd_ref) noexcept {
  Eigen::Vector2d v = v_hand_desired_m_s.head<2>();
  Eigen::Vector2d a = a_hand_desired_m_s2.head<2>();
  const double a_max = limits.max_force_N / limits.vehicle_mass_kg;
  if (v.norm() > limits.max_speed_m_s) v *= limits.max_speed_m_s / v.norm();
  if (a.norm() > a_max) a *= a_max / a.norm();
  qd_ref.head<2>() = v;
  qdd_ref.head<2>() = a;
}

void base_twist_feedforward(const Eigen::Vector3d& v_hand_desired_m_s,
                            const Eigen::Vector3d& a_hand_desired_m_s2, double w_hand_desired_rad_s,
                            double dw_hand_desired_rad_s2, const Eigen::Vector2d& r_base_hand_m,
                            const BaseLimits& limits, Eigen::Ref<Eigen::VectorXd> qd_ref,
                            Eigen::Ref<Eigen::VectorXd> qdd_ref) noexcept {
  const double w = std::clamp(w_hand_desired_rad_s, -limits.max_yaw_rate_rad_s, limits.max_yaw_rate_rad_s);
  const Eigen::Vector2d r = r_base_hand_m;
  // A heuristic bound on the yaw acceleration: the base's force limit at the
  // hand's lever (at least 0.5 m). Clamped before it enters a_b, so the
  // translation and the yaw stay one rigid-body motion.
  const double dw_max = limits.max_force_N / (limits.vehicle_mass_kg * std::max(r.norm(), 0.5));
  const double dw = std::clamp(dw_hand_desired_rad_s2, -dw_max, dw_max);
  const Eigen::Vector2d z_cross_r(-r.y(), r.x());
  const Eigen::Vector3d v(v_hand_desired_m_s.x() - w * z_cross_r.x(),
                          v_hand_desired_m_s.y() - w * z_cross_r.y(), 0.0);
  const Eigen::Vector3d a(a_hand_desired_m_s2.x() - dw * z_cross_r.x() + w * w * r.x(),
                          a_hand_desired_m_s2.y() - dw * z_cross_r.y() + w * w * r.y(), 0.0);
  base_feedforward(v, a, limits, qd_ref, qdd_ref);
  qd_ref(2) = w;
  qdd_ref(2) = dw;
}

double base_heading_target(const Eigen::Vector3d& p_world_wrist, double x_base_m, double y_base_m,
                           double theta_base_rad, double psi0_rad) noexcept {
  const double heading = std::atan2(p_world_wrist.y() - y_base_m, p_world_wrist.x() - x_base_m) - psi0_rad;
  return theta_base_rad + wrap_angle(heading - theta_base_rad);
}

}  // namespace tandem::control
