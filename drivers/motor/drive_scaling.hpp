#pragma once
// The one place where drive units become joint units (STYLE.md 17): encoder
// counts -> rad at the joint, per-mille-of-rated-torque -> N m at the joint.
// Parameters come from the vehicle file.
#include <cstdint>

namespace tandem::drivers {

struct DriveScaling {
  double counts_per_rev = 4096.0;     ///< encoder counts per motor revolution
  double gear_ratio = 1.0;            ///< motor revolutions per joint revolution
  double torque_constant_Nm_A = 0.1;  ///< motor torque per ampere
  double rated_torque_Nm = 1.0;       ///< motor rated torque (0x6076), the 1000 ‰ of 0x6071/0x6077
};

/// Encoder counts (0x6064) -> joint angle. RT-safe.
[[nodiscard]] double joint_position_rad(const DriveScaling& s, std::int64_t counts) noexcept;
/// Counts/s (0x606C) -> joint rate. RT-safe.
[[nodiscard]] double joint_velocity_rad_s(const DriveScaling& s, std::int64_t counts_s) noexcept;
/// Joint torque -> 0x6071 value (‰ of motor rated torque), rounded and
/// saturated to int16. RT-safe.
[[nodiscard]] std::int64_t target_torque_permille(const DriveScaling& s, double tau_joint_Nm) noexcept;
/// 0x6077 value -> joint torque. RT-safe.
[[nodiscard]] double joint_torque_Nm(const DriveScaling& s, std::int64_t permille) noexcept;
/// Motor current that produces a joint torque (for current limits and logs). RT-safe.
[[nodiscard]] double motor_current_A(const DriveScaling& s, double tau_joint_Nm) noexcept;
/// Inverse of joint_position_rad, for the simulated drive. RT-safe.
[[nodiscard]] std::int64_t position_counts(const DriveScaling& s, double q_joint_rad) noexcept;
[[nodiscard]] std::int64_t velocity_counts_s(const DriveScaling& s, double dq_joint_rad_s) noexcept;

}  // namespace tandem::drivers
