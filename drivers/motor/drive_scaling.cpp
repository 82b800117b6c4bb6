#include "drivers/motor/drive_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tandem::drivers {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
std::int64_t round_sat(double v, double lo, double hi) noexcept {
  if (!std::isfinite(v)) return 0;
  return static_cast<std::int64_t>(std::llround(std::clamp(v, lo, hi)));
}
}  // namespace

double joint_position_rad(const DriveScaling& s, std::int64_t counts) noexcept {
  return static_cast<double>(counts) / s.counts_per_rev * kTwoPi / s.gear_ratio;
}

double joint_velocity_rad_s(const DriveScaling& s, std::int64_t counts_s) noexcept {
  return static_cast<double>(counts_s) / s.counts_per_rev * kTwoPi / s.gear_ratio;
}

std::int64_t target_torque_permille(const DriveScaling& s, double tau_joint_Nm) noexcept {
  const double motor_Nm = tau_joint_Nm / s.gear_ratio;
  return round_sat(motor_Nm / s.rated_torque_Nm * 1000.0, -32768.0, 32767.0);
}

double joint_torque_Nm(const DriveScaling& s, std::int64_t permille) noexcept {
  return static_cast<double>(permille) / 1000.0 * s.rated_torque_Nm * s.gear_ratio;
}

double motor_current_A(const DriveScaling& s, double tau_joint_Nm) noexcept {
  return tau_joint_Nm / s.gear_ratio / s.torque_constant_Nm_A;
}

std::int64_t position_counts(const DriveScaling& s, double q_joint_rad) noexcept {
  return round_sat(q_joint_rad * s.gear_ratio / kTwoPi * s.counts_per_rev, -2147483648.0, 2147483647.0);
}

std::int64_t velocity_counts_s(const DriveScaling& s, double dq_joint_rad_s) noexcept {
  return round_sat(dq_joint_rad_s * s.gear_ratio / kTwoPi * s.counts_per_rev, -2147483648.0, 2147483647.0);
}

}  // namespace tandem::drivers
