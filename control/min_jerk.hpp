#pragma once
// Minimum-jerk (quintic) time scaling s(t) on [0, T]: s, ṡ, s̈ continuous
// (C²), zero velocity and acceleration at both ends, so chained segments
// stay C² across their junctions.

namespace tandem::control {

struct Scaling {
  double s = 0.0;         ///< progress in [0, 1]
  double ds_1_s = 0.0;    ///< ṡ, 1/s
  double dds_1_s2 = 0.0;  ///< s̈, 1/s²
};

/// s(τ) = 10τ³ - 15τ⁴ + 6τ⁵ with τ = t/T, clamped outside [0, T]. T must be
/// > 0 (checked at configuration time). RT-safe.
[[nodiscard]] Scaling min_jerk(double t_s, double duration_s) noexcept;

/// Peak |ṡ| of the minimum-jerk profile is 15/(8T); peak |s̈| is
/// 10/(√3 T²). Used to pick T from a speed or acceleration limit.
[[nodiscard]] constexpr double min_jerk_peak_speed(double duration_s) noexcept {
  return 15.0 / (8.0 * duration_s);
}
[[nodiscard]] double min_jerk_peak_accel(double duration_s) noexcept;

}  // namespace tandem::control
